"""The plots of Figs. 4.2–4.8 (the §4.4.5 drive), drawn from the Chapter 4 result only.

``result.data`` holds the runs of :func:`replication.examples.ch4_drive.run_scenarios` for the
primary configuration (decoupling with ω̂) and the variant (decoupling with the machine's ω),
and the sampled-relay illustration; nothing here simulates or designs.
"""

from __future__ import annotations

import numpy as np

from . import style

__all__ = ["fig4_2", "fig4_3", "fig4_4", "fig4_5", "fig4_6", "fig4_7", "fig4_8"]

PRIMARY_LABEL = r"(4.55) with $\hat\omega$ (sensorless)"
VARIANT_LABEL = r"(4.55) with $\omega$ (measured speed)"
#: the window of Figs. 4.4 and 4.8 (s) and of the primary runs' plots (they stop within ms)
WINDOW_S = 0.2


def _ms(t):
    return 1e3 * np.asarray(t)


def _stop_note(ax, run) -> None:
    if np.isfinite(run.diverged_at_s):
        ax.axvline(_ms(run.diverged_at_s), color="k", lw=0.6, ls=":")
        ax.annotate(
            f"stopped at {run.diverged_at_s * 1e3:.3g} ms\n(|$\\hat\\omega$| or |$e_1$| > 10 pu)",
            (0.03, 0.95),
            xycoords="axes fraction",
            va="top",
            fontsize=style.NOTE_FS,
        )


def _mark_sliding(ax, ts: float, y=0.0) -> None:
    if np.isfinite(ts):
        ax.plot([_ms(ts)], [y], "o", color="k", ms=4.5, zorder=5)
        ax.annotate(
            f"sliding from {ts * 1e3:.3g} ms",
            (_ms(ts), y),
            textcoords="offset points",
            xytext=(0, -9),
            ha="center",
            va="top",
            fontsize=style.NOTE_FS,
        )


def fig4_2(result, out_root, name: str) -> None:
    """e_y, e_1 and the phase plane from Fig. 4.2's initial errors, both configurations."""
    runs = [
        (result.data["primary"]["fig42"], PRIMARY_LABEL, "-"),
        (result.data["variant"]["fig42"], VARIANT_LABEL, "--"),
    ]
    fig, ax = style.figure(1, 3, figsize=(10.5, 3.6))
    for run, lab, ls in runs:
        ax[0].plot(_ms(run.t_s), run["e_y"], ls, label=lab)
        ax[1].plot(_ms(run.t_s), run["e_1"], ls, label=lab)
        ax[2].plot(run["e_y"], run["e_1"], ls, label=lab)
    first = runs[0][0]
    ax[0].plot([_ms(first.reaching_time_s)], [0.0], "s", color="C1", ms=4.5, zorder=5)
    ax[0].annotate(
        f"first arrival {first.reaching_time_s * 1e3:.3g} ms\n(a crossing)",
        (_ms(first.reaching_time_s), 0),
        textcoords="axes fraction",
        xytext=(0.36, 0.22),
        fontsize=style.NOTE_FS,
        arrowprops=dict(arrowstyle="->", lw=0.6),
    )
    _mark_sliding(ax[0], result.data["sliding_from"]["fig42"])
    # the time axes start a little before 0, so that the first arrival is not drawn on the frame
    ax[0].set(xlabel="t [ms]", ylabel=r"$e_y$ [pu]", title=r"(a) $e_y(t)$", xlim=(-3, 80))
    ax[1].set(xlabel="t [ms]", ylabel=r"$e_1$ [pu]", title=r"(b) $e_1(t)$", xlim=(-3, 80))
    ax[2].set(xlabel=r"$e_y$ [pu]", ylabel=r"$e_1$ [pu]", title=r"(c) $(e_y, e_1)$ plane")
    style.tight_layout_legend_below(fig, ax[2].get_lines(), ncol=2)
    style.save(fig, out_root, name)


def _currents_speed(ax_i, ax_w, run, t_scale=1.0, unit="s", hat_current=False) -> None:
    t = np.asarray(run.t_s) * t_scale
    ax_i.plot(t, run["iq_ref"], color="0.5", lw=0.8, label=r"$i_q^{ref}$")
    ax_i.plot(t, run["i_q"], label=r"$i_q$")
    if hat_current:
        ax_i.plot(t, run["iq_hat"], "--", lw=0.9, label=r"$\hat i_q$")
    ax_w.plot(t, run["speed_ref"], color="0.5", lw=0.8, label=r"$\omega^{ref}$")
    ax_w.plot(t, run["omega"], label=r"$\omega$")
    ax_w.plot(t, run["omega_hat"], "--", label=r"$\hat\omega$")
    ax_i.set(xlabel=f"t [{unit}]", ylabel=r"$i_q$ [pu]")
    ax_w.set(xlabel=f"t [{unit}]", ylabel=r"speed [pu]")
    style.legend_outside(ax_i)
    style.legend_outside(ax_w)


def fig4_3(result, out_root, name: str) -> None:
    """The 1 pu speed step: primary (first milliseconds, until it stops) and variant."""
    p, v = result.data["primary"]["fig43"], result.data["variant"]["fig43"]
    fig, ax = style.figure(2, 2, figsize=(9.6, 5.6))
    ax = ax.ravel()
    _currents_speed(ax[0], ax[1], p, 1e3, "ms")
    for a in ax[:2]:
        _stop_note(a, p)
    ax[0].set(title=r"(a) $\hat\omega$ in (4.55): $i_q$")
    ax[1].set(title=r"(b) $\hat\omega$ in (4.55): $\omega$, $\hat\omega$", ylim=(-2, 2))
    _currents_speed(ax[2], ax[3], v)
    ax[2].set(title=r"(c) $\omega$ in (4.55): $i_q$")
    ax[3].set(title=r"(d) $\omega$ in (4.55): $\omega$, $\hat\omega$")
    style.tight_layout(fig)
    style.save(fig, out_root, name)


def _errors(ax_y, ax_1, run, label, ls="-", window=WINDOW_S, color=None) -> None:
    keep = run.t_s <= window
    ax_y.plot(_ms(run.t_s[keep]), run["e_y"][keep], ls=ls, lw=0.9, label=label, color=color)
    ax_1.plot(_ms(run.t_s[keep]), run["e_1"][keep], ls=ls, lw=0.9, label=label, color=color)


def fig4_4(result, out_root, name: str) -> None:
    """e_y, e_1 over the first 200 ms of the speed step."""
    p, v = result.data["primary"]["fig43"], result.data["variant"]["fig43"]
    fig, ax = style.figure(2, 2, figsize=(9.6, 5.6))
    ax = ax.ravel()
    _errors(ax[0], ax[1], p, PRIMARY_LABEL)
    for a in ax[:2]:
        _stop_note(a, p)
        a.set_yscale("symlog", linthresh=1e-3)
    _errors(ax[2], ax[3], v, VARIANT_LABEL)
    for a, t in zip(
        ax,
        (
            r"(a) $\hat\omega$ in (4.55): $e_y$",
            r"(b) $\hat\omega$ in (4.55): $e_1$",
            r"(c) $\omega$ in (4.55): $e_y$",
            r"(d) $\omega$ in (4.55): $e_1$",
        ),
    ):
        a.set(xlabel="t [ms]", title=t, ylabel=r"$e_y$ [pu]" if "e_y" in t else r"$e_1$ [pu]")
    style.tight_layout(fig)
    style.save(fig, out_root, name)


#: the two ways the load of Fig. 4.5 enters (variant runs): label, colour, line style
_LOADS = (("fig45", "machine's load $T_l$", "C0", "-"), ("fig45_design_load", "design's $D$", "C1", "--"))


def fig4_5(result, out_root, name: str) -> None:
    """The load step at 1.5 s (variant), the machine's load against the design's D, overlaid:
    (a) i_q, (b) ω, (c) the estimation error ω − ω̂, (d) how far apart the two speeds are."""
    v = result.data["variant"]
    fig, ax = style.figure(2, 2, figsize=(9.6, 5.6))
    ax = ax.ravel()
    ref = v["fig45"]
    ax[0].plot(ref.t_s, ref["iq_ref"], color="0.55", lw=0.8, label="reference")
    ax[1].plot(ref.t_s, ref["speed_ref"], color="0.55", lw=0.8, label="reference")
    for key, lab, color, ls in _LOADS:
        run = v[key]
        ax[0].plot(run.t_s, run["i_q"], color=color, ls=ls, label=lab)
        ax[1].plot(run.t_s, run["omega"], color=color, ls=ls, label=lab)
        ax[2].plot(run.t_s, run["omega"] - run["omega_hat"], color=color, ls=ls, lw=0.9, label=lab)
    other = v["fig45_design_load"]
    ax[3].plot(ref.t_s, np.interp(ref.t_s, other.t_s, other["omega"]) - ref["omega"], color="C2")
    for a in ax:
        a.axvline(1.5, color="k", lw=0.6, ls=":")
    ax[0].set(ylabel=r"$i_q$ [pu]", title=r"(a) $q$-axis current $i_q$")
    ax[1].set(ylabel=r"$\omega$ [pu]", title=r"(b) speed $\omega$", ylim=(0.85, 1.08))
    ax[2].set(ylabel=r"$\omega - \hat\omega$ [pu]", title=r"(c) speed estimation error $\omega - \hat\omega$")
    ax[3].set(ylabel=r"$\Delta\omega$ [pu]", title=r"(d) $\omega$ (design's $D$) $-$ $\omega$ (machine's load)")
    for a in ax:
        a.set(xlabel="t [s]")
    style.legend_outside(ax[1])
    style.tight_layout(fig)
    style.save(fig, out_root, name)


def fig4_6(result, out_root, name: str) -> None:
    """e_y, e_1 around the load step (variant), and the saw-tooth of a sampled sign term."""
    v = result.data["variant"]
    saw = result.data["sawtooth"]
    fig, ax = style.figure(1, 3, figsize=(10.5, 3.1))
    for run, lab, ls in ((v["fig45"], "machine's load", "-"), (v["fig45_design_load"], "design's D", "--")):
        ax[0].plot(run.t_s, run["e_y"], ls, lw=0.9, label=lab)
        ax[1].plot(run.t_s, run["e_1"], ls, lw=0.9, label=lab)
    for a, t, yl in zip(ax[:2], ("(a) $e_y(t)$", "(b) $e_1(t)$"), (r"$e_y$ [pu]", r"$e_1$ [pu]")):
        a.axvline(1.5, color="k", lw=0.6, ls=":")
        a.set(xlabel="t [s]", ylabel=yl, title=t, xlim=(1.0, 3.0))
        a.legend(loc="best")
    keep = saw["t_s"] >= saw["t_s"][-1] - 0.004
    ax[2].plot(_ms(saw["t_s"][keep]), saw["e"][keep, 0], drawstyle="steps-post", lw=0.8)
    ax[2].set(xlabel="t [ms]", ylabel=r"$e_y$ [pu]", title=f"(c) sampled sign, h = {saw['h_s'] * 1e6:g} µs")
    style.tight_layout(fig)
    style.save(fig, out_root, name)


def fig4_7(result, out_root, name: str) -> None:
    """Observer model +10 % on R_s, L_d, L_q (variant), against the nominal observer's run."""
    v = result.data["variant"]
    run, nom = v["fig47"], v["fig45"]
    fig, ax = style.figure(1, 3, figsize=(10.5, 3.1))
    keep = run.t_s <= 1.5
    t = run.t_s[keep]
    ax[0].plot(t, run["i_q"][keep], label=r"$i_q$")
    ax[0].plot(t, run["iq_hat"][keep], "--", lw=0.9, label=r"$\hat i_q$")
    ax[0].set(xlabel="t [s]", ylabel=r"$i_q$ [pu]", title=r"(a) $i_q$, $\hat i_q$ (+10 %)")
    ax[1].plot(t, run["omega"][keep], label=r"$\omega$")
    ax[1].plot(t, run["omega_hat"][keep], "--", label=r"$\hat\omega$")
    ax[1].set(xlabel="t [s]", ylabel="speed [pu]", title=r"(b) $\omega$, $\hat\omega$ (+10 %)")
    dw = np.interp(nom.t_s, run.t_s, run["omega"]) - nom["omega"]
    ax[2].plot(nom.t_s, dw)
    ax[2].set(xlabel="t [s]", ylabel=r"$\Delta\omega$ [pu]", title=r"(c) $\omega$(+10 %) $-$ $\omega$(nominal)")
    for a in ax[:2]:
        a.legend(loc="best")
    style.tight_layout(fig)
    style.save(fig, out_root, name)


#: §4.4.5 (p. 106): "the typical sliding mode switching after about 160ms" (ch4.fig48_switching_160ms)
THESIS_ONSET_MS = 160.0


def _pattern(signs) -> str:
    return " ".join("+" if s > 0 else "\u2212" for s in signs)


def fig4_8(result, out_root, name: str) -> None:
    """e_y, e_1 over the first 200 ms and the onset of sustained sliding, every sign pattern of
    ±10 % on R_s, L_d, L_q (variant).  Eight colours, and solid/dashed alternating with the sign
    of the L_d error, so that runs which coincide stay visible one over the other."""
    runs = result.data["variant"]["fig47_signs"]
    onsets = result.data["sliding_from"]["signs"]
    order = sorted(runs, reverse=True)  # + + + first
    fig, ax = style.figure(1, 3, figsize=(10.5, 3.4), gridspec_kw={"width_ratios": [1.15, 1.15, 0.75]})
    for k, signs in enumerate(order):
        color, ls = style.COLORS[k], ("-" if signs[1] > 0 else "--")
        _errors(ax[0], ax[1], runs[signs], _pattern(signs), ls=ls, color=color)
        ts = onsets[signs]
        if np.isfinite(ts):
            ax[0].plot([_ms(ts)], [0.0], "o", color=color, ms=5, mec="k", mew=0.4, zorder=5)
            ax[2].plot([_ms(ts)], [k], "o", color=color, ms=6, mec="k", mew=0.4)
    ax[2].axvline(THESIS_ONSET_MS, color="k", lw=0.8, ls=":")
    ax[2].annotate(
        "text: about\n160 ms",
        (THESIS_ONSET_MS, -0.6),
        textcoords="offset points",
        xytext=(-4, -4),
        ha="right",
        va="top",
        fontsize=style.NOTE_FS,
    )
    ax[2].set_yticks(range(len(order)), [_pattern(s) for s in order])
    ax[2].set(
        xlim=(0, 1.15 * THESIS_ONSET_MS),
        ylim=(len(order) - 0.4, -0.6),
        xlabel="onset [ms]",
        ylabel=r"signs of the $R_s, L_d, L_q$ errors",
        title="(c) onset of sustained sliding",
    )
    ax[0].set(xlabel="t [ms]", ylabel=r"$e_y$ [pu]", title=r"(a) $e_y$ (dots: onset of sliding)")
    ax[1].set(xlabel="t [ms]", ylabel=r"$e_1$ [pu]", title=r"(b) $e_1$")
    style.legend_outside(ax[2], handles=ax[1].get_lines(), title=r"$R_s, L_d, L_q$")
    style.tight_layout(fig)
    style.save(fig, out_root, name)
