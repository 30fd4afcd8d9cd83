"""Discrete-time designs from Python: the design core on a system read in a discrete domain.

The design core is domain-aware (issue 21): a system with a sample time ``dt`` (python-control's
dt > 0; :meth:`replication.systems._SystemMixin.in_discrete_time`, or the result of
``replication.domain.sample_system``) is designed by :func:`replication.observers.core.design`
with the same algebra, detectability of (F22, G2) decided on |z| ≥ 1, Z2 placing N22 inside
the unit disk (or the Stein-form LMI of Chapter 5, :mod:`.lipschitz_discrete`) and the
verification requiring N22 Schur.  :func:`design` is the phase-1 entry point kept for its
callers: it reads the system in the given domain, calls the core and returns the design with
the domain's verdict on N22.

Supported kinds: every spec without ``no_discrete_form`` (``darouach``, ``unknown-input``,
``lipschitz`` and ``descriptor``; ``neutral`` is refused, ARCHITECTURE.md says why).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..domain import Domain
from ..errors import InvalidSystem
from ..formatting import fmt_num
from . import core

__all__ = ["DiscreteDesign", "design", "SUPPORTED"]

#: the KINDs whose algebra carries over to discrete time unchanged
SUPPORTED = ("darouach", "unknown-input", "lipschitz", "descriptor")


@dataclass(frozen=True)
class DiscreteDesign:
    """A discrete-time design and the domain's verdict on N22.

    Attributes
    ----------
    design : ObserverDesign
        Verified by the core (Theorem 1 residuals, N22 Schur: ``design.verification.schur``).
    domain : Domain
    n22 : replication.domain.StabilityDecision
        N22 Schur with margin (1 − spectral radius).
    """

    design: object
    domain: Domain
    n22: object


def design(
    spec, system, domain: Domain, *, poles=None, Z1=None, tol=None, sliding_gain=None, Gamma1=None
) -> DiscreteDesign:
    """The Design Algorithm of the chapter (§2.2.3, §4.3, §5.3, §6.3) for a discrete-time system.

    Parameters
    ----------
    spec : Spec
        ``replication.observers.SPECS[kind]`` for a kind in :data:`SUPPORTED`.
    system : object
        The discrete-time system's matrices (x[k+1] = …, e.g. from ``domain.sample_system``);
        a system without ``dt`` is read with ``domain.dt``, one with ``dt`` must agree with it.
    domain : Domain
        Discrete (``dt`` > 0).
    poles, Z1, tol, sliding_gain, Gamma1 : optional
        As for :func:`replication.observers.core.design` (poles inside the unit disk; the
        discrete switching law is :mod:`replication.simulate.discrete_sliding`).

    Returns
    -------
    DiscreteDesign

    Raises
    ------
    InvalidSystem
        A continuous domain, a sample time that differs from the system's, a kind without a
        discrete form, or bad options.
    ObserverDoesNotExist
        Solvability fails or (F22, G2) is not detectable on |z| ≥ 1.
    NotCertified
        Chapter 5: the Stein-form LMI (sufficient only) has no solution with margin.
    NumericallyUnreliable
        A decision too close to call or a design that fails its own check.
    """
    if not domain.is_discrete:
        raise InvalidSystem("discrete design: the domain is continuous (use replication.observers.core.design)")
    if spec.no_discrete_form:
        raise InvalidSystem(f"discrete design: KIND {spec.kind} has no discrete form: {spec.no_discrete_form}")
    if system.dt is None:
        system = system.in_discrete_time(domain.dt)
    elif system.dt != domain.dt:
        raise InvalidSystem(
            f"discrete design: the system's sample time dt = {fmt_num(system.dt)} differs from the "
            f"domain's {fmt_num(domain.dt)}"
        )
    d = core.design(spec, system, poles=poles, Z1=Z1, tol=tol, sliding_gain=sliding_gain, Gamma1=Gamma1)
    return DiscreteDesign(d, domain, d.verification.schur)
