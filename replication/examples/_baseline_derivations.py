"""Symbol-by-symbol checks of the baseline derivations of Chapter 2, with sympy.

§2.2.1 (2.2)–(2.7), §2.2.5 (2.46)–(2.55) and §2.3.3 (2.60)–(2.74).  Each function checks
one printed step *as printed*: matrix identities are decided by expanding
non-commutative ``MatrixSymbol`` expressions with symbolic block sizes (a proof for all
dimensions), concrete counterexamples are exact rational matrices.  Each returns a
:class:`Derivation`; ``ch2_baselines`` turns it into a claim.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy import BlockMatrix, Identity, MatrixSymbol, ZeroMatrix, block_collapse

#: erratum kinds of ARCHITECTURE.md
TYPO, PROOF_GAP, FALSE = "typo", "proof gap", "false statement"


@dataclass(frozen=True)
class Derivation:
    """The outcome of checking one printed step."""

    holds_as_printed: bool
    checked: str  # what was computed, for the report
    correction: str | None = None  # the corrected step, when it does not hold as printed
    kind: str | None = None  # erratum kind (the claims file records it; tests compare the two)
    counterexample: str | None = None  # why the printed step fails
    corrected_holds: bool | None = None  # the corrected step verified (None: holds as printed)


def is_zero(expr) -> bool:
    """A matrix expression is identically zero (expanded, blocks collapsed)."""
    e = block_collapse(sp.expand(expr))
    if isinstance(e, BlockMatrix):
        return all(is_zero(b) for b in e.blocks)
    e = sp.expand(e).doit()
    return e == 0 or isinstance(e, ZeroMatrix) or (isinstance(e, sp.MatrixBase) and e.is_zero_matrix)


def show(expr) -> str:
    """Short text of an expanded matrix expression (for the report)."""
    return str(sp.expand(expr).doit()).replace("**", "^")


# ------------------------------------------------------------------ symbols of §2.2.5
m, k, q = sp.symbols("m k q", positive=True, integer=True)  # measured, unknown (= n − m), inputs
A11, A12 = MatrixSymbol("A11", m, m), MatrixSymbol("A12", m, k)
A21, A22 = MatrixSymbol("A21", k, m), MatrixSymbol("A22", k, k)
B1, B2 = MatrixSymbol("B1", m, q), MatrixSymbol("B2", k, q)
L = MatrixSymbol("L", k, m)
xm, xu, xuh = MatrixSymbol("x_m", m, 1), MatrixSymbol("x_u", k, 1), MatrixSymbol("xhat_u", k, 1)
u, z = MatrixSymbol("u", q, 1), MatrixSymbol("z", k, 1)
xm_dot = A11 * xm + A12 * xu + B1 * u  # first block row of (2.46a)
xu_dot = A21 * xm + A22 * xu + B2 * u
F = A22 - L * A12  # (2.54a)
G = A21 - L * A11 + F * L  # (2.54b)
H = B2 - L * B1  # (2.54c)


def ro_2_46_text() -> Derivation:
    """'x_m denotes states that are not measurable or unknown' against (2.46b)/(2.47)."""
    y = block_collapse(BlockMatrix([[Identity(m), ZeroMatrix(m, k)]]) * BlockMatrix([[xm], [xu]]))
    measured = is_zero(y - xm)
    return Derivation(
        False,
        f"[I_m 0][x_m; x_u] = {y} (block product): y = x_m, so x_m is the measured part "
        f"({'confirmed' if measured else 'NOT confirmed'}) and x_u the unknown one.",
        "x_m denotes the measured states (y = x_m) and x_u those that are not measurable (unknown).",
        TYPO,
        "(2.47) y = x_m: the states the text calls 'not measurable or unknown' are the measured ones",
        measured,
    )


def ro_2_47() -> Derivation:
    """(2.47) y = x_m from (2.46b)."""
    y = block_collapse(BlockMatrix([[Identity(m), ZeroMatrix(m, k)]]) * BlockMatrix([[xm], [xu]]))
    return Derivation(is_zero(y - xm), f"block product [I_m 0][x_m; x_u] = {y}.")


def ro_2_48() -> Derivation:
    """(2.48a)/(2.48b) as the block rows of (2.46a); printed with b_1, b_2 for B_1, B_2."""
    # only block row 1 is tested with the printed b1 (enough to show the misprint); b2's row is not
    b1, b2 = MatrixSymbol("b1", m, q), MatrixSymbol("b2", k, q)  # noqa: F841
    rows = block_collapse(
        BlockMatrix([[A11, A12], [A21, A22]]) * BlockMatrix([[xm], [xu]]) + BlockMatrix([[B1], [B2]]) * u
    )
    ok_corr = is_zero(rows.blocks[0, 0] - xm_dot) and is_zero(rows.blocks[1, 0] - xu_dot)
    printed = is_zero(rows.blocks[0, 0] - (A11 * xm + A12 * xu + b1 * u))
    return Derivation(
        printed,
        f"block rows of (2.46a): residual with the printed b1, b2: "
        f"{show(rows.blocks[0, 0] - (A11 * xm + A12 * xu + b1 * u))}; with B1, B2: "
        f"{'0' if ok_corr else 'nonzero'}.",
        "x_m' = A11 x_m + A12 x_u + B1 u, x_u' = A21 x_m + A22 x_u + B2 u (B1, B2 of (2.46a)).",
        TYPO,
        "b1, b2 are not defined; the input blocks of (2.46a) are B1, B2",
        ok_corr,
    )


def ro_2_49() -> Derivation:
    """(2.49) z = A12 x_b = x_m' − A11 x_m − B1 u (x_b is not defined)."""
    x_b = MatrixSymbol("x_b", k, 1)
    rhs = xm_dot - A11 * xm - B1 * u
    res_printed, ok = rhs - A12 * x_b, is_zero(rhs - A12 * xu)
    return Derivation(
        is_zero(res_printed),
        f"x_m' - A11 x_m - B1 u with (2.48a) = {show(rhs)}; minus the printed "
        f"A12 x_b: {show(res_printed)}; with x_u for x_b: {'0' if ok else 'nonzero'}.",
        "z = A12 x_u = x_m' - A11 x_m - B1 u.",
        TYPO,
        "x_b is not defined (the unknown block is x_u)",
        ok,
    )


def ro_2_50() -> Derivation:
    """(2.50) with B_u and x̂_b: does its error obey (2.55c)?"""
    Bu, xbh = MatrixSymbol("B_u", k, q), MatrixSymbol("xhat_b", k, 1)
    z49 = xm_dot - A11 * xm - B1 * u  # the measured form of z (2.49)
    printed = A22 * xuh + A21 * xm + Bu * u + L * (z49 - A12 * xbh)
    corrected = A22 * xuh + A21 * xm + B2 * u + L * (z49 - A12 * xuh)
    target = (A22 - L * A12) * (xu - xuh)
    res_p, ok = xu_dot - printed - target, is_zero(xu_dot - corrected - target)
    return Derivation(
        is_zero(res_p),
        f"x_u' - xhat_u' - (A22 - L A12)(x_u - xhat_u) with the printed (2.50): "
        f"{show(res_p)}; with B2 for B_u and xhat_u for xhat_b: {'0' if ok else 'nonzero'}.",
        "xhat_u' = A22 xhat_u + A21 x_m + B2 u + L(z - A12 xhat_u).",
        TYPO,
        "B_u and xhat_b are not defined; with them the error does not obey (2.55c)",
        ok,
    )


def ro_2_51() -> Derivation:
    """(2.51) 'z = x̂_u = L y' against its use in (2.52a) and (2.53a)."""
    xuh_dot, y_dot = MatrixSymbol("xhat_u_dot", k, 1), MatrixSymbol("x_m_dot", m, 1)  # y' = x_m' (2.47)
    eq_252a = xuh_dot - L * y_dot
    res_printed = xuh_dot - eq_252a  # d/dt of z = xhat_u
    res_corr = (xuh_dot - L * y_dot) - eq_252a  # d/dt of z = xhat_u - L y
    sub_printed = xuh - (xuh + L * xm)  # (2.53a) puts xhat_u = z + L y; with z = xhat_u this misses
    sub_corr = xuh - ((xuh - L * xm) + L * xm)
    holds = is_zero(res_printed) and is_zero(sub_printed)
    return Derivation(
        holds,
        f"d/dt of the printed z = xhat_u minus (2.52a): {show(res_printed)}; of z = xhat_u - L y: "
        f"{'0' if is_zero(res_corr) else show(res_corr)}. (2.53a) substitutes xhat_u = z + L y: with "
        f"z = xhat_u it misses {show(sub_printed)}, with z = xhat_u - L y "
        f"{'0' if is_zero(sub_corr) else show(sub_corr)}. The printed second equality xhat_u = L y "
        "would make the estimate a static function of y.",
        "z = xhat_u - L y.",
        TYPO,
        "z = xhat_u gives z' = xhat_u', not (2.52a) xhat_u' - L x_m'",
        is_zero(res_corr) and is_zero(sub_corr),
    )


def ro_2_52() -> Derivation:
    """(2.52a)–(2.52b) from (2.50) (corrected), (2.51) (corrected) and (2.49)."""
    x_m_dot = MatrixSymbol("x_m_dot", m, 1)  # the measured derivative, kept as a signal
    z49 = x_m_dot - A11 * xm - B1 * u
    xuh_dot = A22 * xuh + A21 * xm + B2 * u + L * (z49 - A12 * xuh)
    z_dot = xuh_dot - L * x_m_dot  # (2.52a)
    printed = (A22 - L * A12) * xuh + (A21 - L * A11) * xm + (B2 - L * B1) * u  # (2.52b), y = x_m
    return Derivation(
        is_zero(z_dot - printed),
        f"z' - (2.52b) = {show(z_dot - printed)} (x_m' cancels: no "
        "differentiation of y is needed), with (2.50) and (2.51) as corrected.",
    )


def ro_2_53() -> Derivation:
    """(2.53a)–(2.53c): substitute x̂_u = z + L y into (2.52b)."""
    y = xm
    a = (A22 - L * A12) * (z + L * y) + (A21 - L * A11) * y + (B2 - L * B1) * u  # (2.53a)
    bc = (A22 - L * A12) * z + (A21 - L * A11 + (A22 - L * A12) * L) * y + (B2 - L * B1) * u  # (2.53b)-(2.53c)
    return Derivation(is_zero(a - bc), f"(2.53a) - (2.53b,c) = {show(a - bc)}.")


def ro_2_54() -> Derivation:
    """(2.53d) F z + G y + H u with F, G, H of (2.54a)–(2.54c) equals (2.53b)–(2.53c)."""
    y = xm
    bc = (A22 - L * A12) * z + (A21 - L * A11 + (A22 - L * A12) * L) * y + (B2 - L * B1) * u
    return Derivation(
        is_zero(F * z + G * y + H * u - bc), f"F z + G y + H u - (2.53b,c) = {show(F * z + G * y + H * u - bc)}."
    )


def ro_2_55() -> Derivation:
    """(2.55a)–(2.55c): e = x_u − x̂_u with the observer (2.53d), x̂_u = z + L y."""
    y, y_dot = xm, xm_dot
    xhat_u = z + L * y
    z_dot = F * z + G * y + H * u
    e_dot = xu_dot - (z_dot + L * y_dot)  # (2.55a)
    b = A22 * (xu - xhat_u) - L * A12 * (xu - xhat_u)  # (2.55b)
    c = (A22 - L * A12) * (xu - xhat_u)  # (2.55c)
    ok = is_zero(e_dot - b) and is_zero(b - c)
    return Derivation(ok, f"e' - (2.55b) = {show(e_dot - b)}; (2.55b) - (2.55c) = {show(b - c)}.")


# ------------------------------------------------------------------ §2.2.1 and (2.7)
def luenberger_2_5() -> Derivation:
    """(2.2)–(2.5): e = z − T x obeys e' = B e exactly when T A − B T = b a'."""
    n_, p_, q_ = sp.symbols("n p q", positive=True, integer=True)
    A, ap = MatrixSymbol("A", n_, n_), MatrixSymbol("a'", p_, n_)
    Bo, b, T = MatrixSymbol("B", q_, q_), MatrixSymbol("b", q_, p_), MatrixSymbol("T", q_, n_)
    x, zz = MatrixSymbol("x", n_, 1), MatrixSymbol("z", q_, 1)
    e_dot = Bo * zz + b * ap * x - T * A * x  # (2.4) minus T times (2.2)
    R = T * A - Bo * T - b * ap  # (2.5) residual
    ok = is_zero(e_dot - Bo * (zz - T * x) + R * x)
    return Derivation(
        ok,
        "e' - B e = -(T A - B T - b a') x identically (sympy), so e' = B e for every x iff (2.5) "
        "holds; then z - T x = e^{Bt}(z(0) - T x(0)): 'z = T x' after the transient needs B stable "
        "(or z(0) = T x(0)), as the text's 'after the initial transient' says.",
    )


def luenberger_2_6() -> Derivation:
    """(2.6): T = I in (2.5) gives B = A − b a'."""
    n_, p_ = sp.symbols("n p", positive=True, integer=True)
    A, ap = MatrixSymbol("A", n_, n_), MatrixSymbol("a'", p_, n_)
    b, I = MatrixSymbol("b", n_, p_), Identity(n_)
    Bo = A - b * ap  # (2.6)
    return Derivation(is_zero(I * A - Bo * I - b * ap), "(2.5) with T = I and B = A - b a': residual 0.")


def obs_matrix_2_7() -> Derivation:
    """(2.7) [C' A'C' (A')² … (A')^(v−1) C']: the third block lacks C'."""
    A = sp.Matrix([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]])  # invertible, cyclic
    C = sp.Matrix([[1, 0, 0, 0]])
    At, Ct = A.T, C.T

    def index(printed: bool) -> int:
        for v in range(1, 5):
            blocks = [Ct] + [(At**j) if (printed and j == 2) else (At**j) * Ct for j in range(1, v)]
            if sp.Matrix.hstack(*blocks).rank() == 4:
                return v
        return 5

    vp, vc = index(True), index(False)
    return Derivation(
        vp == vc,
        f"n = 4, p = 1, A = cyclic shift, C = [1 0 0 0]: least v with rank 4 is {vc} with "
        f"(A')^2 C' and {vp} with the printed (A')^2 (an n x n block, invertible here).",
        "[C' A'C' (A')^2 C' ... (A')^(v-1) C'].",
        TYPO,
        f"A = [0 1 0 0; 0 0 1 0; 0 0 0 1; 1 0 0 0], C = [1 0 0 0]: printed definition gives v = {vp}, "
        f"the observability index is {vc}",
        vc == 4,
    )


# ------------------------------------------------------------------ §2.3.3 Utkin
k_, l_ = sp.symbols("k l", positive=True, integer=True)  # n − m (or n − l) and m (or l)
U11, U12 = MatrixSymbol("A11", k_, k_), MatrixSymbol("A12", k_, l_)
U21, U22 = MatrixSymbol("A21", l_, k_), MatrixSymbol("A22", l_, l_)
V1, V2 = MatrixSymbol("B1", k_, q), MatrixSymbol("B2", l_, q)
L1 = MatrixSymbol("L1", k_, l_)
x1, x2, x1h, yh = (
    MatrixSymbol("x1", k_, 1),
    MatrixSymbol("x2", l_, 1),
    MatrixSymbol("xhat1", k_, 1),
    MatrixSymbol("yhat", l_, 1),
)
v = MatrixSymbol("v", l_, 1)
uu = MatrixSymbol("u", q, 1)


def _regular_form_follows() -> bool:
    """d/dt (T x) with x' = A x + B u and (2.64) gives T A T⁻¹ x̄ + [0; I] u (exact instance)."""
    A, B = sp.Matrix([[0, 1], [0, 0]]), sp.Matrix([[1], [2]])
    T = sp.Matrix([[1, -B[0] / B[1]], [0, 1 / B[1]]])
    xb, uu_ = sp.Matrix(sp.symbols("a b")), sp.Matrix([sp.Symbol("w")])
    x = T.inv() * xb
    return sp.simplify(T * (A * x + B * uu_) - (T * A * T.inv() * xb + sp.Matrix([0, 1]) * uu_)) == sp.zeros(2, 1)


def utkin_2_60() -> Derivation:
    """(2.60) 'x̂' = A x + B u': the transformed equation is the plant's, and no output is given."""
    return Derivation(
        False,
        "(2.63) transforms x, and (2.62), (2.65)-(2.66) differentiate x1, x2 = blocks of T x: the "
        "equation transformed is x' = A x + B u, whose left side is the plant's derivative. "
        "No output equation y = C x is stated, although (2.67)-(2.69) use y.",
        "x' = A x + B u, y = C x (rank C = l).",
        TYPO,
        "The printed left side xhat' would make (2.60) an equation for the estimate driven by the unknown x",
        _regular_form_follows(),
    )


def utkin_2_62() -> Derivation:
    """(2.62) as printed against d/dt (T x) = T A T⁻¹ x̄ + T B u."""
    A = sp.Matrix([[0, 1], [0, 0]])
    B = sp.Matrix([[1], [2]])  # B1 = 1, B2 = 2
    T = sp.Matrix([[1, -B[0] / B[1]], [0, 1 / B[1]]])  # (2.64)
    xb, uval = sp.Matrix([1, 0]), sp.Matrix([0])
    true = T * A * T.inv() * xb + T * B * uval
    printed = T * A * T.inv() * B * uval + T * T.inv() * xb
    return Derivation(
        true == printed,
        f"A = [0 1; 0 0], B = [1; 2], xbar = (1, 0), u = 0: T A T^-1 xbar + T B u = "
        f"{list(true)}, the printed T A T^-1 B u + T T^-1 xbar = {list(printed)}.",
        "[x1'; x2'] = T A T^-1 [x1; x2] + T B u (with T B = [0; I] by (2.64)).",
        TYPO,
        f"A = [0 1; 0 0], B = [1; 2], xbar = (1, 0), u = 0: {list(true)} vs printed {list(printed)}",
        _regular_form_follows(),
    )


def utkin_2_64() -> Derivation:
    """(2.64): T B = [0; I_m] and det T ≠ 0 for B = [B1; B2], det B2 ≠ 0."""
    P1, P2 = MatrixSymbol("B1", k_, l_), MatrixSymbol("B2", l_, l_)
    T = BlockMatrix([[Identity(k_), -P1 * P2.I], [ZeroMatrix(l_, k_), P2.I]])
    TB = block_collapse(T * BlockMatrix([[P1], [P2]]))
    ok = is_zero(TB.blocks[0, 0]) and is_zero(TB.blocks[1, 0] - Identity(l_))
    return Derivation(
        ok,
        f"T [B1; B2] = [{TB.blocks[0, 0]}; {TB.blocks[1, 0]}] (block product); T is block "
        "upper triangular with invertible diagonal blocks I and B2^-1.",
    )


def utkin_2_65_66() -> Derivation:
    """(2.65)–(2.66): the block rows of T A T⁻¹ x̄ + [0; I] u."""
    rows = block_collapse(
        BlockMatrix([[U11, U12], [U21, U22]]) * BlockMatrix([[x1], [x2]])
        + BlockMatrix([[ZeroMatrix(k_, l_)], [Identity(l_)]]) * v
    )
    ok = is_zero(rows.blocks[0, 0] - (U11 * x1 + U12 * x2)) and is_zero(rows.blocks[1, 0] - (U21 * x1 + U22 * x2 + v))
    return Derivation(
        ok,
        "block rows of T A T^-1 [x1; x2] + [0; I] u, with Aij the blocks of T A T^-1: residuals 0 "
        "(u written as an l-vector, as T B = [0; I] requires).",
    )


def _mismatch(plant_x1_dot, plant_y_dot, y, Bo1=V1, Bo2=V2, u_=uu):
    """(x̄1', ȳ') minus the right sides of (2.70)–(2.71), for the observer (2.67)–(2.68)
    with input blocks Bo1, Bo2."""
    x1h_dot = U11 * x1h + U12 * yh + Bo1 * u_ + L1 * v  # (2.67), xhat1' on the left, yhat for yhat1
    yh_dot = U21 * x1h + U22 * yh + Bo2 * u_ - v  # (2.68)
    r70 = (x1h_dot - plant_x1_dot) - (U11 * (x1h - x1) + U12 * (yh - y) + L1 * v)
    r71 = (yh_dot - plant_y_dot) - (U21 * (x1h - x1) + U22 * (yh - y) - v)
    return r70, r71


def utkin_2_67_68() -> Derivation:
    """(2.67)–(2.68) on the regular form (2.65)–(2.66) (y = x2, B1, B2 of (2.61))."""
    # regular form: m inputs, x2 has m entries and the input enters x2' as u (T B = [0; I]);
    # the observer uses B1, B2 of (2.61), B = [B1; B2] with B2 square
    P1, P2, ur = MatrixSymbol("B1", k_, l_), MatrixSymbol("B2", l_, l_), MatrixSymbol("u", l_, 1)
    r70, r71 = _mismatch(U11 * x1 + U12 * x2, U21 * x1 + U22 * x2 + ur, x2, P1, P2, ur)
    ok_out = [is_zero(r) for r in _mismatch(U11 * x1 + U12 * x2 + V1 * uu, U21 * x1 + U22 * x2 + V2 * uu, x2)]
    return Derivation(
        is_zero(r70) and is_zero(r71),
        f"with the plant in the regular form (2.65)-(2.66) and y = x2: (2.70) misses {show(r70)}, "
        f"(2.71) misses {show(r71)}; with the plant in output coordinates x1' = A11 x1 + A12 y + B1 u, "
        f"y' = A21 x1 + A22 y + B2 u: residuals {'0' if all(ok_out) else 'nonzero'}.",
        "Transform with the output, not the input: [x1; y] = T x with y = C x as a block (e.g. "
        "T = [I 0; C1 C2] for C = [C1 C2], det C2 != 0); then x1' = A11 x1 + A12 y + B1 u, "
        "y' = A21 x1 + A22 y + B2 u with Aij, Bi the blocks of T A T^-1, T B, and the observer "
        "xhat1' = A11 xhat1 + A12 yhat + B1 u + L1 v, yhat' = A21 xhat1 + A22 yhat + B2 u - v "
        "(yhat for yhat1, xhat1' on the left of (2.67)) gives (2.70)-(2.71).",
        PROOF_GAP,
        "(2.61)-(2.66) reduce the system to the control regular form (T B = [0; I], no output); "
        "B1 = 1, B2 = 2 in (2.61) give residuals u in (2.70) and u in (2.71). v is an l-vector "
        "(l outputs, never defined) while (2.65)-(2.66) split x by the input dimension m",
        all(ok_out),
    )


def utkin_2_70_72() -> Derivation:
    """(2.70)–(2.72) from (2.67)–(2.69) in output coordinates, signs included."""
    yy = MatrixSymbol("y", l_, 1)
    r70, r71 = _mismatch(U11 * x1 + U12 * yy + V1 * uu, U21 * x1 + U22 * yy + V2 * uu, yy)
    return Derivation(
        is_zero(r70) and is_zero(r71),
        f"xbar1 = xhat1 - x1, ybar = yhat - y: residuals of (2.70): {show(r70)}, of (2.71): {show(r71)}; "
        "(2.72) is (2.69) with yhat - y = ybar. The text's xbar is its xbar1 ('the mismatch xbar = "
        "xhat1 - x1').",
    )


def utkin_2_73() -> Derivation:
    """(2.73): on ȳ = 0 (and so ȳ' = 0), (2.71) gives v_eq = A21 x̄1."""
    ybar, xbar1, veq = ZeroMatrix(l_, 1), MatrixSymbol("xbar1", k_, 1), U21 * MatrixSymbol("xbar1", k_, 1)
    ybar_dot = U21 * xbar1 + U22 * ybar - veq
    return Derivation(
        is_zero(ybar_dot),
        f"(2.71) with ybar = 0 and v = A21 xbar1: ybar' = {show(ybar_dot)}; the "
        "coefficient of v in (2.71) is -I (negative definite), so v_eq is unique.",
    )


def utkin_2_74() -> Derivation:
    """(2.74): (2.70) with ȳ = 0 and v = v_eq."""
    xbar1 = MatrixSymbol("xbar1", k_, 1)
    rhs = U11 * xbar1 + U12 * ZeroMatrix(l_, 1) + L1 * (U21 * xbar1)
    return Derivation(
        is_zero(rhs - (U11 + L1 * U21) * xbar1),
        f"(2.70) with ybar = 0, v = A21 xbar1 minus (A11 + L1 A21) xbar1: {show(rhs - (U11 + L1 * U21) * xbar1)}.",
    )
