"""§B.1.1 symbolically: the substitution (B.4) into (B.1)-(B.2) (sympy, n = 2 with symbolic entries)
against (B.5), (B.6) and the two similar realisations as printed."""

from __future__ import annotations

from functools import cache

import sympy as sp

from ...claims import Recomputed
from ...formatting import fmt_exact

__all__ = [
    "substitution_b4",
    "printed_b5",
    "printed_b6",
    "printed_similar",
    "transfer_function",
    "WITNESS_B5",
    "symbolic_claims",
]


def _symbolic_system():
    """n = 2, m = p = 1 with symbolic entries: A, B, C, D, a transformation T, x̂, x̂', u."""
    A = sp.Matrix(2, 2, sp.symbols("a11 a12 a21 a22"))
    B, C = sp.Matrix(2, 1, sp.symbols("b1 b2")), sp.Matrix(1, 2, sp.symbols("c1 c2"))
    T = sp.Matrix(2, 2, sp.symbols("t11 t12 t21 t22"))
    return (
        A,
        B,
        C,
        sp.Matrix([[sp.Symbol("d")]]),
        T,
        sp.Matrix(sp.symbols("xh1 xh2")),
        sp.Matrix(sp.symbols("xhd1 xhd2")),
        sp.Symbol("u"),
    )


@cache
def substitution_b4(feedthrough: bool = False, inverse: bool = False) -> dict:
    """Substitute x = T x̂ (B.4) (``inverse``: x̂ = T x, i.e. x = T^{-1} x̂) into ẋ = Ax + Bu (B.1)
    and y = Cx (B.2) (``feedthrough``: y = Cx + Du), solve for x̂' (sympy), and read off the
    coefficients of x̂ and u: the realisation the substitution actually gives (cached: it does not
    depend on anything printed).

    Parameters
    ----------
    feedthrough, inverse : bool

    Returns
    -------
    dict
        "A", "B", "C", "D": sympy matrices in the symbols of the generic n = 2 system, and
        "system": (A, B, C, D, T) themselves.
    """
    A, B, C, D, T, xh, xhd, u = _symbolic_system()
    S = T.inv() if inverse else T
    sol = sp.solve(list(S * xhd - (A * S * xh + B * u)), list(xhd), dict=True)[0]
    rhs = xhd.subs(sol)
    y = C * S * xh + (D if feedthrough else sp.zeros(1, 1)) * u
    return dict(A=rhs.jacobian(xh), B=rhs.jacobian([u]), C=y.jacobian(xh), D=y.jacobian([u]), system=(A, B, C, D, T))


def _same(M1: sp.Matrix, M2: sp.Matrix) -> bool:
    return M1.shape == M2.shape and all(sp.cancel(e) == 0 for e in (M1 - M2))


def printed_b5(A, B, T1):
    """(B.5) as printed: x̂' = (T1 A T1^{-1}) x̂ + (T1^{-1} B) u.

    Parameters
    ----------
    A, B, T1 : sympy.Matrix

    Returns
    -------
    (sympy.Matrix, sympy.Matrix)
        The coefficient of x̂ and of u.
    """
    return T1 * A * T1.inv(), T1.inv() * B


def printed_b6(C, D, T1):
    """(B.6) as printed: y = (C T1) x̂ + (D) u.

    Parameters
    ----------
    C, D, T1 : sympy.Matrix

    Returns
    -------
    (sympy.Matrix, sympy.Matrix)
        The coefficient of x̂ and of u.
    """
    return C * T1, D


def printed_similar(A, B, C, D, T, which: str):
    """The similar realisations of §B.1.1 as printed: {T1^{-1}AT1, T1^{-1}B, CT1, D} for x = T1 x̂
    (``which`` = "T1") and {T2AT2^{-1}, T2B, CT2^{-1}, D} for x̂ = T2 x ("T2").

    Parameters
    ----------
    A, B, C, D, T : sympy.Matrix
    which : str

    Returns
    -------
    tuple of sympy.Matrix
    """
    Ti = T.inv()
    return (Ti * A * T, Ti * B, C * T, D) if which == "T1" else (T * A * Ti, T * B, C * Ti, D)


def transfer_function(A, B, C) -> sp.Expr:
    """C (sI − A)^{-1} B of a single-input single-output system, cancelled and factored (sympy).

    Parameters
    ----------
    A, B, C : sympy.Matrix

    Returns
    -------
    sympy.Expr
    """
    s = sp.Symbol("s")
    return sp.factor(sp.cancel((C * (s * sp.eye(A.shape[0]) - A).inv() * B)[0]))


#: an integer instance of (B.4)-(B.5): A = diag(1, 2), B = [1; 1], C = [1 0], T1 = [1 1; 0 1]
WITNESS_B5 = (sp.diag(1, 2), sp.Matrix([1, 1]), sp.Matrix([[1, 0]]), sp.Matrix([[1, 1], [0, 1]]))


def _b5_claim() -> Recomputed:
    """(B.5) against the substitution of (B.4) into (B.1), symbol by symbol."""
    got = substitution_b4()
    A, B, _, _, T = got["system"]
    pA, pB = printed_b5(A, B, T)
    a_ok, b_ok = _same(got["A"], pA), _same(got["B"], pB)
    Aw, Bw, Cw, Tw = WITNESS_B5
    wA, wB = printed_b5(Aw, Bw, Tw)
    shown = (
        f"substituting x = T1 x̂ into (B.1) gives x̂' = (T1^-1 A T1) x̂ + (T1^-1 B) u (sympy, n = 2, symbolic "
        f"entries): the coefficient of u {'agrees' if b_ok else 'differs'}, that of x̂ "
        f"{'agrees' if a_ok else 'differs'} (T1 A T1^-1 as printed)"
    )
    ev = (
        f"With A = diag(1, 2), T1 = [1 1; 0 1]: T1 A T1^-1 = {fmt_exact(Tw * Aw * Tw.inv())}, T1^-1 A T1 = "
        f"{fmt_exact(Tw.inv() * Aw * Tw)}. With B = [1; 1], C = [1 0] the system has C(sI-A)^-1 B = {transfer_function(Aw, Bw, Cw)}; "
        f"the realisation (B.5)-(B.6) as printed has {transfer_function(wA, wB, Cw * Tw)}, so it would not even keep the "
        "input/output behaviour §B.1.1 promises. The printed T1 A T1^-1 is the A-term of the other convention "
        "x̂ = T2 x."
    )
    return Recomputed(
        a_ok and b_ok,
        display=shown,
        evidence=ev,
        correction=None if a_ok else "x̂'(t) = (T1^-1 A T1) x̂(t) + (T1^-1 B) u(t).",
        note="The x̂-coefficient of (B.5) is printed T1 A T1^-1; the substitution gives T1^-1 A T1.",
    )


def _b6_claim() -> Recomputed:
    """(B.6) against the substitution of (B.4) into (B.2) (no D term)."""
    got = substitution_b4()
    _, _, C, D, T = got["system"]
    pC, pD = printed_b6(C, D, T)
    c_ok, d_ok = _same(got["C"], pC), _same(got["D"], pD)
    shown = (
        f"substituting x = T1 x̂ into (B.2) y = Cx gives y = (C T1) x̂ (sympy): the coefficient of x̂ "
        f"{'agrees' if c_ok else 'differs'}; the printed (D) u has no counterpart (coefficient of u: "
        f"{fmt_exact(got['D'])} vs {fmt_exact(pD)})"
    )
    return Recomputed(
        c_ok and d_ok,
        display=shown,
        depends_on=("appb.feedthrough",),
        correction=None
        if d_ok
        else "y(t) = (C T1) x̂(t), since (B.2) has no feedthrough; (B.6) as printed needs (B.2) y(t) = Cx(t) + Du(t).",
        note="D appears nowhere in (B.1)-(B.2); it holds with D = 0.",
    )


def _similar_claim(which: str) -> Recomputed:
    """A similar realisation of §B.1.1 against the substitution, with y = Cx + Du."""
    got = substitution_b4(feedthrough=True, inverse=which == "T2")
    A, B, C, D, T = got["system"]
    printed = printed_similar(A, B, C, D, T, which)
    ok = [_same(g, p) for g, p in zip((got[k] for k in "ABCD"), printed)]
    law = "x = T1 x̂ (B.4)" if which == "T1" else "x̂ = T2 x"
    return Recomputed(
        all(ok),
        depends_on=("appb.feedthrough",),
        display=f"substituting {law} into x' = Ax + Bu, y = Cx + Du (sympy, n = 2, symbolic entries): "
        f"{sum(ok)} of 4 matrices agree with the printed realisation",
        note="This contradicts (B.5) as printed, whose x̂-coefficient T1 A T1^-1 belongs to the T2 convention."
        if which == "T1"
        else None,
    )


def symbolic_claims() -> dict[str, Recomputed]:
    """(B.5), (B.6) and the two similar realisations of §B.1.1.

    Returns
    -------
    dict[str, Recomputed]
    """
    return {
        "appb.B5": _b5_claim(),
        "appb.B6": _b6_claim(),
        "appb.similar_T1": _similar_claim("T1"),
        "appb.similar_T2": _similar_claim("T2"),
    }
