"""Appendix A (with §1.5.1): error dynamics (A.1)-(A.8) of the SRM sliding-mode observer (1.7)-(1.8)
and the error function (A.9)-(A.12).

Plant (1.4)-(1.5): θ' = ω, ω' = −(D/J) ω + (1/J) Σ_n T_n − (1/J) T_L.  Observer (1.7)-(1.8):
θ̂' = ω̂ + K_θ sgn(e_f), ω̂' = K_ω sgn(e_f).  Errors (1.9)-(1.10): e_θ = θ − θ̂, e_ω = ω − ω̂.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from ._core import Outcome, Step, make_step

__all__ = [
    "t",
    "omega_h",
    "K_om",
    "SG",
    "OBSERVER",
    "position_error",
    "velocity_error",
    "velocity_error_reduced",
    "convergence_pair",
    "sliding_dynamics",
    "error_function_sign",
    "steps",
]


CH = "appa"

t = sp.Symbol("t", real=True)
theta, omega, theta_h, omega_h = (sp.Function(n, real=True)(t) for n in ("theta", "omega", "theta_hat", "omega_hat"))
K_th, K_om = sp.symbols("K_theta K_omega", real=True, nonzero=True)
D, J = sp.symbols("D J", positive=True)
T_sum, T_L = sp.Function("T_sum", real=True)(t), sp.Function("T_L", real=True)(t)  # Σ_n T_n(θ_n, λ_n), load
e_f = sp.Function("e_f", real=True)(t)
SG = sp.sign(e_f)
E_TH, E_OM = theta - theta_h, omega - omega_h  # (1.9), (1.10)
OMEGA_DOT = -D / J * omega + T_sum / J - T_L / J  # (1.5)
PLANT = {theta.diff(t): omega, omega.diff(t): OMEGA_DOT}  # (1.4), (1.5)
OBSERVER = {theta_h.diff(t): omega_h + K_th * SG, omega_h.diff(t): K_om * SG}  # (1.7), (1.8)
# the error states and the value of sgn(e_f) as plain symbols, for the reduced system
eom, sig = sp.symbols("e_omega sigma", real=True)


def _zero(expr) -> bool:
    return sp.simplify(sp.expand(expr)) == 0


def position_error() -> Step:
    """(A.1)-(A.3) from (1.9), (1.7), (1.4), (1.10)."""
    o = Outcome()
    a1 = E_TH.diff(t)
    o.require(_zero(a1 - (theta.diff(t) - theta_h.diff(t))), "(A.1) d/dt of (1.9)")
    a2 = a1.subs(OBSERVER).subs(PLANT)
    o.require(_zero(a2 - (omega - omega_h - K_th * SG)), "(A.2) after (1.7) and (1.4)")
    o.require(not _zero(a1.subs(OBSERVER) - (omega - omega_h - K_th * SG)), "(A.2) needs (1.4) as well")
    o.require(_zero(a2 - (E_OM - K_th * SG)), "(A.3) with (1.10)")
    return make_step(
        id="appa.position_error",
        chapter=CH,
        labels="(A.1)-(A.3)",
        title="position error dynamics de_theta/dt = e_omega - K_theta sgn(e_f)",
        expected="verified as printed",
        outcome=o,
        detail=(
            "sympy: d/dt (theta - theta_hat) is (A.1); substituting (1.7) and theta' = omega (1.4, used but not "
            "cited: (1.7) alone leaves theta') gives (A.2); with (1.10) it is (A.3). All residuals 0."
        ),
        related=(),
    )


def velocity_error() -> Step:
    """(A.4)-(A.5) from (1.10), (1.5), (1.8); the sign of the K_ω term."""
    o = Outcome()
    a4 = E_OM.diff(t)
    o.require(_zero(a4 - (omega.diff(t) - omega_h.diff(t))), "(A.4) d/dt of (1.10)")
    a5 = a4.subs(PLANT).subs(OBSERVER)
    printed = -D / J * omega + T_sum / J - T_L / J - K_om * SG
    o.require(_zero(a5 - printed), "(A.5) after (1.5) and (1.8)")
    o.require(_zero(sp.expand(a5).coeff(SG) + OBSERVER[omega_h.diff(t)].coeff(SG)), "K_omega term is -d(omega_hat)/dt")
    o.require(_zero(sp.expand(a5 - sp.expand(a5).coeff(SG) * SG) - OMEGA_DOT), "the rest is the plant's d(omega)/dt")
    return make_step(
        id="appa.velocity_error",
        chapter=CH,
        labels="(A.4)-(A.5)",
        title="velocity error dynamics de_omega/dt = d(omega)/dt - K_omega sgn(e_f)",
        expected="verified as printed",
        outcome=o,
        detail=(
            "sympy: d/dt (omega - omega_hat) is (A.4); (A.5) substitutes the plant's d(omega)/dt from (1.5) and "
            "also d(omega_hat)/dt = K_omega sgn(e_f) from (1.8), which the text does not cite: the term "
            "-K_omega sgn(e_f) is exactly -d(omega_hat)/dt, so its sign is consistent with (1.8); the other three "
            "terms are (1.5). Residual 0."
        ),
        related=(),
    )


def velocity_error_reduced() -> Step:
    """(A.6): which terms of (A.5) must be neglected."""
    o = Outcome()
    a5 = -D / J * omega + T_sum / J - T_L / J - K_om * SG
    a6 = -K_om * SG
    first_two = a5.subs({D: 0}).subs(T_sum, 0)
    o.require(_zero(first_two - a6 + T_L / J), "neglecting the first two terms leaves -T_L/J")
    o.require(not _zero(first_two - a6), "printed assumption does not give (A.6)")
    o.require(_zero((a5 - OMEGA_DOT) - a6), "neglecting all of d(omega)/dt gives (A.6)")
    return make_step(
        id="appa.velocity_error_reduced",
        chapter=CH,
        labels="(A.6)",
        title="reduced velocity error dynamics de_omega/dt = -K_omega sgn(e_f)",
        expected="verified after correction",
        outcome=o,
        detail=(
            "(A.5) has four terms: -(D/J) omega, (1/J) sum T_n, -(1/J) T_L and -K_omega sgn(e_f). Neglecting the "
            "'first two' (sympy: D -> 0, sum T_n -> 0) leaves de_omega/dt = -T_L/J - K_omega sgn(e_f), not (A.6); "
            "(A.6) follows when all three plant terms, i.e. the whole d(omega)/dt of (1.5), are neglected."
        ),
        correction=(
            "'the first three terms' (all of d(omega)/dt): the assumption is |d(omega)/dt| << |K_omega|. A large "
            "K_omega does not remove these terms, it makes them small beside the switching term; without the "
            "approximation de_omega/dt = d(omega)/dt - K_omega sgn(e_f) and (A.8) gains the forcing term "
            "d(omega)/dt."
        ),
        counterexample="D = 0, sum T_n = 0, T_L/J = 1: with the first two terms neglected de_omega/dt = -1 - K_omega sgn(e_f).",
        related=(),
    )


def convergence_pair() -> Step:
    """'(A.4) and (A.6) describe the convergence': (A.4) is a definition; (A.3) and (A.6) form the system."""
    o = Outcome()
    a4_rhs = omega.diff(t) - omega_h.diff(t)
    o.require(not any(a4_rhs.has(x) for x in (K_th, K_om, e_f)), "(A.4) holds no gain and no e_f")
    # (A.3), (A.6) in the original variables depend on theta, omega, theta_hat, omega_hat only through the errors
    a3 = (omega - omega_h - K_th * SG).subs(omega, eom + omega_h)
    a6 = -K_om * SG
    o.require(
        not any(e.has(f) for e in (a3, a6) for f in (theta, omega, theta_h, omega_h)),
        "(A.3), (A.6) closed in (e_theta, e_omega) given e_f",
    )
    return make_step(
        id="appa.convergence_pair",
        chapter=CH,
        labels="(A.3), (A.4), (A.6)",
        title="which equations describe the convergence",
        expected="verified after correction",
        outcome=o,
        detail=(
            "sympy: the right side of (A.4), d(omega)/dt - d(omega_hat)/dt, contains neither K_theta, K_omega nor "
            "e_f, so it cannot describe the observer's convergence; the right sides of (A.3) and (A.6), written with "
            "omega = e_omega + omega_hat, no longer contain theta, omega, theta_hat or omega_hat: they form a closed "
            "system in (e_theta, e_omega) driven by sgn(e_f)."
        ),
        correction="'(A.3) and (A.6) describe the convergence properties of the observer'.",
        related=(),
    )


def _linearised_error_function(n_phases: int = 3):
    """e_f of (A.9)-(A.11) to first order in e_θ: (sympy residual, coefficient c)."""
    thh, eps = sp.symbols("theta_hat eps", real=True)
    total, c = 0, 0
    for k in range(1, n_phases + 1):
        i_k = sp.Symbol(f"i_{k}", real=True)
        lam, f = sp.Function(f"lambda_{k}"), sp.Function(f"f_{k}")
        fprime = sp.diff(f(thh), thh)  # (A.10) at theta = theta_hat
        total += fprime * (lam(i_k, thh + eps) - lam(i_k, thh))  # lambda_n(i, theta) - lambda_hat_n (A.11)
        c += fprime * sp.diff(lam(i_k, thh), thh)
    first = sp.series(total, eps, 0, 2).removeO().doit()
    return sp.simplify(first - c * eps), c


def _lyapunov_on_e_theta(c_sign: int, k_sign: int):
    """e_θ e_θ' on (A.3) with e_f = c e_θ: returns the expression for e_θ > 0 and e_θ < 0."""
    r, k = sp.symbols("r k", positive=True)
    out = []
    for et in (r, -r):
        sgn_ef = sp.sign(c_sign * et)
        out.append(sp.simplify(et * (eom - k_sign * k * sgn_ef)))
    return out, r, k


def _sliding_numeric(k_theta=2.0, k_omega=3.0, e0=(0.5, 0.5), h=1e-5, t_end=3.0) -> tuple[float, float]:
    """(A.3), (A.6) with e_f = e_θ integrated with the discontinuity as it stands (forward Euler,
    sgn evaluated each step, so the trajectory chatters in a band O(h) about e_θ = 0): the
    reaching time, and the largest deviation of e_ω after it from e_ω(t_s) exp(−(K_ω/K_θ)(t − t_s))."""
    et, eo, t, ts, eo_ts, dev = e0[0], e0[1], 0.0, None, 0.0, 0.0
    for _ in range(int(round(t_end / h))):
        sg = (et > 0) - (et < 0)
        et, eo, t = et + h * (eo - k_theta * sg), eo - h * k_omega * sg, t + h
        if ts is None and et * e0[0] <= 0:
            ts, eo_ts = t, eo
        elif ts is not None:
            dev = max(dev, abs(eo - eo_ts * float(np.exp(-(k_omega / k_theta) * (t - ts)))))
    return ts, dev


#: forward Euler with h = 1e-5 chatters in a band K_θ h about e_θ = 0 and its mean sgn matches the
#: equivalent value e_ω/K_θ to O(h), so e_ω follows (A.8) to O(h) (≈ 1e-5); 1e-3 leaves two decades
#: while a wrong rate (e.g. K_θ/K_ω instead of K_ω/K_θ) would miss by ≈ 0.1
NUMERIC_A8_TOL = 1e-3


def sliding_dynamics() -> Step:
    """(A.7)-(A.8) from (A.3), (A.6) by the equivalent value of sgn(e_f) on e_θ = 0, and when
    e_θ = 0 is the sliding surface although the switching function is e_f (A.9)-(A.11)."""
    o = Outcome()
    sig_eq = sp.solve(sp.Eq(eom - K_th * sig, 0), sig)  # (A.3) with de_theta/dt = 0, i.e. (A.7)
    o.require(len(sig_eq) == 1 and _zero(sig_eq[0] - eom / K_th), "equivalent value e_omega/K_theta")
    o.require(_zero((-K_om * sig).subs(sig, sig_eq[0]) + K_om / K_th * eom), "(A.8)")
    res, _ = _linearised_error_function()
    o.require(res == 0, f"e_f = c e_theta + O(e_theta^2): residual {res}")
    good, r, k = _lyapunov_on_e_theta(+1, +1)  # c K_theta > 0
    bad, _, _ = _lyapunov_on_e_theta(-1, +1)  # c K_theta < 0
    # e_theta = r > 0 and e_theta = -r < 0
    o.require(
        all(_zero(g - x) for g, x in zip(good, (r * eom - k * r, -r * eom - k * r))),
        "c K_theta > 0: e_theta e_theta' = e_theta e_omega - |K_theta| |e_theta|",
    )
    o.require(
        all(_zero(b - x) for b, x in zip(bad, (r * eom + k * r, -r * eom + k * r))),
        "c K_theta < 0: e_theta e_theta' = e_theta e_omega + |K_theta| |e_theta|",
    )
    ts, dev = _sliding_numeric()
    ts_exact = min(
        x for x in sp.solve(sp.Rational(1, 2) - sp.Rational(3, 2) * t - sp.Rational(3, 2) * t**2, t) if x > 0
    )
    o.require(ts is not None and abs(ts - float(ts_exact)) <= 1e-4, f"numeric reaching time {ts} vs {ts_exact}")
    o.require(dev <= NUMERIC_A8_TOL, f"numeric (A.8): deviation {dev:.1e}")
    return make_step(
        id="appa.sliding_dynamics",
        chapter=CH,
        labels="(A.7)-(A.8), (A.9)-(A.11)",
        title="sliding dynamics de_theta/dt = 0, de_omega/dt = -(K_omega/K_theta) e_omega",
        expected="verified after correction",
        outcome=o,
        detail=(
            "sympy: holding e_theta = 0 makes (A.3) vanish, so the equivalent value of sgn(e_f) is e_omega/K_theta, "
            "and (A.6) becomes (A.8). But the switching function is e_f (A.9), not e_theta: with lambda_hat_n = "
            "lambda_n(i_n, theta_hat) (A.11) a Taylor expansion (sympy, three phases, residual 0) gives e_f = "
            "c e_theta + O(e_theta^2) with c = sum_n f'_n(theta_hat) d(lambda_n)/d(theta)(i_n, theta_hat), so "
            "e_f = 0 is e_theta = 0 to first order where c != 0. Then "
            "e_theta e_theta' = e_theta e_omega - sgn(c K_theta) |K_theta| |e_theta| (sympy, both signs of e_theta): "
            "e_theta = 0 attracts only if c K_theta > 0 and |e_omega| < |K_theta| (the equivalent value must lie in "
            "[-1, 1]). Numerically ((A.3), (A.6) with e_f = e_theta, K_theta = 2, K_omega = 3, e(0) = (0.5, 0.5), "
            "forward Euler with the sign switching at every step, h = 1e-5), e_theta reaches 0 at the exact "
            "t_s = (sqrt(21) - 3)/6 (to 1e-4) and e_omega then follows (A.8) to within "
            f"{NUMERIC_A8_TOL:g}."
        ),
        correction=(
            "(A.7)-(A.8) hold on the surface e_f = 0 only where e_f = c e_theta + O(e_theta^2) with "
            "c = sum_n f'_n(theta_hat) d(lambda_n)/d(theta)(i_n, theta_hat) != 0 and c K_theta > 0 (then e_f = 0 "
            "and e_theta = 0 coincide locally and sliding exists), and while |e_omega| < |K_theta|; (A.8) decays "
            "iff K_omega/K_theta > 0. The thesis states none of these."
        ),
        counterexample=(
            "e_f = -e_theta (c = -1), K_theta = K_omega = 1, e_omega = 0: e_theta e_theta' = +|e_theta| > 0, "
            "e_theta = 0 repels and (A.7) is never reached; with c = 1, K_theta = 1, e_omega = 2 the equivalent "
            "value 2 is outside [-1, 1]: no sliding on e_theta = 0."
        ),
        related=(),
    )


def error_function_sign() -> Step:
    """(A.12) f_n = cos θ: the sign of c under the two usual one-harmonic flux models."""
    th, thh, L0, L1, i = sp.symbols("theta theta_hat L0 L1 i", real=True)
    fprime = sp.diff(sp.cos(th), th).subs(th, thh)
    c_unaligned = sp.simplify(fprime * sp.diff((L0 - L1 * sp.cos(th)) * i, th).subs(th, thh))
    c_aligned = sp.simplify(fprime * sp.diff((L0 + L1 * sp.cos(th)) * i, th).subs(th, thh))
    ok = _zero(c_unaligned + L1 * i * sp.sin(thh) ** 2) and _zero(c_aligned - L1 * i * sp.sin(thh) ** 2)
    return Step(
        id="appa.error_function_sign",
        chapter=CH,
        labels="(A.12)",
        title="does f_n = cos(theta) give the sign c K_theta > 0 that (A.7)-(A.8) need?",
        status="not verified",
        asserted=False,
        detail=(
            "The thesis gives no flux model lambda_n(i, theta) ((1.1) only names it; [7] has it) and no signs of "
            "K_theta, K_omega. With f = cos (A.12) and a one-harmonic model, sympy gives c = "
            f"{sp.sstr(c_unaligned)} when theta = 0 is the unaligned position (lambda = (L0 - L1 cos theta) i, as "
            f"'theta increasing from the unaligned position' suggests) and c = {sp.sstr(c_aligned)} when it is the "
            "aligned one: the sign that decides whether e_theta = 0 attracts depends on data the thesis does not "
            "give (with the first model K_theta < 0 would be needed), and c = 0 wherever sin(theta_hat) = 0, "
            "where e_f carries no first-order position information. Not checkable here."
            + ("" if ok else " (sympy expressions did not simplify as expected)")
        ),
        related_claims=(),
    )


def steps() -> list[Step]:
    """The steps of Appendix A, in equation order."""
    return [
        position_error(),
        velocity_error(),
        velocity_error_reduced(),
        convergence_pair(),
        sliding_dynamics(),
        error_function_sign(),
    ]
