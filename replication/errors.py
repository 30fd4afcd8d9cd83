"""Errors a user can meet, and nothing else.

Both errors subclass ``ValueError`` (as sympy's ``ShapeError(ValueError, MatrixError)``
does), so callers can catch either the specific class or ``ValueError``.  The CLI turns
``InvalidSystem`` into exit status 2 and ``ObserverDoesNotExist`` into exit status 1, each
with a one-line message; no traceback reaches a user.
"""
from __future__ import annotations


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

    ``condition`` is the failing :class:`replication.conditions.Condition`
    (its label names the thesis equation, e.g. ``"(3.24)"``).
    """

    def __init__(self, message: str, condition=None, design=None):
        super().__init__(message)
        self.condition = condition
        # Whatever was computed before the failure (partial design), for the CLI's JSON.
        self.design = design
