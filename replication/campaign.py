"""`make campaign`: the existence theorems of every chapter checked on many seeded systems.

``python -m replication.campaign`` writes ``CAMPAIGN.json`` (atomically, deterministic:
fixed seeds, no timings) with, for every "iff" and special-case claim, how many systems
were tried, how many agreed, how many could not be decided reliably, and the smallest
counterexample (exact integer data) of any disagreement.  The report renders it.

The systems come from the same generators as the property tests of
``tests/test_properties.py``: :func:`draw_case` draws every entry from a *source* — a
numpy Generator here (:class:`RngSource`), hypothesis primitives in the tests — through
the KIND's family (:data:`replication.families.FAMILIES`), so that both exercise the same
constructions (:mod:`replication.families.violations`):

* ``planted``: an observer exists by construction (p − r̃ ≥ 1 mostly; with a redundant
  measurement about half the time, which gives N22 modes that Z2 can move);
* ``hidden-stable``: the same with an extra decoupled, unmeasured, stable mode in z (a
  fixed mode of N22 by construction);
* ``hidden-input``: solvability (Theorem 2, Condition 1) fails by construction;
* ``hidden-mode``: solvability holds, detectability fails (an unstable, unmeasured mode
  in z);
* ``axis`` / ``near-axis``: the same with the mode on, or within 1e-8 of, the imaginary
  axis (the answer must be reported as unreliable or settled exactly, never guessed);
* ``lmi-gamma`` (Lipschitz only): ``hidden-stable`` with a large γ, for which the derived
  LMI fails by construction (:data:`replication.families.lipschitz.LMI_GAMMA_FACTOR`);

each possibly followed by a change of state, output, input (and equation) basis.

The independent oracle is the family's (:meth:`replication.families.Family.direct`,
:mod:`replication.direct`): Theorem 1's equations vectorised (Kronecker products), solved
by least squares, none of Σ, Ψ, A_u.  Its solution set gives
the attainable N22 = N0 − Z G directly, so "a Hurwitz N22 exists" is decided by a PBH
test written here (:func:`independent_detectability`) on the pair it yields.
"""
from __future__ import annotations

import json
import sys

import numpy as np

from . import direct, planted
from .errors import InvalidSystem
from .families import CONSTRUCTIONS, FAMILIES, Case, family_of
from .families.blocks import full_rank_rows, output_matrix
from .families.violations import NEAR_AXIS_MODES
from .systems import DescriptorSystem
from .tolerances import DIRECT_RTOL, LMI_MARGIN

__all__ = ["RngSource", "Reject", "Case", "Tally", "KINDS", "CONSTRUCTIONS", "draw_case",
           "draw_poles", "change_basis", "draw_identity_functional", "draw_unknown_input_form",
           "independent_detectability", "deciding_decisions", "system_data", "evaluate_case",
           "evaluate_identity_functional", "evaluate_corollary", "multiset_contains", "lyapunov_decreases", "tasks",
           "run_task", "merge", "run", "main"]

#: the KINDs in thesis order (those of the family registry; the constructions of :func:`draw_case`
#: are :data:`CONSTRUCTIONS`, the "families" of CAMPAIGN.json)
KINDS = tuple(FAMILIES)
#: entries of the drawn blocks are integers in [-ENTRY, ENTRY] (small, so every system is
#: exact data and a counterexample is readable)
ENTRY = 2
#: fixed modes are compared to this relative accuracy: an eigenvalue of a Jordan block of size m
#: is computed only to about eps^(1/m) (7e-4 for m = 5, the largest block drawn here); the planted
#: eigenvalues are integers or −a ± i√(bc), at least 0.5 apart, so this still tells them apart
DEFECTIVE_RTOL = 1e-3
#: an eigenvalue of the oracle's N0 with |Re| below this (relative to ‖N0‖) is too close to the axis
#: for the oracle to decide: ten times NEAR_AXIS_RTOL, since N0 comes from a least-squares solve
ORACLE_AXIS_RTOL = 1e-6
#: a PBH rank test in :func:`independent_detectability` counts σ_min/σ_max ≤ this as rank
#: loss, and needs two decades of clearance (like RELIABLE_MARGIN) to call it reliable
PBH_RTOL = 1e-9


class Reject(Exception):
    """A draw that the construction cannot use (a rank condition failed); draw again."""


class RngSource:
    """Draws from a numpy Generator (the campaign); the tests' source draws with hypothesis.

    Parameters
    ----------
    rng : numpy.random.Generator
    """

    def __init__(self, rng: np.random.Generator):
        self.rng = rng

    def integer(self, lo: int, hi: int) -> int:
        """An integer in [lo, hi]."""
        return int(self.rng.integers(lo, hi + 1))

    def matrix(self, rows: int, cols: int, lo: int = -ENTRY, hi: int = ENTRY) -> np.ndarray:
        """A rows × cols matrix of integers in [lo, hi] (a fifth of them zero, at least)."""
        a = self.rng.integers(lo, hi + 1, size=(rows, cols)).astype(float)
        a[self.rng.random((rows, cols)) < 0.2] = 0.0
        return a

    def reject(self):
        """Give up this draw (:class:`Reject`)."""
        raise Reject()


# --------------------------------------------------------------------- draws
def draw_case(src, kind: str, family: str, transform: bool | None = None) -> Case:
    """A system of KIND from the construction FAMILY (module docstring), possibly in other bases.

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    kind : str
        One of :data:`KINDS`.
    family : str
        One of the KIND family's constructions (:data:`CONSTRUCTIONS`; "lmi-gamma" only for
        KIND lipschitz).
    transform : bool, optional
        Apply a change of basis (default: drawn, about half the time).

    Returns
    -------
    Case

    Raises
    ------
    Reject
        Through ``src.reject()``.
    ValueError
        A construction the KIND does not have (e.g. "lmi-gamma" for another KIND).
    KeyError
        An unknown KIND.
    """
    case = FAMILIES[kind].draw(src, family)
    if transform if transform is not None else src.integer(0, 1):
        case = change_basis(src, case)
    return case


def _shears(src, n: int) -> tuple[np.ndarray, np.ndarray]:
    """1–3 shears I + c e_i e_jᵀ (i ≠ j, c = ±1, ±2) and the inverse of their product."""
    out = []
    for _ in range(src.integer(1, 3) if n > 1 else 0):
        i = src.integer(0, n - 1)
        j = (i + 1 + src.integer(0, n - 2)) % n
        out.append((i, j, (-2, -1, 1, 2)[src.integer(0, 3)]))
    return planted.shear_product(n, out)


def change_basis(src, case: Case) -> Case:
    """The case in other bases: state (x = T x̂), outputs (W y), inputs (u = V û) and, for the
    implicit forms (3.1), (6.2), the equations (S ·), each an integer unimodular product of
    shears (so the data stay integer and exact).

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    case : Case

    Returns
    -------
    Case
        With ``transforms`` naming what changed and ``base`` the system before.

    Raises
    ------
    Reject
        Through ``src.reject()`` (a change that makes an entry too large).
    """
    s = case.system
    T, Ti = _shears(src, s.C.shape[1])
    W, _ = _shears(src, s.C.shape[0])
    V, _ = _shears(src, s.B.shape[1])
    S = _shears(src, s.E.shape[0])[0] if FAMILIES[case.kind].implicit else None
    try:
        new = planted.transformed(s, T=T, T_inv=Ti, W=W, V=V, S=S)
    except InvalidSystem:
        src.reject()
    names = tuple(nm for nm, M in (("state", T), ("output", W), ("input", V), ("equations", S))
                  if M is not None and not np.array_equal(M, np.eye(M.shape[0])))
    return Case(case.kind, case.family, new, case.r_tilde, case.expect, case.planted_N22, case.redundant, names,
                case.system, {**case.extra})


def draw_poles(src, count: int) -> list[complex]:
    """``count`` distinct poles in the open left half-plane: −a/2 (a = 1..12) and pairs
    −a/2 ± i b/2 (b = 1..6), complex ones in conjugate pairs.

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    count : int

    Returns
    -------
    list of complex
    """
    out: list[complex] = []
    while len(out) < count:
        re = -src.integer(1, 12) / 2
        if count - len(out) >= 2 and src.integer(0, 1):
            z = complex(re, src.integer(1, 6) / 2)
            cand = [z, z.conjugate()]
        else:
            cand = [complex(re, 0.0)]
        if all(abs(c - o) > 0.25 for c in cand for o in out):
            out += cand
        else:
            out.append(complex(-(len(out) + 7), 0.0))  # a distinct real pole; never loops for long
    return out


# ------------------------------------------------------------------- oracles
def _row_basis(M: np.ndarray, tol: float) -> np.ndarray:
    """Orthonormal rows spanning the rows of M (singular values above ``tol``)."""
    if M.size == 0:
        return np.zeros((0, M.shape[1] if M.ndim == 2 else 0))
    _, s, Vt = np.linalg.svd(M, full_matrices=False)
    return Vt[: int(np.sum(s > tol))]


def independent_detectability(dsol: direct.DirectSolution, r_tilde: int) -> dict:
    """Does a Hurwitz N22 exist, decided from the direct solution set only?

    The attainable N22 are N0 + span of the N22 blocks of the homogeneous solutions; those
    blocks are exactly the matrices Z G (all rows in the row space of one matrix G), so G
    is recovered as a basis of all their rows and the question is the detectability of
    (N0, G): a PBH test at the eigenvalues of N0 with Re λ ≥ −tol, written here.

    Parameters
    ----------
    dsol : replication.direct.DirectSolution
    r_tilde : int

    Returns
    -------
    dict
        ``exists`` (bool), ``reliable`` (bool: no eigenvalue near the axis and every rank
        decision clear by two decades), ``fixed`` (number of modes no Z moves) and
        ``fixed_modes`` (their values, the eigenvalues of N0 on the unobservable part).
    """
    k = dsol.N0.shape[0] - r_tilde
    if not dsol.solvable:
        return dict(exists=False, reliable=True, fixed=None, fixed_modes=())
    if k == 0:
        return dict(exists=True, reliable=True, fixed=0, fixed_modes=())
    N0 = dsol.N0[r_tilde:, r_tilde:]
    dirs = [np.asarray(D) for D in dsol.N22_directions]
    # the homogeneous solutions are unit vectors of the whole unknown: an N22 block below
    # direct's own threshold (DIRECT_RTOL relative to the stacked system) is rounding
    G = _row_basis(np.vstack(dirs), DIRECT_RTOL * dsol.scale) if dirs else np.zeros((0, k))
    scale = max(1.0, float(np.linalg.norm(N0, 2)))
    eig = np.linalg.eigvals(N0)
    exists, reliable = True, True
    for lam in eig:
        if lam.real < -ORACLE_AXIS_RTOL * scale:
            continue
        if abs(lam.real) <= ORACLE_AXIS_RTOL * scale:
            reliable = False
        s = np.linalg.svd(np.vstack([lam * np.eye(k) - N0, G.astype(complex)]), compute_uv=False)
        ratio = s[-1] / s[0] if s[0] > 0 else 0.0
        if ratio <= PBH_RTOL:
            exists = False
        if PBH_RTOL / 100 < ratio < PBH_RTOL * 100:
            reliable = False
    fixed_modes = _unobservable_modes(N0, G, DIRECT_RTOL * dsol.scale)
    return dict(exists=exists, reliable=reliable, fixed=len(fixed_modes), fixed_modes=tuple(fixed_modes))


def _unobservable_modes(F: np.ndarray, G: np.ndarray, tol: float) -> list[complex]:
    """Eigenvalues of F on the unobservable subspace of (F, G) (kernel of [G; GF; …]);
    G has orthonormal rows, so ``tol`` is absolute."""
    k = F.shape[0]
    blocks, Gi = [], G
    for _ in range(k):
        blocks.append(Gi)
        Gi = Gi @ F
    O = np.vstack(blocks) if G.shape[0] else np.zeros((0, k))
    rank = _row_basis(O, tol * max(1.0, float(np.linalg.norm(F, 2))) ** k).shape[0] if O.size else 0
    if rank == k:
        return []
    _, _, Vt = np.linalg.svd(O if O.size else np.zeros((1, k)))
    U = Vt[rank:].T  # orthonormal basis of the unobservable subspace (F-invariant)
    return [complex(z) for z in np.linalg.eigvals(U.T @ F @ U)]


# -------------------------------------------------------------- special cases
def draw_identity_functional(src, with_D: bool):
    """A system (4.1) with L = I_n (the special cases after the Design Algorithm of §4.3):
    A free, C = [X I_r] (r < n) or I_n, D free with q ≤ r columns (none when not ``with_D``).

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    with_D : bool

    Returns
    -------
    UnknownInputSystem

    Raises
    ------
    Reject
        Through ``src.reject()``.
    """
    from .systems import UnknownInputSystem

    n = src.integer(2, 4)
    r = src.integer(1, n)
    q = src.integer(1, min(r, 2)) if with_D else 0
    C = output_matrix(src, r, n) if r < n else np.eye(n)
    D = src.matrix(n, q)
    if q and r < n and src.integer(0, 2) == 0:  # an unknown input C does not see: the matching condition fails
        j = src.integer(0, n - r - 1)
        D[:, 0] = np.concatenate([np.eye(n - r)[j], -C[:, :n - r][:, j]])  # C [e_j; -X e_j] = X e_j - X e_j = 0
    try:
        return UnknownInputSystem.from_matrices(src.matrix(n, n), src.matrix(n, src.integer(1, 2)), C, D, np.eye(n))
    except InvalidSystem:
        src.reject()


def draw_unknown_input_form(src, case: int, w_deficient: bool = False):
    """A system (6.1) → (6.2) for the special cases of §6.3: case 1 L = I_{n+q}; case 2
    rank [C; L] = n + q; case 3 W of full column rank and a general functional.
    ``w_deficient`` (cases 1, 2) makes W rank deficient, so that (6.58) fails.

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    case : int
        1, 2 or 3.
    w_deficient : bool

    Returns
    -------
    DescriptorSystem

    Raises
    ------
    Reject
        Through ``src.reject()``.
    """
    from . import linalg

    n = src.integer(1, 3)
    q = src.integer(1, min(2, n))
    r = src.integer(q, n)  # (6.1): rank C̄ = r (so r <= n) and r >= q
    N = n + q
    W = src.matrix(r, q)
    if w_deficient and case < 3:
        W[:, -1] = W[:, 0] if q > 1 else 0.0
    elif linalg.rank_decision(W).rank < q:
        W[:q] += np.eye(q) * (1 + np.abs(W[:q]).sum())  # full column rank (diagonally dominant head)
    Ab, D, Cb = src.matrix(n, n), src.matrix(n, q), output_matrix(src, r, n)
    C = np.hstack([Cb, W])
    if case == 1:
        L = np.eye(N)
    elif case == 2:
        rt = src.integer(0, r)
        L = np.vstack([full_rank_rows(src, rt, r) @ C, src.matrix(N - r, N)]) if N > r else None
        if L is None or linalg.rank_decision(np.vstack([C, L])).rank != N:
            src.reject()
    else:
        p = src.integer(1, N)
        rt = src.integer(max(0, r + p - N), min(r, p)) if max(0, r + p - N) <= min(r, p) else src.reject()
        L = np.vstack([full_rank_rows(src, rt, r) @ C, src.matrix(p - rt, N)])
        if linalg.rank_decision(L).rank != p or linalg.rank_decision(np.vstack([C, L])).rank != r + p - rt:
            src.reject()
    try:
        return DescriptorSystem.from_unknown_input(Ab, src.matrix(n, 1), D, Cb, W, L)
    except InvalidSystem:
        src.reject()


# ------------------------------------------------------------------ the runner
#: seed of every draw (any fixed value: only reproducibility matters)
SEED = 20081101
#: systems per (KIND, family) and per special case: about five minutes on one core
COUNT = 600
COUNT_SPECIAL = 1000


class Tally:
    """Per claim: systems tried, agreeing, undecidable in floating point, and the smallest
    disagreement (by number of entries, then by the sum of |entries|)."""

    def __init__(self):
        self.claims: dict[str, dict] = {}

    def record(self, cid: str, statement: str, agreed: bool | None, system=None, detail: str = "") -> None:
        c = self.claims.setdefault(cid, dict(id=cid, statement=statement, tried=0, agreed=0, undecided=0,
                                             counterexample=None))
        if agreed is None:
            c["undecided"] += 1
            return
        c["tried"] += 1
        c["agreed"] += bool(agreed)
        if not agreed and system is not None:
            cand = dict(size=_size(system), system=system_data(system), detail=detail)
            old = c["counterexample"]
            if old is None or cand["size"] < old["size"]:
                c["counterexample"] = cand

    def as_list(self) -> list:
        return [self.claims[k] for k in sorted(self.claims)]


def system_data(system) -> dict:
    """The system's matrices as JSON numbers: integers where integral, else floats (which JSON
    writes as their shortest decimal, so the data are exact as written), plus the class name.

    Parameters
    ----------
    system : object

    Returns
    -------
    dict
    """
    def num(x):
        x = float(x)
        return int(x) if x == int(x) and abs(x) < 2 ** 53 else x

    out = {name: [[num(v) for v in row] for row in np.atleast_2d(M)] for name, M in system.floats.items()}
    for key in family_of(system).spec.scalar_keys:  # γ of (5.19)
        out[key] = num(getattr(system, key))
    out["class"] = type(system).__name__
    return out


def _size(system) -> tuple:
    mats = [np.asarray(M) for M in system.floats.values()]
    return (sum(M.size for M in mats), float(sum(np.abs(M).sum() for M in mats)))


def _draw(kind_index: int, family_index: int, i: int, draw):
    """Draw with a seed of its own; a rejected draw continues from the same generator."""
    rng = np.random.default_rng([SEED, kind_index, family_index, i])
    for _ in range(200):
        try:
            return draw(RngSource(rng))
        except Reject:
            continue
    return None


def _outcome(spec, system):
    from .errors import NotCertified, NumericallyUnreliable, ObserverDoesNotExist
    from .observers import core

    try:
        return "exists", core.design(spec, system)
    except (ObserverDoesNotExist, NotCertified) as exc:  # NotCertified: the Ch. 5 LMI (role LMI)
        c = exc.condition
        role = c.role.name.lower()
        return (role if c.reliable else f"{role} (exact)" if c.exact_holds is not None else f"{role} (fragile)"), None
    except NumericallyUnreliable:
        return "unreliable", None
    except Exception as exc:  # noqa: BLE001 — an internal error is a finding, recorded with its data
        return f"error: {type(exc).__name__}: {exc}", None


#: outcomes decided reliably in floating point
DECIDED = ("exists", "solvability", "detectability", "lmi")
#: outcomes that agree with what a family guarantees ("unreliable": refused as unreliable, or
#: settled in exact arithmetic with the floating-point decision flagged as fragile)
EXPECTED = {"exists": ("exists",), "solvability": ("solvability",), "detectability": ("detectability",),
            "lmi": ("lmi",), "unreliable": ("unreliable", "detectability (exact)"), "any": ("exists", "lmi")}



def _expected_outcome(case: Case, got: str) -> bool | None:
    """Whether ``got`` is what the family guarantees; None where the construction decides nothing.

    A Lipschitz system of the near-axis family whose fixed mode λ is stable, |Re λ| ≤ 5e-9,
    can be refused by the LMI: on λ's eigenvector the LMI's (1,1) block gives t ≤ |Re λ|/γ²
    (as for :data:`replication.families.lipschitz.LMI_GAMMA_FACTOR`).  That proves
    infeasibility at LMI_MARGIN only when max |NEAR_AXIS_MODES|/γ² < LMI_MARGIN; for a
    smaller γ the construction does not say.
    """
    if got in EXPECTED[case.expect]:
        return True
    if FAMILIES[case.kind].lmi and case.family == "near-axis" and got == "lmi":
        bound = max(abs(m) for m in NEAR_AXIS_MODES) / case.system.gamma ** 2
        return True if bound < LMI_MARGIN else None
    return False


def _thesis_form(system):
    """The system with L replaced by Q L (first r̃ rows in the row space of C), and r̃: the
    direct oracle reads N22 off the last p − r̃ rows.  Existence does not change."""
    from .observers.partition import partition_L

    part = partition_L(system.L, system.C)
    return (system.with_L(part.Q @ system.L) if part.transformed else system), part.r_tilde


def multiset_contains(spectrum, modes, tol: float = None) -> bool:
    """Every mode (with multiplicity) matched by a distinct element of ``spectrum`` to
    DEFECTIVE_RTOL (relative, at least 1).

    Parameters
    ----------
    spectrum, modes : sequence of complex
    tol : float, optional
        Relative tolerance (default DEFECTIVE_RTOL).

    Returns
    -------
    bool
    """
    tol = DEFECTIVE_RTOL if tol is None else tol
    rest = [complex(z) for z in spectrum]
    for z in modes:
        if not rest:
            return False
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - z))
        if abs(rest[j] - z) > tol * max(1.0, abs(z)):
            return False
        rest.pop(j)
    return True


def evaluate_case(case: Case, tally: Tally, dist: dict) -> None:
    """Every claim one drawn system can test (module docstring), recorded in ``tally``.

    Parameters
    ----------
    case : Case
    tally : Tally
    dist : dict
        Counters of what was drawn, filled in.
    """
    from .observers import core

    fam, s, kind = FAMILIES[case.kind], case.system, case.kind
    spec = fam.spec
    out, d = _outcome(spec, s)
    k = s.p - case.r_tilde
    dist["outcome: " + out.split(":")[0]] = dist.get("outcome: " + out.split(":")[0], 0) + 1
    dist[f"p - r~ = {k}"] = dist.get(f"p - r~ = {k}", 0) + 1
    role = out.split(" (")[0]
    got = out if case.expect == "unreliable" else role
    tally.record(f"{kind}: {case.family} gives {case.expect}",
                 f"the design's outcome for the {case.family} family is what its construction guarantees "
                 f"({' or '.join(EXPECTED[case.expect])}"
                 + (", or the LMI refused where t <= |Re lambda|/gamma^2 < LMI_MARGIN proves it infeasible)"
                    if fam.lmi and case.family == "near-axis" else ")"),
                 _expected_outcome(case, got), s, f"outcome {out}")
    if case.expect in ("solvability", "detectability", "lmi") and role == case.expect:
        tally.record(f"{kind}: a violation by construction is a reliable refusal",
                     "the refused condition of a clear violation is flagged reliable (not fragile)",
                     not out.endswith("(fragile)"), s, f"outcome {out}")
    sx, rt = _thesis_form(s)
    ds = fam.direct(sx, rt)
    ind = independent_detectability(ds, rt)
    try:
        conds = core.conditions(spec, s)
    except Exception as exc:  # noqa: BLE001 — recorded as a disagreement with its data
        tally.record(f"{kind}: conditions() runs", "conditions() returns for every drawn system", False, s,
                     f"{type(exc).__name__}: {exc}")
        conds = []
    for c in conds:
        _record_condition(tally, kind, c, ds, ind, s)
    deciding = [c for c in conds if c.decides and c.role.name == "DETECTABILITY"]
    if ds.solvable and k == 1 and deciding:
        agree = None if not deciding[0].reliable else ds.hurwitz_n22_exists(rt) == deciding[0].holds
        tally.record(f"{kind}: p - r~ = 1, direct", "for p - r~ = 1 the direct solution decides a Hurwitz N22 as the "
                     "deciding detectability form does", agree, s)
    if d is not None:
        _record_design(tally, case, d, ind, dist)
    if case.transforms and not fam.lmi:
        out_b, d_b = _outcome(spec, case.base)
        same = out_b == out and (d is None or multiset_contains(d.fixed_modes, d_b.fixed_modes)
                                 and len(d.fixed_modes) == len(d_b.fixed_modes))
        decided = out in DECIDED and out_b in DECIDED  # both decided reliably in floating point
        tally.record(f"{kind}: change of basis", "a change of state, output, input (and equation) basis keeps the "
                     "outcome and the fixed modes of N22 (when both are decided reliably in floating point)",
                     same if decided else None, s, f"{out_b} -> {out}")
    elif case.transforms:  # the LMI is not invariant: f's Lipschitz constant changes with the bases
        before, after = _condition_a(core.conditions(spec, case.base)), _condition_a(conds)
        tally.record(f"{kind}: change of basis", "a change of state, output or input basis keeps Condition A "
                     "(the deciding solvability and, when solvable, detectability forms)",
                     None if None in before + after else before == after, s, f"{before} -> {after}")


def deciding_decisions(conds) -> tuple:
    """(role, decision) of the deciding solvability and detectability forms: the exact decision
    when there is one, the floating-point one when it is reliable, else None."""
    return tuple((c.role.name, c.exact_holds if c.exact_holds is not None else c.holds if c.reliable else None)
                 for c in conds if c.decides and c.role.name in ("SOLVABILITY", "DETECTABILITY"))


def _condition_a(conds) -> tuple:
    d = dict(deciding_decisions(conds))
    solv = d.get("SOLVABILITY")
    return solv, (d.get("DETECTABILITY") if solv else False)


def _record_condition(tally, kind, c, ds, ind, s) -> None:
    role = c.role.name
    if role == "SOLVABILITY":
        agree = (c.holds == ds.solvable) if c.reliable else None
        tally.record(f"{kind}: {c.label} iff solvable", f"{c.label} ({c.form.name.lower()}) holds iff Theorem 1's "
                     "equations have a solution (direct Kronecker solve)", agree, s,
                     f"{c.label} {'holds' if c.holds else 'fails'}, direct: {'solvable' if ds.solvable else 'unsolvable'}")
    elif role == "DETECTABILITY" and ds.solvable:
        agree = (c.holds == ind["exists"]) if (c.reliable and ind["reliable"]) else None
        tally.record(f"{kind}: {c.label} iff Hurwitz N22", f"given solvability, {c.label} ({c.form.name.lower()}) holds "
                     "iff some N22 is Hurwitz (PBH on the direct solution set)", agree, s,
                     f"{c.label} {'holds' if c.holds else 'fails'}, direct: Hurwitz N22 "
                     f"{'exists' if ind['exists'] else 'does not exist'}")


def _record_design(tally, case, d, ind, dist) -> None:
    kind, s = case.kind, case.system
    k = s.p - d.r_tilde
    if not FAMILIES[kind].lmi:
        fixed = len(d.fixed_modes)
        ok = fixed == ind["fixed"] and (case.planted_N22 is None or
                                        multiset_contains(np.linalg.eigvals(case.planted_N22), d.fixed_modes))
        tally.record(f"{kind}: fixed modes", "the design's fixed modes are as many as the direct solution set's and "
                     "are eigenvalues of the planted N22", ok, s, f"design {len(d.fixed_modes)}, direct {ind['fixed']}")
    else:
        fixed = ind["fixed"] or 0
        if k:
            tally.record(f"{kind}: certificate", "a feasible LMI makes V = e1' R e1 decrease on the surface for every "
                         "f with |f~| <= gamma |e1| (from the returned N, P, R, beta1, beta2)",
                         lyapunov_decreases(d, s), s)
    key = "movable and fixed" if fixed and k - fixed else "movable only" if k - fixed else "fixed only" if k else "empty"
    dist[f"N22: {key}"] = dist.get(f"N22: {key}", 0) + 1


def lyapunov_decreases(d, s) -> bool:
    """Θ = R N22 + N22ᵀ R + R P_q P_qᵀ R/β + γ² β I ≺ 0 (5.51) from the returned design's
    N, P and certificate (R, β1 + β2): V = e_1ᵀ R e_1 decreases on the surface.

    Parameters
    ----------
    d : ObserverDesign
        A Lipschitz design with p − r̃ ≥ 1.
    s : LipschitzSystem

    Returns
    -------
    bool
    """
    rt = d.r_tilde
    cert = d.stabilisation.certificate
    R, beta = np.asarray(cert["R"]), cert["beta1"] + cert["beta2"]
    Nb = d.Q @ d.matrices["N"] @ d.Q.T
    N22, Pq = Nb[rt:, rt:], (d.Q @ d.matrices["P"])[rt:]
    Th = R @ N22 + N22.T @ R + R @ Pq @ Pq.T @ R / beta + s.gamma ** 2 * beta * np.eye(N22.shape[0])
    return bool(np.max(np.linalg.eigvalsh((Th + Th.T) / 2)) < 0)


def _pbh_detectable(A, C) -> bool:
    """(C, A) detectable: PBH at the eigenvalues of A with Re ≥ 0 (written here, independent)."""
    n = A.shape[0]
    for lam in np.linalg.eigvals(A):
        if lam.real >= -PBH_RTOL * max(1.0, np.linalg.norm(A, 2)):
            sv = np.linalg.svd(np.vstack([lam * np.eye(n) - A, C.astype(complex)]), compute_uv=False)
            if sv[-1] <= PBH_RTOL * sv[0]:
                return False
    return True


def evaluate_identity_functional(s, tally: Tally) -> None:
    """The special cases of §4.3 with L = I_n (module docstring), recorded in ``tally``.

    Parameters
    ----------
    s : UnknownInputSystem
        With L = I_n.
    tally : Tally
    """
    from . import linalg
    from .observers import SPECS, core, unknown_input

    conds = {c.label: c for c in core.conditions(SPECS["unknown-input"], s)}
    sc = {c.label: c for c in unknown_input.special_case_conditions(s)}
    exists = conds["(4.41)"].holds and conds["(4.43b)"].holds
    rel = all(c.reliable for c in conds.values() if c.decides)

    def rec(cid, statement, agree, used):
        tally.record("ch4 L = I: " + cid, statement, agree if rel and all(sc[u].reliable for u in used) else None, s)

    rec("(4.45) iff (4.51)", "with L = L2 = I, Theorem 2 (4.45) is the matching condition (4.51)",
        sc["(4.45) with L2 = I"].holds == sc["(4.51)"].holds, ["(4.45) with L2 = I", "(4.51)"])
    rec("exists iff (4.45), (4.48) with L2 = I", "with L = I the sliding observer exists iff Theorems 2 and 3 hold "
        "with L2 = I", exists == (sc["(4.45) with L2 = I"].holds and sc["(4.48) with L2 = I"].holds),
        ["(4.45) with L2 = I", "(4.48) with L2 = I"])
    if s.q == 0:
        rec("D = 0: exists iff (C, A) detectable", "with L = I and D = 0 an observer exists iff (C, A) is detectable "
            "(the Utkin observer's condition)", exists == _pbh_detectable(s.A, s.C), [])
    elif sc["(4.51)"].holds and linalg.rank_decision(s.D).rank == s.q:
        for label in ("(4.52) as printed", "(4.52) with n + q"):
            rec(f"(4.48) iff {label}", f"given (4.51) and rank D = q, Theorem 3 with L2 = I (4.48) is {label}",
                sc["(4.48) with L2 = I"].holds == sc[label].holds, ["(4.48) with L2 = I", label])


def evaluate_corollary(s, case_no: int, tally: Tally) -> None:
    """Corollaries 1–3 of §6.3 against existence (the direct oracle), recorded in ``tally``.

    Parameters
    ----------
    s : DescriptorSystem
        In the form (6.1) → (6.2).
    case_no : int
        1, 2 or 3.
    tally : Tally
    """
    from .observers import descriptor_corollaries as cor

    sx, rt = _thesis_form(s)
    ind = independent_detectability(FAMILIES["descriptor"].direct(sx, rt), rt)  # §6.3: KIND descriptor
    exists = ind["exists"] if ind["reliable"] else None

    def rec(cid, statement, conds):
        agree = None if exists is None else all(c.holds for c in conds) == exists
        tally.record("ch6 " + cid, statement, agree, s)

    if case_no == 1:
        rec("Corollary 1 as printed", "Special Case 1 (L = I): (6.58) and (6.59) as printed hold iff an observer exists",
            cor.corollary1_printed(s))
    if case_no == 2:
        rec("Corollary 1 (second) as printed", "Special Case 2 (rank [C; L] = n + q): (6.65) and (6.66) as printed hold "
            "iff an observer exists", cor.corollary2_printed(s))
    if case_no < 3:
        rec(f"Special Case {case_no} corrected", "Rank W = q and Rank [sE - A; C] = n + q on Re s >= 0 hold iff an "
            "observer exists", cor.corrected_special_case_1_2(s))
    else:
        rec("Corollary 3 as printed", "Special Case 3 (rank W = q): (6.72) and its Condition 2 hold iff an observer "
            "exists", cor.corollary3_printed(s))


#: draws per task: a few seconds of work, so that a cluster's workers share the campaign evenly
#: while a task's overhead (pickling, scheduling) stays negligible
CHUNK = 50


def tasks(count: int = COUNT, count_special: int = COUNT_SPECIAL, chunk: int = CHUNK) -> list[tuple]:
    """The campaign as independent tasks, in the order a serial run visits the draws.

    Each task is ``(what, a, b, start, stop)``: draws ``start … stop-1`` of the family ``b`` of
    KIND ``a`` (``what`` = "family"), of the identity-functional special case (a = with D), or of
    Corollary ``a`` (b = W deficient).  Every draw is seeded by its own indices (:func:`_draw`),
    so a task's result does not depend on where or with which others it runs.

    Returns
    -------
    list of tuple
    """
    out = []

    def add(what, a, b, n):
        out.extend((what, a, b, i, min(i + chunk, n)) for i in range(0, n, chunk))

    for ki, kind in enumerate(KINDS):
        for fi, fam in enumerate(CONSTRUCTIONS):
            if fam in FAMILIES[kind].constructions:
                add("family", ki, fi, count)
    for with_D in (False, True):
        add("identity", with_D, None, count_special)
    for case_no in (1, 2, 3):
        for deficient in ((False, True) if case_no < 3 else (False,)):
            add("corollary", case_no, deficient, count_special // 2)
    return out


def run_task(task: tuple) -> tuple[dict, dict]:
    """One task of :func:`tasks`: (the tally's claims, the counters of what was drawn).

    Parameters
    ----------
    task : tuple

    Returns
    -------
    (dict, dict)
    """
    import warnings

    what, a, b, start, stop = task
    tally, dist = Tally(), {"drawn": 0, "rejected draws": 0}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(start, stop):
            if what == "family":
                kind, fam = KINDS[a], CONSTRUCTIONS[b]
                case = _draw(a, b, i, lambda src: draw_case(src, kind, fam))
                if case is None:
                    dist["rejected draws"] += 1
                    continue
                dist["drawn"] += 1
                evaluate_case(case, tally, dist)
            elif what == "identity":
                s = _draw(100, int(a), i, lambda src: draw_identity_functional(src, a))
                if s is not None:
                    evaluate_identity_functional(s, tally)
            else:
                s = _draw(200 + a, int(b), i, lambda src: draw_unknown_input_form(src, a, b))
                if s is not None:
                    evaluate_corollary(s, a, tally)
    return tally.claims, dist


def merge(todo, parts) -> tuple["Tally", dict]:
    """The tasks' results combined as one serial run would have counted them: counts added, and
    of equally small counterexamples the first in task order kept (the serial rule).

    Parameters
    ----------
    todo : list of tuple
        The tasks, in :func:`tasks` order.
    parts : list of (dict, dict)
        Their :func:`run_task` results, in the same order.

    Returns
    -------
    (Tally, dict)
    """
    tally = Tally()
    dists = {kind: {fam: {"drawn": 0, "rejected draws": 0} for fam in CONSTRUCTIONS
                    if fam in FAMILIES[kind].constructions} for kind in KINDS}
    for task, (claims, dist) in zip(todo, parts):
        for cid, c in claims.items():
            m = tally.claims.setdefault(cid, dict(id=cid, statement=c["statement"], tried=0, agreed=0, undecided=0,
                                                  counterexample=None))
            for k in ("tried", "agreed", "undecided"):
                m[k] += c[k]
            cand, old = c["counterexample"], m["counterexample"]
            if cand is not None and (old is None or cand["size"] < old["size"]):
                m["counterexample"] = cand
        if task[0] == "family":
            into = dists[KINDS[task[1]]][CONSTRUCTIONS[task[2]]]
            for k, v in dist.items():
                into[k] = into.get(k, 0) + v
    return tally, dists


def run(count: int = COUNT, count_special: int = COUNT_SPECIAL, executor=None, chunk: int = CHUNK) -> dict:
    """Draw every family of every KIND ``count`` times and the special cases ``count_special``
    times (fixed seeds) and evaluate every claim.

    Parameters
    ----------
    count, count_special : int
    executor : concurrent.futures.Executor, optional
        Where the tasks run (:func:`replication.parallel.executor`: worker processes or a Dask
        cluster); default: in this process.  The result is the same whatever runs them.
    chunk : int, optional
        Draws per task (:func:`tasks`); the result does not depend on it either.

    Returns
    -------
    dict
        JSON-ready: seed, counts, claims (id, statement, tried, agreed, undecided,
        counterexample), and the distribution of what was drawn.
    """
    todo = tasks(count, count_special, chunk)
    if executor is None:
        parts = [run_task(t) for t in todo]
    else:
        futures = [executor.submit(run_task, t) for t in todo]
        parts = [f.result() for f in futures]
    tally, dists = merge(todo, parts)
    return {"generated_by": "python -m replication.campaign", "seed": SEED, "count_per_family": count,
            "count_per_special_case": count_special, "entries": f"integers in [-{ENTRY}, {ENTRY}]",
            "claims": tally.as_list(), "drawn": dists}


def main(argv=None) -> int:
    """``python -m replication.campaign [--out CAMPAIGN.json] [--count N] [--count-special N]
    [--jobs N | --local-cluster N | --scheduler ADDRESS]``.

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        0 (disagreements are findings, recorded in the file, not failures of the run); 2 for
        unusable arguments (e.g. --scheduler without the ``distributed`` extra).
    """
    import argparse

    from .outputs import write_text
    from .parallel import executor

    ap = argparse.ArgumentParser(prog="python -m replication.campaign", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="CAMPAIGN.json", help="where to write the counts (default ./CAMPAIGN.json)")
    ap.add_argument("--count", type=int, default=COUNT, help=f"systems per KIND and family (default {COUNT})")
    ap.add_argument("--count-special", type=int, default=COUNT_SPECIAL,
                    help=f"systems per special case (default {COUNT_SPECIAL})")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=1, help="worker processes on this machine (default 1)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on the Dask distributed cluster whose scheduler is at ADDRESS (e.g. tcp://host:8786; "
                       "pip install .[distributed])")
    where.add_argument("--local-cluster", type=int, metavar="N",
                       help="start a Dask LocalCluster of N single-threaded worker processes and run on it")
    args = ap.parse_args(argv)
    try:
        with executor(jobs=args.jobs, scheduler=args.scheduler, local_cluster=args.local_cluster) as ex:
            result = run(args.count, args.count_special, executor=ex)
    except ImportError as exc:
        print(f"invalid input: {exc}", file=sys.stderr)
        return 2
    write_text(args.out, json.dumps(result, indent=1, sort_keys=True, allow_nan=False) + "\n")
    bad = [c for c in result["claims"] if c["tried"] != c["agreed"]]
    for c in result["claims"]:
        print(f"{c['id']}: {c['agreed']}/{c['tried']} agree" + (f", {c['undecided']} undecided" if c["undecided"] else ""))
    print(f"{len(result['claims'])} claims, {len(bad)} with disagreements; written to {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
