"""Modules imported on first use, so that the command line starts quickly.

``import sympy`` costs about half a second and ``import scipy.signal`` more than a second
(it pulls in ``scipy.stats``); a ``design`` of a well-posed system in floating point needs
neither sympy (exact arithmetic: ``--exact``, or a fragile decision settled over the
rationals) nor, when no pole is placed, ``scipy.signal``.  A module that uses them binds a
:class:`LazyModule` at import time and calls it as usual (``sp.Matrix``); the real import
happens at the first attribute access.
"""
from __future__ import annotations

import importlib
import sys

__all__ = ["LazyModule", "lazy_import", "is_sympy_matrix"]


class LazyModule:
    """A stand-in for the module ``name``, imported at the first attribute access.

    Parameters
    ----------
    name : str
        The dotted module name, e.g. ``"scipy.signal"``.
    """

    def __init__(self, name: str):
        self._name = name

    def __getattr__(self, attr):
        return getattr(importlib.import_module(self._name), attr)

    def __repr__(self) -> str:
        return f"<lazily imported module {self._name!r}>"


def lazy_import(name: str) -> LazyModule:
    """The module ``name``, imported when first used (:class:`LazyModule`).

    Parameters
    ----------
    name : str

    Returns
    -------
    LazyModule
    """
    return LazyModule(name)


def is_sympy_matrix(M) -> bool:
    """Whether ``M`` is a sympy matrix, without importing sympy (if it is not imported,
    ``M`` cannot be one).

    Parameters
    ----------
    M : object

    Returns
    -------
    bool
    """
    sympy = sys.modules.get("sympy")
    return sympy is not None and isinstance(M, sympy.MatrixBase)
