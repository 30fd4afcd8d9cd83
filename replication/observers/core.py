"""The one design algorithm and its driver, for every chapter's :class:`~.spec.Spec`.

Given the spec's Σ, Ψ, Λ, Φ (:class:`~.spec.Skeleton`) for the partitioned functional
Q L = [L1; L2] (step 1), the Design Algorithms of §2.2.3, §3.3, §4.3, §5.3 and §6.3 are

* step 2 — the unknowns X = [X1; X2] (rows r̃ and p − r̃) solve X Σ = Ψ iff
  rank [Σ; Ψ2] = rank Σ (X1 Σ = Ψ1 always has a solution because L1 = G C);
* step 3 — with the general solution X_i = Ψ_i Σ⁺ + Z_i (I − ΣΣ⁺),
  N_ij = F_ij − Z_i G_j with F_ij = Λ_ij − Ψ_i Σ⁺ Φ_j and G_j = (I − ΣΣ⁺) Φ_j, so a
  Hurwitz N22 exists iff (F22, G2) is detectable;
* step 4 — Z2 from the spec's stabilisation strategy (pole placement or an LMI);
* steps 5–6 — N21, then N11, N12 from Z1 (zero unless given);
* steps 7–10 — the observer matrices from X and N (the spec's :meth:`assemble`), the
  sliding gain Γ = [Γ1; 0], everything mapped back from Q z to z;

and finally the design checks itself (:func:`verify`): every Theorem 1 residual small
relative to its terms, N22 Hurwitz with margin, achieved poles where they were
requested.  A design that fails its own check is refused (:class:`NumericallyUnreliable`),
never returned.

Each existence condition is evaluated once, in its cheapest form, read off one SVD of
Σ (:class:`replication.linalg.SVDFactor`); the printed forms and their equivalences are
evaluated by :func:`conditions` (and compared in the claims and tests), not by every
design.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..conditions import Condition, Form, Role, detectable, discrete, solvability
from ..errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist
from ..formatting import fmt_modes, fmt_num
from ..lazy import lazy_import
from ..tolerances import (
    EPS,
    EXACT_ESCALATION_ENTRIES,
    NEAR_AXIS_RTOL,
    POLE_RTOL,
    RANK_RTOL,
    RELIABLE_MARGIN,
    TINY,
    USER_RTOL_RANGE,
    VERIFY_FORWARD_RTOL,
    VERIFY_RTOL,
)
from .backends import ExactOps, FloatOps, block
from .partition import Partition, partition_L
from .record import ObserverDesign, Verification
from .spec import Skeleton, Spec
from .stabilisation import GivenZ2, Stabilisation, StabilisationContext

sp = lazy_import("sympy")

__all__ = [
    "design",
    "conditions",
    "exact_design",
    "check_rtol",
    "verify",
    "fg_blocks",
    "float_skeleton",
    "prepare",
    "Prepared",
    "assemble",
    "free_parameter_solution",
]


# ------------------------------------------------------------------ inputs
def check_rtol(tol) -> float | None:
    """A user's relative rank tolerance, or InvalidSystem when outside USER_RTOL_RANGE.

    Parameters
    ----------
    tol : object
        The user's value (None: the default).

    Returns
    -------
    float or None

    Raises
    ------
    InvalidSystem
    """
    if tol is None:
        return None
    lo, hi = USER_RTOL_RANGE
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.floating)) or not (lo <= float(tol) <= hi):
        raise InvalidSystem(f"tol: the relative rank tolerance must be a number in [{lo:g}, {hi:g}], got {tol!r}")
    return float(tol)


def _check_system(spec: Spec, system) -> None:
    if spec.system_class is not None and not isinstance(system, spec.system_class):
        raise InvalidSystem(f"KIND {spec.kind} needs a {spec.system_class.__name__}, got {type(system).__name__}")
    if getattr(system, "dt", None) is not None and spec.no_discrete_form:
        raise InvalidSystem(f"dt: KIND {spec.kind} has no discrete-time form: {spec.no_discrete_form}")


def sliding_gain_matrix(spec: Spec, r_tilde: int, sliding_gain=None, Gamma1=None) -> np.ndarray:
    """Γ1 (r̃ × r̃): ``Gamma1`` as given, or gamma_sign · ``sliding_gain`` · I (default gain 1).

    The gain must make the switching term stabilising in the chapter's error equation
    (ė_y = N11 e_y + N12 e_1 + B sgn e_y with B = ±Γ1): B must have a negative diagonal
    that dominates its rows, otherwise no reaching condition ((3.20), (4.20)) can hold.
    """
    if Gamma1 is not None and sliding_gain is not None:
        raise InvalidSystem("give either sliding_gain or Gamma1, not both")
    if Gamma1 is None:
        g = 1.0 if sliding_gain is None else sliding_gain
        if isinstance(g, bool) or not isinstance(g, (int, float, np.floating)) or not (np.isfinite(g) and g > 0):
            raise InvalidSystem(
                f"sliding_gain: must be a positive finite number (Gamma1 = {spec.gamma_sign:+d}·sliding_gain·I), got "
                f"{g!r}"
            )
        return spec.gamma_sign * float(g) * np.eye(r_tilde)
    G1 = linalg.as_float_matrix(Gamma1, "Gamma1") if r_tilde else np.zeros((0, 0))
    if G1.shape != (r_tilde, r_tilde):
        raise InvalidSystem(f"Gamma1: must be {r_tilde}x{r_tilde} (r~ = {r_tilde} sliding variables), got {G1.shape}")
    B = spec.error_sign * G1
    off = np.sum(np.abs(B), axis=1) - np.abs(np.diag(B)) if r_tilde else np.zeros(0)
    if r_tilde and not np.all(-np.diag(B) > off):
        raise InvalidSystem(
            "Gamma1: the switching term must be stabilising: in the error equation it enters as "
            f"{'+' if spec.error_sign > 0 else '-'}Gamma1 sgn(e_y), which needs a negative, row-dominant "
            f"diagonal (a {'negative' if spec.error_sign > 0 else 'positive'} definite-like Gamma1)"
        )
    return G1


# ------------------------------------------------------------- the blocks
def fg_blocks(sk: Skeleton, factor, r_tilde: int, ops):
    """F_ij = Λ_ij − Ψ_i Σ⁺ Φ_j and G_j = (I − ΣΣ⁺) Φ_j ((2.38)–(2.39), (3.57)–(3.62),
    (4.36), (4.44), (5.21)–(5.23), (6.44)–(6.57)).  ``factor`` is the SVD of Σ (float) or
    None (exact).

    Parameters
    ----------
    sk : Skeleton
    factor : linalg.SVDFactor or None
    r_tilde : int
    ops : FloatOps or ExactOps

    Returns
    -------
    (F, G, Σ⁺, I − ΣΣ⁺)
        F a 2 × 2 nested list of blocks, G a list of two blocks.
    """
    S = sk.Sigma
    Sp = ops.pinv(S) if factor is None else factor.pinv()
    Pr = (ops.eye(S.shape[0]) - S @ Sp) if factor is None else factor.left_projector()
    Psi, Lam, Phi = sk.Psi, sk.Lam, sk.Phi
    p = Lam.shape[0]
    rows = [(0, r_tilde), (r_tilde, p)]
    F = [[Lam[a:b, c:d] - Psi[a:b, :] @ Sp @ Phi[:, c:d] for (c, d) in rows] for (a, b) in rows]
    G = [Pr @ Phi[:, c:d] for (c, d) in rows]
    if factor is not None:
        G = [_drop_rounding(Gj, factor, Phi) for Gj in G]
    return F, G, Sp, Pr


def _drop_rounding(Gj, factor, Phi):
    """Set to zero the singular values of G_j = (I − ΣΣ⁺)Φ_j that are rounding noise.

    In floating point (I − ΣΣ⁺)Φ carries an error of about eps·cond(Σ)·‖Φ‖ even when it
    is exactly zero (as G2 in §3.4 and §6.4).  Singular values below
    ``max(RANK_RTOL, 100 · eps · cond(Σ)) · max(‖Φ‖, 1)`` are taken as rounding (the same
    relative level as the rank tolerance, widened by the conditioning of Σ); the exact
    computation for the thesis data confirms these zeros.
    """
    if Gj.size == 0:
        return Gj
    thr = max(RANK_RTOL, 100 * EPS * factor.cond()) * max(np.linalg.norm(Phi, 2), 1.0)
    U, sv, Vt = np.linalg.svd(Gj, full_matrices=False)
    return (U * np.where(sv > thr, sv, 0.0)) @ Vt


# --------------------------------------------------------- deciding conditions
def _solvability_condition(spec: Spec, sk: Skeleton, factor, rt: int, exact_sk=None) -> Condition:
    ex = None if exact_sk is None else (exact_sk.Sigma, exact_sk.Psi[rt:, :])
    return solvability(
        spec.deciding_labels[Role.SOLVABILITY],
        "rank [Sigma; Psi2] = rank Sigma (X2 Sigma = Psi2 is solvable)",
        factor,
        np.asarray(sk.Psi)[rt:],
        exact=ex,
    )


def _first_rows_solvable(sk: Skeleton, factor, rt: int) -> Condition:
    return solvability(
        "X1 Sigma = Psi1", "rows of Psi1 in the row space of Sigma (L1 = G C)", factor, np.asarray(sk.Psi)[:rt]
    )


def _detectability_condition(spec: Spec, F22, G2, rtol, exact_FG=None, domain=None) -> Condition:
    kw = {} if exact_FG is None else dict(F_exact=exact_FG[0], G_exact=exact_FG[1])
    dom = discrete(domain)
    if dom is None:
        text = f"pair (F22, G2) detectable, so that {spec.n22_label} can be made Hurwitz"
    else:
        text = f"pair (F22, G2) detectable on {dom.region_text}, so that {spec.n22_label} can be made Schur"
    return detectable(spec.deciding_labels[Role.DETECTABILITY], text, F22, G2, rtol, domain=dom, **kw)


#: what a failing deciding condition of each role means, in a refusal's one line
_FAILS_MEANING = {
    Role.SOLVABILITY: "the observer equations of Theorem 1 have no solution",
    Role.DETECTABILITY: "N22 cannot be made Hurwitz (an unobservable mode with Re >= 0)",
}
#: the same for a discrete-time system (Schur: the closed unstable region is |z| >= 1)
_FAILS_MEANING_DISCRETE = {
    **_FAILS_MEANING,
    Role.DETECTABILITY: "N22 cannot be made Schur (an unobservable mode with |z| >= 1)",
}


def _refuse(spec: Spec, system, cond: Condition, part: Partition, rtol, small: bool = True):
    """Raise ObserverDoesNotExist for a failing deciding condition (one line; the evidence is
    ``cond.detail``), saying, for small systems, whether the thesis' printed condition of the
    same role holds as printed (the printed pencils are not evaluated for large ones)."""
    how = "exactly" if cond.exact_holds is False else "reliably"
    note = ""
    if small:
        printed = [
            c
            for c in spec.printed_conditions(system, part, exact=False, rtol=rtol)
            if c.role is cond.role and c.form is Form.PRINTED
        ]
        note = "".join(f"; NB {c.label} holds as printed (see the report)" for c in printed if c.holds)
    meanings = _FAILS_MEANING_DISCRETE if getattr(system, "dt", None) is not None else _FAILS_MEANING
    meaning = meanings[cond.role].replace("N22", spec.n22_label.split(" =")[0])
    raise ObserverDoesNotExist(
        f"no observer: {cond.label} fails {how}, so {meaning} (thesis condition {spec.label(cond.role)}){note}", cond
    )


# ------------------------------------------------------------------ design
def design(
    spec: Spec,
    system,
    *,
    poles=None,
    Z1=None,
    Z2=None,
    tol=None,
    sliding_gain=None,
    Gamma1=None,
    exact: bool = False,
    **options,
) -> ObserverDesign:
    """Design the chapter's observer (the Design Algorithm of its section; module docstring).

    Parameters
    ----------
    spec : Spec
        The chapter (e.g. ``replication.observers.neutral.SPEC``).
    system : object
        A validated system of ``spec.system_class``.
    poles : sequence of complex, optional
        The wanted spectrum of N22 (all p − r̃ eigenvalues, fixed modes included).
    Z1, Z2 : array_like, optional
        The free parameters of the general solutions (Z1: r̃ × k, Z2: (p − r̃) × k, k the
        rows of Σ).  A given Z2 replaces the stabilisation strategy and is checked.
    tol : float, optional
        Relative rank tolerance in ``USER_RTOL_RANGE``.
    sliding_gain : float, optional
        Γ1 = gamma_sign · sliding_gain · I (default 1), the stabilising sign of the chapter.
    Gamma1 : (r̃, r̃) array_like, optional
        A full sliding gain instead (checked to be stabilising).
    exact : bool
        Also decide the deciding conditions in exact rational arithmetic (the system's
        decimal data); a disagreement with floating point is refused as unreliable.
    **options
        Chapter options (``spec.design_options()``), e.g. ``Au_free`` in Chapter 6.

    Returns
    -------
    ObserverDesign
        Verified: Theorem 1 residuals small relative to their terms, N22 Hurwitz with
        margin, poles as requested.

    Raises
    ------
    InvalidSystem
        Bad options (poles, Z1, Z2, gains, tol).
    ObserverDoesNotExist
        A deciding condition fails; ``exc.condition`` is that condition.
    NumericallyUnreliable
        A condition too close to call, or a design that fails its own verification.
    """
    _check_system(spec, system)
    unknown = sorted(set(options) - set(spec.design_options()))
    if unknown:
        raise InvalidSystem(f"unknown design option(s) {', '.join(unknown)} for KIND {spec.kind}")
    rtol = check_rtol(tol)
    given = dict(poles=poles, Z1=Z1, Z2=Z2, sliding_gain=sliding_gain, Gamma1=Gamma1)
    try:
        return _design_as_given(spec, system, rtol, exact, given, options)
    except (ObserverDoesNotExist, NotCertified, NumericallyUnreliable) as exc:
        return _design_normalised(spec, system, rtol, exact, given, options, exc)


def _design_normalised(spec, system, rtol, exact, given, options, exc) -> ObserverDesign:
    """The answer when the user's data gave none, or a refusal: decide on the normalised
    representative (:mod:`.normalisation`), which equivalent systems share, and design there.

    A refusal stands when the representative does not contradict it: its condition of the
    same role does not hold there either, or the refusal was proved in exact arithmetic
    (exact decisions do not depend on scaling).  Otherwise the observer is designed for the
    representative, mapped back and verified on the user's data; given Z1, Z2 or Gamma1 refer
    to the user's coordinates and cannot be carried over, so then the first answer stands.
    """
    from .normalisation import normalise

    norm = normalise(spec, system)
    cond = getattr(exc, "condition", None)
    if norm.trivial or (cond is not None and cond.exact_holds is False):
        raise exc
    if isinstance(exc, (ObserverDoesNotExist, NotCertified)):
        verdicts = {
            c.role: c.verdict
            for c in conditions(spec, norm.system, exact=exact, rtol=rtol, printed=False, normalised=False)
        }
        if verdicts.get(cond.role) is not True:
            raise exc
    if any(given[k] is not None for k in ("Z1", "Z2", "Gamma1")):
        raise exc
    try:
        dn = _design_as_given(
            spec,
            norm.system,
            rtol,
            exact,
            dict(given, poles=norm.poles_in(given["poles"]), sliding_gain=norm.gain_in(given["sliding_gain"])),
            options,
        )
    except NumericallyUnreliable:
        raise exc from None
    return verify(norm.map_back(dn, system))


def _design_as_given(spec, system, rtol, exact, given, options) -> ObserverDesign:
    """Steps 1–10 and the self-verification on ``system`` as it is (module docstring)."""
    poles, Z1, Z2, sliding_gain, Gamma1 = (given[k] for k in ("poles", "Z1", "Z2", "sliding_gain", "Gamma1"))
    check_block_scales(spec, system, rtol)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # overflow is caught by _finite below
        part, sk, factor = prepare(spec, system, rtol, **options)
        conds, F, G, Sp, Pr = _decide(spec, system, part, sk, factor, rtol, exact, options, refuse=True)
        Gam1 = sliding_gain_matrix(spec, part.r_tilde, sliding_gain, Gamma1)
        stab = _stabilise(spec, system, sk, factor, part, F, G, rtol, poles, Z2, options)
        d = _assemble(spec, system, part, sk, F, G, Sp, Pr, stab, Z1, Gam1, tuple(conds), rtol)
        _finite("the observer matrices", *d.matrices.values())
        return verify(d)


@dataclass(frozen=True)
class Prepared:
    """What every design and every condition starts from: the partition of step 1, the
    chapter's Σ, Ψ, Λ, Φ in floating point for Q L, and the one SVD of Σ.

    Attributes
    ----------
    part : Partition
    sk : Skeleton
        Float arrays (:func:`float_skeleton`).
    factor : linalg.SVDFactor
        Σ factorised once, with the chapter's scale for its rank tolerance (:meth:`Spec.sigma_scale`).
    """

    part: Partition
    sk: Skeleton
    factor: linalg.SVDFactor

    def __iter__(self):  # unpacks as (part, sk, factor)
        return iter((self.part, self.sk, self.factor))


def prepare(spec: Spec, system, rtol=None, *, part: Partition | None = None, **options) -> Prepared:
    """Step 1 (partition L = [L1; L2]), the chapter's skeleton for Q L and the SVD of Σ.

    The preparation every design (:func:`design`), every deciding condition
    (:func:`deciding_conditions`) and the chapter's own studies of its blocks share.

    Parameters
    ----------
    spec : Spec
    system : object
    rtol : float, optional
        Relative rank tolerance.
    part : Partition, optional
        Step 1 when the caller has it already (:func:`partition_L` with the same ``rtol``).
    **options
        Chapter options (``spec.design_options()``).

    Returns
    -------
    Prepared

    Raises
    ------
    NumericallyUnreliable
        Σ, Ψ, Λ or Φ has non-finite entries (overflow).
    """
    part = partition_L(system.L, system.C, rtol, spec.sliding) if part is None else part
    sk = float_skeleton(spec.skeleton(system, part.Q @ system.L, FloatOps(rtol), **options))
    _finite("Sigma, Psi, Lambda, Phi", sk.Sigma, sk.Psi, sk.Lam, sk.Phi)
    return Prepared(part, sk, linalg.svd_factor(sk.Sigma, rtol, spec.sigma_scale(system, sk)))


def assemble(
    spec: Spec, system, *, Z2, Z1=None, Gamma1=None, sliding_gain=None, tol=None, verified: bool = True, **options
) -> ObserverDesign:
    """The observer for free parameters the caller chose: steps 1, 3 and 5–10 with Z2 given
    and without the decisions of steps 2–4.

    X_i = Ψ_i Σ⁺ + Z_i (I − ΣΣ⁺) and N_ij = F_ij − Z_i G_j for the given Z1, Z2, then the
    chapter's matrices as :func:`design` assembles them.  With ``verified`` (the default) the
    result passes :func:`verify` like any design; ``verified=False`` returns it unchecked, for
    counterexamples that need an observer the design would refuse (N22 not Hurwitz, Γ1 = 0):
    the caller then measures what it claims (e.g. the Theorem 1 residuals).

    Parameters
    ----------
    spec : Spec
    system : object
    Z2 : (p − r̃, k) array_like
    Z1 : (r̃, k) array_like, optional
        Zero by default.
    Gamma1 : (r̃, r̃) array_like, optional
        The sliding gain; checked to be stabilising only when ``verified`` (any r̃ × r̃ matrix,
        0 included, otherwise).
    sliding_gain : float, optional
        Γ1 = gamma_sign · sliding_gain · I instead (as for :func:`design`).
    tol : float, optional
        Relative rank tolerance.
    verified : bool, optional
    **options
        Chapter options (``spec.design_options()``).

    Returns
    -------
    ObserverDesign
        Its ``conditions`` are empty (none was decided); unverified, its ``verification``
        says so (``ok`` is False).

    Raises
    ------
    InvalidSystem
        Bad shapes or gains.
    NumericallyUnreliable
        ``verified`` and the observer fails its self-check.
    """
    _check_system(spec, system)
    rtol = check_rtol(tol)
    part, sk, factor = prepare(spec, system, rtol, **options)
    rt = part.r_tilde
    F, G, Sp, Pr = fg_blocks(sk, factor, rt, FloatOps(rtol))
    if verified or Gamma1 is None:
        Gam1 = sliding_gain_matrix(spec, rt, sliding_gain, Gamma1)
    else:
        Gam1 = np.asarray(Gamma1, dtype=float).reshape(rt, rt)
    ctx = StabilisationContext(F[1][1], G[1], spec.n22_label, rtol, {}, discrete(system.domain))
    stab = GivenZ2(linalg.as_float_matrix(Z2, "Z2") if np.size(Z2) else np.zeros(np.shape(Z2))).stabilise(ctx)
    d = _assemble(spec, system, part, sk, F, G, Sp, Pr, stab, Z1, Gam1, (), rtol)
    _finite("the observer matrices", *d.matrices.values())
    if verified:
        return verify(d)
    unchecked = dataclasses.replace(
        d.verification,
        failures=("not verified: assembled for given free parameters (core.assemble with verified=False)",),
    )
    return dataclasses.replace(d, verification=unchecked)


def check_block_scales(spec: Spec, system, rtol=None) -> None:
    """Refuse data whose blocks in Σ differ in size beyond what a rank decision resolves.

    A rank decision keeps singular values above rtol·σ_1; a block of Σ smaller than
    RELIABLE_MARGIN times that (e.g. C under C A when A is 1e20: time measured in a unit
    1e20 too small) can vanish from the decision, which would then look reliable and be
    wrong.  Such data are reported as unreliable, with the remedy (rescale time or the
    unknown input), not decided.

    Raises
    ------
    NumericallyUnreliable
        Two nonzero blocks differ by more than 1/(rtol·RELIABLE_MARGIN).
    """
    blocks = [(name, v) for name, v in spec.sigma_blocks(system) if v > 0]
    if len(blocks) < 2:
        return
    (big, hi), (small, lo) = max(blocks, key=lambda b: b[1]), min(blocks, key=lambda b: b[1])
    limit = 1.0 / ((RANK_RTOL if rtol is None else rtol) * RELIABLE_MARGIN)
    if hi / lo > limit:
        raise NumericallyUnreliable(
            f"badly scaled data: ||{big}|| = {hi:.3g} and ||{small}|| = {lo:.3g} in Sigma differ by more than "
            f"{limit:.3g}; rescale time (A, B, D by 1/alpha) or the unknown input (D)"
        )


def _finite(what: str, *Ms) -> None:
    """Overflow anywhere (e.g. from a huge Z1) is refused, not propagated as NaN."""
    if not all(np.all(np.isfinite(np.asarray(M, dtype=float))) for M in Ms):
        raise NumericallyUnreliable(
            f"overflow: {what} have non-finite entries (the data or the given Z1/Z2 are too large for double precision)"
        )


def _decide(spec, system, part, sk, factor, rtol, exact, options, refuse: bool):
    """Steps 2–3: the deciding conditions (solvability, then detectability of (F22, G2)).

    A fragile floating-point decision is settled in exact arithmetic when the data are
    small enough (``EXACT_ESCALATION_ENTRIES``); with ``refuse`` a failing condition
    raises at once (the design), otherwise both are evaluated (``conditions``).
    """
    rt = part.r_tilde
    if refuse and not part.rank_CL.reliable:
        raise NumericallyUnreliable(
            f"r~ (the rows of L in the row space of C) is not decided reliably: rank [C; L] "
            f"has margin {fmt_num(part.rank_CL.margin, 3)}",
            checks={"rank [C; L]": part.rank_CL.describe()},
        )
    lazy = _ExactOnDemand(spec, system, part, options)
    c1 = _solvability_condition(spec, sk, factor, rt, lazy.skeleton() if exact else None)
    doubles = None if exact else _ExactOnDemand(spec, system.as_doubles(), part, options)
    if not c1.reliable and c1.exact_holds is None and lazy.affordable(sk):
        c1 = _solvability_condition(spec, sk, factor, rt, lazy.skeleton())
        c1 = _also_for_the_doubles(c1, lambda: _solvability_condition(spec, sk, factor, rt, doubles.skeleton()))
    small = lazy.affordable(sk)
    if refuse:
        _require(spec, system, c1, part, rtol, small)
        first = _first_rows_solvable(sk, factor, rt)
        if not first.holds:
            raise NumericallyUnreliable(
                "L1 = G C does not hold to working accuracy (the first r~ rows of Q L are not in the row space of C)",
                first,
            )
    F, G, Sp, Pr = fg_blocks(sk, factor, rt, FloatOps(rtol))
    exact_fg = lazy.FG() if exact and c1.exact_holds else None
    c2 = _detectability_condition(spec, F[1][1], G[1], rtol, exact_fg, system.domain)
    if not c2.reliable and c2.exact_holds is None and c1.verdict is not False and lazy.affordable(sk):
        c2 = _detectability_condition(spec, F[1][1], G[1], rtol, lazy.FG(), system.domain)
        c2 = _also_for_the_doubles(
            c2, lambda: _detectability_condition(spec, F[1][1], G[1], rtol, doubles.FG(), system.domain)
        )
    if refuse:
        _require(spec, system, c2, part, rtol, small)
    return [c1, c2], F, G, Sp, Pr


def _also_for_the_doubles(cond: Condition, on_doubles) -> Condition:
    """An escalated exact failure (no ``--exact``) decided the shortest decimals of the doubles,
    which need not be the numbers typed (5 * 2**-31 is read back as 2.3283064365386963e-09):
    it proves nothing when the doubles' own binary values satisfy the condition, so then
    the decision is left open (too close to call; ``--exact`` decides the numbers as typed)."""
    if cond.exact_holds is not False:
        return cond
    alt = on_doubles()
    if alt.exact_holds is not True:
        return cond
    return dataclasses.replace(
        cond,
        exact_holds=None,
        reliable=False,
        detail=cond.detail + "; but holds exactly for the binary values of the doubles "
        "(the decimal reading and the doubles disagree)",
    )


class _ExactOnDemand:
    """The exact skeleton and exact (F22, G2), computed at most once and only when asked."""

    def __init__(self, spec, system, part, options):
        self.args = (spec, system, part, options)
        self._sk, self._fg = False, False

    def affordable(self, sk) -> bool:
        return sk.Sigma.size + sk.Psi.size <= EXACT_ESCALATION_ENTRIES

    def skeleton(self):
        if self._sk is False:
            self._sk = _exact_skeleton(*self.args)
        return self._sk

    def FG(self):
        if self._fg is False:
            self._fg = _exact_FG(self.skeleton(), self.args[2].r_tilde)
        return self._fg


def float_skeleton(sk: Skeleton) -> Skeleton:
    """The skeleton's Σ, Ψ, Λ, Φ as float arrays (extras unchanged).

    Parameters
    ----------
    sk : Skeleton

    Returns
    -------
    Skeleton
    """
    return Skeleton(*(np.asarray(M, dtype=float) for M in (sk.Sigma, sk.Psi, sk.Lam, sk.Phi)), sk.extras)


def _require(spec, system, cond: Condition, part, rtol, small: bool = True) -> None:
    """Continue if ``cond`` holds; otherwise refuse with what it shows (``Condition.verdict``).

    An exact decision, when there is one (``--exact``, or a fragile floating-point decision
    settled over the rationals), decides: it is a proof for the data as typed.  Otherwise a
    failing condition is a proof of non-existence when its decision is reliable, and a
    fragile failure is refused as unreliable.  A condition that holds (exactly, or in
    floating point even with a fragile margin) lets the design go on: the design's own
    verification then decides whether the floating-point observer can be trusted.
    """
    if cond.verdict is True or (cond.exact_holds is None and cond.holds):
        return
    if not cond.reliable and cond.exact_holds is None:
        raise NumericallyUnreliable(
            f"cannot decide {cond.label} reliably in floating point (margin "
            f"{fmt_num(cond.margin, 3)}): try --exact (exact arithmetic) or rescale the data",
            cond,
        )
    _refuse(spec, system, cond, part, rtol, small)


def _stabilise(spec, system, sk, factor, part, F, G, rtol, poles, Z2, options) -> Stabilisation:
    """Step 4: Z2 by the spec's strategy, or the user's Z2."""
    if Z2 is not None and poles is not None:
        raise InvalidSystem("give either poles or Z2, not both (a given Z2 fixes N22 = F22 - Z2 G2)")
    extras = spec.stabilisation_extras(system, sk, factor, part, **options)
    ctx = StabilisationContext(F[1][1], G[1], spec.n22_label, rtol, extras, discrete(system.domain))
    if Z2 is not None:
        return GivenZ2(linalg.as_float_matrix(Z2, "Z2") if np.size(Z2) else np.zeros(np.shape(Z2))).stabilise(ctx)
    return spec.strategy(system, poles=poles, **options).stabilise(ctx)


def _assemble(spec, system, part, sk, F, G, Sp, Pr, stab, Z1, Gam1, conds, rtol) -> ObserverDesign:
    """Steps 5–10: Z1, X1, X2, N, the chapter's matrices, Γ, mapped back from Q z to z."""
    rt, k = part.r_tilde, sk.Sigma.shape[0]
    Z1 = np.zeros((rt, k)) if Z1 is None or (rt == 0 and np.size(Z1) == 0) else linalg.as_float_matrix(Z1, "Z1")
    if Z1.shape != (rt, k):
        raise InvalidSystem(
            f"Z1: must be {rt}x{k} (r~ rows, one column per row of Sigma), got {Z1.shape[0]}x{Z1.shape[1]}"
        )
    X, N = free_parameter_solution(FloatOps(rtol), sk, F, G, Sp, Pr, Z1, stab.Z2, rt, stab.N22)
    named = _split_columns(spec, system, X)
    m = spec.assemble(system, N, named, FloatOps(rtol), sk, part.Q @ system.L)
    Q = part.Q
    back = {name: Q.T @ M for name, M in {**named, **m}.items()}
    back["N"] = Q.T @ N @ Q
    back["Gamma"] = Q.T @ np.vstack([Gam1, np.zeros((N.shape[0] - rt, rt))])
    back["K_surface"] = np.hstack([np.eye(rt), np.zeros((rt, N.shape[0] - rt))]) @ Q
    if spec.surface_name:
        back[spec.surface_name] = back["K_surface"]
    blocks = dict(F11=F[0][0], F12=F[0][1], F21=F[1][0], F22=F[1][1], G1=G[0], G2=G[1], Z1=Z1, Z2=stab.Z2)
    extras = {k_: np.asarray(sk.extras[k_]) for k_ in spec.exposed_extras}
    verification = Verification({}, VERIFY_RTOL, None, 0.0, (), POLE_RTOL)
    return ObserverDesign(spec.kind, system, rt, Q, part.G, back, blocks, stab, conds, verification, spec, extras)


def free_parameter_solution(ops, sk: Skeleton, F, G, Sp, Pr, Z1, Z2, r_tilde: int, N22=None):
    """Steps 5–6 in either arithmetic: X_i = Ψ_i Σ⁺ + Z_i (I − ΣΣ⁺) (the general solution of
    X Σ = Ψ) and N_ij = F_ij − Z_i G_j (step 3 of the module docstring; (5.40), (5.41) in Chapter 5).
    (``linalg.general_solution`` is the same X for one float X Σ = Ψ with its own SVD; here Σ⁺ and
    I − ΣΣ⁺ come from :func:`fg_blocks`, in either arithmetic.)

    Parameters
    ----------
    ops : FloatOps or ExactOps
    sk : Skeleton
    F, G, Sp, Pr
        From :func:`fg_blocks`.
    Z1, Z2 : matrix
        The free parameters (r̃ × k and (p − r̃) × k).
    r_tilde : int
    N22 : matrix, optional
        F22 − Z2 G2 as the stabilisation formed it (default: formed here).

    Returns
    -------
    (X, N)
    """
    rt, Psi = r_tilde, sk.Psi
    X = ops.vstack(Psi[:rt, :] @ Sp + Z1 @ Pr, Psi[rt:, :] @ Sp + Z2 @ Pr)
    N22 = F[1][1] - Z2 @ G[1] if N22 is None else N22
    N = block(ops, [[F[0][0] - Z1 @ G[0], F[0][1] - Z1 @ G[1]], [F[1][0] - Z2 @ G[0], N22]])
    return X, N


def _split_columns(spec, system, X) -> dict:
    out, c = {}, 0
    for name, w in spec.unknowns(system):
        out[name] = X[:, c : c + w]
        c += w
    if c != X.shape[1]:
        raise AssertionError(f"{spec.kind}: unknown blocks cover {c} of {X.shape[1]} columns of X")
    return out


# ------------------------------------------------------------ verification
def verify(d: ObserverDesign) -> ObserverDesign:
    """Measure the design against Theorem 1 and the request; refuse it if it fails.

    * every Theorem 1 residual relative to its terms ≤ ``VERIFY_RTOL``, and relative to the
      size of the equation's data ≤ ``VERIFY_FORWARD_RTOL`` (huge gains cannot hide it);
    * max Re eig(N22) < −``NEAR_AXIS_RTOL``·max(1, ‖N22‖) (Hurwitz with margin), or for a
      discrete-time system 1 − max |eig(N22)| > ``NEAR_UNIT_CIRCLE_RTOL``·max(1, ‖N22‖)
      (Schur with margin, :meth:`replication.domain.Domain.stability`);
    * every requested pole matched by an achieved one to ``POLE_RTOL`` relative.

    Returns
    -------
    ObserverDesign
        ``d`` with its :class:`Verification` filled in.

    Raises
    ------
    NumericallyUnreliable
        Naming every check that failed and by how much.

    Parameters
    ----------
    d : ObserverDesign
    """
    # each gate once ("not v <= tol" so that NaN fails), then its message and its tag
    rel = d.relative_residuals()
    bad_rel = {k: v for k, v in rel.items() if not v <= VERIFY_RTOL}
    failures = [f"{k}: relative residual {v:.2g} > {VERIFY_RTOL:g}" for k, v in bad_rel.items()]
    tags = [f"{k} relative residual" for k in bad_rel]
    bad_fwd = {k: v for k, v in d.forward_residuals().items() if not v <= VERIFY_FORWARD_RTOL}
    failures += [
        f"{k}: residual {v:.2g} of the size of the equation's data (> {VERIFY_FORWARD_RTOL:g}: gains amplify rounding)"
        for k, v in bad_fwd.items()
    ]
    tags += [f"{k} residual against the data" for k in bad_fwd]
    N22 = d.N_blocks[d.r_tilde :, d.r_tilde :]
    eig = np.linalg.eigvals(N22) if N22.size else np.zeros(0)
    max_re = float(np.max(eig.real)) if eig.size else None
    thr = -NEAR_AXIS_RTOL * max(1.0, float(np.linalg.norm(N22, 2)) if N22.size else 1.0)
    dom = discrete(getattr(d.system, "domain", None))
    schur = None if dom is None else dom.stability(N22)
    if dom is None and max_re is not None and not max_re < thr:
        failures.append(f"N22 is not Hurwitz with margin: eigenvalues {fmt_modes(eig)} (need max Re < {thr:.2g})")
        tags.append("N22 is not Hurwitz with margin")
    if schur is not None and not schur.stable:
        failures.append(
            f"N22 is not Schur with margin: eigenvalues {fmt_modes(eig)} (need max |z| < {1 - schur.threshold:.6g})"
        )
        tags.append("N22 is not Schur with margin")
    errs = _pole_errors(d.stabilisation.requested, eig)
    bad = [e for e in errs if not e <= POLE_RTOL]
    if bad:
        failures.append(
            f"achieved N22 eigenvalues {fmt_modes(eig)} differ from the requested "
            f"{fmt_modes(d.stabilisation.requested)} by up to {max(bad):.2g} (relative) > {POLE_RTOL:g}"
        )
        tags.append("the achieved N22 eigenvalues differ from the requested ones")
    v = Verification(rel, VERIFY_RTOL, max_re, thr, tuple(errs), POLE_RTOL, tuple(failures), schur)
    out = dataclasses.replace(d, verification=v)
    if failures:
        first = failures[0] if len(failures[0]) <= 100 else tags[0]  # (a spectrum can be long: the JSON has it)
        also = f"; also: {', '.join(tags[1:])}" if len(tags) > 1 else ""
        raise NumericallyUnreliable(
            f"the observer failed its self-check: {first}{also}",
            checks={**rel, "max Re eig N22": max_re, "failures": list(failures)},
        )
    return out


def _pole_errors(requested, achieved) -> list[float]:
    """Relative error of each requested pole (multiple poles as clusters, :func:`linalg.spectrum_errors`)."""
    return linalg.spectrum_errors(requested, achieved, POLE_RTOL, TINY)


# -------------------------------------------------------------- conditions
def conditions(
    spec: Spec, system, *, exact: bool = False, rtol=None, printed: bool = True, normalised: bool = True
) -> list[Condition]:
    """Every existence condition of the chapter: the printed forms (Theorems 2 and 3 and
    their equivalents from the proofs, corrected forms where the printed ones are wrong)
    and the deciding forms the design evaluates, each with its role and form.

    Parameters
    ----------
    spec : Spec
    system : object
    exact : bool
        Also decide each condition in exact rational arithmetic.
    rtol : float, optional
        Relative rank tolerance.
    printed : bool, optional
        Also evaluate the printed, equivalent and corrected forms (False: only the deciding
        forms and the strategy's conditions, which is what the design needs; the printed
        pencils cost far more at large n).
    normalised : bool, optional
        When a deciding condition fails or is undecided on the data as given, decide it on
        the normalised representative too (:mod:`.normalisation`) and report that decision
        when it differs (an exact decision always stands); badly scaled data are decided
        there altogether.

    Returns
    -------
    list of Condition
    """
    _check_system(spec, system)
    rtol = check_rtol(rtol)
    base = system
    try:
        check_block_scales(spec, system, rtol)
    except NumericallyUnreliable:
        base = _normalised(spec, system) if normalised else None
        if base is None:
            raise
        check_block_scales(spec, base, rtol)
    part = partition_L(base.L, base.C, rtol, spec.sliding)
    out = list(spec.printed_conditions(base, part, exact=exact, rtol=rtol)) if printed else []
    deciding = deciding_conditions(spec, base, part, exact=exact, rtol=rtol)
    strategy = [c for c in spec.strategy_conditions(base, rtol=rtol) if printed or c.decides]
    deciding += [c for c in strategy if c.decides]
    out += [c for c in strategy if not c.decides]  # (5.20) as printed
    if normalised and base is system and any(c.verdict is not True for c in deciding):
        # a failure or an undecided condition may be an artefact of the data's units: the
        # normalised representative (which equivalent systems share) decides when it disagrees
        other = _normalised(spec, system)
        if other is not None and not any(c.exact_holds is False for c in deciding):
            alt = conditions(spec, other, exact=exact, rtol=rtol, printed=False, normalised=False)
            if [c.verdict for c in alt] != [c.verdict for c in deciding]:
                base, deciding = other, alt
    if base is not system:
        deciding = [_on_normalised(c) for c in deciding]
    return out + deciding


def _normalised(spec, system):
    """The normalised representative of ``system``, or None when it is the system itself."""
    from .normalisation import normalise

    norm = normalise(spec, system)
    return None if norm.trivial else norm.system


def _on_normalised(c: Condition) -> Condition:
    return dataclasses.replace(
        c,
        detail="decided on the normalised data (exact powers of two: units of time, outputs "
        "and functionals): " + c.detail,
    )


def deciding_conditions(spec: Spec, system, part: Partition, *, exact: bool = False, rtol=None) -> list[Condition]:
    """The deciding forms exactly as :func:`design` evaluates them (the same code)."""
    _, sk, factor = prepare(spec, system, rtol, part=part)
    conds, *_ = _decide(spec, system, part, sk, factor, rtol, exact, {}, refuse=False)
    return conds


# -------------------------------------------------------- exact arithmetic
def exact_functional(system, part: Partition):
    """The partitioned functional [L1; L2] in exact arithmetic, or None.

    When L already has the thesis' form it is the exact L.  Otherwise the rows of L that
    lie in the row space of C are found exactly (null space of [Lᵀ, −Cᵀ] over Q) and
    completed by rows of the identity to an invertible rational T; T L has the form
    (3.9)/(4.9)/(6.9) and the same conditions (they depend on L2 only through the row
    space of [C; L2]).
    """
    Lx, Cx = system.exact["L"], system.exact["C"]
    if not part.transformed:
        return Lx
    p = Lx.rows
    K = sp.Matrix.hstack(Lx.T, -Cx.T)
    coeff = [v[:p, 0].T for v in K.nullspace()]
    if len(coeff) != part.r_tilde:
        return None
    rows = list(coeff)
    for i in range(p):
        cand = rows + [sp.eye(p)[i, :]]
        if sp.Matrix.vstack(*cand).rank() == len(cand):
            rows = cand
    T = sp.Matrix.vstack(*rows)
    return T * Lx if T.rows == p else None


def _exact_skeleton(spec: Spec, system, part: Partition, options) -> Skeleton | None:
    Lx = exact_functional(system, part)
    return None if Lx is None else spec.skeleton(system, Lx, ExactOps, **options)


def _exact_FG(exact_sk, rt):
    if exact_sk is None:
        return None
    F, G, _, _ = fg_blocks(exact_sk, None, rt, ExactOps)
    return F[1][1], G[1]


def exact_design(spec: Spec, system, Z1=None, Z2=None, **options) -> dict:
    """The algorithm over the rationals, for rational data such as the thesis examples.

    Z1 and Z2 default to zero (the thesis' choices in §3.4, §4.4.4, §6.4); a nonzero G2
    with no Z2 given is refused, since exact pole placement is not attempted.

    Returns
    -------
    dict
        The exact F11 … G2, Z1, Z2, N, the blocks of X and the chapter's matrices, and G.

    Parameters
    ----------
    spec : Spec
    system : object
    Z1, Z2 : matrix, optional
    **options
        Chapter options (as for :func:`design`).

    Raises
    ------
    InvalidSystem
        L not in the thesis' form (exact design needs it).
    ValueError
        G2 ≠ 0 and no Z2 given.
    """
    part = partition_L(system.L, system.C, None, spec.sliding)
    if part.transformed:
        raise InvalidSystem("exact design needs L with its first r~ rows in the row space of C (the thesis' form)")
    ops, rt = ExactOps, part.r_tilde
    sk = spec.skeleton(system, system.exact["L"], ops, **options)
    F, G, Sp, Pr = fg_blocks(sk, None, rt, ops)
    k, p = sk.Sigma.shape[0], sk.Lam.shape[0]
    if Z2 is None:
        if any(x != 0 for x in G[1]):
            raise ValueError("exact design: G2 is not zero, so Z2 must be given")
        Z2 = ops.zeros(p - rt, k)
    Z1 = ops.zeros(rt, k) if Z1 is None else ops.asmatrix(Z1)
    Z2 = ops.asmatrix(Z2)
    X, N = free_parameter_solution(ops, sk, F, G, Sp, Pr, Z1, Z2, rt)
    named = _split_columns(spec, system, X)
    m = spec.assemble(system, N, named, ops, sk, system.exact["L"])
    Cx = system.exact["C"]
    Gx = system.exact["L"][:rt, :] @ Cx.pinv() if rt else sp.zeros(0, Cx.rows)
    out = dict(F11=F[0][0], F12=F[0][1], F21=F[1][0], F22=F[1][1], G1=G[0], G2=G[1], Z1=Z1, Z2=Z2, N=N, G=Gx)
    out.update(named)
    out.update(m)
    out.update({k_: sk.extras[k_] for k_ in spec.exposed_extras})
    return out
