"""Existence conditions as evaluated, comparable objects.

A :class:`Condition` is one condition of the thesis, decided numerically (and, where the
data are rational, exactly), with the ranks of both sides and the margin of the
decision.  It carries its **role** (what it decides: solvability of X Σ = Ψ, stability
of N22, an LMI) and its **form** (as printed, an equivalent form from the proof, our
correction, or the form the design algorithm actually evaluates), so that code never
looks conditions up by their label strings.

Builders below evaluate the shapes that occur in the thesis: a constant rank equality
((3.24), (6.23), (4.45)), a rank equality for all s with Re s ≥ 0 ((3.25), (6.24),
(4.48)), detectability of a pair ((3.51), (6.52)), and solvability of X Σ = Ψ2 read off
one SVD of Σ (the form every design uses).
"""

from __future__ import annotations

import enum
from dataclasses import asdict, dataclass

import numpy as np

from . import linalg
from .formatting import fmt_complex
from .lazy import lazy_import
from .tolerances import RANK_RTOL, RELIABLE_MARGIN

sp = lazy_import("sympy")

__all__ = [
    "Role",
    "Form",
    "Condition",
    "rank_equality",
    "crhp_rank_equality",
    "detectable",
    "solvability",
    "theorem2_conditions",
    "discrete",
    "region_text",
]


class Role(enum.Enum):
    """What a condition decides (the messages are what a user reads)."""

    SOLVABILITY = "the observer equations of Theorem 1 have a solution (Theorem 2, Condition 1)"
    DETECTABILITY = "N22 can be made Hurwitz (Theorem 2, Condition 2 / Theorem 3)"
    LMI = "the Lyapunov LMI has a solution (N22 stable despite the nonlinearity)"


class Form(enum.Enum):
    """In which form a condition was evaluated."""

    PRINTED = "as printed in the thesis"
    EQUIVALENT = "an equivalent form from the thesis' proof"
    CORRECTED = "corrected form (see the report)"
    DECIDING = "the form the design algorithm evaluates"


@dataclass(frozen=True)
class Condition:
    """One evaluated existence condition.

    Attributes
    ----------
    label : str
        The thesis equation, e.g. ``"(3.24)"``.
    description : str
    holds : bool
        The floating-point decision.
    lhs_rank, rhs_rank : int or None
        Ranks compared (None for non-rank conditions).
    margin : float or None
        Rank margin (``linalg.RankDecision.margin``), detectability margin, or LMI margin;
        ``inf`` when nothing lies near the decision threshold.
    detail : str
    exact_holds : bool or None
        The same decision in exact rational arithmetic (None: not evaluated or not decidable).
    role, form : Role, Form
    reliable : bool
        False when the decision is too close to call in floating point (a margin below
        ``RELIABLE_MARGIN`` or a decision point next to the imaginary axis).
    """

    label: str
    description: str
    holds: bool
    lhs_rank: int | None
    rhs_rank: int | None
    margin: float | None
    detail: str = ""
    exact_holds: bool | None = None
    role: Role = Role.SOLVABILITY
    form: Form = Form.PRINTED
    reliable: bool = True

    @property
    def decides(self) -> bool:
        """This is the form the design evaluates for its role."""
        return self.form is Form.DECIDING

    @property
    def verdict(self) -> bool | None:
        """The decision to act on: the exact one when it was evaluated (a proof for the data
        as typed), otherwise the floating-point one when it is reliable, otherwise None (too
        close to call)."""
        if self.exact_holds is not None:
            return self.exact_holds
        return self.holds if self.reliable else None

    def as_dict(self) -> dict:
        """JSON-ready fields (an unbounded margin is None: JSON has no infinity)."""
        d = asdict(self)
        if d["margin"] is not None and not np.isfinite(d["margin"]):
            d["margin"] = None
        d["role"] = self.role.name.lower()
        d["form"] = self.form.name.lower()
        return d

    def one_line(self) -> str:
        verdict = "holds" if self.holds else "fails"
        ranks = f" (rank {self.lhs_rank} vs {self.rhs_rank})" if self.lhs_rank is not None else ""
        extra = f"; {self.detail}" if self.detail else ""
        return f"{self.label} {self.description}: {verdict}{ranks}{extra}"


def rank_equality(
    label: str,
    description: str,
    lhs,
    rhs,
    *,
    lhs_exact=None,
    rhs_exact=None,
    rtol=None,
    role: Role = Role.SOLVABILITY,
    form: Form = Form.PRINTED,
) -> Condition:
    """rank(lhs) = rank(rhs), with margin = the smaller of the two rank margins.

    Parameters
    ----------
    label, description : str
    lhs, rhs : array_like
        The matrices whose ranks are compared.
    lhs_exact, rhs_exact : sympy.Matrix, optional
        The same matrices over the rationals (both or neither).
    rtol : float, optional
        Relative rank tolerance.
    role, form : Role, Form

    Returns
    -------
    Condition
    """
    dl = linalg.rank_decision(lhs, rtol)
    dr = linalg.rank_decision(rhs, rtol)
    exact = None
    detail = f"LHS {dl.describe()}; RHS {dr.describe()}"
    if lhs_exact is not None and rhs_exact is not None:
        el, er = linalg.exact_rank(lhs_exact), linalg.exact_rank(rhs_exact)
        exact = el == er
        agree = "agree" if (el, er) == (dl.rank, dr.rank) else "DISAGREE"
        detail += f"; exact ranks {el} vs {er} ({agree} with float)"
    margin = min(dl.margin, dr.margin)
    return Condition(
        label,
        description,
        dl.rank == dr.rank,
        dl.rank,
        dr.rank,
        margin,
        detail,
        exact,
        role,
        form,
        margin >= RELIABLE_MARGIN,
    )


def crhp_rank_equality(
    label: str,
    description: str,
    X,
    Y,
    rhs,
    *,
    X_exact=None,
    Y_exact=None,
    rhs_exact=None,
    rtol=None,
    role: Role = Role.DETECTABILITY,
    form: Form = Form.PRINTED,
    domain=None,
) -> Condition:
    """rank(sX − Y) = rank(rhs) for all s with Re s ≥ 0 (rhs constant in s).

    Decided at the finite candidate set of :func:`linalg.pencil_rank_drop_candidates`
    (provably containing every point where the rank of sX − Y drops), never on a grid.
    With a discrete-time ``domain`` (:class:`replication.domain.Domain`) the region is
    |z| ≥ 1 instead (the same candidate set, filtered by the region).

    Parameters
    ----------
    label, description : str
    X, Y : array_like
        The pencil sX − Y (the condition's left-hand side).
    rhs : array_like
        The constant right-hand side.
    X_exact, Y_exact, rhs_exact : sympy.Matrix, optional
        The same over the rationals (all three or none).
    rtol : float, optional
    role, form : Role, Form
    domain : replication.domain.Domain, optional
        The time domain (default: continuous, the closed right half-plane).

    Returns
    -------
    Condition
    """
    domain = discrete(domain)
    dr = linalg.rank_decision(rhs, rtol)
    pd = linalg.crhp_pencil_rank(X, Y, dr.rank) if domain is None else domain.pencil_rank(X, Y, dr.rank)
    region = "closed-RHP" if domain is None else domain.region_text
    parts = [f"normal rank of LHS {pd.normal_rank}, RHS {dr.describe()}"]
    if pd.drops:
        parts.append("LHS rank drops at s = " + ", ".join(fmt_complex(z) for z in pd.drops))
    parts.append(f"{len(pd.candidates)} {region} candidate point(s) examined")
    if pd.near_axis:
        parts.append(
            "rank-drop candidate(s) within the near-axis band: " + ", ".join(fmt_complex(z) for z in pd.near_axis)
        )
    exact = None
    if X_exact is not None and Y_exact is not None and rhs_exact is not None:
        exact, text = _exact_crhp(X_exact, Y_exact, rhs_exact, domain)
        parts.append(text)
    margin = min(dr.margin, pd.margin)
    reliable = margin >= RELIABLE_MARGIN and not pd.near_axis
    holds = pd.holds
    if not reliable and exact is not None:  # a fragile float decision settled over the rationals
        holds, reliable = exact, True
        parts.append("the floating-point decision is fragile: settled by the exact one")
    return Condition(
        label, description, holds, pd.normal_rank, dr.rank, margin, "; ".join(parts), exact, role, form, reliable
    )


def _exact_crhp(X_exact, Y_exact, rhs_exact, domain=None) -> tuple[bool | None, str]:
    drops = linalg.exact_pencil_rank_drops if domain is None else domain.exact_pencil_rank_drops
    rho, dpoly, crhp_free = drops(X_exact, Y_exact)
    er = linalg.exact_rank(rhs_exact)
    if rho != er:
        exact = False
    elif crhp_free:
        exact = True  # proof: no candidate point in the closed RHP
    else:
        exact = None  # candidates in the closed RHP: decided in floating point only (see detail)
    region, test = ("Re s >= 0", "Routh-Hurwitz") if domain is None else (domain.region_text, _exact_test(domain))
    text = f"exact: normal rank {rho}, RHS rank {er}, " + (
        f"no possible rank drop with {region} ({test} on the exact candidate polynomial)"
        if crhp_free
        else f"candidate polynomial of degree {dpoly.degree()} has roots with {region}"
    )
    return exact, text


def detectable(
    label: str,
    description: str,
    F,
    G,
    rtol=None,
    *,
    F_exact=None,
    G_exact=None,
    role: Role = Role.DETECTABILITY,
    form: Form = Form.DECIDING,
    domain=None,
) -> Condition:
    """Detectability of (F, G) by PBH at the closed-RHP eigenvalues of F.

    With ``F_exact``/``G_exact`` it is also decided exactly
    (:func:`linalg.exact_detectability`: the unobservable modes' characteristic
    polynomial, Routh–Hurwitz).  With a discrete-time ``domain``
    (:class:`replication.domain.Domain`) the eigenvalues with |z| ≥ 1 are tested and the
    exact polynomial must be Schur.

    Parameters
    ----------
    label, description : str
    F, G : array_like
        The pair; e.g. (F22, G2).
    rtol : float, optional
    F_exact, G_exact : sympy.Matrix, optional
    role, form : Role, Form
    domain : replication.domain.Domain, optional
        The time domain (default: continuous).

    Returns
    -------
    Condition
    """
    domain = discrete(domain)
    d = linalg.detectability(F, G, rtol) if domain is None else domain.detectability(F, G, rtol)
    region, stable, boundary = (
        ("Re >= 0", "Hurwitz", "the imaginary axis")
        if domain is None
        else (domain.region_text, domain.stable_name, "the stability boundary")
    )
    k = np.asarray(F).shape[0]
    if d.unobservable:
        detail = f"unobservable modes with {region}: " + ", ".join(fmt_complex(z) for z in d.unobservable)
    elif d.closed_rhp_eigenvalues:
        detail = (
            ("closed-RHP" if domain is None else f"{region}")
            + " eigenvalues "
            + ", ".join(fmt_complex(z) for z in d.closed_rhp_eigenvalues)
            + " are observable"
        )
    else:
        detail = f"F is {stable}"
    if d.near_axis:
        detail += f"; unobservable mode(s) too close to {boundary} to decide: " + ", ".join(
            fmt_complex(z) for z in d.near_axis
        )
    exact = None
    if F_exact is not None and G_exact is not None:
        exact, poly = (linalg.exact_detectability if domain is None else domain.exact_detectability)(F_exact, G_exact)
        test = "Routh-Hurwitz" if domain is None else _exact_test(domain)
        detail += (
            "; exact: observable"
            if poly.degree() <= 0
            else f"; exact: unobservable part has characteristic polynomial {poly.as_expr()}, "
            f"{stable if exact else 'not ' + stable} ({test})"
        )
    rk = min((c.rank for c in d.checks), default=k)
    return Condition(label, description, d.detectable, rk, k, d.margin, detail, exact, role, form, d.reliable)


def discrete(domain):
    """``domain`` when it is discrete-time, else None (the continuous code path and its texts,
    unchanged since the thesis).

    Parameters
    ----------
    domain : replication.domain.Domain or None

    Returns
    -------
    Domain or None
    """
    return domain if domain is not None and domain.is_discrete else None


def region_text(text: str, domain) -> str:
    """A condition's description with "Re s >= 0" (and "sI", "s[" of its pencil) read in the
    domain: "|z| >= 1" and z for a discrete-time system; unchanged for continuous time.

    Parameters
    ----------
    text : str
    domain : replication.domain.Domain or None

    Returns
    -------
    str
    """
    if discrete(domain) is None:
        return text
    return text.replace("Re s >= 0", "|z| >= 1").replace("sI", "zI").replace("s[", "z[").replace("sE", "zE")


def _exact_test(domain) -> str:
    return "bilinear map and Routh-Hurwitz" if domain.is_discrete else "Routh-Hurwitz"


def solvability(
    label: str,
    description: str,
    factor: linalg.SVDFactor,
    Psi2,
    *,
    exact=None,
    role: Role = Role.SOLVABILITY,
    form: Form = Form.DECIDING,
) -> Condition:
    """rank [Σ; Ψ2] = rank Σ, read off one SVD of Σ: Ψ2 (I − Σ⁺Σ) = 0.

    In exact arithmetic rank [Σ; Ψ2] = rank Σ + rank(Ψ2 (I − Σ⁺Σ)), so the condition is
    that the part of Ψ2 outside the row space of Σ vanishes; numerically that part must
    be below the rank tolerance of the stacked matrix.  ``exact`` is an optional pair
    (Σ, Ψ2) of exact matrices for the same decision over the rationals.

    Parameters
    ----------
    label, description : str
    factor : linalg.SVDFactor
        The SVD of Σ.
    Psi2 : array_like
        The rows whose solvability is decided.
    exact : tuple of sympy.Matrix, optional
        (Σ, Ψ2) over the rationals.
    role, form : Role, Form

    Returns
    -------
    Condition
    """
    Psi2 = np.asarray(Psi2, dtype=float)
    off = factor.off_row_space(Psi2)
    so = np.linalg.svd(off, compute_uv=False) if off.size else np.zeros(0)
    s_aug = max(factor.scale, np.linalg.norm(Psi2, 2) if Psi2.size else 0.0)
    tol = (factor.rtol if factor.rtol is not None else RANK_RTOL) * s_aug
    extra = int(np.sum(so > tol)) if so.size and tol > 0 else 0
    worst = float(so[0]) if so.size else 0.0
    holds = extra == 0
    m_off = (tol / worst if worst > 0 else float("inf")) if holds else worst / tol
    margin = min(factor.decision.margin, m_off)
    rs = factor.rank
    detail = (
        f"Sigma {factor.decision.describe()}; part of Psi2 outside the row space of Sigma: "
        f"largest singular value {worst:.3g} vs tol {tol:.2g}"
    )
    ex = None
    if exact is not None:
        S_x, P_x = exact
        er_s, er_a = linalg.exact_rank(S_x), linalg.exact_rank(sp.Matrix.vstack(S_x, P_x))
        ex = er_s == er_a
        agree = "agree" if (er_a, er_s) == (rs + extra, rs) else "DISAGREE"
        detail += f"; exact ranks {er_a} vs {er_s} ({agree} with float)"
    return Condition(
        label, description, holds, rs + extra, rs, margin, detail, ex, role, form, margin >= RELIABLE_MARGIN
    )


def theorem2_conditions(
    b,
    bx,
    labels,
    what,
    *,
    l2row_in_condition2: bool = False,
    rtol=None,
    forms=(Form.PRINTED, Form.PRINTED),
    domain=None,
) -> list[Condition]:
    """Theorem 2's Conditions 1 and 2 in the printed shape of every chapter, from row
    blocks ``core``, ``L2A`` = [L2 A …], ``L2row`` = [L2 0 …] and the pencil row
    s·``sX`` + ``s0`` = [sL2 − L2 A … −L2 …]:

        rank [L2A; core; L2row] = rank [core; L2row]
        rank [s·sX + s0; core (; L2row)] = rank [core; L2row]   for all Re s ≥ 0.

    ``l2row_in_condition2`` reproduces printed forms whose Condition 2 also contains the
    row [L2 0] ((6.24)); ``bx`` holds the same blocks in exact arithmetic (or None).

    Parameters
    ----------
    b : dict
        The row blocks in floating point.
    bx : dict or None
        The same in exact arithmetic.
    labels : (str, str)
        Thesis labels of Conditions 1 and 2.
    what : str
        How the form is described.
    l2row_in_condition2 : bool
    rtol : float, optional
    forms : (Form, Form)
    domain : replication.domain.Domain, optional
        Discrete time: Condition 2 for all |z| >= 1 (:func:`crhp_rank_equality`).

    Returns
    -------
    list of Condition
        [Condition 1 (role SOLVABILITY), Condition 2 (role DETECTABILITY)].
    """

    def parts(bb, V, Z):
        rhs = V(bb["core"], bb["L2row"])
        lhs1 = V(bb["core"], bb["L2A"], bb["L2row"])
        rows2 = [bb["core"], bb["L2row"]] if l2row_in_condition2 else [bb["core"]]
        X = V(bb["sX"], *[Z(*r.shape) for r in rows2])
        Y = -V(bb["s0"], *rows2)
        return rhs, lhs1, X, Y

    rhs, lhs1, X, Y = parts(b, lambda *M: np.vstack(M), lambda m, n: np.zeros((m, n)))
    kw1, kw2 = {}, {}
    if bx is not None:
        erhs, elhs1, eX, eY = parts(bx, sp.Matrix.vstack, sp.zeros)
        kw1 = dict(lhs_exact=elhs1, rhs_exact=erhs)
        kw2 = dict(X_exact=eX, Y_exact=eY, rhs_exact=erhs)
    c1 = rank_equality(
        labels[0], f"Theorem 2 Condition 1 ({what})", lhs1, rhs, rtol=rtol, role=Role.SOLVABILITY, form=forms[0], **kw1
    )
    c2 = crhp_rank_equality(
        labels[1],
        region_text(f"Theorem 2 Condition 2 ({what}), for all Re s >= 0", domain),
        X,
        Y,
        rhs,
        rtol=rtol,
        role=Role.DETECTABILITY,
        form=forms[1],
        domain=domain,
        **kw2,
    )
    return [c1, c2]
