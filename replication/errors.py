"""Errors a user can meet, and nothing else.

All subclass ``ValueError`` (as sympy's ``ShapeError(ValueError, MatrixError)`` does),
so callers can catch either the specific class or ``ValueError``.  The CLI turns each
into its own exit status with a one-line message; no traceback reaches a user:

* :class:`InvalidSystem` → exit 2 (the input is not a system of the chapter's class);
* :class:`ObserverDoesNotExist` → exit 1 (a condition of the thesis fails: a proof of
  non-existence, up to the margin the condition reports);
* :class:`NumericallyUnreliable` → exit 4 (the data are too ill-conditioned for a
  floating-point decision, or a computed design failed its own verification: neither
  existence nor non-existence was shown);
* :class:`NotCertified` → exit 5 (the necessary conditions hold but a condition that is only
  sufficient — the Lyapunov LMI of Chapter 5 — fails: no certified observer, and no proof
  that none exists).
"""

from __future__ import annotations

__all__ = ["ReplicationError", "InvalidSystem", "ObserverDoesNotExist", "NumericallyUnreliable", "NotCertified"]


class ReplicationError(ValueError):
    """Base class of every error this package raises on purpose."""


class InvalidSystem(ReplicationError):
    """The input is not a system of the chapter's class.

    Wrong shapes, non-finite entries, or a violated standing assumption
    (e.g. rank(C) = r in Section 3.2).  The message names the assumption,
    the measured value and the tolerance.
    """


class ObserverDoesNotExist(ReplicationError):
    """An existence condition of the chapter's Theorem 2 fails.

    Parameters
    ----------
    message : str
    condition : replication.conditions.Condition, optional
        The failing condition, exactly as the design evaluated it (its label names the
        thesis equation, e.g. ``"(3.41)"``; its role says what it decides).
    """

    def __init__(self, message: str, condition=None):
        super().__init__(message)
        self.condition = condition


class NumericallyUnreliable(ReplicationError):
    """No trustworthy answer in floating point.

    Either a deciding condition is too close to call (its margin is below
    ``RELIABLE_MARGIN`` or a decision point lies next to the imaginary axis), or a
    computed design failed its self-verification (a Theorem 1 residual too large for the
    data's scale, N22 not Hurwitz with margin, poles not where they were requested).

    Parameters
    ----------
    message : str
    condition : replication.conditions.Condition, optional
        The condition that could not be decided reliably, if that was the cause.
    checks : dict, optional
        What the verification measured (label → value), if that was the cause.
    """

    def __init__(self, message: str, condition=None, checks=None):
        super().__init__(message)
        self.condition = condition
        self.checks = dict(checks or {})


class NotCertified(ReplicationError):
    """The necessary existence conditions hold, but the sufficient one the design relies on fails.

    Chapter 5 certifies the observer by the LMI of Condition C (Theorem 2 gives sufficient
    conditions only): when the LMI has no solution with margin while Condition A (5.18a),
    (5.18b) holds, an observer may or may not exist — it is not *certified*.  Never reported
    as "does not exist".

    Parameters
    ----------
    message : str
    condition : replication.conditions.Condition, optional
        The sufficient condition that failed (the derived LMI), as evaluated.
    """

    def __init__(self, message: str, condition=None):
        super().__init__(message)
        self.condition = condition
