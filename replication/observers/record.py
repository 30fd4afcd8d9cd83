"""The result of a design: :class:`ObserverDesign`, and what its self-check measured.

A design holds the observer matrices under the chapter's own names (``d.N``, ``d.J``,
``d.E`` …, also reachable as ``d.matrices``), the intermediate quantities the thesis
prints (``d.F22``, ``d.G2``, ``d.Z1`` … in ``d.blocks``, in the partitioned coordinates
(3.13b)/(4.14)); each name is a documented property (:data:`THESIS_NAMES`), the
stabilisation record (requested vs achieved poles, or the LMI
certificate), the conditions the design evaluated, and its verification.  Its Theorem 1
residuals are computed from the matrices whenever asked (:meth:`ObserverDesign.residuals`),
never stored.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .stabilisation import Stabilisation

__all__ = [
    "Verification",
    "ObserverDesign",
    "THESIS_NAMES",
    "Residual",
    "relative_residual",
    "forward_residual",
    "measure",
    "unit",
]


@dataclass(frozen=True)
class Residual:
    """One Theorem 1 equation: terms whose sum must vanish, and its natural unit.

    Each term is a tuple of factors whose product is added (a one-factor term is a
    1-tuple).  ``unit`` is the size the equation's terms have for data of that size
    (e.g. ‖L‖‖A‖/‖E‖ for N P E + J C − P A, whose terms all scale like L A / E): it keeps
    the relative residual meaningful when the observer matrices are themselves zero.
    """

    terms: tuple
    unit: float


def relative_residual(res: Residual) -> tuple[float, float]:
    """(max-abs of R = Σ terms, ‖R‖₂ / (Σ ∏ ‖factor‖₂ + unit)).

    The second number is scale-free: the residual compared with the size rounding errors
    in the products can have (‖N‖‖P‖‖E‖ + ‖J‖‖C‖ + ‖P‖‖A‖ for N P E + J C − P A) and with
    the equation's unit.

    Parameters
    ----------
    res : Residual

    Returns
    -------
    (float, float)
    """
    return measure(res)[:2]


def forward_residual(res: Residual) -> float:
    """‖R‖₂ / unit: the residual against the size of the equation's *data* (not of its terms).

    A design with enormous gains can have a tiny :func:`relative_residual` and still leave
    a residual as large as the data (the rounding of 1e30-sized products); the estimate then
    carries that residual times the state, so it must be small on this scale too.

    Parameters
    ----------
    res : Residual

    Returns
    -------
    float
    """
    return measure(res)[2]


def measure(res: Residual, norms: dict | None = None) -> tuple[float, float, float]:
    """(max-abs, :func:`relative_residual`, :func:`forward_residual`) of one equation in one
    pass (the same arithmetic, so the same numbers), factor norms shared through ``norms``.

    Parameters
    ----------
    res : Residual
    norms : dict, optional
        id(factor) → (factor, ‖factor‖₂), shared by the equations of one design.

    Returns
    -------
    (float, float, float)
    """
    norms = {} if norms is None else norms

    def norm(f):
        hit = norms.get(id(f))
        if hit is None or hit[0] is not f:
            hit = norms[id(f)] = (f, _norm2(f))
        return hit[1]

    R, scale = None, float(res.unit)
    for factors in res.terms:
        prod = factors[0]
        for f in factors[1:]:
            prod = prod @ f
        prod = np.asarray(prod, dtype=float)
        R = prod.copy() if R is None else R + prod
        scale += float(np.prod([norm(f) for f in factors]))
    if R is None or not R.size:
        return 0.0, 0.0, 0.0
    absr = float(np.max(np.abs(R)))
    r = _norm2(R) if np.all(np.isfinite(R)) else float("inf")
    if not np.isfinite(absr) or not np.isfinite(scale):
        absr = rel = float("inf")
    else:
        rel = r / scale if scale > 0 else 0.0
    fwd = float(r / res.unit) if res.unit > 0 and np.isfinite(r) else (0.0 if r == 0 else float("inf"))
    return absr, rel, fwd


def unit(*factors, over=None) -> float:
    """∏‖factor‖₂ / ‖over‖₂ (1 for an empty or zero divisor): an equation's unit.

    Parameters
    ----------
    *factors : array_like
    over : array_like, optional

    Returns
    -------
    float
    """
    u = float(np.prod([_norm2(f) for f in factors]))
    d = _norm2(over) if over is not None else 1.0
    return u / d if d > 0 else u


def _norm2(M) -> float:
    M = np.asarray(M, dtype=float)
    return float(np.linalg.norm(M, 2)) if M.size else 0.0


@dataclass(frozen=True)
class Verification:
    """What a design measured about itself before it was returned.

    Attributes
    ----------
    relative_residuals : dict[str, float]
        Theorem 1 label → relative residual (:func:`relative_residual`).
    residual_threshold : float
        ``tolerances.VERIFY_RTOL``.
    max_real_n22 : float or None
        max Re eig(N22) (None when N22 is empty).
    hurwitz_threshold : float
        max Re eig(N22) must be below this (a negative number).
    pole_errors : tuple of float
        |achieved − requested| / |requested| after matching, per requested pole.
    pole_threshold : float
    failures : tuple of str
        Human-readable reasons; empty when the design passed.
    schur : replication.domain.StabilityDecision or None
        For a discrete-time system: N22 Schur with margin (1 − spectral radius against its
        threshold), the check that replaces the Hurwitz one (``max_real_n22`` and
        ``hurwitz_threshold`` are then informative only); None in continuous time.
    """

    relative_residuals: dict
    residual_threshold: float
    max_real_n22: float | None
    hurwitz_threshold: float
    pole_errors: tuple
    pole_threshold: float
    failures: tuple = ()
    schur: object = None

    @property
    def ok(self) -> bool:
        return not self.failures


def _thesis_name(name: str, doc: str) -> property:
    """A read-only attribute of :class:`ObserverDesign` for the matrix ``name``: looked up in
    ``matrices``, then ``blocks``, then ``extras``; an AttributeError when the design has none."""

    def get(self):
        for store in (self.matrices, self.blocks, self.extras):
            if name in store:
                return store[name]
        raise AttributeError(f"{type(self).__name__} of kind {self.kind!r} has no matrix {name!r}")

    get.__name__ = name
    return property(get, doc=doc)


#: every name a design's ``matrices``, ``blocks`` or ``extras`` may hold (each is an attribute)
THESIS_NAMES = (
    "N",
    "J",
    "Jd",
    "H",
    "M",
    "P",
    "T",
    "K",
    "E",
    "Gamma",
    "K_surface",
    "F11",
    "F12",
    "F21",
    "F22",
    "G1",
    "G2",
    "Z1",
    "Z2",
    "Au",
)


@dataclass(frozen=True)
class ObserverDesign:
    """A designed sliding mode functional observer (or a Darouach observer, §2.2.3).

    Attributes
    ----------
    kind : str
        The spec's KIND (``"neutral"``, ``"unknown-input"``, …).
    system : object
        The system it was designed for.
    r_tilde : int
        Number of sliding variables, dim e_y.
    Q : ndarray
        The partition map [e_y; e_1] = Q e: an orthogonal change of functional (identity
        when L had the thesis' form); the blocks refer to Q z, the matrices to z.  Not
        orthogonal (``partition_orthogonal`` False) for a design made on normalised data
        (``replication.observers.normalisation``).
    G : ndarray
        L1 = G C (the partition of step 1), in the coordinates of Q z.
    matrices : dict
        The observer under the chapter's names, plus ``Gamma`` (p × r̃) and
        ``K_surface`` = K of (3.11)/(4.11) mapped to z (the sliding variable is
        K_surface e).
    blocks : dict
        F11, F12, F21, F22, G1, G2, Z1, Z2 (partitioned coordinates).
    stabilisation : Stabilisation
    conditions : tuple of Condition
        The deciding conditions the design evaluated.
    verification : Verification
    extras : dict
        Chapter-specific data (e.g. A_u in Chapter 6).
    notes : tuple of str
        What was done to the data before designing (e.g. redundant outputs compressed),
        for a user to read.
    partition_orthogonal : bool
        Q is orthogonal (Q⁻¹ = Qᵀ).
    """

    kind: str
    system: object = field(repr=False)
    r_tilde: int
    Q: np.ndarray
    G: np.ndarray
    matrices: dict
    blocks: dict
    stabilisation: Stabilisation
    conditions: tuple
    verification: Verification
    spec: object = field(repr=False, default=None)
    extras: dict = field(default_factory=dict, repr=False)
    notes: tuple = ()
    partition_orthogonal: bool = True
    _memo: dict = field(default_factory=dict, repr=False, compare=False)

    # ------------------------------------------------ the matrices by their thesis names
    # (properties, so dir(), IDEs and the docs see them; a name the design's kind has not is an
    # AttributeError, so hasattr(d, "Jd") says whether the observer has a Jd)
    N = _thesis_name("N", "The observer's state matrix: ẇ = N w + J y + H u + Γ sgn(·) ((2.78), (4.4)); every kind.")
    J = _thesis_name("J", "The gain on y in the observer's state equation; every kind.")
    Jd = _thesis_name("Jd", "The gain on the delayed output y(t − h) (Chapter 3, neutral).")
    H = _thesis_name("H", "The gain on u in the observer's state equation; every kind.")
    M = _thesis_name("M", "M of Theorem 1 (Chapters 3 and 6, neutral and descriptor).")
    P = _thesis_name("P", "P of Theorem 1 (P x is what the observer's state tracks); every kind.")
    T = _thesis_name("T", "T of Theorem 1 (Chapters 3 and 6, neutral and descriptor).")
    K = _thesis_name(
        "K",
        "K: the sliding-surface selector (3.11) in Chapters 3 and 6 (= ``K_surface``); the gain "
        "K = J − N E of (2.42) for the unknown-input, Darouach and Lipschitz kinds.",
    )
    E = _thesis_name("E", "E of (4.5): the feedthrough ẑ = w + E y (unknown-input, Darouach and Lipschitz kinds).")
    Gamma = _thesis_name("Gamma", "Γ (p × r̃): the switching gain of the term Γ sgn(e_y), mapped to z; every kind.")
    K_surface = _thesis_name(
        "K_surface", "K of (3.11)/(4.11) mapped to z: the sliding variable is K_surface e; every kind."
    )
    F11 = _thesis_name("F11", "Block (1, 1) of F in the partitioned coordinates (3.13b)/(4.14); every kind.")
    F12 = _thesis_name("F12", "Block (1, 2) of F in the partitioned coordinates (3.13b)/(4.14); every kind.")
    F21 = _thesis_name("F21", "Block (2, 1) of F in the partitioned coordinates (3.13b)/(4.14); every kind.")
    F22 = _thesis_name("F22", "Block (2, 2) of F (partitioned coordinates): N22 = F22 − Z2 G2; every kind.")
    G1 = _thesis_name("G1", "The first block row of G in the partitioned coordinates; every kind.")
    G2 = _thesis_name("G2", "The second block row of G (partitioned coordinates): N22 = F22 − Z2 G2; every kind.")
    Z1 = _thesis_name("Z1", "The free parameter Z1 (r̃ × k) of steps 5–6 (zero unless given); every kind.")
    Z2 = _thesis_name("Z2", "The stabilising Z2 of step 4: N22 = F22 − Z2 G2 Hurwitz; every kind.")
    Au = _thesis_name("Au", "A_u of (6.16), the descriptor system's completion (Chapter 6, descriptor).")

    # --------------------------------------------------------------- spectra
    @property
    def N_blocks(self) -> np.ndarray:
        """N in the partitioned coordinates (3.13b)/(4.14): Q N Q⁻¹ (Q N Qᵀ for an orthogonal Q)."""
        if self.partition_orthogonal:
            return self.Q @ self.matrices["N"] @ self.Q.T
        return self.Q @ np.linalg.solve(self.Q.T, self.matrices["N"].T).T

    @property
    def n22_eigenvalues(self) -> np.ndarray:
        rt = self.r_tilde
        return np.linalg.eigvals(self.N_blocks[rt:, rt:])

    @property
    def requested_poles(self) -> tuple:
        return self.stabilisation.requested

    @property
    def achieved_poles(self) -> tuple:
        return self.stabilisation.achieved

    @property
    def fixed_modes(self) -> tuple:
        return self.stabilisation.fixed_modes

    @property
    def placement_method(self) -> str:
        return self.stabilisation.method

    # ------------------------------------------------------------- Theorem 1
    def _measured(self) -> dict:
        """label → (max-abs, relative, forward) residual, computed once for these matrices and
        this system (a design copied with other matrices or another system recomputes)."""
        key = self._memo.get("key")
        if key is None or key[0] is not self.matrices or key[1] is not self.system:
            terms = self.spec.residual_terms(self.system, self.matrices)
            norms: dict = {}
            self._memo["value"] = {k: measure(t, norms) for k, t in terms.items()}
            self._memo["key"] = (self.matrices, self.system)
        return self._memo["value"]

    def residuals(self) -> dict[str, float]:
        """Theorem 1's equations evaluated from the matrices: label → max-abs residual."""
        return {k: v[0] for k, v in self._measured().items()}

    def relative_residuals(self) -> dict[str, float]:
        """Theorem 1's residuals relative to the size of their terms (scale-free)."""
        return {k: v[1] for k, v in self._measured().items()}

    def forward_residuals(self) -> dict[str, float]:
        """Theorem 1's residuals against the size of the equation's data (:func:`forward_residual`)."""
        return {k: v[2] for k, v in self._measured().items()}

    # ----------------------------------------------------------- the observer
    def observer_matrices(self) -> dict:
        """The observer matrices and the printed intermediate quantities, by name."""
        names = tuple(self.spec.observer_names) + ("Gamma", "K_surface")
        out = {k: self.matrices[k] for k in names if k in self.matrices}
        out.update(G=self.G, Q=self.Q)
        out.update(self.blocks)
        return out

    def error_equation(self) -> tuple[np.ndarray, np.ndarray]:
        """(N_b, B) with ė = N_b e + B sgn(e_y) in the partitioned coordinates, e = [e_y; e_1]
        ((3.21), (4.21), (6.20)); e is ẑ − z or z − ẑ as the chapter defines it."""
        return self.N_blocks, self.spec.error_sign * (self.Q @ self.matrices["Gamma"])

    def sliding_variable(self, zhat, y) -> np.ndarray:
        """e_y = K e computed from what the observer knows ((3.12), (4.12)): K ẑ − G y when
        e = ẑ − z, G y − K ẑ when e = z − ẑ, with K = ``K_surface`` (so that K z = L1 x = G y)."""
        Kz = self.matrices["K_surface"] @ np.asarray(zhat, dtype=float)
        return self.spec.error_sign * (Kz - self.G @ np.asarray(y, dtype=float))

    def linear_part(self):
        """(A, B, C, D, input names) of the observer's linear part: state ξ (w), inputs the
        chapter's channels (u, y, …, and ``sgn`` for the switching term), output ẑ."""
        chans = [(name, self.matrices[m]) for name, m in self.spec.input_channels]
        p = self.matrices["N"].shape[0]
        B = np.hstack([M for _, M in chans]) if chans else np.zeros((p, 0))
        D = np.zeros((p, B.shape[1]))
        col = 0
        for name, M in chans:
            if name == "y":
                D[:, col : col + M.shape[1]] = self.matrices[self.spec.feedthrough]
            col += M.shape[1]
        return self.matrices["N"], B, np.eye(p), D, [name for name, _ in chans]

    def to_statespace(self, name: str = "observer"):
        """The observer's linear part as a ``control.StateSpace`` (python-control, optional).

        Inputs, in order, are the chapter's channels, named as python-control names vector
        signals (``y[0]``, …, ``u[0]``, …, and ``sgn[i]`` for the switching term Γ sgn(e_y),
        which a user closes by feeding sgn of :meth:`sliding_variable`); outputs ``zhat[i]``
        = ẑ; states ``xi[i]`` (:func:`replication.interop.observer_statespace`).

        Parameters
        ----------
        name : str, optional

        Returns
        -------
        control.StateSpace
        """
        from ..interop import observer_statespace

        return observer_statespace(self, name)

    def to_nlsys(self, name: str = "observer"):
        """The whole observer, switching term closed, as a ``control.NonlinearIOSystem``
        reading ``y[i]`` and ``u[i]`` (:func:`replication.interop.observer_nlsys`).

        Parameters
        ----------
        name : str, optional

        Returns
        -------
        control.NonlinearIOSystem
        """
        from ..interop import observer_nlsys

        return observer_nlsys(self, name)

    def reaching_region(self, initial_error_bound=None):
        """The guaranteed region of initial errors that reach the surface (Theorem 1's reaching
        condition made quantitative), and the gain needed for ``initial_error_bound``.

        Parameters
        ----------
        initial_error_bound : float, optional

        Returns
        -------
        replication.observers.reaching.ReachingRegion or None
        """
        from .reaching import reaching_region

        return reaching_region(self, initial_error_bound)

    def with_matrices(self, **changes) -> ObserverDesign:
        """The same design with some matrices replaced (e.g. a printed P, to evaluate the
        Theorem 1 residuals it leaves)."""
        return dataclasses.replace(self, matrices={**self.matrices, **changes})
