"""Figure 2.10: nominal responses of the SMO- and NESO-based control systems (§2.3.5, after [48],
configuration of Fig. 2.9), regenerated on substitute data (see ``examples/ch2_comparison/``).

Also the shared drawing of the closed-loop Figures 2.10–2.12 (:func:`draw_closed_loop`).
"""

from __future__ import annotations

from . import style
from .fig2_6 import COLORS

__all__ = ["make", "draw_closed_loop", "THESIS_CAPTION"]

THESIS_CAPTION = "Nominal responses of the control systems"
_LOOPS = {"SMO": "SMO + state feedback", "NESO": "NESO + ADRC"}


def draw_closed_loop(result, out_root, name: str, condition: str, caption: str) -> None:
    """(a) position y and reference r, (b) tracking error r − y, (c) control torque u, both loops.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch2_comparison.run` (draws ``result.data["closed"]`` only).
    out_root : path-like
    name : str
        File stem.
    condition : str
        "nominal", "friction" or "sinusoid".
    caption : str
        The thesis caption, used as the title.
    """
    d = result.data["closed"][condition]
    t = d["t"]
    fig, ax = style.figure(3, 1, figsize=(7.2, 6.6), sharex=True)
    ax[0].plot(t, d["r"], "k--", lw=0.9, label="reference r (trapezoidal profile)")
    for o, lab in _LOOPS.items():
        ax[0].plot(t, d[o]["y"], color=COLORS[o], label=lab)
        ax[1].plot(t, d[o]["e"], color=COLORS[o], label=lab)
        ax[2].plot(t, d[o]["u"], color=COLORS[o], lw=0.8, label=lab)
    fig.suptitle(f"{caption} (substitute data)")
    ax[0].set(ylabel="y, r [rad]", title="(a) position y and reference r")
    ax[0].legend(loc="lower right")
    ax[1].set(ylabel="r - y [rad]", title="(b) tracking error r - y")
    ax[2].set(ylabel="u [N m]", xlabel="t [s]", title="(c) control torque u")
    style.tight_layout(fig)
    style.save(fig, out_root, name)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.10 (nominal plant) and write it with ``style.save``.

    Parameters
    ----------
    result : ChapterResult
    out_root : path-like
    name : str
    """
    draw_closed_loop(result, out_root, name, "nominal", THESIS_CAPTION)
