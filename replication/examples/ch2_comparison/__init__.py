"""§2.3.5: the comparison of advanced state observers after the thesis' reference [48]
(W. Wang and Z. Gao, "A comparison study of advanced state observer design techniques",
ACC 2003), regenerated on *substitute data* (Figures 2.6–2.8 and 2.10–2.12).

The plant, the observer gains, the noise level and the test signals of [48] could not be
found (only its abstract is available), so this is a **replication on different data**:

* plant: the mechanical part of the MathWorks DC-motor example (J = 0.02 kg·m²,
  Kf = 0.2 N·m·s/rad, load-torque input T_d), torque-commanded:
  ÿ = −a ẏ + b (u + d), a = Kf/J, b = 1/J, u and d in N·m;
* Coulomb friction −0.5 sgn(ẏ) N·m enters like T_d (set-valued at ẏ = 0: sticking);
* observers: Khalil's high-gain observer (HGO, §2.3.2), Utkin's sliding-mode observer
  (SMO, (2.67)–(2.72) of §2.3.3), Han's nonlinear extended state observer with fal() gains
  (NESO, §2.3.4), and (beyond the thesis) the linear ESO (LESO);
* the rule of [48] "the parameters of the observers are adjusted so that their
  sensitivities to the measurement noise are roughly the same" is made exact: each
  observer's one bandwidth parameter is solved for so that its steady-state RMS
  velocity-estimation error under the noise alone equals that of the HGO (ε = 0.01 s);
* closed loop (Fig. 2.9): trapezoidal profile → state feedback (separation principle)
  with the SMO estimates, or ADRC with the NESO estimates and its disturbance estimate.

Sign terms are handled consistently with Filippov solutions (the sign taken implicitly at
the end of each step, as in :mod:`replication.simulate.sliding`): the SMO injection and the
Coulomb friction, including sticking.  Linear loops with sign terms use the exact
discretization of the linear part and loops with the NESO classical RK4 with the friction sign
solved implicitly, both from :mod:`replication.simulate.fixed_step_sign`.  Every threshold that
turns a measured number into a verdict is fixed in :mod:`.data`, with its reason, before any run.

The package by concern: :mod:`.data` (every number), :mod:`.signals`, :mod:`.observers`,
:mod:`.runs` (plant and observer together), :mod:`.tuning` (the equal-noise rule),
:mod:`.metrics`, :mod:`.claims`, :mod:`.report` (figures, findings), :mod:`.assumptions`.
"""

from __future__ import annotations

import numpy as np

from ...simulate.fixed_step_sign import simulate_linear_sign
from .._common import ChapterResult
from .assumptions import ASSUMPTIONS
from .claims import closed_claims, data_entries, open_claims
from .data import (
    CHAPTER,
    CLOSED_CONDITIONS,
    EQUAL_NOISE_RTOL,
    FAL_ALPHAS,
    FAL_DELTA,
    NOISE_STD,
    NOISE_TS,
    NOMINAL,
    OBSERVERS,
    OPEN_CONDITIONS,
    PLANTS,
    PROFILE,
    STEPS_PER_SAMPLE,
    T_CLOSED,
    T_OPEN,
    THESIS_OBSERVERS,
    U_STEP,
    H,
    Plant,
)
from .metrics import closed_metrics, neso_fal_activity, open_metrics, rms, settling_time
from .observers import LinearObserver, fal, hgo, leso, neso_gains, smo
from .report import figures, findings, gains_text
from .runs import (
    closed_loop_run,
    joint_linear,
    open_loop_run,
    open_loop_run_at_rest,
    sign_offsets,
    simulate_neso,
    step_of,
)
from .signals import disturbance, noise_record, trapezoid
from .tuning import equal_noise_rule, noise_only_rms, tune_equal_noise

__all__ = [
    "run",
    "CHAPTER",
    "ASSUMPTIONS",
    "Plant",
    "PLANTS",
    "NOMINAL",
    "noise_record",
    "trapezoid",
    "disturbance",
    "hgo",
    "leso",
    "smo",
    "neso_gains",
    "fal",
    "simulate_linear_sign",
    "simulate_neso",
    "open_loop_run",
    "noise_only_rms",
    "open_loop_run_at_rest",
    "tune_equal_noise",
    "closed_loop_run",
    "settling_time",
    "rms",
    "LinearObserver",
    "joint_linear",
    "sign_offsets",
    "step_of",
    "open_claims",
    "closed_claims",
    "CLOSED_CONDITIONS",
    "EQUAL_NOISE_RTOL",
    "FAL_ALPHAS",
    "FAL_DELTA",
    "H",
    "NOISE_STD",
    "NOISE_TS",
    "OBSERVERS",
    "OPEN_CONDITIONS",
    "PROFILE",
    "STEPS_PER_SAMPLE",
    "T_CLOSED",
    "T_OPEN",
    "THESIS_OBSERVERS",
    "U_STEP",
]


def run(*, steps: int = STEPS_PER_SAMPLE) -> ChapterResult:
    """§2.3.5 regenerated on substitute data: tuning, open- and closed-loop tests, claims.

    Parameters
    ----------
    steps : int
        Integration steps per noise sample (the test of step independence halves the step).

    Returns
    -------
    ChapterResult
        chapter ``"ch2_comparison"``; ``data`` holds what Figs 2.6–2.8 and 2.10–2.12 draw.
    """
    noise = noise_record(int(round(max(T_OPEN, T_CLOSED) / NOISE_TS)))
    tune = equal_noise_rule(noise, steps=steps)
    bw = tune["bandwidth"]
    runs = {c: {o: open_loop_run(o, bw[o], PLANTS[c], noise, steps=steps) for o in OBSERVERS} for c in OPEN_CONDITIONS}
    quiet = {o: open_loop_run_at_rest(o, bw[o], noise, steps=steps) for o in OBSERVERS}
    clean = {o: open_loop_run(o, bw[o], NOMINAL, None, steps=steps) for o in OBSERVERS}
    m = open_metrics(runs, quiet, clean, tune)
    cl = {c: {o: closed_loop_run(o, bw[o], c, noise, steps=steps) for o in ("SMO", "NESO")} for c in CLOSED_CONDITIONS}
    cm = closed_metrics(cl)
    fal_active = neso_fal_activity(noise, bw["NESO"], steps=steps)
    rc = {**open_claims(m, tune), **closed_claims(cm), **data_entries()}
    cm["output_gap"] = {c: float(np.max(np.abs(cl[c]["SMO"]["y"] - cl[c]["NESO"]["y"]))) for c in CLOSED_CONDITIONS}
    k = slice(None, None, steps)  # the figures get one point per noise sample
    data = dict(
        open={
            c: dict(
                t=runs[c]["HGO"]["t"][k],
                **{o: dict(e_pos=runs[c][o]["e_pos"][k], e_vel=runs[c][o]["e_vel"][k]) for o in OBSERVERS},
            )
            for c in OPEN_CONDITIONS
        },
        closed={
            c: dict(
                t=cl[c]["SMO"]["t"][k],
                r=cl[c]["SMO"]["r"][k],
                **{o: dict(y=cl[c][o]["y"][k], e=cl[c][o]["e"][k], u=cl[c][o]["u"][k]) for o in ("SMO", "NESO")},
            )
            for c in CLOSED_CONDITIONS
        },
        tuning=tune,
        metrics=m,
        closed_metrics=cm,
        fal_active=fal_active,
        gains=gains_text(tune),
        observers=THESIS_OBSERVERS,
        extra_observers=("LESO",),
        noise_std=NOISE_STD,
    )
    return ChapterResult(
        CHAPTER,
        "§2.3.5: comparison of advanced observers (after [48]), on substitute data",
        rc,
        ASSUMPTIONS,
        figures(),
        findings(tune, m, cm, fal_active),
        data=data,
    )
