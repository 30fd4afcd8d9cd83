"""Appendix C (after the thesis' reference [6]): the chattering example.

Plant (C.1) ẋ = a x + d(t) + b w tracks x_d(t) = sin t through the sliding variable
s = x_d − x (C.4) and the relay w = M sign(s) (C.5).  Figure C.2: ideal loop, w = u.
Figure C.4: the same relay drives the "unmodelled" second-order actuator (C.2),
w = ω²/(p² + 2ωp + ω²) u, and the loop chatters.

Both loops are linear systems with inputs and one relay, x' = A x + w(t) + Γ σ,
σ ∈ Sgn(K x + c(t)), so both are integrated by
:func:`replication.simulate.sliding.simulate_sliding` (Filippov solutions: linear part
exact, sign implicit, arrivals on s = 0 located inside the step).  In the ideal loop the
implicit sign yields the equivalent control while sliding; with the actuator the relative
degree from u to s is three, no selection of Sgn(s) can hold s at zero, and the
integrator switches at the located zero crossings of s.

Beyond the thesis: the reaching arc is also computed in closed form, the results are
shown to be independent of the step, and a forward-Euler (sampled) implementation of the
ideal loop shows the discretization chatter that the appendix names as its second cause.

The package by concern: :mod:`.data` (as printed, choices, thresholds), :mod:`.loops` (the
simulations), :mod:`.reaching` (the closed form), :mod:`.measurements`, :mod:`.derivations` (sympy),
:mod:`.recomputed` (the claims), :mod:`.report` (findings, figures), :mod:`.assumptions`.
"""

from __future__ import annotations

import numpy as np

from ...claims import Recomputed
from .._common import ChapterResult
from .assumptions import ASSUMPTIONS
from .data import (
    A_PLANT,
    B_PLANT,
    CHATTER_FLOOR,
    EULER_STEPS,
    H_CHECK,
    H_STEP,
    M_GAIN,
    OMEGA,
    OMEGAS_MORE,
    STEP_AGREEMENT,
    T_BW,
    WINDOW_BW,
    X0,
)
from .derivations import Check, derivation_checks, exact_bounds
from .loops import actuator_loop, disturbance, euler_loop, g_function, ideal_loop
from .measurements import actuator_lags, euler_stats, sup_abs_weq, switching_stats
from .reaching import reaching_arc, reaching_sensitivity, reaching_time_closed_form
from .recomputed import (
    actuator_claims,
    bandwidth_claims,
    bound_claims,
    constants,
    derivation_claims,
    euler_claims,
    lyapunov_claims,
    reaching_claims,
    weq_claims,
)
from .report import figures, findings

__all__ = [
    "run",
    "ASSUMPTIONS",
    "disturbance",
    "g_function",
    "ideal_loop",
    "actuator_loop",
    "euler_loop",
    "reaching_arc",
    "reaching_time_closed_form",
    "reaching_sensitivity",
    "switching_stats",
    "actuator_lags",
    "euler_stats",
    "sup_abs_weq",
    "exact_bounds",
    "derivation_checks",
    "Check",
    "A_PLANT",
    "B_PLANT",
    "CHATTER_FLOOR",
    "M_GAIN",
    "OMEGA",
    "STEP_AGREEMENT",
    "X0",
]


def run() -> ChapterResult:
    """Appendix C: both loops, every claim of appc.toml recomputed.

    Returns
    -------
    ChapterResult
        chapter ``"appc"``; ``data`` holds the simulations the figures draw.
    """
    k = constants()
    ideal, ideal2 = ideal_loop(H_STEP), ideal_loop(H_CHECK)
    ts, ts_closed = float(ideal.reaching_times[0]), reaching_time_closed_form()
    sup_weq, t_sup = sup_abs_weq()
    act, act2 = actuator_loop(OMEGA, H_STEP), actuator_loop(OMEGA, H_CHECK)
    sims = {OMEGA: act, **{w: actuator_loop(w, H_STEP, t_end=T_BW) for w in OMEGAS_MORE}}
    all_stats = {w: switching_stats(s, WINDOW_BW) for w, s in sims.items()}
    stats50 = switching_stats(act)
    onsets = {
        w0: float(actuator_loop(OMEGA, H_STEP, t_end=1.0, w0=(w0, 0.0)).reaching_times[0]) for w0 in (-M_GAIN, M_GAIN)
    }
    eul_runs = {h: euler_loop(h) for h in EULER_STEPS}
    eul = {h: euler_stats(r) for h, r in eul_runs.items()}

    rc: dict[str, Recomputed] = {}
    rc.update(bound_claims(k))
    rc.update(derivation_claims(k))
    lyap = lyapunov_claims(k, ideal, ts, sup_weq)
    along = lyap.pop("appc.C11_along")
    c11 = rc["appc.C11"]
    rc["appc.C11"] = Recomputed(bool(c11.value and along.value), display=f"{c11.display}; {along.display}")
    rc.update(lyap)
    rc.update(reaching_claims(ideal, ideal2, ts, ts_closed, reaching_sensitivity()))
    rc.update(weq_claims(ideal, ideal2, ts, sup_weq, t_sup))
    rc.update(euler_claims(eul))
    rc.update(actuator_claims(act, stats50, switching_stats(act2), actuator_lags(act), onsets))
    rc.update(bandwidth_claims(all_stats))
    found = findings(ideal, ideal2, ts, ts_closed, act, act2, all_stats, eul)
    weq = np.where(ideal.t >= ts, g_function(ideal.x[:, 0], ideal.t), np.nan)
    data = dict(
        ideal=ideal,
        ideal_xd=np.sin(ideal.t),
        act_xd=np.sin(act.t),
        weq=weq,
        t_s=ts,
        euler=eul_runs[EULER_STEPS[0]],
        actuator=act,
        bandwidth=sims,
        stats=all_stats,
        stats50=stats50,
        M=M_GAIN,
        omega=OMEGA,
        zoom=(3.0, 3.5),
    )
    return ChapterResult("appc", "Appendix C: the chattering example", rc, ASSUMPTIONS, figures(), found, data=data)
