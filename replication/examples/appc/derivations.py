"""The sympy checks of Appendix C: the exact bounds of §C.1.2 and each printed derivation step
((C.3), (C.8), (C.11), (C.12), (C.14), (C.15), the stability remark)."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.calculus.util import maximum, minimum

from ...formatting import fmt_num
from .data import A_PLANT, D_TERMS

__all__ = ["exact_bounds", "Check", "derivation_checks"]


def exact_bounds() -> dict:
    """x_d⁺, v_d⁺ and sup|d| exactly: cos 20t = 1 − 2 sin² 10t turns d into the quadratic
    0.2 v + 0.3 (1 − 2 v²) in v = sin 10t ∈ [−1, 1] (identity checked by sympy).

    Returns
    -------
    dict
        ``xd_plus``, ``vd_plus``, ``d_max``, ``d_min``, ``d_sup`` (sympy Rationals), ``identity`` (bool).
    """
    t, v = sp.symbols("t v", real=True)
    one_period = sp.Interval(0, 2 * sp.pi)
    xd_plus = sp.Max(maximum(sp.sin(t), t, one_period), -minimum(sp.sin(t), t, one_period))
    vd_plus = sp.Max(maximum(sp.cos(t), t, one_period), -minimum(sp.cos(t), t, one_period))
    (c1, k1, _), (c2, k2, _) = ((sp.nsimplify(x), sp.nsimplify(k), kind) for x, k, kind in D_TERMS)
    d_t = c1 * sp.sin(k1 * t) + c2 * sp.cos(k2 * t)  # as printed: sin first, cos second
    f = c1 * v + c2 * (1 - 2 * v**2)  # the identity below fails unless k2 = 2 k1
    identity = sp.simplify(sp.expand_trig(d_t - f.subs(v, sp.sin(k1 * t)))) == 0
    dmax, dmin = maximum(f, v, sp.Interval(-1, 1)), minimum(f, v, sp.Interval(-1, 1))
    where = {x: [p for p in [*sp.solve(sp.diff(f, v), v), -1, 1] if f.subs(v, p) == x] for x in (dmax, dmin)}
    return dict(
        xd_plus=xd_plus,
        vd_plus=vd_plus,
        d_max=dmax,
        d_min=dmin,
        d_sup=sp.Max(dmax, -dmin),
        v_max=where[dmax][0],
        v_min=where[dmin][0],
        identity=bool(identity),
    )


@dataclass(frozen=True)
class Check:
    """One sympy check of a printed equation: does it hold, what was done, a counterexample."""

    holds: bool
    detail: str
    counterexample: str | None = None


def _check_c3() -> Check:
    """(C.2) = (C.3)?  ω²/(p² + 2ωp + ω²) against the printed 1/(εp + 1²), ε = 1/ω."""
    p, w = sp.symbols("p omega", positive=True)
    c2 = w**2 / (p**2 + 2 * w * p + w**2)
    printed, corrected = 1 / (p / w + 1**2), 1 / (p / w + 1) ** 2
    ok_p, ok_c = sp.simplify(c2 - printed) == 0, sp.simplify(c2 - corrected) == 0
    at = {p: 1, w: 50}
    return Check(
        bool(ok_p),
        f"sympy: (C.2) - 1/(eps p + 1)^2 = 0 ({'holds' if ok_c else 'FAILS'}); "
        f"(C.2) - printed 1/(eps p + 1^2) = {sp.factor(sp.simplify(c2 - printed))}",
        None
        if ok_p
        else f"p = 1, omega = 50: (C.2) = {c2.subs(at)}, printed (C.3) = {printed.subs(at)}, "
        f"1/(eps p + 1)^2 = {corrected.subs(at)}",
    )


def _sdot_and_g():
    xdd, a, x, d, w = sp.symbols("xd_dot a x d w", real=True)
    b = sp.Symbol("b", positive=True)
    sdot = xdd - (a * x + d + b * w)  # (C.13) with (C.1)
    g = (xdd - a * x - d) / b  # (C.9)
    return sdot, g, w, b, (xdd, a, x, d)


def _check_c8() -> Check:
    """(C.6)-(C.8): V = s²/(2b), V' = s s'/b = g s − M|s| under w = M sign(s)."""
    sdot, g, w, b, _ = _sdot_and_g()
    M, r = sp.Symbol("M", real=True), sp.Symbol("r", positive=True)
    s = sp.Symbol("s", real=True)
    Vdot = sp.diff(s**2 / (2 * b), s) * sdot  # chain rule, (C.7)
    res = [
        sp.simplify(Vdot.subs(w, M * sp.sign(s)).subs(s, sg * r) - (g * s - M * sp.Abs(s)).subs(s, sg * r))
        for sg in (1, -1)
    ]
    ok = all(x == 0 for x in res)
    return Check(ok, f"sympy: V' - (g s - M|s|) for s > 0 and s < 0: {res}")


def _check_c11() -> Check:
    """(C.11) from M ≥ g⁺ + α/√(2b⁻), |g| ≤ g⁺, b ≥ b⁻: V' ≤ (|g| − M)|s| ≤ −α|s|/√(2b⁻) =
    −α √(b/b⁻) V^{1/2} ≤ −α V^{1/2}; sympy checks the identities of the chain."""
    s = sp.Symbol("s", real=True)
    b, bm, al, V = sp.symbols("b b_minus alpha V", positive=True)
    ident1 = sp.simplify(sp.sqrt(2 * b * (s**2 / (2 * b))) - sp.Abs(s)) == 0  # |s| = √(2bV)
    ident2 = sp.simplify(al / sp.sqrt(2 * bm) * sp.sqrt(2 * b * V) - al * sp.sqrt(b / bm) * sp.sqrt(V)) == 0
    ok = bool(ident1 and ident2)
    return Check(
        ok,
        f"sympy: |s| = sqrt(2 b V) ({ident1}), alpha/sqrt(2 b-) sqrt(2 b V) = alpha sqrt(b/b-) V^(1/2) "
        f"({ident2}); sqrt(b/b-) >= 1 since b >= b-",
    )


def _check_c12(alpha: float, v0: float) -> Check:
    """(C.12) as printed, V = −(α/2) t + V^{1/2}(0)² = V(0) − αt/2, against V' = −α V^{1/2}."""
    t, V0, al, u = sp.symbols("t V0 alpha u", positive=True)
    printed = -al / 2 * t + sp.sqrt(V0) ** 2
    corrected = (sp.sqrt(V0) - al * t / 2) ** 2
    res_p = sp.simplify(sp.diff(printed, t) + al * sp.sqrt(printed))
    # for 0 <= t < 2 V0^(1/2)/alpha write t = 2 (V0^(1/2) - u)/alpha with u > 0
    res_c = sp.simplify((sp.diff(corrected, t) + al * sp.sqrt(corrected)).subs(t, 2 * (sp.sqrt(V0) - u) / al))
    t_zero = sp.solve(sp.Eq(sp.sqrt(V0) - al * t / 2, 0), t)
    ok_p = res_p == 0
    a0 = sp.nsimplify(alpha)
    r0 = (sp.diff(printed, t) + al * sp.sqrt(printed)).subs({t: 0, V0: sp.nsimplify(v0), al: a0})
    return Check(
        bool(ok_p),
        f"sympy: printed V' + alpha V^(1/2) = {res_p}; corrected V = (V^(1/2)(0) - alpha t/2)^2 "
        f"gives {res_c} and vanishes at t = {t_zero}",
        None
        if ok_p
        else f"V(0) = {sp.nsimplify(v0)}, alpha = {a0}: at t = 0 the printed V' + alpha V^(1/2) "
        f"= {sp.nsimplify(r0)} = {fmt_num(float(r0))}, not 0",
    )


def _check_c14_c15() -> tuple[Check, Check]:
    """(C.13)-(C.14): s' = b(g − w); (C.15): s' = 0 gives w = g, and w = g in (C.1) gives ẋ = ẋ_d."""
    sdot, g, w, b, (xdd, a, x, d) = _sdot_and_g()
    r14 = sp.simplify(sdot - b * (g - w))
    sol = sp.solve(sp.Eq(sdot, 0), w)
    xdot_eq = sp.simplify((a * x + d + b * w).subs(w, g) - xdd)
    ok15 = len(sol) == 1 and sp.simplify(sol[0] - g) == 0 and xdot_eq == 0
    return (
        Check(r14 == 0, f"sympy: s' - b (g - w) = {r14}"),
        Check(
            bool(ok15), f"sympy: s' = 0 solved for w gives {sol} (= g: {ok15}); w = g in (C.1): x' - xd' = {xdot_eq}"
        ),
    )


def _check_stability_remark() -> Check:
    """'with a < 0 the plant (C.1) is unstable': the free response x0 e^{at} for every a < 0, and for the example's a."""
    t = sp.Symbol("t", positive=True)
    a_neg = sp.Symbol("a", negative=True)
    lim_neg = sp.limit(sp.exp(a_neg * t), t, sp.oo)
    lim_ex = sp.limit(sp.exp(sp.nsimplify(A_PLANT) * t), t, sp.oo)
    holds = lim_neg != 0  # the statement holds only if a < 0 gave a non-decaying response
    return Check(
        bool(holds),
        f"sympy: x' = a x has x0 e^(a t); for every a < 0 the limit is {lim_neg} (stable); for "
        f"the example's a = {A_PLANT:g} it is {lim_ex} (unstable)",
        None if holds else "a = -1/2: x(t) = x0 e^(-t/2) -> 0, asymptotically stable",
    )


def derivation_checks(alpha: float, v0: float) -> dict[str, Check]:
    """Every sympy check of Appendix C, keyed by claim id.

    Parameters
    ----------
    alpha : float
        α of (C.11).
    v0 : float
        V(0) of (C.6).

    Returns
    -------
    dict of str to Check
    """
    c14, c15 = _check_c14_c15()
    return {
        "appc.plant_unstable": _check_stability_remark(),
        "appc.C3": _check_c3(),
        "appc.C8": _check_c8(),
        "appc.C11": _check_c11(),
        "appc.C12": _check_c12(alpha, v0),
        "appc.C14": c14,
        "appc.C15": c15,
    }
