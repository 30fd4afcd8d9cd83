"""Replication and verification suite for N. Nikraz (2008), *Sliding Mode Functional
Observers for Classes of Linear and Non-Linear Systems*.

Public API
----------
Every name below is importable from ``replication`` itself; all but the errors are loaded on
first use (PEP 562), so ``import replication`` stays cheap for the command line.

* Errors (all ``ValueError`` subclasses, see :mod:`replication.errors`): ``ReplicationError``,
  ``InvalidSystem`` (exit 2), ``ObserverDoesNotExist`` (1), ``NumericallyUnreliable`` (4),
  ``NotCertified`` (5).
* Validated systems (:mod:`replication.systems`): ``LinearSystem``, ``NeutralSystem``,
  ``UnknownInputSystem``, ``LipschitzSystem``, ``DescriptorSystem``.
* Designs by kind, one module per system class with ``design(system, ...)`` and
  ``conditions(system)``: ``darouach`` (§2.2.3), ``neutral`` (Ch. 3), ``unknown_input`` (Ch. 4),
  ``lipschitz`` (Ch. 5), ``descriptor`` (Ch. 6); ``SPECS`` maps each CLI KIND to its spec.
* The design core (:mod:`replication.observers.core`): ``design(spec, system, ...)``,
  ``exact_design``, ``verify``, and the result ``ObserverDesign``; the core's
  ``conditions(spec, system)`` is ``replication.observers.conditions`` (``replication.conditions``
  is the module of :class:`~replication.conditions.Condition`).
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

import importlib as _importlib  # noqa: E402
import importlib.util as _import_util  # noqa: E402

from .errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist, ReplicationError  # noqa: E402

#: public name -> the module it is loaded from on first use
_LAZY = {
    **dict.fromkeys(
        ["LinearSystem", "NeutralSystem", "UnknownInputSystem", "LipschitzSystem", "DescriptorSystem"], ".systems"
    ),
    **dict.fromkeys(["design", "exact_design", "verify"], ".observers.core"),
    **dict.fromkeys(["SPECS"], ".observers"),
    **dict.fromkeys(["ObserverDesign"], ".observers.record"),
}
#: the designs by kind: the chapter modules of :mod:`replication.observers`
_KIND_MODULES = {
    "darouach": ".observers.darouach",
    "neutral": ".observers.neutral",
    "unknown_input": ".observers.unknown_input",
    "lipschitz": ".observers.lipschitz",
    "descriptor": ".observers.descriptor",
}

__all__ = [
    "ReplicationError",
    "InvalidSystem",
    "ObserverDoesNotExist",
    "NumericallyUnreliable",
    "NotCertified",
    "LinearSystem",
    "NeutralSystem",
    "UnknownInputSystem",
    "LipschitzSystem",
    "DescriptorSystem",
    "darouach",
    "neutral",
    "unknown_input",
    "lipschitz",
    "descriptor",
    "SPECS",
    "design",
    "exact_design",
    "verify",
    "ObserverDesign",
]
__version__ = "0.1.0"


def __getattr__(name: str):
    """Load a public name of :data:`__all__` on first use (PEP 562) and keep it in the namespace."""
    if name in _KIND_MODULES:
        value = _importlib.import_module(_KIND_MODULES[name], __name__)
    elif name in _LAZY:
        value = getattr(_importlib.import_module(_LAZY[name], __name__), name)
    elif not name.startswith("__") and _import_util.find_spec(f"{__name__}.{name}") is not None:
        value = _importlib.import_module(f"{__name__}.{name}")  # a subpackage, as `import replication.x` gives it
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
