"""Figure 2.6: position and velocity estimation errors of the HGO, SMO and NESO, nominal plant
(§2.3.5, after [48]), regenerated on substitute data (see ``examples/ch2_comparison/``).

Also the shared drawing of the open-loop Figures 2.6–2.8 (:func:`draw_open_loop`).
"""

from __future__ import annotations

from . import style

__all__ = ["make", "draw_open_loop", "THESIS_CAPTION", "COLORS"]

THESIS_CAPTION = "Estimation error of the nominal plant"
#: one colour per observer in all six figures; the linear ESO (beyond the thesis) in grey
COLORS = {"HGO": "C0", "SMO": "C1", "NESO": "C2", "LESO": "0.6"}
_ORDER = ("SMO", "HGO", "LESO", "NESO")  # the SMO's position error is the noise: drawn first, underneath


def draw_open_loop(result, out_root, name: str, condition: str, caption: str) -> None:
    """(a) position and (b) velocity estimation errors (estimate − plant) of every observer.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch2_comparison.run` (draws ``result.data["open"]`` only).
    out_root : path-like
    name : str
        File stem.
    condition : str
        "nominal", "friction" or "inertia".
    caption : str
        The thesis caption, used as the title.
    """
    d = result.data["open"][condition]
    t = d["t"]
    fig, ax = style.figure(2, 1, figsize=(7.2, 5.2), sharex=True)
    for o in _ORDER:
        extra = o in result.data["extra_observers"]
        kw = dict(
            color=COLORS[o],
            lw=0.8 if extra else 1.0,
            ls="--" if extra else "-",
            label=f"{o} (beyond the thesis)" if extra else o,
            zorder=1 if o == "SMO" else 2,
        )
        ax[0].plot(t, d[o]["e_pos"], **kw)
        ax[1].plot(t, d[o]["e_vel"], **kw)
    fig.suptitle(f"{caption} (substitute data)")
    ax[0].set(ylabel="position error [rad]", title="(a) position estimation error")
    ax[1].set(ylabel="velocity error [rad/s]", xlabel="t [s]", title="(b) velocity estimation error")
    ax[0].legend(loc="upper right", ncol=4)
    style.tight_layout(fig)
    style.save(fig, out_root, name)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.6 (nominal plant) and write it with ``style.save``.

    Parameters
    ----------
    result : ChapterResult
    out_root : path-like
    name : str
    """
    draw_open_loop(result, out_root, name, "nominal", THESIS_CAPTION)
