"""Modules imported on first use, so that the command line starts quickly.

``import sympy`` costs about half a second and ``import scipy.signal`` more than a second
(it pulls in ``scipy.stats``); a ``design`` of a well-posed system in floating point needs
neither sympy (exact arithmetic: ``--exact``, or a fragile decision settled over the
rationals) nor, when no pole is placed, ``scipy.signal``.  A module that uses them binds a
:class:`LazyModule` at import time and calls it as usual (``sp.Matrix``); the real import
happens at the first attribute access.

``scipy.signal`` is a special case: ``place_poles`` lives in its submodule ``_ltisys``, which
needs scipy.linalg and scipy.interpolate only, but any import of a submodule runs the
package's ``__init__`` first, and that imports all of scipy.signal (scipy.stats, the windows:
about 0.4 s of CPU, 40 % of the start-up of a design that places poles).
``lazy_import("scipy.signal", via="_ltisys")`` imports that submodule with the package's
``__init__`` deferred (:func:`import_deferring_package`): the package module is created from
its spec as the import system does, and its ``__init__`` runs, in the same module object, the
first time the package is used for anything but its submodules.  The function objects are those of a plain
``import scipy.signal`` (``scipy.signal.place_poles is scipy.signal._ltisys.place_poles``).
"""

from __future__ import annotations

import importlib
import importlib.util
import sys

__all__ = ["LazyModule", "lazy_import", "import_deferring_package", "is_sympy_matrix"]


class LazyModule:
    """A stand-in for the module ``name``, imported at the first attribute access.

    Parameters
    ----------
    name : str
        The dotted module name, e.g. ``"scipy.signal"``.
    via : str, optional
        A submodule that defines every attribute used through this stand-in: the attributes
        are read from ``name.via``, imported by :func:`import_deferring_package` (so that the
        package's ``__init__`` runs only if something else uses the package).
    """

    def __init__(self, name: str, via: str | None = None):
        self._name, self._via = name, via

    def __getattr__(self, attr):
        if self._via is not None:  # (a lookup in sys.modules once the submodule is imported)
            return getattr(import_deferring_package(f"{self._name}.{self._via}"), attr)
        return getattr(importlib.import_module(self._name), attr)

    def __repr__(self) -> str:
        return f"<lazily imported module {self._name!r}>"


def lazy_import(name: str, via: str | None = None) -> LazyModule:
    """The module ``name``, imported when first used (:class:`LazyModule`).

    Parameters
    ----------
    name : str
    via : str, optional
        Read the attributes from this submodule, without running ``name``'s ``__init__``
        (:class:`LazyModule`).

    Returns
    -------
    LazyModule
    """
    return LazyModule(name, via)


def import_deferring_package(name: str):
    """Import the submodule ``name`` (e.g. ``"scipy.signal._ltisys"``) with its package's
    ``__init__`` deferred until the package is first used for anything but its submodules.

    The package module is created from its spec (``importlib.util.module_from_spec``, as the
    import system does) with a module ``__getattr__`` (PEP 562): a submodule is imported as
    usual; any other name first runs the package's ``__init__`` in that same module object,
    so that ``import scipy.signal`` later, anywhere, gives the whole package.  When the
    package is already imported, this is ``importlib.import_module(name)``; when the
    deferred import fails, the package is left unimported and imported the ordinary way.

    Parameters
    ----------
    name : str
        ``package.submodule``.

    Returns
    -------
    module
    """
    package, _, _ = name.rpartition(".")
    if name in sys.modules or package in sys.modules:
        return importlib.import_module(name)
    spec = importlib.util.find_spec(package)
    pkg = importlib.util.module_from_spec(spec)

    def __getattr__(attr):
        if importlib.util.find_spec(f"{package}.{attr}") is not None:  # a submodule: no __init__ needed
            return importlib.import_module(f"{package}.{attr}")
        del pkg.__getattr__  # the package is used: run its __init__ now, once
        spec.loader.exec_module(pkg)
        return getattr(pkg, attr)

    pkg.__getattr__ = __getattr__
    parent, _, child = package.rpartition(".")
    sys.modules[package] = pkg
    if parent:
        setattr(sys.modules[parent], child, pkg)
    try:
        return importlib.import_module(name)
    except Exception:  # not importable this way (another version of the package): the ordinary import
        for mod in [m for m in sys.modules if m == package or m.startswith(package + ".")]:
            del sys.modules[mod]
        if parent:
            delattr(sys.modules[parent], child)
        return importlib.import_module(name)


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
