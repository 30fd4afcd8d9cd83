"""The switching term in discrete time: a reaching law for e_y and its quasi-sliding band.

In continuous time the sign term Γ1 sgn(e_y) keeps e_y ≡ 0 after a finite reaching time
((3.20)–(3.23), (4.20)–(4.23)); sampled, no bounded switching can: e_y stays in a band
around 0 whose width is what a digital implementation must be designed for (Fig. 4.6's
saw-tooth is such a band; App. C calls its oscillation "discretization chatter").  This
module gives the discrete-time law, the band it guarantees (proved below), and the
simulation of the error equations under it.

**The error equations.**  For a design in discrete time (N22 Schur; see
:mod:`replication.domain`), in the partitioned coordinates e = [e_y; e_1] of (3.13)/(4.14),

    e_y[k+1] = N11 e_y[k] + N12 e_1[k] + v_y[k],      e_1[k+1] = N21 e_y[k] + N22 e_1[k] + v_1[k],

where v = [v_y; v_1] is the switching input as it enters the error.  The observer knows
e_y[k] (it is G y − K ẑ, (3.12)/(4.12)) but not e_1[k].  The law used here is

    v_y[k] = (a I − N11) e_y[k] − ε h sgn(e_y[k]),        v_1[k] = −c N21 e_y[k],   c ∈ {0, 1},

so that, componentwise, with the unknown d[k] = N12 e_1[k],

    e_y[k+1] = a e_y[k] − ε h sgn(e_y[k]) + d[k]          (Gao's reaching law, a = 1 − q h),

and e_1[k+1] = N22 e_1[k] + (1 − c) N21 e_y[k].  Gao, Wang & Homaifa (IEEE TIE 42, 1995) take
0 < a < 1; a = 0 is the equivalent-control (deadbeat) step plus a bounded switching part;
a = 1 − h|N11|, ε = Γ1 with c = 0 is what a forward-Euler implementation of the continuous
observer does by itself (the naive sampling of :mod:`replication.examples.beyond_future_work`).

**Band theorem** (scalar; apply it to each component of e_y).  Let
s[k+1] = a s[k] − σ sgn(s[k]) + d[k] with 0 ≤ a ≤ 1, σ = ε h ≥ 0 and |d[k]| ≤ δ, and let

    Δ = σ + δ                       if δ < σ  (any a ∈ [0, 1]),
    Δ = max(σ + δ, (δ − σ)/(1 − a))  if δ ≥ σ and a < 1      (Δ = ∞ if δ ≥ σ and a = 1).

Then (i) |s[k]| ≤ Δ implies |s[k+1]| ≤ Δ, and (ii) outside the band
(|s[k+1]| − Δ)₊ ≤ (a (|s[k]| − Δ) − c_Δ)₊ with c_Δ = (1 − a) Δ + σ − δ ≥ 0.
*Proof.*  Take s > 0 (s < 0 is symmetric; s = 0 gives |s⁺| = |d| ≤ δ ≤ Δ).  Then
s⁺ ∈ [a s − σ − δ, a s − σ + δ].  Lower end: a s − σ − δ ≥ −(σ + δ) ≥ −Δ.  Upper end, for
0 < s ≤ Δ: a s − σ + δ ≤ a Δ − σ + δ ≤ Δ because (1 − a) Δ ≥ δ − σ in both cases — (i).
For s > Δ: s − s⁺ ≥ (1 − a) s + σ − δ = (1 − a)(s − Δ) + c_Δ, with c_Δ ≥ 0 by the same
inequality, so s⁺ − Δ ≤ a (s − Δ) − c_Δ, while s⁺ ≥ −Δ — (ii).  ∎
So the band is reached in at most ⌈(|s[0]| − Δ)/c_Δ⌉ steps when c_Δ > 0 (always when
δ < σ, since then c_Δ ≥ σ − δ), in one step when a = 0, and otherwise approached
geometrically at the rate a.  It is tight: d = −δ at s = 0⁺ gives s⁺ = −σ − δ.  For δ < σ
the switching widens the band (σ + δ ≥ δ): with an unknown d it buys reaching from far
away, not accuracy; for a near 1 it narrows it (2δ/(2 − a) at σ = δ a/(2 − a), against
δ/(1 − a) with σ = 0).

**Coupling (the bound on e_1).**  With c = 1 the error of e_1 is e_1[k+1] = N22 e_1[k]: e_1 → 0
at the rate of N22 whatever e_y does, d[k] = N12 N22^k e_1[0] → 0, and the band tends to
Δ(0) = σ.  With c = 0 (the thesis' Γ = [Γ1; 0]) e_1 is driven by e_y: with the ℓ1 gain
g = Σ_j ‖N22^j N21‖∞ of e_y → e_1 (:func:`ell1_gain`, a certified upper bound) and
κ = ‖N12‖∞ g, the small-gain condition κ < 1 − a bounds the loop (|s⁺| ≤ a|s| + σ + |d|
gives e_y a gain 1/(1 − a) from d), and passing to limits superior in the band theorem
(limsup|d| ≤ κ limsup|e_y|; the branch (δ − σ)/(1 − a) cannot hold when κ < 1 − a) gives

    limsup ‖e_y‖∞ ≤ Δ∞ = σ/(1 − κ),      limsup ‖e_1‖∞ ≤ g Δ∞,

e_1 ends in a ball proportional to the band, and with σ = 0 the error tends to zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tolerances import ELL1_TAIL_FACTOR

__all__ = [
    "ReachingLaw",
    "quasi_sliding_band",
    "reaching_steps",
    "ell1_gain",
    "UltimateBound",
    "ultimate_bound",
    "error_injection",
    "DiscreteSlidingRun",
    "simulate_error",
]

#: at most this many powers are summed (a Schur matrix with spectral radius 1 − 1e-4 needs
#: ~1e5; beyond that the gain is reported as infinite, i.e. no bound is claimed)
_MAX_POWERS = 200_000


@dataclass(frozen=True)
class ReachingLaw:
    """s[k+1] = a s[k] − step·sgn(s[k]) + d[k] (module docstring).

    Attributes
    ----------
    a : float
        Contraction per step, 0 ≤ a ≤ 1 (Gao: a = 1 − q h).
    step : float
        The switching part σ = ε h ≥ 0.

    Raises
    ------
    ValueError
        a outside [0, 1] or a negative step.
    """

    a: float
    step: float

    def __post_init__(self):
        if not (0.0 <= self.a <= 1.0) or not self.step >= 0:
            raise ValueError(f"reaching law: need 0 <= a <= 1 and step >= 0, got a = {self.a}, step = {self.step}")

    @classmethod
    def gao(cls, q: float, eps: float, h: float) -> ReachingLaw:
        """Gao's law s[k+1] − s[k] = −q h s[k] − ε h sgn(s[k]) (0 ≤ q h ≤ 1).

        Parameters
        ----------
        q, eps, h : float

        Returns
        -------
        ReachingLaw
        """
        return cls(1.0 - q * h, eps * h)

    def next(self, s, d=0.0):
        """One step of the law (componentwise).

        Parameters
        ----------
        s : float or ndarray
        d : float or ndarray

        Returns
        -------
        float or ndarray
        """
        return self.a * np.asarray(s, dtype=float) - self.step * np.sign(s) + d

    def band(self, delta: float) -> float:
        """Δ(δ) of the band theorem (:func:`quasi_sliding_band`).

        Parameters
        ----------
        delta : float

        Returns
        -------
        float
        """
        return quasi_sliding_band(self.a, self.step, delta)


def quasi_sliding_band(a: float, step: float, delta: float) -> float:
    """The invariant band |s| ≤ Δ of the band theorem (module docstring).

    Parameters
    ----------
    a : float
        0 ≤ a ≤ 1.
    step : float
        σ = ε h ≥ 0.
    delta : float
        Bound on |d[k]|.

    Returns
    -------
    float
        Δ (inf when δ ≥ σ and a = 1: no band is guaranteed).
    """
    if delta < step:
        return step + delta
    if a >= 1.0:
        return float("inf")
    return max(step + delta, (delta - step) / (1.0 - a))


def reaching_steps(s0: float, a: float, step: float, delta: float) -> float:
    """An upper bound on the steps until |s| ≤ Δ from |s[0]| = s0 (band theorem (ii)).

    Parameters
    ----------
    s0 : float
    a, step, delta : float

    Returns
    -------
    float
        0 inside the band; ⌈(s0 − Δ)/c_Δ⌉ when c_Δ > 0; 1 when a = 0; inf when the band is
        only approached geometrically (or there is none).
    """
    D = quasi_sliding_band(a, step, delta)
    excess = abs(s0) - D
    if excess <= 0:
        return 0.0
    if a == 0.0:
        return 1.0
    c = (1.0 - a) * D + step - delta if np.isfinite(D) else 0.0
    return float(np.ceil(excess / c)) if c > 0 else float("inf")


def ell1_gain(A, B) -> float:
    """A certified upper bound of Σ_{j≥0} ‖A^j B‖∞ (the ℓ∞ → ℓ∞ gain of x[k+1] = A x + B u).

    The powers are summed until ‖A^J‖∞ ≤ 1/2; the tail Σ_{j≥J} ‖A^j B‖ ≤ Σ_{m≥1} ‖A^J‖^m S_J
    (S_J the partial sum) is added as a geometric bound.

    Parameters
    ----------
    A : (k, k) array_like
        Schur.
    B : (k, m) array_like

    Returns
    -------
    float
        inf when A is not Schur (within ``_MAX_POWERS`` powers).
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if A.size == 0 or B.size == 0:
        return 0.0
    if np.max(np.abs(np.linalg.eigvals(A))) >= 1.0:
        return float("inf")
    inf_norm = lambda M: float(np.max(np.sum(np.abs(M), axis=1)))  # noqa: E731
    S, P = 0.0, np.eye(A.shape[0])
    for _ in range(_MAX_POWERS):
        S += inf_norm(P @ B)
        P = P @ A
        r = inf_norm(P)
        if r <= ELL1_TAIL_FACTOR:
            return S + S * r / (1.0 - r)
    return float("inf")


@dataclass(frozen=True)
class UltimateBound:
    """The limit superior bounds of the module docstring for one design and law.

    Attributes
    ----------
    decoupled : bool
        c = 1 (e_1[k+1] = N22 e_1[k]) or c = 0 (Γ = [Γ1; 0] only).
    gain : float
        g = Σ_j ‖N22^j N21‖∞ (0 when decoupled).
    kappa : float
        ‖N12‖∞ g.
    small_gain : bool
        κ < 1 − a (always True when decoupled).
    band : float
        limsup ‖e_y‖∞ ≤ band (σ when decoupled, σ/(1 − κ) otherwise; inf without small gain).
    e1 : float
        limsup ‖e_1‖∞ ≤ e1 (0 when decoupled, g·band otherwise).
    """

    decoupled: bool
    gain: float
    kappa: float
    small_gain: bool
    band: float
    e1: float


def ultimate_bound(N_blocks, r_tilde: int, law: ReachingLaw, decouple: bool) -> UltimateBound:
    """The bounds of the coupling paragraph of the module docstring.

    Parameters
    ----------
    N_blocks : (p, p) array_like
        N in the partitioned coordinates (N22 Schur).
    r_tilde : int
    law : ReachingLaw
    decouple : bool

    Returns
    -------
    UltimateBound
    """
    N = np.asarray(N_blocks, dtype=float)
    rt = r_tilde
    if decouple:
        return UltimateBound(True, 0.0, 0.0, True, law.step, 0.0)
    g = ell1_gain(N[rt:, rt:], N[rt:, :rt])
    n12 = float(np.max(np.sum(np.abs(N[:rt, rt:]), axis=1))) if N[:rt, rt:].size else 0.0
    kappa = n12 * g if n12 > 0 else 0.0
    ok = kappa < 1.0 - law.a
    band = law.step / (1.0 - kappa) if ok else float("inf")
    return UltimateBound(False, g, kappa, ok, band, g * band if ok else float("inf"))


def error_injection(N_blocks, r_tilde: int, law: ReachingLaw, decouple: bool, ey) -> np.ndarray:
    """The switching input v[k] as it enters the error, from the measured e_y[k] alone.

    v_y = (a I − N11) e_y − step·sgn(e_y), v_1 = −c N21 e_y (module docstring).

    Parameters
    ----------
    N_blocks : (p, p) array_like
    r_tilde : int
    law : ReachingLaw
    decouple : bool
    ey : (r̃,) array_like

    Returns
    -------
    ndarray of shape (p,)
    """
    N = np.asarray(N_blocks, dtype=float)
    rt = r_tilde
    ey = np.asarray(ey, dtype=float).reshape(rt)
    vy = (law.a * np.eye(rt) - N[:rt, :rt]) @ ey - law.step * np.sign(ey)
    v1 = -N[rt:, :rt] @ ey if decouple else np.zeros(N.shape[0] - rt)
    return np.concatenate([vy, v1])


@dataclass(frozen=True)
class DiscreteSlidingRun:
    """The error equations under the law, step by step.

    Attributes
    ----------
    e : ndarray
        (steps + 1, p) in the partitioned coordinates.
    r_tilde : int
    delta : ndarray
        (steps + 1,) ‖N12 e_1[k] + w_y[k]‖∞: the disturbance d[k] of the band theorem at each step.
    reached : int or None
        The first k with ‖e_y[k]‖∞ ≤ Δ(max_{j ≥ k} δ_j) (None if never).
    """

    e: np.ndarray
    r_tilde: int
    delta: np.ndarray
    reached: int | None

    @property
    def ey(self) -> np.ndarray:
        return self.e[:, : self.r_tilde]

    @property
    def e1(self) -> np.ndarray:
        return self.e[:, self.r_tilde :]


def simulate_error(
    N_blocks, r_tilde: int, law: ReachingLaw, e0, steps: int, *, decouple: bool = False, w=None
) -> DiscreteSlidingRun:
    """e[k+1] = N e[k] + v[k] + w[k] with v from :func:`error_injection`.

    Parameters
    ----------
    N_blocks : (p, p) array_like
    r_tilde : int
    law : ReachingLaw
    e0 : (p,) array_like
    steps : int
    decouple : bool, optional
        Inject −N21 e_y into e_1 (c = 1).
    w : (steps, p) array_like, optional
        An extra disturbance of the error (e.g. the plant's model error); its e_y rows count
        in ``delta``.

    Returns
    -------
    DiscreteSlidingRun
    """
    N = np.asarray(N_blocks, dtype=float)
    rt, p = r_tilde, N.shape[0]
    E = np.empty((steps + 1, p))
    E[0] = np.asarray(e0, dtype=float)
    W = np.zeros((steps, p)) if w is None else np.asarray(w, dtype=float).reshape(steps, p)
    delta = np.empty(steps + 1)
    for k in range(steps):
        d = N[:rt, rt:] @ E[k, rt:] + W[k, :rt]
        delta[k] = float(np.max(np.abs(d))) if rt else 0.0
        E[k + 1] = N @ E[k] + error_injection(N, rt, law, decouple, E[k, :rt]) + W[k]
    delta[steps] = float(np.max(np.abs(N[:rt, rt:] @ E[steps, rt:]))) if rt and p > rt else 0.0
    sup_after = np.maximum.accumulate(delta[::-1])[::-1]
    inside = [k for k in range(steps + 1) if np.max(np.abs(E[k, :rt]), initial=0.0) <= law.band(sup_after[k])]
    return DiscreteSlidingRun(E, rt, delta, inside[0] if inside else None)
