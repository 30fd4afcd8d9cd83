"""The two arithmetics the design algorithm runs in: floating point and exact rationals.

A spec builds its Σ, Ψ, Λ, Φ through an ``ops`` object, so the same code runs in NumPy
(every design) and, for rational data such as the thesis examples, in exact arithmetic
(sympy), where it proves the printed intermediate quantities.
"""

from __future__ import annotations

import numpy as np

from .. import linalg
from ..lazy import lazy_import

sp = lazy_import("sympy")

__all__ = ["FloatOps", "ExactOps", "block"]


class FloatOps:
    """NumPy backend; pseudo-inverses use the rank tolerance ``rtol`` of :mod:`replication.linalg`."""

    exact = False

    def __init__(self, rtol=None):
        self.rtol = rtol

    def pinv(self, M):
        return linalg.pinv(M, self.rtol)

    eye = staticmethod(lambda n: np.eye(n))
    zeros = staticmethod(lambda m, n: np.zeros((m, n)))
    hstack = staticmethod(lambda *Ms: np.hstack(Ms))
    vstack = staticmethod(lambda *Ms: np.vstack(Ms))
    asmatrix = staticmethod(lambda M: np.asarray(M, dtype=float))

    @staticmethod
    def matrices(system) -> dict:
        """The system's matrices in this arithmetic."""
        return system.floats


class ExactOps:
    """sympy backend over the rationals (Moore-Penrose inverse exact)."""

    exact = True
    rtol = None
    eye = staticmethod(lambda n: sp.eye(n))
    zeros = staticmethod(lambda m, n: sp.zeros(m, n))
    hstack = staticmethod(lambda *Ms: sp.Matrix.hstack(*Ms))
    vstack = staticmethod(lambda *Ms: sp.Matrix.vstack(*Ms))
    asmatrix = staticmethod(linalg.exact_matrix)

    @staticmethod
    def pinv(M):
        if 0 in M.shape:
            return sp.zeros(M.shape[1], M.shape[0])
        return M.pinv()

    @staticmethod
    def matrices(system) -> dict:
        return system.exact


def block(ops, rows):
    """Assemble a block matrix from a list of rows of blocks.

    Parameters
    ----------
    ops : FloatOps or ExactOps
    rows : list of list of matrices

    Returns
    -------
    matrix
    """
    return ops.vstack(*[ops.hstack(*r) for r in rows])
