"""Shared machinery of the symbolic checks.

* ``Step``: the record one thesis step produces (the interface consumed by ``replication``).
* ``Rule`` / ``rewrite`` / ``zero_test``: rewriting of non-commutative matrix words
  (sympy ``MatrixSymbol`` products) with named facts such as ``L1*M1 -> I``; the facts a
  proof uses are thereby explicit and are named in the log.
* ``shape_errors`` / ``grid_shape_errors``: dimension checks of matrix words and block grids
  with symbolic dimensions (sympy does not validate symbolic shapes of ``MatMul`` itself).
* exact instances: seeded random rational matrices of prescribed shape and rank.
* ``RankFunction``: the rank of a polynomial matrix ``M(s)`` as a function of ``s``,
  computed exactly from the Smith normal form over ``Q[s]`` (normal rank plus the
  polynomial whose roots, with multiplicity, are the rank drops). Two matrices have equal
  rank at every complex ``s`` iff their ``RankFunction`` objects are equal (after offsets).
"""

from __future__ import annotations

import dataclasses
import json
import random
from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp
from sympy import QQ, MatAdd, MatMul, MatPow, Matrix, MatrixExpr, Poly, Rational, ZeroMatrix
from sympy import I as IMAG
from sympy.matrices.normalforms import smith_normal_form
from sympy.polys.matrices import DomainMatrix

STATUSES = ("verified as printed", "verified after correction", "fails", "not verified")
s = sp.Symbol("s")  # the Laplace variable of every rank condition


class StepFailure(AssertionError):
    """A check that a module asserts to hold did not hold."""


@dataclass(frozen=True)
class Step:
    id: str
    chapter: str
    labels: str
    title: str
    status: str
    detail: str
    correction: str | None = None
    counterexample: str | None = None
    related_claims: tuple[str, ...] = ()
    asserted: bool = True

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"bad status {self.status!r}")
        if self.chapter not in ("ch2", "ch3", "ch4", "ch5", "ch6", "appa", "appc"):
            raise ValueError(f"bad chapter {self.chapter!r}")

    @property
    def failed_assertion(self) -> bool:
        """An asserted step (holds as printed or after its correction) that did not hold."""
        return self.asserted and self.status in ("fails", "not verified")

    def as_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["related_claims"] = list(self.related_claims)
        return d


def mlist(M) -> str:
    """Compact nested-list text of an exact matrix (rationals as a/b)."""
    M = Matrix(M)
    return json.dumps([[str(v) for v in M.row(i)] for i in range(M.rows)]).replace('"', "").replace(" ", "")


# ----------------------------------------------------------------------------------------
# Rewriting of matrix words
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Rule:
    """``lhs`` (a word of matrix atoms) may be replaced by ``rhs``; ``name`` is logged."""

    name: str
    lhs: tuple
    rhs: object

    @staticmethod
    def of(name: str, lhs, rhs) -> Rule:
        word = tuple(_split(lhs)[1]) if isinstance(lhs, MatrixExpr) else tuple(lhs)
        return Rule(name, word, rhs)


def _split(term):
    """(scalar coefficient, list of matrix atoms) of a product term; powers are unrolled."""
    if isinstance(term, MatMul):
        c, mats = term.as_coeff_matrices()
    else:
        c, mats = sp.S.One, [term]
    out = []
    for m in mats:
        if isinstance(m, MatPow) and m.exp.is_Integer and m.exp > 0:
            out.extend([m.base] * int(m.exp))
        else:
            out.append(m)
    return c, out


def _terms(e):
    e = sp.expand(e)
    e = e.doit() if hasattr(e, "doit") else e
    if e == 0 or isinstance(e, ZeroMatrix):
        return []
    return list(e.args) if isinstance(e, MatAdd) else [e]


def rewrite(expr, rules: Sequence[Rule], max_rounds: int = 60):
    """Apply ``rules`` until none applies. Returns (expression, names of the rules used)."""
    used: list[str] = []
    shape = expr.shape
    for _ in range(max_rounds):
        changed = False
        new_terms = []
        for t in _terms(expr):
            c, atoms = _split(t)
            hit = None
            for rule in rules:
                k = len(rule.lhs)
                for i in range(len(atoms) - k + 1):
                    if tuple(atoms[i : i + k]) == rule.lhs:
                        hit = (rule, i, k)
                        break
                if hit:
                    break
            if hit is None:
                new_terms.append(t)
                continue
            rule, i, k = hit
            if rule.name not in used:
                used.append(rule.name)
            changed = True
            left, right = atoms[:i], atoms[i + k :]
            parts = [*left, rule.rhs, *right]
            new_terms.append(sp.expand((c * MatMul(*parts)).doit()) if len(parts) > 1 else c * rule.rhs)
        expr = MatAdd(*new_terms).doit() if new_terms else ZeroMatrix(*shape)
        if not changed:
            break
    return expr, used


def zero_test(expr, rules: Sequence[Rule] = ()):
    """('zero', rules used, residual) if the rules reduce ``expr`` to 0, else ('undetermined', ...).

    'undetermined' is never read as verified: callers count it as not verified.
    """
    res, used = rewrite(expr, rules)
    if res == 0 or isinstance(res, ZeroMatrix) or _terms(res) == []:
        return "zero", used, res
    return "undetermined", used, res


def grid_zero_test(grid, rules: Sequence[Rule] = ()):
    """zero_test on every block of a grid (list of lists of matrix expressions)."""
    used, residual = [], []
    for i, row in enumerate(grid):
        for j, blk in enumerate(row):
            verdict, u, res = zero_test(blk, rules)
            used += [x for x in u if x not in used]
            if verdict != "zero":
                residual.append(((i, j), res))
    return ("zero" if not residual else "undetermined"), used, residual


def bmul(X, Y):
    """Product of two block grids (lists of lists of matrix expressions)."""
    if len(X[0]) != len(Y):
        raise ValueError("block grids not conformable")
    out = []
    for i in range(len(X)):
        row = []
        for j in range(len(Y[0])):
            terms = [X[i][k] * Y[k][j] for k in range(len(Y))]
            row.append(MatAdd(*terms).doit() if len(terms) > 1 else terms[0].doit())
        out.append(row)
    return out


# ----------------------------------------------------------------------------------------
# Shapes
# ----------------------------------------------------------------------------------------
def _eq(a, b) -> bool:
    return sp.simplify(sp.sympify(a) - sp.sympify(b)) == 0


def shape_errors(expr) -> list[str]:
    """Non-conformable products or sums inside a matrix expression (symbolic dimensions)."""
    errs: list[str] = []

    def walk(e):
        if isinstance(e, MatMul):
            mats = [a for a in e.args if isinstance(a, MatrixExpr)]
            for a, b in zip(mats, mats[1:]):
                if not _eq(a.shape[1], b.shape[0]):
                    errs.append(f"{a}*{b}: {a.shape[1]} columns against {b.shape[0]} rows")
        if isinstance(e, MatAdd):
            shp = e.args[0].shape
            for a in e.args[1:]:
                if not (_eq(a.shape[0], shp[0]) and _eq(a.shape[1], shp[1])):
                    errs.append(f"{e.args[0]} + {a}: shapes {shp} and {a.shape}")
        for a in e.args:
            if isinstance(a, MatrixExpr):
                walk(a)

    walk(expr)
    return errs


def grid_shape_errors(grid, names: Sequence[str] | None = None) -> list[str]:
    """Inconsistent block heights within a block row or widths within a block column."""
    errs = []
    for i, row in enumerate(grid):
        for blk in row:
            errs += shape_errors(blk)
        h = row[0].shape[0]
        for j, blk in enumerate(row[1:], 1):
            if not _eq(blk.shape[0], h):
                errs.append(f"block ({i},{j}) = {blk} has {blk.shape[0]} rows, block row {i} has {h}")
    for j in range(len(grid[0])):
        w = grid[0][j].shape[1]
        for i in range(1, len(grid)):
            if not _eq(grid[i][j].shape[1], w):
                errs.append(
                    f"block ({i},{j}) = {grid[i][j]} has {grid[i][j].shape[1]} columns, block column {j} has {w}"
                )
    return errs


# ----------------------------------------------------------------------------------------
# Exact instances
# ----------------------------------------------------------------------------------------
def rng(seed: int) -> random.Random:
    return random.Random(seed)


def rand_mat(R: random.Random, rows: int, cols: int, lo: int = -3, hi: int = 3) -> Matrix:
    return Matrix(rows, cols, lambda i, j: Rational(R.randint(lo, hi)))


def rand_rank(R: random.Random, rows: int, cols: int, rank: int) -> Matrix:
    """Exact integer matrix of the given rank (product of two random factors)."""
    if rank == 0 or rows == 0 or cols == 0:
        return sp.zeros(rows, cols)
    while True:
        M = rand_mat(R, rows, rank) * rand_mat(R, rank, cols)
        if M.rank() == rank:
            return M


def rand_full_row_rank(R: random.Random, rows: int, cols: int) -> Matrix:
    return rand_rank(R, rows, cols, min(rows, cols)) if rows <= cols else None


def explicit(expr, mats: dict, dims: dict) -> Matrix:
    """Evaluate a matrix expression on an exact instance."""
    e = expr.xreplace({k: sp.ImmutableMatrix(v) for k, v in mats.items()})
    e = e.subs(dims)
    return Matrix(e.doit().as_explicit()) if isinstance(e, MatrixExpr) else Matrix(e)


def stack(*blocks) -> Matrix:
    """Exact block matrix from a list of rows of explicit matrices (empty blocks allowed)."""
    rows = [Matrix.hstack(*r) for r in blocks]
    return Matrix.vstack(*rows)


# ----------------------------------------------------------------------------------------
# Rank as a function of s
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RankFunction:
    """rank M(s0) = normal_rank - (multiplicity of s0 as a root of ``drop``) for every s0 in C."""

    normal_rank: int
    drop: Poly

    def shifted(self, k: int) -> RankFunction:
        return RankFunction(self.normal_rank + k, self.drop)

    def at(self, s0) -> int:
        mult, f = 0, self.drop
        while f.degree() > 0 and f.eval(s0) == 0:
            mult += 1
            f = sp.div(f, Poly(s - s0, s))[0]
        return self.normal_rank - mult

    def __eq__(self, other):
        return (
            isinstance(other, RankFunction)
            and self.normal_rank == other.normal_rank
            and self.drop.monic() == other.drop.monic()
        )

    def __hash__(self):
        return hash((self.normal_rank, str(self.drop.monic().as_expr())))

    def closed_rhp_drops(self) -> int:
        """Number of rank-drop points (with multiplicity) in Re(s) >= 0, counted exactly."""
        f = self.drop
        if f.degree() <= 0:
            return 0
        coeffs = f.monic().all_coeffs()
        B = 1 + max(abs(c) for c in coeffs[1:])  # Cauchy bound on |roots|
        return int(f.count_roots(0 - B * IMAG, B + B * IMAG))

    def describe(self) -> str:
        return f"normal rank {self.normal_rank}, drops at roots of {sp.factor(self.drop.as_expr())}"


def rank_function(M: Matrix) -> RankFunction:
    """Exact rank of ``M(s)`` for all complex s, from the Smith form over Q[s]."""
    M = Matrix(M)
    if M.rows == 0 or M.cols == 0:
        return RankFunction(0, Poly(1, s))
    S = smith_normal_form(M, domain=QQ[s])
    diag = [sp.expand(S[i, i]) for i in range(min(S.shape))]
    nz = [d for d in diag if d != 0]
    drop = Poly(1, s)
    for d in nz:
        drop = drop * Poly(d, s).sqf_part()
    rf = RankFunction(len(nz), drop.monic())
    # Independent cross-checks of the Smith form: normal rank over Q(s), and the exact rank
    # at each rational drop point and at a point that is not a drop.
    nr = DomainMatrix.from_Matrix(M).convert_to(QQ.frac_field(s)).rank() if M.has(s) else M.rank()
    if nr != rf.normal_rank:
        raise StepFailure(f"Smith form normal rank {rf.normal_rank} != rank over Q(s) {nr}")
    pts = [r for r in sp.roots(rf.drop, filter="Q")] + [next(k for k in range(-7, 50) if rf.drop.eval(k) != 0)]
    for p0 in pts:
        if Matrix(M.subs(s, p0)).rank() != rf.at(p0):
            raise StepFailure(f"Smith form rank at s={p0} disagrees with direct rank")
    return rf


def rank_holds_closed_rhp(M: Matrix, target: int):
    """(holds, witness) for 'rank M(s) = target for all s with Re(s) >= 0' decided exactly."""
    rf = rank_function(M)
    if rf.normal_rank != target:
        s0 = next(k for k in range(0, 60) if rf.drop.eval(k) != 0)
        return False, f"rank {rf.at(s0)} != {target} at s={s0} (normal rank {rf.normal_rank})"
    k = rf.closed_rhp_drops()
    if k:
        rr = [r for r in sp.roots(rf.drop, filter="Q") if r >= 0]
        where = f"s={rr[0]}" if rr else f"a root of {sp.factor(rf.drop.as_expr())} with Re>=0"
        return False, f"rank drops below {target} at {where}"
    return True, None


# ----------------------------------------------------------------------------------------
# Building steps
# ----------------------------------------------------------------------------------------
class Outcome:
    """Collects the checks of one step; any failed requirement turns the step 'not verified'."""

    def __init__(self):
        self.ok = True
        self.problems: list[str] = []
        self.rules: list[str] = []

    def require(self, cond, what: str) -> bool:
        if not cond:
            self.ok = False
            self.problems.append(what)
        return bool(cond)

    def zero(self, verdict, what: str) -> bool:
        """Require a zero test (tuple from zero_test / grid_zero_test) to give 'zero'."""
        self.rules += [u for u in verdict[1] if u not in self.rules]
        return self.require(verdict[0] == "zero", f"{what}: zero test {verdict[0]} ({verdict[2]})")

    def nonzero(self, verdict, what: str) -> bool:
        """Require a zero test to leave a residual (used to show a rule is needed)."""
        return self.require(verdict[0] != "zero", f"{what}: unexpectedly zero")


def make_step(
    *, id, chapter, labels, title, expected, detail, outcome: Outcome, correction=None, counterexample=None, related=()
) -> Step:
    """Status ``expected`` if every check came out as the module asserts, else 'not verified'.

    An erratum step (expected 'fails') is not asserted to hold; if its counterexample could
    not be confirmed the step is 'not verified' and asserted, so that the run exits 1.
    """
    if outcome.rules:
        detail = f"{detail} Rewrite rules used: {'; '.join(outcome.rules)}."
    if outcome.ok:
        status, asserted = expected, expected != "fails"
    else:
        status, asserted = "not verified", True
        detail = f"{detail} NOT CONFIRMED: {'; '.join(outcome.problems)}"
    return Step(
        id=id,
        chapter=chapter,
        labels=labels,
        title=title,
        status=status,
        detail=detail,
        correction=correction,
        counterexample=counterexample,
        related_claims=tuple(related),
        asserted=asserted,
    )
