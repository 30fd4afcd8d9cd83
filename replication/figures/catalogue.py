"""The thesis' 32 figures as listed in its List of Figures (number, caption, page).

The captions are transcribed once, here, from the List of Figures of the thesis text
(spacing of the extraction normalised); the figure index of REPORT.md and the review PDF
read them from this table.
"""

from __future__ import annotations

__all__ = ["THESIS_FIGURES", "thesis_caption", "figure_name"]

#: (number, caption as listed, page) in thesis order
THESIS_FIGURES = (
    ("1.1", "Open-Loop System Configuration", 2),
    ("1.2", "Closed-Loop Observer-based Control System", 2),
    ("1.3", "Luenberger Observer Error Trajectory", 6),
    ("1.4", "The Utkin Observer Error Trajectory", 8),
    ("1.5", "Block Diagram of the Observer Based Motor Drive", 12),
    ("1.6", "Block Diagram of the SRM Sliding Mode Observer", 14),
    ("2.1", "Observation of the Entire State Vector", 26),
    ("2.2", "Feedback Control Law $Lx$ Implemented by a Functional Observer", 29),
    ("2.3", "Exploded View of Darouach Functional Observer", 35),
    ("2.4", "Schematic of a Reduced-Order Observer", 41),
    ("2.5", "Distributed Control Systems", 44),
    ("2.6", "Estimation error of the nominal plant", 55),
    ("2.7", "Estimation error of the plant with 0.5N-m coulomb friction", 55),
    ("2.8", "Estimated error with 100% change of inertia", 56),
    ("2.9", "Observer Based State Feedback Control Configuration", 56),
    ("2.10", "Nominal responses of the control systems", 57),
    ("2.11", "Simulation results with $0.5N - m$ coulomb frictions", 57),
    ("2.12", "Simulation results with sinusoid disturbance", 57),
    ("3.1", "Error Trajectory for $e_1$, and $e_y$", 80),
    ("4.1", "Complete simulation model in block diagram form", 102),
    ("4.2", "Error Trajectory for $e_y$ and $e_1$", 103),
    ("4.3", "$q$ -axis current variation and the speed response for a step", 104),
    ("4.4", "Time variations of $e_y(t)$ and $e_1(t)$ during the transient period", 104),
    ("4.5", "$q$ -axis current and the speed response for a step load torque", 105),
    ("4.6", "Time variations of $e_y(t)$ and $e_1(t)$ during the speed fluctuation", 105),
    ("4.7", "Estimated $q$ -axis current and speed response with inaccurate machine parameters", 106),
    ("4.8", "Time variations of $e_y(t)$ and $e_1(t)$ with inaccurate machine parameters", 107),
    ("6.1", "Error Trajectory for $e_1$, and $e_y$", 148),
    (
        "C.1",
        "Block Diagram of ideal sliding mode control loop. A discontinuous controller forces the output $x(t)$ of the plant to exactly track the desired trajectory $x_d(t)$. No chattering occurs since the control loop is free of unmodelled dynamics",
        166,
    ),
    (
        "C.2",
        "Ideal sliding mode in first-order system. State $x(t)$ converges to the desired $x_d(t)$ in finite time, i.e. $s(t) = 0$ after $t \\approx 0.45s$. Thereafter, control $u(t)$ switches with infinite frequency and shows as a black area. Equivalent control $u_{eq}$ is drawn as a dashed line (a) output and desired output, (b) control inputs and sliding variable",
        168,
    ),
    (
        "C.3",
        "Control loop with actuator dynamics in ideal control design. Sliding mode does not occur since the actuator dynamics are excited by the fast switching of the discontinuous controller, leading to chattering in the loop",
        169,
    ),
    (
        "C.4",
        "Chattering in first-order system with second-order actuator dynamics, under discontinuous control. After switches in control $u(t)$, actuator output, $w(t)$ lags behind, leading to oscillatory system trajectories. (a) output and desired output, (b) control inputs and sliding variable",
        170,
    ),
)


def figure_name(number: str) -> str:
    """The file stem of a thesis figure: ``"4.2"`` → ``"fig4_2"``, ``"C.1"`` → ``"figC_1"``.

    Parameters
    ----------
    number : str

    Returns
    -------
    str
    """
    return "fig" + number.replace(".", "_")


def thesis_caption(number: str) -> str:
    """The caption of thesis figure ``number`` as listed in the List of Figures.

    Parameters
    ----------
    number : str

    Returns
    -------
    str

    Raises
    ------
    KeyError
        No such figure in the thesis.
    """
    for num, cap, _ in THESIS_FIGURES:
        if num == number:
            return cap
    raise KeyError(f"the thesis has no Figure {number}")


#: what the thesis' text says each data figure shows, verbatim (math as in the text extraction);
#: a FigureSpec's own ``quote`` takes precedence
TEXT_QUOTES = {
    "1.3": "Figure 1.3 illustrates the error trajectory that will result when plotting e_2(t) against e_1(t).",
    "1.4": "it can be seen from Figure 1.4 that the error trajectory does approach the origin, however does so in an "
    "oscillatory manner. The Sliding Mode Observer error equation e_1(t) approaches zero in finite time, while "
    "e_2(t) approaches zero as time approaches infinity.",
    "2.6": "Figure 2.6 shows the position and velocity estimation errors for the nominal plant in terms of the tracking "
    "errors for y and ŷ.",
    "2.7": "Figure 2.7 illustrates the tracking errors for plants with added coulomb friction, clearly demonstrating that "
    "NESO and SMO are much more robust than HGO in the presence of disturbance.",
    "2.8": "Figure 2.8 illustrates the simulation results for the plant with a 100% increase of inertia.",
    "2.10": "Both control systems appear to have similar output responses for the nominal plant.",
    "2.11": "as soon as unknown friction or disturbances are introduced, the differences between NESO and SMO become "
    "apparent, indicating that NESO-based design has inherent robustness against the uncertainties.",
    "2.12": "as soon as unknown friction or disturbances are introduced, the differences between NESO and SMO become "
    "apparent",
    "3.1": "As can be seen in Fig 3.1, the initial error in e_y(t) is dragged towards the plane e_y(t) = 0 in finite time "
    "and e(t) slides along the plane e_y(t) = 0 towards the origin.",
    "6.1": "As can be seen in Fig 6.1, the initial error in e_y(t) is dragged towards the plane e_y(t) = 0 in finite time "
    "and e(t) slides along the plane e_y(t) = 0 towards the origin.",
    "C.2": "After reaching the sliding manifold s(t) = 0 at t ≈ 0.45s, system trajectory x(t) coincides exactly with the "
    "desired x_d(t), and control w(t) is switched at very high frequency, creating a solidly black area. For "
    "illustration, Figure C.2(b) shows equivalent control w_eq(t) in (C.15) as a white dashed line in this black "
    "area.",
    "C.4": "Figure C.4(a) depicts output x(t) oscillating around the desired x_d(t) after t ≈ 0.5s. In Figure C.4(b) control u(t) switches at finite frequency (solid line), whereas output w(t) of the actuator "
    "(dotted line) clearly cannot follow the steps in control command u(t).",
}


def text_quote(number: str) -> str:
    """What the text says figure ``number`` shows ("" when it says nothing quotable)."""
    return TEXT_QUOTES.get(number, "")
