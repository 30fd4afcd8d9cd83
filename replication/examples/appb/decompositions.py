"""§B.1.2-B.1.3 on the draws: the claims about (B.7)-(B.14) and the properties of the decompositions."""

from __future__ import annotations

import sympy as sp

from ... import linalg
from ...claims import Recomputed
from ...formatting import fmt_exact
from ...realisation import QQ, obsv_pivot_P, transform
from .draws import ON_DRAWS, Drawn
from .facts import Facts, drawn_witness, ranks_text, smallest
from .printed import B13A_ZERO_BLOCKS

__all__ = ["decomposition_claims"]


_NONE = "No drawn system satisfies the hypothesis."


def _b7_b9_claim(facts: list[Facts]) -> Recomputed:
    """(B.7)-(B.9): a T giving the controllable form exists whenever rank C(A, B) = r < n."""
    sel = [f for f in facts if f.ctrb]
    ok = [f for f in sel if f.ctrb.form and f.ctrb_random.form]
    return Recomputed(
        len(ok) == len(sel) > 0,
        depends_on=ON_DRAWS,
        display=f"(B.9) holds exactly for all {len(ok)} of {len(sel)} drawn systems with r < n "
        f"(r = {min(f.rc for f in sel)}..{max(f.rc for f in sel)}, "
        f"m = 1..{max(f.drawn.dims[1] for f in sel)}) "
        "with T = [r independent columns of C(A, B), a basis of their complement], and with a "
        "second, random T of that shape",
    )


def _b10_structure_claim(facts: list[Facts]) -> Recomputed:
    """(B.10) for single-input systems: square, nonsingular, gives (B.9)."""
    sel = [f for f in facts if f.ctrb and f.drawn.dims[1] == 1]
    ok = [f for f in sel if f.b10.square and f.b10.nonsingular and f.b10.form]
    nontrivial = [f for f in sel if f.rc > 0]
    literal_square = [f for f in nontrivial if f.b10_literal_columns == f.drawn.dims[0]]
    cols = sorted({(f.drawn.dims[0], f.rc, f.b10_literal_columns) for f in nontrivial})[:3]
    return Recomputed(
        len(ok) == len(sel) > 0,
        depends_on=ON_DRAWS,
        display=f"m = 1: T = [b Ab ... A^(r-1)b v1 ... v(n-r)] is square and nonsingular and gives "
        f"(B.9) for {len(ok)} of {len(sel)} draws; read literally (last Krylov block A^(r-1), "
        f"n x n) it is square for {len(literal_square)} of the {len(nontrivial)} with r >= 1 "
        "(n, r, columns: "
        f"{', '.join(map(str, cols))})",
        correction=None
        if len(literal_square) == len(nontrivial)
        else "the last Krylov block of (B.10) is A^(r-1)B: T = [B AB ... A^(r-1)B v1 ... v(n-r)].",
        note="(B.10) prints A^(r-1) where A^(r-1)B is meant.",
    )


def _b10_multi_input_claim(facts: list[Facts]) -> Recomputed:
    """(B.10) for multi-input systems: T has r m + n − r columns."""
    sel = [f for f in facts if f.ctrb and f.drawn.dims[1] > 1 and f.rc > 0]
    bad = [f for f in sel if not (f.b10.square and f.b10.nonsingular and f.b10.form)]
    shape = lambda f: (
        f"T = [B ... A^(r-1)B v1 ... v(n-r)] is {f.drawn.dims[0]} x {f.rc * f.drawn.dims[1] + f.drawn.dims[0] - f.rc}"
    )
    text = _smallest_two(bad, "B", shape, "so T^-1 in (B.8) does not exist")
    return Recomputed(
        not bad and bool(sel),
        depends_on=ON_DRAWS,
        counterexample=text,
        note=None if sel else _NONE,
        checked_by=_shape_checks(smallest(bad), "B") if bad else (),
        witness=drawn_witness(smallest(bad)),
        display=f"m > 1, 0 < r < n: T as printed is square for {len(sel) - len(bad)} of {len(sel)} draws "
        "(it has r m + n - r columns; its r m Krylov columns have rank r)",
        correction=None
        if not bad
        else "take r linearly independent columns of C(A, B) = "
        "[B AB ... A^(n-1)B] as the first r columns of T (claim appb.B7_B9 uses its pivot columns).",
    )


def _shape_checks(f: Facts, which: str) -> tuple[str, str]:
    """The two computations behind a (B.10)/(B.14) counterexample: the matrix built as printed, and the
    count of its columns (rows) from the exact rank r of the controllability (observability) matrix."""
    n, m, p = f.drawn.dims
    d, r, k = (f.b10, f.rc, m) if which == "B" else (f.b14_inverse, f.ro, p)
    return (
        f"the matrix built as printed for {f.drawn.describe()}: square {d.square}, nonsingular {d.nonsingular}",
        f"the count r {'m' if which == 'B' else 'p'} + n - r = {r * k + n - r} != n = {n} from the exact rank "
        f"r = {r} (sympy) of the {'controllability' if which == 'B' else 'observability'} matrix",
    )


def _smallest_two(bad: list[Facts], which: str, shape, consequence: str) -> str | None:
    """The smallest failing draw, and the smallest whose inputs (``which`` = "B": rank B = m) or
    outputs ("C": rank C = p) are independent, so that the failure is not a redundant port."""
    cex = smallest(bad)
    if cex is None:
        return None
    full = lambda f: linalg.exact_rank(getattr(f.drawn, which)) == min(getattr(f.drawn, which).shape)
    text = f"{cex.drawn.describe()} ({ranks_text(cex)}): {shape(cex)}, {consequence}"
    ind = smallest([f for f in bad if full(f)])
    if ind is not None and ind is not cex:
        kind = "inputs, rank B = m" if which == "B" else "outputs, rank C = p"
        text += f"; with independent {kind}: {ind.drawn.describe()} ({ranks_text(ind)}): {shape(ind)}"
    return text


def _property_claims(facts: list[Facts], kind: str) -> tuple[Recomputed, Recomputed]:
    """Properties 1 and 2 of §B.1.2 (kind "ctrb") or §B.1.3 ("obsv") over every T that gave the form."""
    if kind == "ctrb":
        ds = [d for f in facts if f.ctrb for d in (f.ctrb, f.ctrb_random, f.b10) if d.form]
        word, sub = "controllable", "{A_c, B_c, C_c}"
    else:
        ds = [d for f in facts if f.obsv for d in (f.obsv, f.obsv_random) if d.form]
        word, sub = "observable", "{A_o, B_o, C_o}"
    n_sub, n_tf = sum(d.sub for d in ds), sum(d.tf for d in ds)
    where = f"over {len(ds)} decompositions of the drawn systems with r < n (exact)"
    return (
        Recomputed(
            n_sub == len(ds) > 0,
            depends_on=ON_DRAWS,
            display=f"the r x r subsystem {sub} is {word} (exact rank r) in {n_sub} of {len(ds)} cases, {where}",
        ),
        Recomputed(
            n_tf == len(ds) > 0,
            depends_on=ON_DRAWS,
            display=f"C_sub (sI - A_sub)^-1 B_sub = C (sI - A)^-1 B (the first n + r Markov parameters agree "
            f"exactly) in {n_tf} of {len(ds)} cases, {where}",
        ),
    )


def _dual_claim(facts: list[Facts]) -> Recomputed:
    """§B.1.3 "a dual statement": the controllable decomposition of (Aᵀ, Cᵀ, Bᵀ), transposed."""
    sel = [f for f in facts if f.obsv]
    ok = [f for f in sel if f.obsv.form]
    return Recomputed(
        len(ok) == len(sel) > 0,
        depends_on=ON_DRAWS,
        display=f"the controllable decomposition of the dual (A^T, C^T, B^T), transposed, gives "
        f"A = [A_o 0; A_21 A_obar], C = [C_o 0] for {len(ok)} of {len(sel)} draws with "
        "rank O(C, A) < n",
        note="The dual of (B.9a) is lower block-triangular; (B.13a) prints a block-diagonal matrix "
        "(claim appb.B11_B13).",
    )


def _observable_blocks(d: Drawn) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """(Ā_o, Ā_21, Ā_ō) of the corrected observable decomposition of one system."""
    R = d.realisation()
    P, r = obsv_pivot_P(R)
    Ab = transform(P.convert_to(QQ).inv(), R, P).A.to_Matrix()
    return Ab[:r, :r], Ab[r:, :r], Ab[r:, r:]


def _common_eigenvalue(d: Drawn) -> bool:
    """Do Ā_o and Ā_ō share an eigenvalue (the only case in which (B.13a) can fail, Roth)?"""
    Ao, _, Au = _observable_blocks(d)
    s = sp.Symbol("s")
    return sp.gcd(Ao.charpoly(s).as_expr(), Au.charpoly(s).as_expr()).has(s)


def _b11_b13_claim(facts: list[Facts]) -> Recomputed:
    """(B.11)-(B.13): a T giving Ā = diag(Ā_o, Ā_ō), C̄ = [C̄_o 0] whenever rank O(C, A) < n."""
    sel = [f for f in facts if f.obsv]
    possible = (lambda f: f.block_diagonal) if "lower left" in B13A_ZERO_BLOCKS else (lambda f: f.obsv.form)
    bad = [f for f in sel if not possible(f)]
    cex, text = smallest(bad), None
    if cex is not None:
        Ao, A21, Au = _observable_blocks(cex.drawn)
        text = (
            f"{cex.drawn.describe()} ({ranks_text(cex)}): in observable coordinates A_o = {fmt_exact(Ao)}, A_21 = "
            f"{fmt_exact(A21)}, A_obar = {fmt_exact(Au)}; A_obar X - X A_o = -A_21 has no solution, so the unobservable "
            "subspace ker O(C, A) has no A-invariant complement and no nonsingular T gives (B.13a)"
            + ("" if sp.Matrix(cex.drawn.A.tolist()).is_diagonalizable() else "; A is not even diagonalisable")
        )
    shared = sum(_common_eigenvalue(f.drawn) for f in bad)
    checks = ()
    if cex is not None:
        Ao, A21, Au = _observable_blocks(cex.drawn)
        split = sp.diag(Ao, Au)
        whole = sp.Matrix(sp.BlockMatrix([[Ao, sp.zeros(Ao.rows, Au.cols)], [A21, Au]]))
        same = whole.jordan_form(calc_transform=False) == split.jordan_form(calc_transform=False)
        checks = (
            "Roth's theorem: the Sylvester equation A_obar X - X A_o = -A_21 has no solution (exact ranks of its "
            "Kronecker form, sympy)",
            f"the Jordan forms of [A_o 0; A_21 A_obar] and diag(A_o, A_obar) (sympy) "
            f"{'agree' if same else 'differ'}: {'they are similar' if same else 'no T makes A block-diagonal'}",
        )
        if same:  # the two computations disagree: not shown
            text, checks = None, ()
    return Recomputed(
        not bad and bool(sel),
        depends_on=ON_DRAWS,
        counterexample=text,
        checked_by=checks,
        witness=drawn_witness(cex) if checks else None,
        display=f"(B.13) with (B.13a) as printed is attainable for {len(sel) - len(bad)} of {len(sel)} "
        f"draws with rank O(C, A) < n (decided exactly by Roth's theorem); (B.13b), (B.13c) with "
        f"a lower block-triangular A for {sum(f.obsv.form for f in sel)} of {len(sel)}",
        correction=None
        if not bad
        else "A = [A_o 0; A_21 A_obar] (B.13a, lower block-triangular, the "
        "dual of (B.9a)); "
        "A_21 can be made zero only when the Sylvester equation A_obar X - X A_o = -A_21 is "
        "solvable, e.g. when A_o and A_obar have no common eigenvalue.",
        note=f"{shared} of the {len(bad)} failing draws have an eigenvalue shared by the observable and "
        "unobservable parts (with disjoint spectra the block-diagonal form always exists). (B.13a) "
        "also labels the unobservable block A_oo for A_obar."
        if sel
        else _NONE,
    )


def _b14_structure_claim(facts: list[Facts]) -> Recomputed:
    """(B.14) for single-output systems, used as T in (B.12), and as T^{-1}."""
    sel = [f for f in facts if f.obsv and f.drawn.dims[2] == 1]
    as_T = [f for f in sel if f.b14.square and f.b14.nonsingular and f.b14.form]
    as_inv = [f for f in sel if f.b14_inverse.form]
    nontrivial = sum(f.ro > 0 for f in sel)
    as_T_nontrivial = sum(f.ro > 0 for f in as_T)
    return Recomputed(
        len(as_inv) == len(sel) > 0 or len(as_T) == len(sel) > 0,
        depends_on=ON_DRAWS,
        display=f"p = 1, r < n: with T = (B.14) in (B.12), C T = [C_o 0] and A_12 = 0 hold for "
        f"{len(as_T)} of {len(sel)} draws ({as_T_nontrivial} of the {nontrivial} with r >= 1); "
        "with T^-1 = (B.14) for "
        f"{len(as_inv)} of {len(sel)}",
        correction=None
        if len(as_T) == len(sel)
        else "(B.14) is T^-1, not T: with T^-1 = [C; CA; ...; CA^(r-1); v1; ...; v(n-r)] (rows v_i "
        "independent of the first r rows), {T^-1 A T, T^-1 B, C T} has the form (B.13) (with the lower "
        "block-triangular A of claim appb.B11_B13).",
        note="Stacking the rows C, CA, ... builds x_bar = T^-1 x, i.e. (B.14) is the inverse of the T of (B.12).",
    )


def _b14_multi_output_claim(facts: list[Facts]) -> Recomputed:
    """(B.14) for multi-output systems: T has r p + n − r rows."""
    sel = [f for f in facts if f.obsv and f.drawn.dims[2] > 1 and f.ro > 0]
    bad = [f for f in sel if not (f.b14_inverse.square and f.b14_inverse.nonsingular and f.b14_inverse.form)]
    shape = lambda f: (
        f"[C; ...; CA^(r-1); v1; ...; v(n-r)] is {f.ro * f.drawn.dims[2] + f.drawn.dims[0] - f.ro} x {f.drawn.dims[0]}"
    )
    text = _smallest_two(bad, "C", shape, "not square")
    return Recomputed(
        not bad and bool(sel),
        depends_on=ON_DRAWS,
        counterexample=text,
        note=None if sel else _NONE,
        checked_by=_shape_checks(smallest(bad), "C") if bad else (),
        witness=drawn_witness(smallest(bad)),
        display=f"p > 1, 0 < r < n: (B.14) is square for {len(sel) - len(bad)} of {len(sel)} draws "
        "(it has r p + n - r rows)",
        correction=None
        if not bad
        else "take r linearly independent rows of O(C, A) = [C; CA; ...; CA^(n-1)] as the first r rows of T^-1.",
    )


def decomposition_claims(facts: list[Facts]) -> dict[str, Recomputed]:
    """§B.1.2-B.1.3: (B.7)-(B.14) and their properties, over the drawn systems.

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    dict[str, Recomputed]
    """
    c1, c2 = _property_claims(facts, "ctrb")
    o1, o2 = _property_claims(facts, "obsv")
    return {
        "appb.B7_B9": _b7_b9_claim(facts),
        "appb.B10_structure": _b10_structure_claim(facts),
        "appb.B10_multi_input": _b10_multi_input_claim(facts),
        "appb.ctrb_subsystem_controllable": c1,
        "appb.ctrb_subsystem_tf": c2,
        "appb.dual_statement": _dual_claim(facts),
        "appb.B11_B13": _b11_b13_claim(facts),
        "appb.B14_structure": _b14_structure_claim(facts),
        "appb.B14_multi_output": _b14_multi_output_claim(facts),
        "appb.obsv_subsystem_observable": o1,
        "appb.obsv_subsystem_tf": o2,
    }
