"""Phase 1 of discrete-time designs: the chapters' algorithm with the domain's stability region.

For a discrete-time system (x[k+1] = A x[k] + …) the algebra of Theorems 1 and 2 is the
continuous one (:mod:`replication.domain` explains why for each kind); what changes is step 3
(detectability of (F22, G2) on |z| ≥ 1), step 4 (Z2 placing N22 inside the unit disk, or
the Stein-form LMI of Chapter 5) and the verification (N22 Schur).  Until the design core
takes a domain (issue 21, phase 2), :func:`design` runs the core's own steps — the partition,
the spec's Σ, Ψ, Λ, Φ, the SVD of Σ, ``core.fg_blocks``, the solvability condition and the
core's assembly of the observer matrices — and swaps in the domain's decisions exactly at
the calls a domain-aware core would route through the domain:

* the detectability condition (``conditions.detectable(..., domain=...)``);
* the stabilisation of N22 (``Domain.place``, or ``lipschitz_discrete.SteinLMI``);
* the stability check of the verification (``Domain.stability``).

Supported kinds: ``darouach``, ``unknown-input``, ``descriptor`` and ``lipschitz``
(``neutral`` is refused: see :mod:`replication.domain`).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..conditions import Role, detectable, solvability
from ..domain import Domain
from ..errors import InvalidSystem, NumericallyUnreliable, ObserverDoesNotExist
from ..formatting import fmt_modes
from ..tolerances import POLE_RTOL, VERIFY_FORWARD_RTOL, VERIFY_RTOL
from . import core
from .backends import FloatOps
from .lipschitz_discrete import SteinLMI
from .partition import partition_L
from .record import ObserverDesign, Verification
from .stabilisation import Stabilisation, StabilisationContext

__all__ = ["DiscreteDesign", "design", "SUPPORTED"]

#: the KINDs whose algebra carries over to discrete time unchanged
SUPPORTED = ("darouach", "unknown-input", "lipschitz", "descriptor")


@dataclass(frozen=True)
class DiscreteDesign:
    """A discrete-time design: the observer (matrices, blocks, conditions, residual check)
    and the domain's verdict on N22.

    Attributes
    ----------
    design : ObserverDesign
        Its ``verification`` holds the Theorem 1 residuals (``max_real_n22`` is None: the
        stability check of a discrete design is ``n22``).
    domain : Domain
    n22 : replication.domain.StabilityDecision
        N22 Schur with margin (1 − spectral radius).
    """

    design: ObserverDesign
    domain: Domain
    n22: object


def design(spec, system, domain: Domain, *, poles=None, Z1=None, tol=None, sliding_gain=None,
           Gamma1=None) -> DiscreteDesign:
    """The Design Algorithm of the chapter (§2.2.3, §4.3, §5.3, §6.3) for a discrete-time system.

    Parameters
    ----------
    spec : Spec
        ``replication.observers.SPECS[kind]`` for a kind in :data:`SUPPORTED`.
    system : object
        The discrete-time system (its matrices are those of x[k+1] = …, e.g. from
        ``domain.sample_system``).
    domain : Domain
        Discrete (``dt`` > 0).
    poles : sequence of complex, optional
        The spectrum of N22 (inside the unit disk); default: fixed modes kept, the movable
        ones at ``domain.default_poles``.  Not accepted for ``lipschitz`` (the LMI chooses Z2).
    Z1 : array_like, optional
    tol : float, optional
    sliding_gain, Gamma1 : optional
        As for the continuous design (the gain of the continuous switching term; the
        discrete switching law is :mod:`replication.simulate.discrete_sliding`).

    Returns
    -------
    DiscreteDesign

    Raises
    ------
    InvalidSystem
        A continuous domain, an unsupported kind, or bad options.
    ObserverDoesNotExist
        Solvability fails, (F22, G2) is not detectable on |z| ≥ 1, or the Stein LMI is infeasible.
    NumericallyUnreliable
        A decision too close to call or a design that fails its own check.
    """
    if not domain.is_discrete:
        raise InvalidSystem("discrete design: the domain is continuous (use replication.observers.core.design)")
    if spec.kind not in SUPPORTED:
        raise InvalidSystem(f"discrete design: KIND {spec.kind} has no discrete form in phase 1 (supported: "
                            f"{', '.join(SUPPORTED)})")
    rtol = core.check_rtol(tol)
    part = partition_L(system.L, system.C, rtol, spec.sliding)
    sk = core.float_skeleton(spec.skeleton(system, part.Q @ system.L, FloatOps(rtol)))
    factor = linalg.svd_factor(sk.Sigma, rtol, spec.sigma_scale(system, sk))
    rt = part.r_tilde
    c1 = solvability(spec.deciding_labels[Role.SOLVABILITY], "rank [Sigma; Psi2] = rank Sigma", factor, sk.Psi[rt:])
    _require(c1, spec)
    F, G, Sp, Pr = core.fg_blocks(sk, factor, rt, FloatOps(rtol))
    c2 = detectable(spec.deciding_labels[Role.DETECTABILITY], f"pair (F22, G2) detectable on {domain.region_text}, so "
                    f"that N22 can be made Schur", F[1][1], G[1], rtol, domain=domain)
    _require(c2, spec)
    stab = _stabilise(spec, system, sk, factor, part, F, G, rtol, domain, poles)
    Gam1 = core.sliding_gain_matrix(spec, rt, sliding_gain, Gamma1)
    d = core._assemble(spec, system, part, sk, F, G, Sp, Pr, stab, Z1, Gam1, (c1, c2), rtol)
    return _verify(d, domain)


def _require(cond, spec) -> None:
    if cond.holds:
        return
    if not cond.reliable:
        raise NumericallyUnreliable(f"cannot decide {cond.label} reliably: {cond.detail}", cond)
    raise ObserverDoesNotExist(f"no discrete-time {spec.title or 'observer'}: {cond.role.value} fails — "
                               f"{cond.label}: {cond.detail}", cond)


def _stabilise(spec, system, sk, factor, part, F, G, rtol, domain, poles) -> Stabilisation:
    """Step 4 on the domain: pole placement inside the unit disk, or the Stein LMI (Ch. 5)."""
    if spec.kind == "lipschitz":
        if poles is not None:
            raise InvalidSystem("poles: the Lipschitz design chooses Z2 by the (Stein-form) LMI, not by placement")
        extras = spec.stabilisation_extras(system, sk, factor, part)
        return SteinLMI(system.gamma).stabilise(StabilisationContext(F[1][1], G[1], spec.n22_label, rtol, extras))
    pl = domain.place(F[1][1], G[1], None if poles is None else list(poles), spec.n22_label, rtol)
    return Stabilisation(pl.method, pl.Z, F[1][1] - pl.Z @ G[1], pl.requested, pl.achieved, pl.fixed_modes)


def _verify(d: ObserverDesign, domain: Domain) -> DiscreteDesign:
    """Theorem 1's residuals (the same equations in discrete time), N22 Schur, poles as requested."""
    rel, fwd = d.relative_residuals(), d.forward_residuals()
    failures = [f"{k}: relative residual {v:.2g} > {VERIFY_RTOL:g}" for k, v in rel.items() if not v <= VERIFY_RTOL]
    failures += [f"{k}: residual {v:.2g} of the size of the data" for k, v in fwd.items() if not v <= VERIFY_FORWARD_RTOL]
    N22 = d.N_blocks[d.r_tilde:, d.r_tilde:]
    st = domain.stability(N22)
    if not st.stable:
        failures.append(f"N22 is not Schur with margin: eigenvalues {fmt_modes(st.eigenvalues)}")
    errs = linalg.spectrum_errors(d.stabilisation.requested, np.linalg.eigvals(N22) if N22.size else [], POLE_RTOL)
    if any(not e <= POLE_RTOL for e in errs):
        failures.append(f"achieved N22 eigenvalues {fmt_modes(st.eigenvalues)} miss the request "
                        f"{fmt_modes(d.stabilisation.requested)}")
    v = Verification(rel, VERIFY_RTOL, None, 0.0, tuple(errs), POLE_RTOL, tuple(failures))
    if failures:
        raise NumericallyUnreliable("the discrete-time observer failed its own verification: " + "; ".join(failures))
    return DiscreteDesign(dataclasses.replace(d, verification=v), domain, st)
