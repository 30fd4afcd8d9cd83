"""Step 4 of every Design Algorithm: choose Z2 so that N22 = F22 − Z2 G2 is Hurwitz
(Schur, inside the unit disk, for a discrete-time system: the context's ``domain``).

A *stabilisation strategy* is an object with ``stabilise(ctx) -> Stabilisation``; the
core calls it with the chapter's F22, G2 (and whatever else the strategy needs, in
``ctx``).  Three strategies exist:

* :class:`PolePlacement` — output injection by ``scipy.signal.place_poles`` on the dual
  pair (Chapters 2, 3, 4 and 6: "any pole placement method");
* :class:`GivenZ2` — a Z2 the user supplies, checked, never trusted;
* the Lyapunov LMI of Chapter 5, in :mod:`replication.observers.lipschitz`.

All return the same record, :class:`Stabilisation`, which keeps what was asked for and
what was achieved (as ``scipy.signal.place_poles``' result does).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import linalg
from ..errors import InvalidSystem

__all__ = [
    "Stabilisation",
    "StabilisationContext",
    "PolePlacement",
    "GivenZ2",
    "DEFAULT_POLES_RULE",
    "DEFAULT_POLES_RULE_DISCRETE",
]

#: The spectrum of N22 placed when no ``poles`` are given (``linalg.place_output_injection``).
DEFAULT_POLES_RULE = (
    "the fixed modes of N22 (eigenvalues no Z2 can move) are kept and the movable ones placed at -1, -2, ..., -k"
)
#: the same for a discrete-time system (``replication.domain.Domain.default_poles``)
DEFAULT_POLES_RULE_DISCRETE = (
    "the fixed modes of N22 are kept and the movable ones placed at exp(-dt), exp(-2 dt), "
    "..., exp(-k dt) (the ZOH images of -1, -2, ..., -k)"
)


@dataclass(frozen=True)
class StabilisationContext:
    """What a strategy may use: the pair (F22, G2), the skeleton, rank tolerance, names.

    Attributes
    ----------
    F22, G2 : ndarray
        N22 = F22 − Z2 G2 ((3.61b), (4.43b), (5.41), (6.56b)).
    what : str
        How messages name N22 (e.g. "N22 = F22 - Z2 G2 (4.43b)").
    rtol : float or None
    extras : dict
        Chapter data a strategy needs (e.g. P1, P2 and the Lipschitz constant for Chapter 5).
    domain : replication.domain.Domain or None
        The system's time domain (None or continuous: Hurwitz; discrete: Schur).
    """

    F22: np.ndarray
    G2: np.ndarray
    what: str
    rtol: float | None = None
    extras: dict = field(default_factory=dict)
    domain: object = None


@dataclass(frozen=True)
class Stabilisation:
    """The chosen Z2 and how it was obtained.

    Attributes
    ----------
    method : str
    Z2 : ndarray
    N22 : ndarray
        F22 − Z2 G2.
    requested : tuple of complex
        The requested spectrum of N22 (empty when the strategy does not place poles).
    achieved : tuple of complex
        The eigenvalues of N22, always.
    fixed_modes : tuple of complex
        Eigenvalues of F22 that no Z2 can move (unobservable from G2).
    solver_status : str or None
        For an LMI: the solver's status.
    margin : float or None
        For an LMI: the margin by which the assembled matrix is negative definite,
        re-checked by its eigenvalues (not the solver's word).
    certificate : dict
        For an LMI: the matrices a user needs to check it (R, T, β1, β2, eigenvalues).
    condition : Condition or None
        For an LMI: its decision as a Condition (role LMI, deciding form).
    """

    method: str
    Z2: np.ndarray
    N22: np.ndarray
    requested: tuple = ()
    achieved: tuple = ()
    fixed_modes: tuple = ()
    solver_status: str | None = None
    margin: float | None = None
    certificate: dict = field(default_factory=dict)
    condition: object = None


class PolePlacement:
    """Z2 by output injection: eig(F22 − Z2 G2) = ``poles``.

    Parameters
    ----------
    poles : sequence of complex, optional
        All p − r̃ wanted eigenvalues of N22, fixed modes included; when omitted the fixed
        modes are kept and the movable ones go to −1, −2, … (``linalg.default_poles``), or
        for a discrete-time system (``ctx.domain``) to e^{−h}, e^{−2h}, … inside the unit disk.
    """

    def __init__(self, poles=None):
        self.poles = None if poles is None else [complex(z) for z in poles]

    def stabilise(self, ctx: StabilisationContext) -> Stabilisation:
        """Place the poles (see class docstring)."""
        if ctx.domain is not None and ctx.domain.is_discrete:  # inside the unit disk, defaults exp(-k dt)
            pl = ctx.domain.place(ctx.F22, ctx.G2, self.poles, what=ctx.what, rtol=ctx.rtol)
        else:
            pl = linalg.place_output_injection(ctx.F22, ctx.G2, self.poles, what=ctx.what, rtol=ctx.rtol)
        N22 = ctx.F22 - pl.Z @ ctx.G2
        return Stabilisation(pl.method, pl.Z, N22, pl.requested, pl.achieved, pl.fixed_modes)


class GivenZ2:
    """A Z2 given by the user: N22 = F22 − Z2 G2 is formed and later verified (Hurwitz).

    Parameters
    ----------
    Z2 : (p − r̃, k) array_like
        k is the number of rows of Σ (the chapter's (3.40a), (4.31), (6.36a)).
    """

    def __init__(self, Z2):
        self.Z2 = np.asarray(Z2, dtype=float)

    def stabilise(self, ctx: StabilisationContext) -> Stabilisation:
        """Form N22 from the given Z2 (shape checked)."""
        k = ctx.F22.shape[0]
        m = ctx.G2.shape[0] if ctx.G2.ndim == 2 else 0
        if self.Z2.shape != (k, m):
            raise InvalidSystem(
                f"Z2: must be {k}x{m} (p - r~ rows, one column per row of Sigma), got "
                f"{self.Z2.shape[0]}x{self.Z2.shape[1] if self.Z2.ndim == 2 else 0}"
            )
        N22 = ctx.F22 - self.Z2 @ ctx.G2
        return Stabilisation("given Z2", self.Z2, N22, (), linalg.sorted_spectrum(np.linalg.eigvals(N22)) if k else ())
