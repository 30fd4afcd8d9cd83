"""Beyond the thesis (§7.2, discrete time): the discrete switching law on the ZOH PMSM — e_y in
its proved quasi-sliding band, e_1 with and without the injection into e_1."""

from __future__ import annotations

import numpy as np

from . import style

__all__ = ["make"]


def make(result, out_root, name: str) -> None:
    """(a) |e_y[k]| for the equivalent-control step and Gao's law with the band Δ; (b) |e_1[k]|
    with (→ 0) and without the injection (within g·Δ∞).

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.beyond_future_work.run` (draws ``result.data["law"]``).
    out_root : path-like
    name : str
        File stem.
    """
    laws, h = result.data["law"], result.data["law_h"]
    fig, ax = style.figure(1, 2, figsize=(9.6, 3.6))
    for (law, dec), col in ((("deadbeat", False), "C0"), (("gao", False), "C1")):
        v = laws[(law, dec)]
        k = np.arange(v["run"].ey.shape[0])
        ax[0].semilogy(
            k,
            np.maximum(np.abs(v["run"].ey[:, 0]), 1e-12),
            color=col,
            label=f"{'a = 0 (equivalent control)' if law == 'deadbeat' else 'Gao, a = 1/2'}",
        )
        ax[0].axhline(v["band"], color=col, ls="--", lw=0.8)
    ax[0].annotate(
        r"band $\Delta = \sigma + \delta$",
        (k[-1], laws[("deadbeat", False)]["band"]),
        textcoords="offset points",
        xytext=(-4, 4),
        ha="right",
        fontsize=style.NOTE_FS,
    )
    ax[0].set(
        xlabel=f"step k [-] (h = {h:g} pu)", ylabel=r"$|e_y[k]|$ [pu]", title=r"(a) $e_y$ reaches its band and stays"
    )
    ax[0].legend()
    for dec, col, lab in (
        (False, "C0", r"$\Gamma = [\Gamma_1; 0]$ only"),
        (True, "C2", r"with $-N_{21} e_y$ into $e_1$"),
    ):
        v = laws[("deadbeat", dec)]
        k = np.arange(v["run"].e1.shape[0])
        ax[1].semilogy(k, np.maximum(np.abs(v["run"].e1[:, 0]), 1e-18), color=col, label=lab)
    ub = laws[("deadbeat", False)]["bound"]
    ax[1].axhline(ub.e1, color="C0", ls="--", lw=0.8)
    ax[1].annotate(
        r"$g\,\Delta_\infty$ (proved limsup)",
        (k[-1], ub.e1),
        textcoords="offset points",
        xytext=(-4, 4),
        ha="right",
        fontsize=style.NOTE_FS,
    )
    ax[1].set(xlabel=f"step k [-] (h = {h:g} pu)", ylabel=r"$|e_1[k]|$ [pu]", title=r"(b) $e_1$: bounded, or $\to 0$")
    ax[1].legend()
    style.tight_layout(fig)
    style.save(fig, out_root, name)
