"""Bridge to python-control (an optional dependency, the ``control`` extra), both ways.

* out: :func:`observer_statespace` — a design's linear part as a ``control.StateSpace``
  with named signals (inputs ``y[i]``, ``u[i]``, … and ``sgn[i]`` for the switching term,
  output ``zhat[i]``); :func:`observer_nlsys` — the whole observer, switching term closed,
  as a ``control.NonlinearIOSystem`` reading ``y`` and ``u`` (simulate it against the plant
  with ``control.interconnect`` and ``control.input_output_response``);
* in: :func:`from_statespace` — a ``control.StateSpace`` or ``scipy.signal`` system and a
  functional L made into the validated system of a KIND (unknown inputs named or indexed
  among the plant's inputs).

``control`` is imported lazily inside the functions, so the package works without it;
a missing install is reported as an ``ImportError`` that names the extra.  Only
continuous-time systems are accepted, because every observer of the thesis is
continuous-time ((2.1), (2.8)).
"""

from __future__ import annotations

import numpy as np

from . import linalg
from .errors import InvalidSystem

__all__ = [
    "require_control",
    "state_space_matrices",
    "to_statespace",
    "observer_statespace",
    "observer_nlsys",
    "from_statespace",
    "signal_names",
]

_MISSING = (
    "python-control is not installed; it is an optional dependency of this package. Install the "
    "'control' extra (pip install 'replication[control]') or the package itself (pip install control)."
)


def require_control():
    """The ``control`` module, or an ImportError that names the ``control`` extra.

    Returns
    -------
    module

    Raises
    ------
    ImportError
        python-control is not installed.
    """
    try:
        import control
    except ImportError as exc:
        raise ImportError(_MISSING) from exc
    return control


def state_space_matrices(sys, *, discrete: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) of a continuous-time ``control.StateSpace`` as float arrays.

    Parameters
    ----------
    sys : control.StateSpace
    discrete : bool, optional
        Also accept a discrete-time system (its matrices are those of x[k+1] = A x[k] + B u[k];
        read its sample time with :func:`sample_time`).

    Returns
    -------
    A, B, C, D : ndarray
        Shapes (n, n), (n, m), (p, n), (p, m); copies, so changing them leaves ``sys`` alone.

    Raises
    ------
    ImportError
        python-control is not installed.
    TypeError
        ``sys`` is not a ``control.StateSpace``.
    InvalidSystem
        ``sys`` is discrete-time (unless ``discrete``), or has non-finite entries.
    """
    control = require_control()
    if not isinstance(sys, control.StateSpace):
        raise TypeError(f"state_space_matrices: expected a control.StateSpace, got {type(sys).__name__}")
    if not discrete and control.isdtime(sys, strict=True):
        raise InvalidSystem(
            f"state_space_matrices: the thesis' observers are continuous-time ((2.1)); "
            f"this system has sampling time dt = {sys.dt}"
        )
    n, m, p = sys.nstates, sys.ninputs, sys.noutputs
    out = []
    for name, M, shape in (("A", sys.A, (n, n)), ("B", sys.B, (n, m)), ("C", sys.C, (p, n)), ("D", sys.D, (p, m))):
        a = np.array(M, dtype=float).reshape(shape)
        if not np.all(np.isfinite(a)):
            raise InvalidSystem(f"state_space_matrices: {name} contains NaN or Inf entries")
        out.append(a)
    return tuple(out)


def sample_time(sys) -> float | None:
    """The sample time of a python-control or scipy.signal system as the suite reads it: None
    for continuous time (python-control's dt = 0, scipy's dt None), h for dt = h > 0.

    Parameters
    ----------
    sys : control.StateSpace or scipy.signal system

    Returns
    -------
    float or None

    Raises
    ------
    InvalidSystem
        python-control's ``dt=True`` (discrete with unspecified sample time: no h for the
        default spectrum or for sampling), or a sample time that is not positive and finite.
    """
    from .domain import check_dt

    dt = getattr(sys, "dt", None)
    if dt is None or (dt == 0 and not isinstance(dt, bool)):
        return None
    try:
        return check_dt(dt)
    except InvalidSystem:
        raise InvalidSystem(
            f"from_statespace: the system's sample time dt = {dt!r} is not a positive finite number "
            "(python-control's dt=True, 'unspecified', gives no h): build it with dt = h"
        ) from None


def to_statespace(A, B, C, D=None, **kwargs):
    """A continuous-time ``control.StateSpace`` from matrices (discrete-time with ``dt`` = h).

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
    C : (p, n) array_like
    D : (p, m) array_like, optional
        Zero when omitted.
    **kwargs
        Passed to ``control.ss`` (e.g. ``inputs``, ``outputs``, ``states``, ``name``);
        ``dt`` = h > 0 (or None: continuous) for the observer of a discrete-time design.

    Returns
    -------
    control.StateSpace

    Raises
    ------
    ImportError
        python-control is not installed.
    InvalidSystem
        Bad shapes or non-finite entries, or a ``dt`` that is not a positive finite number.
    """
    from .domain import check_dt

    control = require_control()
    if kwargs.get("dt") is None:
        kwargs.pop("dt", None)
    else:
        kwargs["dt"] = check_dt(kwargs["dt"])
    A = linalg.as_float_matrix(A, "A")
    n = A.shape[0]
    if A.shape != (n, n):
        raise InvalidSystem(f"to_statespace: A must be square, got shape {A.shape}")
    B = linalg.as_float_matrix(B, "B").reshape(n, -1) if np.size(B) else np.zeros((n, 0))
    C = linalg.as_float_matrix(C, "C").reshape(-1, n) if np.size(C) else np.zeros((0, n))
    if B.shape[0] != n or C.shape[1] != n:
        raise InvalidSystem(f"to_statespace: B must have {n} rows and C {n} columns, got {B.shape} and {C.shape}")
    D = np.zeros((C.shape[0], B.shape[1])) if D is None else linalg.as_float_matrix(D, "D")
    if D.shape != (C.shape[0], B.shape[1]):
        raise InvalidSystem(f"to_statespace: D must be {C.shape[0]}x{B.shape[1]}, got {D.shape}")
    return control.ss(A, B, C, D, **kwargs)


def signal_names(base: str, width: int) -> list[str]:
    """python-control's names of a vector signal: ``base[0]``, ``base[1]``, ….

    Parameters
    ----------
    base : str
    width : int

    Returns
    -------
    list of str
    """
    return [f"{base}[{i}]" for i in range(width)]


def _channels(d) -> list[tuple[str, np.ndarray]]:
    return [(name, np.asarray(d.matrices[m], dtype=float)) for name, m in d.spec.input_channels]


def observer_statespace(d, name: str = "observer"):
    """The linear part of a design as a ``control.StateSpace`` with named signals.

    State ξ (or w, ω: the chapter's observer state) ``xi[i]``; inputs the chapter's channels
    in order (``y[i]``, ``y_delayed[i]``, ``u[i]``, ``f[i]``, and ``sgn[i]`` for the switching
    term Γ sgn(e_y), which the caller closes with e_y from :meth:`ObserverDesign.sliding_variable`);
    output ``zhat[i]`` = ẑ.

    Parameters
    ----------
    d : ObserverDesign
    name : str, optional

    Returns
    -------
    control.StateSpace
    """
    A, B, C, D, chans = d.linear_part()
    widths = [M.shape[1] for _, M in _channels(d)]
    inputs = [x for c, w in zip(chans, widths) for x in signal_names(c, w)]
    p = A.shape[0]
    return to_statespace(
        A,
        B,
        C,
        D,
        inputs=inputs,
        outputs=signal_names("zhat", p),
        states=signal_names("xi", p),
        name=name,
        dt=getattr(d.system, "dt", None),
    )


def observer_nlsys(d, name: str = "observer"):
    """The observer with its switching term closed, as a ``control.NonlinearIOSystem``.

    ξ' = N ξ + J y + H u (+ P f([y; ẑ], u) in Ch. 5) + Γ sgn(e_y), ẑ = ξ + (M or E) y, with
    e_y = :meth:`ObserverDesign.sliding_variable` (ẑ, y): inputs ``y[i]``, ``u[i]``, output
    ``zhat[i]``, state ``xi[i]``; for a discrete-time design a discrete system with its ``dt``
    (ξ[k+1] = N ξ[k] + …).  sgn is discontinuous: an adaptive integrator meets the
    sliding surface with small steps (use the package's own ``simulate.sliding`` for long or
    stiff runs).

    Parameters
    ----------
    d : ObserverDesign
    name : str, optional

    Returns
    -------
    control.NonlinearIOSystem

    Raises
    ------
    InvalidSystem
        A neutral design (its y(t − τ) input needs a delay, which nlsys does not have), or a
        Lipschitz design whose system carries no f.
    """
    control = require_control()
    chans = dict(_channels(d))
    if "y_delayed" in chans:
        raise InvalidSystem(
            "observer_nlsys: the neutral observer reads y(t - tau); python-control systems have no "
            "delay (use observer_statespace and feed y(t - tau) yourself)"
        )
    f = getattr(d.system, "f", None) if "f" in chans else None
    if "f" in chans and f is None:
        raise InvalidSystem("observer_nlsys: the Lipschitz observer evaluates P f([y; z^], u): give the system an f")
    N = np.asarray(d.matrices["N"], dtype=float)
    F = np.asarray(d.matrices[d.spec.feedthrough], dtype=float)
    J, H, Gam = chans["y"], chans["u"], chans.get("sgn", np.zeros((N.shape[0], 0)))
    P = chans.get("f")
    r, m, p = J.shape[1], H.shape[1], N.shape[0]

    def zhat(xi, y):
        return xi + F @ y

    def update(t, xi, v, params):
        y, u = v[:r], v[r : r + m]
        dx = N @ xi + J @ y + H @ u
        if Gam.size:
            dx = dx + Gam @ np.sign(d.sliding_variable(zhat(xi, y), y))
        if P is not None:
            dx = dx + P @ np.asarray(f(np.concatenate([y, zhat(xi, y)]), u), dtype=float)
        return dx

    def output(t, xi, v, params):
        return zhat(xi, v[:r])

    dt = getattr(d.system, "dt", None)  # discrete time: update() is then xi[k+1], the observer's difference equation
    return control.nlsys(
        update,
        output,
        inputs=signal_names("y", r) + signal_names("u", m),
        outputs=signal_names("zhat", p),
        states=signal_names("xi", p),
        name=name,
        **({} if dt is None else {"dt": dt}),
    )


def _plant_matrices(sys):
    """(A, B, C, D, input names, sample time or None) of a control.StateSpace or a scipy.signal
    state-space system."""
    if hasattr(sys, "nstates") and hasattr(sys, "input_labels"):  # python-control
        dt = sample_time(sys)
        A, B, C, D = state_space_matrices(sys, discrete=True)
        return A, B, C, D, list(sys.input_labels), dt
    if all(hasattr(sys, k) for k in ("A", "B", "C", "D")) and type(sys).__module__.startswith("scipy.signal"):
        dt = sample_time(sys)
        mats = [linalg.as_float_matrix(np.atleast_2d(getattr(sys, k)), k) for k in ("A", "B", "C", "D")]
        return (*mats, [f"u[{i}]" for i in range(mats[1].shape[1])], dt)
    raise TypeError(
        f"from_statespace: expected a control.StateSpace or a scipy.signal state-space system, got {type(sys).__name__}"
    )


def from_statespace(sys, L, kind: str, *, unknown_inputs=(), gamma=None):
    """A plant from python-control (or scipy.signal) as the validated system of ``kind``.

    x' = A x + B u (+ D_v v), y = C x (+ W v): the inputs listed in ``unknown_inputs`` (names
    or indices) are the unknown input v; the others are the known u.

    * ``darouach``, ``lipschitz``: no unknown input, no feedthrough (y = C x);
    * ``unknown-input``: D = the unknown inputs' columns of B; no feedthrough;
    * ``descriptor``: the form (6.1): Ā = A, D = the unknown columns of B, C̄ = C and W the
      unknown columns of the plant's D (a known input may not feed through);
    * ``neutral`` has delays, which a state-space system cannot carry.

    A discrete-time plant (python-control's dt = h > 0, or a scipy.signal ``dlti``) gives the
    discrete-time system with that ``dt`` (x[k+1] = A x[k] + …), which the design core designs
    with N22 Schur.

    Parameters
    ----------
    sys : control.StateSpace or scipy.signal.StateSpace / lti
    L : (p, n) array_like
        The functional z = L x (for ``descriptor``: p × (n + q), acting on [x; v]).
    kind : str
    unknown_inputs : sequence of str or int, optional
    gamma : float, optional
        The Lipschitz constant of (5.19) (``lipschitz`` only).

    Returns
    -------
    LinearSystem, UnknownInputSystem, LipschitzSystem or DescriptorSystem
        With ``dt`` set for a discrete-time plant.

    Raises
    ------
    InvalidSystem
        A kind the plant cannot be, feedthrough the kind does not allow, unknown names, or a
        discrete plant without a numeric sample time (python-control's dt=True).
    TypeError
        ``sys`` is not a state-space system.
    """
    A, B, C, D, names, dt = _plant_matrices(sys)
    system = _system_of_kind(A, B, C, D, names, L, kind, unknown_inputs, gamma)
    return system if dt is None else system.in_discrete_time(dt)


def _system_of_kind(A, B, C, D, names, L, kind, unknown_inputs, gamma):
    """The validated system of ``kind`` from a plant's matrices (:func:`from_statespace`)."""
    from . import systems

    idx = [names.index(k) if isinstance(k, str) and k in names else k for k in unknown_inputs]
    bad = [k for k in idx if not isinstance(k, (int, np.integer)) or not 0 <= int(k) < B.shape[1]]
    if bad:
        raise InvalidSystem(f"from_statespace: unknown_inputs {bad!r} are not inputs of the plant ({', '.join(names)})")
    v = [int(k) for k in idx]
    known = [i for i in range(B.shape[1]) if i not in v]
    Bu, Bv, Du, Dv = B[:, known], B[:, v], D[:, known], D[:, v]
    if np.any(Du != 0):
        raise InvalidSystem(
            "from_statespace: the thesis' observers read y = C x: a known input that feeds through "
            "(D u) must be subtracted from y first"
        )
    if kind == "descriptor":
        return systems.DescriptorSystem.from_unknown_input(A, Bu, Bv, C, Dv, L)
    if np.any(Dv != 0):
        raise InvalidSystem(
            f"from_statespace: KIND {kind} reads y = C x; an unknown input that feeds through is "
            "handled by KIND descriptor (the form (6.1))"
        )
    if kind == "unknown-input":
        return systems.UnknownInputSystem.from_matrices(A, Bu, C, Bv, L)
    if v:
        raise InvalidSystem(f"from_statespace: KIND {kind} has no unknown input; use unknown-input or descriptor")
    if kind == "darouach":
        return systems.LinearSystem.from_matrices(A, Bu, C, L)
    if kind == "lipschitz":
        if gamma is None:
            raise InvalidSystem("from_statespace: KIND lipschitz needs gamma, the Lipschitz constant of (5.19)")
        return systems.LipschitzSystem.from_matrices(A, Bu, C, L, gamma)
    raise InvalidSystem(
        f"from_statespace: KIND {kind!r} cannot be built from a state-space system (neutral has "
        "delays); use darouach, unknown-input, lipschitz or descriptor"
    )
