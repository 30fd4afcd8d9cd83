"""The time domain of a system: continuous (Hurwitz) or discrete with a sample time (Schur).

Every stability statement of the thesis is continuous-time: N22 Hurwitz, "rank … for all
s with Re s ≥ 0", poles in the open left half-plane.  Their discrete-time counterparts for
x[k+1] = A x[k] + B u[k] (python-control's convention: ``dt > 0`` is discrete with that
sample time) replace the closed right half-plane by the closed exterior of the unit disk:

============================  ==================================  ==================================
                              continuous (``dt`` None)            discrete (``dt`` = h > 0)
============================  ==================================  ==================================
unstable region (closed)      Re s ≥ 0                            |z| ≥ 1
stable matrix                 Hurwitz: max Re λ < 0               Schur: max |λ| < 1
stability margin              −max Re λ                           1 − max |λ|
exact polynomial test         Routh–Hurwitz                       bilinear map z = (1 + s)/(1 − s),
                                                                  then Routh–Hurwitz
default spectrum              −1, −2, …                           e^{−h}, e^{−2h}, … (the ZOH
                                                                  image of the continuous default)
============================  ==================================  ==================================

Everything else is the existing machinery of :mod:`replication.linalg`, called with the
domain's region: PBH detectability at the eigenvalues in the region
(:func:`linalg.region_detectability`), the pencil conditions at the finite candidate set
that provably contains every rank-drop point (:func:`linalg.region_pencil_rank` — the
candidate set does not depend on the region, only the filter does), exact detectability
from the characteristic polynomial of the unobservable part
(:func:`linalg.unobservable_polynomial`), and output injection by
``scipy.signal.place_poles`` (:func:`linalg.place_output_injection`, which places any
target) with the domain's check of the request.

**Why the algebra of the chapters carries over.**  For x[k+1] = A x[k] + B u[k] + D v[k],
y = C x, the observer w[k+1] = N w[k] + J y[k] + H u[k] has the error
e[k+1] = N e[k] + (P A − N P − J C) x[k] + (P B − H) u[k] + P D v[k] (Chapter 4's (4.13) with
the derivative replaced by the shift), so Theorem 1's equations, the matrices Σ, Ψ and the
solvability conditions are the same; only "N22 Hurwitz" becomes "N22 Schur", and the
detectability of (F22, G2) is decided on |z| ≥ 1.  The same holds for Darouach's observer
(§2.2.3), Chapter 5 (with the Stein form of the LMI,
:mod:`replication.observers.lipschitz_discrete`) and Chapter 6 (E x[k+1] = A x[k] + B u[k]:
ε[k+1] = N ε[k] + (N P E + J C − P A) x[k] + (H − P B) u[k]).  Chapter 3's neutral system does
not carry over verbatim: its descriptor form (3.5) uses the derivative ẋ̃ as part of the
descriptor variable, which has no shift analogue (with an integer delay of d samples the
discrete neutral system is a delay-free descriptor system of dimension (d + 1)·n, to which
Chapter 6 applies).

ZOH sampling of a continuous system (:func:`sample_zoh`, ``scipy.signal.cont2discrete``)
reports what it did: the sample time, the method, the eigenvalue map λ ↦ e^{λh}
(checked against the computed eigenvalues of A_d) and any pathological pair of
eigenvalues, where sampling alone can destroy observability.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import linalg
from .errors import InvalidSystem
from .formatting import fmt_modes, fmt_num
from .lazy import lazy_import
from .tolerances import EIG_RTOL, NEAR_AXIS_RTOL, NEAR_UNIT_CIRCLE_RTOL, SAMPLING_ALIAS_RTOL

# (a design in floating point needs neither: imported on first use, as in the design core)
sp = lazy_import("sympy")
_signal = lazy_import("scipy.signal")

__all__ = [
    "Domain",
    "CONTINUOUS",
    "StabilityDecision",
    "schur_polynomial",
    "bilinear_image",
    "check_dt",
    "ZOHSampling",
    "sample_zoh",
    "sample_system",
]


def check_dt(dt) -> float:
    """A sample time as python-control reads it: a finite number > 0.

    Parameters
    ----------
    dt : object

    Returns
    -------
    float

    Raises
    ------
    InvalidSystem
        A boolean (python-control's ``dt=True``, "discrete with unspecified sample time",
        gives no h for the default spectrum or for sampling), a non-number, or a value that
        is not finite and positive.
    """
    if isinstance(dt, (bool, np.bool_)) or not isinstance(dt, (int, float, np.integer, np.floating)):
        raise InvalidSystem(
            f"dt: the sample time must be a positive finite number (python-control's dt > 0), got {dt!r}"
        )
    h = float(dt)
    if not (np.isfinite(h) and h > 0):
        raise InvalidSystem(
            f"dt: the sample time must be a positive finite number (python-control's dt > 0), got {dt!r}"
        )
    return h


@dataclass(frozen=True)
class StabilityDecision:
    """Is a matrix Hurwitz (continuous) or Schur (discrete), and by how much?

    Attributes
    ----------
    stable : bool
        The margin exceeds the threshold (strictly inside the stable region, off the
        near-boundary band).
    margin : float
        −max Re λ (continuous) or 1 − max |λ| (discrete); inf for an empty matrix.
    threshold : float
        The margin must exceed this (NEAR_AXIS_RTOL or NEAR_UNIT_CIRCLE_RTOL times
        max(1, ‖M‖)).
    eigenvalues : tuple of complex
    """

    stable: bool
    margin: float
    threshold: float
    eigenvalues: tuple = ()


@dataclass(frozen=True)
class Domain:
    """Continuous time (``dt`` None) or discrete time with sample time ``dt`` > 0.

    Parameters
    ----------
    dt : float or None
        python-control's convention: None (or 0) continuous, > 0 discrete.

    Raises
    ------
    InvalidSystem
        ``dt`` neither None/0 nor a positive finite number (:func:`check_dt`).
    """

    dt: float | None = None

    def __post_init__(self):
        if self.dt is not None and not (self.dt == 0 and not isinstance(self.dt, bool)):
            object.__setattr__(self, "dt", check_dt(self.dt))
        else:
            object.__setattr__(self, "dt", None)

    # ------------------------------------------------------------ naming
    @property
    def is_discrete(self) -> bool:
        return self.dt is not None

    @property
    def stable_name(self) -> str:
        """ "Hurwitz" or "Schur"."""
        return "Schur" if self.is_discrete else "Hurwitz"

    @property
    def region_text(self) -> str:
        """The closed unstable region as conditions name it: "Re s >= 0" or "|z| >= 1"."""
        return "|z| >= 1" if self.is_discrete else "Re s >= 0"

    def describe(self) -> str:
        """One line for reports and messages."""
        if self.is_discrete:
            return f"discrete time, sample time dt = {fmt_num(self.dt)} (stable: Schur, |z| < 1)"
        return "continuous time (stable: Hurwitz, Re s < 0)"

    # ------------------------------------------------------------ the region
    def unstable(self, points, scale: float = 1.0) -> list[complex]:
        """The points in the closed unstable region, sorted (rounding allowance as
        :func:`linalg.closed_rhp`: EIG_RTOL·max(1, scale) on the stable side).

        Parameters
        ----------
        points : iterable of complex
        scale : float, optional
            ‖F‖ (or the pencil's scale), for the relative allowance.

        Returns
        -------
        list of complex
        """
        if not self.is_discrete:
            return linalg.closed_rhp(points, scale)
        thr = 1.0 - EIG_RTOL * max(1.0, scale)
        return sorted(
            (complex(z) for z in points if abs(z) >= thr), key=lambda z: (round(z.real, 12), round(z.imag, 12))
        )

    def near_boundary(self, points, scale: float = 1.0) -> list[complex]:
        """The points too close to the stability boundary for a floating-point decision.

        Parameters
        ----------
        points : iterable of complex
        scale : float, optional

        Returns
        -------
        list of complex
        """
        if not self.is_discrete:
            return linalg.near_axis(points, scale)
        thr = NEAR_UNIT_CIRCLE_RTOL * max(1.0, scale)
        return [complex(z) for z in points if abs(abs(z) - 1.0) <= thr]

    def margin(self, eigenvalues) -> float:
        """Stability margin of a spectrum: −max Re λ (continuous), 1 − max |λ| (discrete).

        Parameters
        ----------
        eigenvalues : iterable of complex

        Returns
        -------
        float
            Positive iff every eigenvalue is in the open stable region; inf when empty.
        """
        ev = np.asarray(list(eigenvalues), dtype=complex)
        if ev.size == 0:
            return float("inf")
        return float(1.0 - np.max(np.abs(ev))) if self.is_discrete else float(-np.max(ev.real))

    def stability(self, M) -> StabilityDecision:
        """Hurwitz or Schur with margin, as the design core verifies N22 (``core.verify``).

        Parameters
        ----------
        M : (k, k) array_like

        Returns
        -------
        StabilityDecision
        """
        M = np.asarray(M, dtype=float)
        if M.size == 0:
            return StabilityDecision(True, float("inf"), 0.0, ())
        eig = np.linalg.eigvals(M)
        rtol = NEAR_UNIT_CIRCLE_RTOL if self.is_discrete else NEAR_AXIS_RTOL
        thr = rtol * max(1.0, float(np.linalg.norm(M, 2)))
        m = self.margin(eig)
        return StabilityDecision(bool(m > thr), m, thr, linalg.sorted_spectrum(eig))

    # ---------------------------------------------------------- conditions
    def detectability(self, F, G, rtol: float | None = None) -> linalg.DetectabilityDecision:
        """(F, G) detectable: rank [λI − F; G] = dim F for every λ in the closed unstable region.

        Parameters
        ----------
        F : (k, k) array_like
        G : (m, k) array_like
        rtol : float, optional

        Returns
        -------
        linalg.DetectabilityDecision
            ``closed_rhp_eigenvalues`` holds the eigenvalues in the domain's region.
        """
        return linalg.region_detectability(F, G, rtol, unstable=self.unstable, near=self.near_boundary)

    def pencil_rank(self, X, Y, target: int) -> linalg.PencilDecision:
        """rank(λX − Y) = target for every λ of the closed unstable region (finite sufficient set).

        Parameters
        ----------
        X, Y : (m, n) array_like
        target : int

        Returns
        -------
        linalg.PencilDecision
        """
        return linalg.region_pencil_rank(X, Y, target, unstable=self.unstable, near=self.near_boundary)

    def stable_polynomial(self, poly: sp.Poly) -> bool:
        """Exact: are all roots of ``poly`` (rational coefficients) in the open stable region?

        Parameters
        ----------
        poly : sympy.Poly

        Returns
        -------
        bool
        """
        return schur_polynomial(poly) if self.is_discrete else linalg.hurwitz_polynomial(poly)

    def exact_detectability(self, F_exact: sp.Matrix, G_exact: sp.Matrix) -> tuple[bool, sp.Poly]:
        """Detectability over the rationals: the unobservable part's characteristic
        polynomial (:func:`linalg.unobservable_polynomial`) is Hurwitz or Schur, exactly.

        Parameters
        ----------
        F_exact, G_exact : sympy.Matrix

        Returns
        -------
        (bool, sympy.Poly)
        """
        poly = linalg.unobservable_polynomial(F_exact, G_exact)
        return self.stable_polynomial(poly), poly

    def exact_pencil_rank_drops(self, X_exact: sp.Matrix, Y_exact: sp.Matrix) -> tuple[int, sp.Poly, bool]:
        """(ρ, g, region_free): exact normal rank, candidate polynomial, and whether g has
        no root in the closed unstable region (a proof that the rank never drops there).

        Parameters
        ----------
        X_exact, Y_exact : sympy.Matrix

        Returns
        -------
        (int, sympy.Poly, bool)
        """
        rho, g = linalg.exact_rank_drop_polynomial(X_exact, Y_exact)
        return rho, g, g.degree() <= 0 or self.stable_polynomial(g)

    # --------------------------------------------------------- placement
    def default_poles(self, count: int) -> list[complex]:
        """The default spectrum for ``count`` movable modes: −1, −2, … (continuous) or
        their ZOH images e^{−h}, e^{−2h}, … (discrete), so that a sampled system designed
        with the defaults has the sampled continuous default design's spectrum.

        Parameters
        ----------
        count : int

        Returns
        -------
        list of complex
        """
        cont = linalg.default_poles(count)
        return [complex(np.exp(z * self.dt)) for z in cont] if self.is_discrete else cont

    def check_request(self, requested, k: int, what: str, scale: float) -> None:
        """A pole request for a k × k matrix: k poles, strictly stable and off the
        near-boundary band, in conjugate pairs.

        Parameters
        ----------
        requested : sequence of complex
        k : int
        what : str
        scale : float
            max(1, ‖F‖) of the matrix being placed.

        Raises
        ------
        InvalidSystem
            Wrong count, a pole in the closed unstable region or too close to its boundary,
            or unpaired complex poles.
        """
        linalg.check_pole_count(requested, k, what)
        for z in requested:
            if self.unstable([z]) or self.near_boundary([z], scale):
                where = "inside the unit disk" if self.is_discrete else "in the open left half-plane"
                raise InvalidSystem(
                    f"poles: requested pole {complex(z):.6g} is not strictly {where} (off the "
                    f"band of {self._band(scale):.2g} at the boundary); {what} must be {self.stable_name}"
                )
        linalg.check_conjugate_pairs(requested)

    def _band(self, scale: float) -> float:
        return (NEAR_UNIT_CIRCLE_RTOL if self.is_discrete else NEAR_AXIS_RTOL) * max(1.0, scale)

    def place(self, F, G, poles=None, what: str = "F - Z G", rtol: float | None = None) -> linalg.Placement:
        """Output injection Z with eig(F − Z G) at ``poles`` (default: fixed modes kept,
        movable ones at :meth:`default_poles`), by :func:`linalg.place_output_injection`.

        Parameters
        ----------
        F : (k, k) array_like
        G : (m, k) array_like
        poles : sequence of complex, optional
        what : str
        rtol : float, optional

        Returns
        -------
        linalg.Placement
            Whether F − Z G is stable is the caller's check (:meth:`stability`).
        """
        return linalg.place_output_injection(
            F, G, poles, what, rtol, check_request=self.check_request, defaults=self.default_poles
        )


#: the continuous-time domain (every thesis system)
CONTINUOUS = Domain()


# ------------------------------------------------------------- exact Schur test
def bilinear_image(poly: sp.Poly) -> sp.Poly:
    """q(s) = (1 − s)^n p((1 + s)/(1 − s)) for p of degree n (the Möbius map of the unit
    disk onto the left half-plane): |z| < 1 ⟺ Re s < 0 for z = (1 + s)/(1 − s).

    Its s^n coefficient is (−1)^n p(−1), so deg q < n exactly when p(−1) = 0 (the root
    z = −1 is mapped to s = ∞).

    Parameters
    ----------
    poly : sympy.Poly
        Rational coefficients, one variable.

    Returns
    -------
    sympy.Poly
        In the variable s over QQ.
    """
    s = sp.Symbol("s")
    c = [sp.Rational(x) for x in poly.all_coeffs()]  # highest degree first
    n = len(c) - 1
    expr = sum(ck * (1 + s) ** (n - i) * (1 - s) ** i for i, ck in enumerate(c))
    return sp.Poly(sp.expand(expr), s, domain=sp.QQ)


def schur_polynomial(poly: sp.Poly) -> bool:
    """Exact Schur test: are all roots of ``poly`` (rational coefficients) inside the open
    unit disk?  By the bilinear map (:func:`bilinear_image`) and the exact Routh–Hurwitz
    test :func:`linalg.hurwitz_polynomial`: p is Schur iff its image q has full degree
    (no root at z = −1) and q is Hurwitz.  No floating point is used.

    Parameters
    ----------
    poly : sympy.Poly

    Returns
    -------
    bool
    """
    n = poly.degree()
    if n <= 0:
        return True
    q = bilinear_image(poly)
    return q.degree() == n and linalg.hurwitz_polynomial(q)


# -------------------------------------------------------------- ZOH sampling
@dataclass(frozen=True)
class ZOHSampling:
    """A continuous system sampled with a zero-order hold, and what the sampling did.

    Attributes
    ----------
    dt : float
    method : str
        ``"zoh"`` (the input is held constant over each sample).
    A, B : ndarray
        The continuous matrices.
    Ad, Bd : ndarray
        x[k+1] = Ad x[k] + Bd u[k]: Ad = e^{A h}, Bd = ∫_0^h e^{A s} ds B.
    eigenvalues : tuple of complex
        Of A.
    mapped : tuple of complex
        e^{λ h} for each eigenvalue λ of A (in the order of ``eigenvalues``).
    map_error : float
        max over λ of the distance from e^{λ h} to the nearest computed eigenvalue of Ad,
        relative to max(1, |e^{λ h}|): the report's check that Ad is the ZOH image of A.
    aliased : tuple of (complex, complex)
        Distinct eigenvalues λ ≠ μ with e^{λ h} = e^{μ h} (to SAMPLING_ALIAS_RTOL): λ − μ is a
        nonzero multiple of 2πi/h, and sampling may destroy observability or detectability.
    """

    dt: float
    method: str
    A: np.ndarray
    B: np.ndarray
    Ad: np.ndarray
    Bd: np.ndarray
    eigenvalues: tuple
    mapped: tuple
    map_error: float
    aliased: tuple = field(default=())

    @property
    def domain(self) -> Domain:
        return Domain(self.dt)

    def report(self) -> list[str]:
        """Lines saying what was done (for the CLI's output and the report).

        Returns
        -------
        list of str
        """
        lines = [
            f"sampled with a zero-order hold (scipy.signal.cont2discrete, method 'zoh'), dt = {fmt_num(self.dt)}",
            "Ad = expm(A dt), Bd = int_0^dt expm(A s) ds B",
            f"eigenvalues of A {fmt_modes(self.eigenvalues)} map to exp(lambda dt) = {fmt_modes(self.mapped)} "
            f"(eigenvalues of Ad agree to {self.map_error:.1e} relative)",
        ]
        if self.aliased:
            pairs = "; ".join(f"{fmt_modes([a])} and {fmt_modes([b])}" for a, b in self.aliased)
            lines.append(
                f"PATHOLOGICAL SAMPLING: distinct eigenvalues with the same image exp(lambda dt): {pairs} "
                "(they differ by a multiple of 2 pi i/dt); observability may be lost by sampling"
            )
        return lines


def sample_zoh(A, B, dt) -> ZOHSampling:
    """ZOH discretisation of x' = A x + B u with sample time ``dt``.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like
        Every input channel (known and unknown inputs alike: an unknown input is then taken
        as constant over each sample, the assumption a ZOH model makes of every input).
    dt : float
        > 0.

    Returns
    -------
    ZOHSampling

    Raises
    ------
    InvalidSystem
        A not square, B of the wrong height, non-finite entries, or a bad ``dt``.
    """
    h = check_dt(dt)
    A = linalg.as_float_matrix(A, "A")
    n = A.shape[0]
    if A.shape != (n, n) or n == 0:
        raise InvalidSystem(f"A: must be square and non-empty to be sampled, got shape {A.shape}")
    B = linalg.as_float_matrix(B, "B") if np.size(B) else np.zeros((n, 0))
    if B.shape[0] != n:
        raise InvalidSystem(f"B: must have n = {n} rows (as A), got shape {B.shape}")
    m = B.shape[1]
    Bc = B if m else np.zeros((n, 1))  # cont2discrete needs an input column
    Ad, Bd, *_ = _signal.cont2discrete((A, Bc, np.zeros((1, n)), np.zeros((1, Bc.shape[1]))), h, method="zoh")
    Bd = Bd[:, :m]
    eig = np.linalg.eigvals(A)
    mapped = np.exp(eig * h)
    eig_d = np.linalg.eigvals(Ad)
    err = max((float(np.min(np.abs(eig_d - w))) / max(1.0, abs(w)) for w in mapped), default=0.0)
    aliased = tuple(
        (complex(a), complex(b))
        for i, (a, wa) in enumerate(zip(eig, mapped))
        for b, wb in zip(eig[i + 1 :], mapped[i + 1 :])
        if abs(a - b) > SAMPLING_ALIAS_RTOL * max(1.0, abs(a))
        and abs(wa - wb) <= SAMPLING_ALIAS_RTOL * max(1.0, abs(wa))
    )
    return ZOHSampling(
        h, "zoh", A, B, Ad, Bd, tuple(complex(z) for z in eig), tuple(complex(z) for z in mapped), err, aliased
    )


def sample_system(system, dt):
    """The ZOH model of a continuous system of the suite, as a system of the same class.

    * ``LinearSystem`` (§2.2.3) and ``UnknownInputSystem`` (Ch. 4): A, [B D] sampled together;
    * ``DescriptorSystem`` (Ch. 6) in the form (6.1) (E = [I_n 0]): Ā, [B D] sampled, C̄, W, L kept;
      a general E (e.g. §6.4's 4 × 7) is first brought to that form by x = V [ω; d] with V from
      the SVD of E (the row space of E carries ω, its null space the unknown input d), and L
      becomes L V;
    * ``NeutralSystem`` and ``LipschitzSystem`` are refused: a delay has no ZOH model unless it
      is an integer number of samples (the system carries no τ), and a nonlinearity f has no
      exact ZOH image (e^{Ah} x + ∫ e^{A(h−s)} f(x(s)) ds is not a function of x[k] alone).

    Parameters
    ----------
    system : LinearSystem, UnknownInputSystem or DescriptorSystem
    dt : float

    Returns
    -------
    (system, ZOHSampling)
        The sampled system (its matrices are the discrete-time model's, its ``dt`` the sample
        time, so the design core designs it in discrete time) and the sampling record.

    Raises
    ------
    InvalidSystem
        A kind without a ZOH model, a descriptor system whose E does not have full row rank,
        or a bad ``dt``.
    """
    from .systems import DescriptorSystem, LinearSystem, UnknownInputSystem

    if getattr(system, "dt", None) is not None:
        raise InvalidSystem(
            f"sample: the system is already discrete-time (dt = {fmt_num(system.dt)}); only a "
            "continuous system is sampled"
        )
    if isinstance(system, LinearSystem):
        zs = sample_zoh(system.A, system.B, dt)
        return LinearSystem.from_matrices(zs.Ad, zs.Bd, system.C, system.L).in_discrete_time(zs.dt), zs
    if isinstance(system, UnknownInputSystem):
        m = system.B.shape[1]
        zs = sample_zoh(system.A, np.hstack([system.B, system.D]), dt)
        sampled = UnknownInputSystem.from_matrices(zs.Ad, zs.Bd[:, :m], system.C, zs.Bd[:, m:], system.L)
        return sampled.in_discrete_time(zs.dt), zs
    if isinstance(system, DescriptorSystem):
        sampled, zs = _sample_descriptor(system, dt)
        return sampled.in_discrete_time(zs.dt), zs
    raise InvalidSystem(
        f"sample: a {type(system).__name__} has no ZOH model (a delay must be an integer number of "
        "samples and a nonlinearity has no exact sampled form); give the discrete-time system instead"
    )


def _sample_descriptor(system, dt):
    from .systems import DescriptorSystem

    E, A, C, L, B = system.E, system.A, system.C, system.L, system.B
    n = E.shape[0]
    if linalg.rank_decision(E).rank != n:
        raise InvalidSystem("sample: E must have full row rank (the form (6.1), E x = omega) to be sampled")
    _, _, Vt = np.linalg.svd(E)
    V = Vt.T  # x = V [omega; d]: E V = [E V1, 0]
    T = np.linalg.inv(E @ V[:, :n])
    Abar, D, Bn = T @ A @ V[:, :n], T @ A @ V[:, n:], T @ B
    m = Bn.shape[1]
    zs = sample_zoh(Abar, np.hstack([Bn, D]), dt)
    sampled = DescriptorSystem.from_unknown_input(zs.Ad, zs.Bd[:, :m], zs.Bd[:, m:], C @ V[:, :n], C @ V[:, n:], L @ V)
    return sampled, zs
