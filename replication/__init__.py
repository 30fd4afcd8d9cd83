"""Replication and verification suite for N. Nikraz (2008), *Sliding Mode Functional
Observers for Classes of Linear and Non-Linear Systems*.

Public API
----------
* ``replication.observers.<kind>.design(system, ...)`` and ``.conditions(system)`` for each
  system class (``neutral``, ``descriptor``, …), all on one design core
  (``replication.observers.design(spec, system, ...)``); :data:`replication.observers.SPECS`
  lists the kinds.
* The validated systems of :mod:`replication.systems`.
* The errors below (all ``ValueError`` subclasses).
* ``python -m replication`` — the command line (see the README).
"""
import os as _os
import sys as _sys


def _cli_blas_threads(orig_argv, argv0: str, environ) -> bool:
    """Single-threaded BLAS for the command line itself (``python -m replication``, the
    ``replication`` script), set before numpy is imported, as the Makefile does for ``make``.

    The design path works with many small matrices, for which OpenBLAS' threads cost far more
    than they give (an n = 200 design: 46–62 s with default threads on a loaded machine, 4–6 s
    with one); a value the user set is kept.  Importing the package as a library changes
    nothing.  Returns whether it applies.
    """
    argv = list(orig_argv or [])
    as_module = any(a == "-m" and b == "replication" for a, b in zip(argv, argv[1:]))
    if not (as_module or _os.path.basename(argv0 or "") == "replication") or "numpy" in _sys.modules:
        return False
    for key in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        environ.setdefault(key, "1")
    return True


_cli_blas_threads(getattr(_sys, "orig_argv", None), _sys.argv[0] if _sys.argv else "", _os.environ)

from .errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist, ReplicationError  # noqa: E402
from .systems import DescriptorSystem, NeutralSystem  # noqa: E402

__all__ = ["InvalidSystem", "ObserverDoesNotExist", "NumericallyUnreliable", "NotCertified", "ReplicationError",
           "NeutralSystem", "DescriptorSystem"]
__version__ = "0.1.0"
