"""Theorem 1's reaching condition made quantitative: for which initial errors does the
designed observer reach its sliding surface, and which sliding gain guarantees it.

In the partitioned coordinates [e_y; e_1] = Q e every chapter's error obeys ((3.21),
(4.21), (5.13), (6.20))

    e_y' = N11 e_y + N12 e_1 + B1 sgn(e_y) (+ P_p f~),    e_1' = N21 e_y + N22 e_1 (+ P_q f~),

with B1 = ±Γ1 the stabilising switching gain (negative, row-dominant diagonal) and, in
Chapter 5 only, f~ = f([y; z]) − f([y; ẑ]), |f~| ≤ γ |e| (Condition B, (5.19)).  Theorem 1
asks for e_yᵀ e_y' < −η |e_y| ((3.20), (4.20), Condition 2 of Chapter 5, (6.19)) but leaves
open when it holds.  Here:

* e_yᵀ B1 sgn(e_y) ≤ −δ |e_y|₁ ≤ −δ |e_y| with δ = minᵢ (−B1ᵢᵢ − Σ_{j≠i} |B1ᵢⱼ|) (δ = g for
  Γ1 = ±g I), so the reaching condition holds with η = δ − sup |w| as long as
  w = N11 e_y + N12 e_1 (+ P_p f~) stays below δ;
* while it holds |e_y(t)| ≤ a = |e_y(0)|, and V = e_1ᵀ R e_1 (R from N22ᵀR + R N22 = −I, or
  the LMI certificate of Chapter 5, which gives V' ≤ −μ|e_1|² + 2|R N21| a |e_1| + c a² with
  μ = −max eig M, c = γ²(β1 + β2)) cannot grow beyond λmax(R)·ρ*², ρ* = a(κ + √(κ² + μc))/μ,
  κ = |R N21|; so |e_1(t)| ≤ b̄ = √(λmax/λmin)·max(|e_1(0)|, ρ*) on the whole run;
* hence sup |w| ≤ W(a, b0) = |N11| a + |N12| b̄ (+ γ |P_p| √(a² + b̄²)), positively
  homogeneous: W(a, b0) ≤ |e(0)|·W(1, 1) for every e(0), and reaching (and staying on the
  surface, where the same bound holds) is guaranteed for |e(0)| < δ / W(1, 1), within
  t_s ≤ |e_y(0)| / (δ − |e(0)| W(1, 1)).

The region is sufficient (a guarantee), not the exact basin: R is one choice of Lyapunov
function.  It is unbounded when N11 = 0 and N12 = 0 (as in §3.4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..formatting import fmt_modes, fmt_num
from ..lazy import lazy_import
from ..tolerances import REACHING_ZERO_RTOL

_scipy_linalg = lazy_import("scipy.linalg")

__all__ = ["ReachingRegion", "reaching_region", "switching_margin", "unstable_mode_warnings"]


@dataclass(frozen=True)
class ReachingRegion:
    """The guaranteed region of initial errors from which the surface e_y = 0 is reached.

    Attributes
    ----------
    condition : str
        The chapter's reaching condition ("(3.20)", ...).
    switching_margin : float
        δ: e_yᵀ B1 sgn(e_y) ≤ −δ |e_y| (the sliding gain g for Γ1 = ±g I).
    growth : float
        W(1, 1): sup |N11 e_y + N12 e_1 (+ P_p f~)| along the reaching phase per unit |e(0)|.
    radius : float
        Every initial error with |e(0)| < radius reaches the surface (inf: every one).
    lyapunov : str
        Which V = e_1ᵀ R e_1 bounds e_1.
    initial_error_bound : float or None
        The user's ρ (``initial_error_bound``), if given.
    gain_needed : float or None
        The smallest δ (sliding gain) that guarantees reaching from every |e(0)| ≤ ρ: ρ·W(1, 1).
    reaching_time : float or None
        t_s ≤ ρ / (δ − ρ W(1, 1)) with the design's gain, when it suffices for ρ.
    warnings : tuple of str
    """

    condition: str
    switching_margin: float
    growth: float
    radius: float
    lyapunov: str
    initial_error_bound: float | None = None
    gain_needed: float | None = None
    reaching_time: float | None = None
    warnings: tuple = ()

    def summary(self) -> list[str]:
        """One or two lines for the text output."""
        where = (
            "every initial error"
            if not np.isfinite(self.radius)
            else f"every initial error with |e(0)| < {fmt_num(self.radius, 4)}"
        )
        out = [
            f"{self.condition} holds, and e_y = 0 is reached and kept, from {where} (switching margin "
            f"{fmt_num(self.switching_margin, 4)}; {self.lyapunov})."
        ]
        if self.initial_error_bound is not None:
            t = (
                ""
                if self.reaching_time is None
                else f"; with the design's gain t_s <= {fmt_num(self.reaching_time, 4)}"
            )
            out.append(
                f"for |e(0)| <= {fmt_num(self.initial_error_bound, 4)} a sliding gain > "
                f"{fmt_num(self.gain_needed, 4)} guarantees reaching{t}."
            )
        return out

    def as_dict(self) -> dict:
        """JSON-ready fields (an unbounded radius is None)."""
        return {
            "condition": self.condition,
            "radius": self.radius if np.isfinite(self.radius) else None,
            "unbounded": not bool(np.isfinite(self.radius)),
            "switching_margin": self.switching_margin,
            "growth": self.growth,
            "lyapunov": self.lyapunov,
            "initial_error_bound": self.initial_error_bound,
            "sliding_gain_needed": self.gain_needed,
            "reaching_time_bound": self.reaching_time,
            "summary": self.summary(),
        }


def switching_margin(B1: np.ndarray) -> float:
    """δ = minᵢ (−B1ᵢᵢ − Σ_{j≠i} |B1ᵢⱼ|): e_yᵀ B1 sgn(e_y) ≤ −δ |e_y|₁ ≤ −δ |e_y|.

    Parameters
    ----------
    B1 : (r̃, r̃) ndarray
        The switching gain as it enters e_y' (error_sign · Γ1).

    Returns
    -------
    float
        Positive for a stabilising gain (``core.sliding_gain_matrix`` requires it).
    """
    off = np.sum(np.abs(B1), axis=1) - np.abs(np.diag(B1))
    return float(np.min(-np.diag(B1) - off))


def _lyapunov_bound(d):
    """(R, μ, c, description): V = e_1ᵀ R e_1 with V' ≤ −μ|e_1|² + 2 e_1ᵀ R N21 e_y + c |e_y|²."""
    rt = d.r_tilde
    N22 = d.N_blocks[rt:, rt:]
    cert = d.stabilisation.certificate
    if d.kind == "lipschitz":
        if not cert or cert.get("max_eig_M") is None:
            return None
        R = np.asarray(cert["R"], dtype=float)
        c = d.system.gamma**2 * (cert["beta1"] + cert["beta2"])
        return R, -float(cert["max_eig_M"]), float(c), "R from the LMI certificate, nonlinearity included"
    return _lyapunov(N22), 1.0, 0.0, "R solves N22^T R + R N22 = -I"


#: N22 up to this size: the Lyapunov equation by Kronecker vectorisation (numpy only, so a small
#: design does not import scipy.linalg); larger ones by Bartels–Stewart (scipy)
KRONECKER_MAX = 16


def _lyapunov(N22: np.ndarray) -> np.ndarray:
    """R with N22ᵀ R + R N22 = −I, symmetrised."""
    k = N22.shape[0]
    if k <= KRONECKER_MAX:
        I = np.eye(k)
        R = np.linalg.solve(np.kron(I, N22.T) + np.kron(N22.T, I), -I.reshape(-1)).reshape(k, k)
    else:
        R = _scipy_linalg.solve_continuous_lyapunov(N22.T, -np.eye(k))
    return (R + R.T) / 2


def reaching_region(d, initial_error_bound: float | None = None) -> ReachingRegion | None:
    """The guaranteed reaching region of a design (module docstring).

    Parameters
    ----------
    d : ObserverDesign
    initial_error_bound : float, optional
        ρ: also give the smallest sliding gain that guarantees reaching from |e(0)| ≤ ρ.

    Returns
    -------
    ReachingRegion or None
        None when there is no sliding part (r̃ = 0) or, in Chapter 5, no LMI certificate
        (a given Z2): then the nonlinearity is not bounded and no region is guaranteed; and
        for a discrete-time design, where the continuous reaching condition has no meaning
        (the discrete switching law and its quasi-sliding band are
        :mod:`replication.simulate.discrete_sliding`'s).
    """
    rt = d.r_tilde
    if getattr(d.system, "dt", None) is not None:
        return None
    if rt == 0 or (d.kind == "lipschitz" and not d.partition_orthogonal):
        return None  # (the certificate of a normalised Lipschitz design is in the representative's units)
    warnings = tuple(unstable_mode_warnings(d))
    # |[e_y; e_1]| = |Q e| <= |Q| |e|: the region below is in |e| (Q is orthogonal unless normalised)
    qn = 1.0 if d.partition_orthogonal else _norm(d.Q)
    Nb, B = d.error_equation()
    delta = switching_margin(B[:rt, :rt])
    N11, N12, N21 = Nb[:rt, :rt], Nb[:rt, rt:], Nb[rt:, :rt]
    gamma, Pp = 0.0, np.zeros((rt, 0))
    if d.kind == "lipschitz":
        gamma, Pp = d.system.gamma, (d.Q @ d.matrices["P"])[:rt]
    k = Nb.shape[0] - rt
    if k:
        lyap = _lyapunov_bound(d)
        if lyap is None:
            return None
        R, mu, c, how = lyap
        ev = np.linalg.eigvalsh(R)
        if not (ev[0] > 0 and mu > 0):
            return None
        kappa = _norm(R @ N21)
        rho_star = (kappa + np.sqrt(kappa**2 + mu * c)) / mu  # per unit a = |e_y(0)|
        bbar = np.sqrt(ev[-1] / ev[0]) * max(1.0, rho_star)  # per unit |e(0)| (a = b0 = 1)
    else:
        how, bbar = "no e_1 (p = r~)", 0.0
    growth = _norm(N11) + _norm(N12) * bbar + gamma * _norm(Pp) * np.sqrt(1.0 + bbar**2)
    if growth <= REACHING_ZERO_RTOL * max(1.0, _norm(Nb)):  # N11, N12 zero but for rounding (as in §3.4)
        growth = 0.0
    growth *= qn
    radius = delta / growth if growth > 0 else float("inf")
    need = t_s = None
    if initial_error_bound is not None:
        need = float(initial_error_bound * growth)
        eta = delta - need
        t_s = float(initial_error_bound * qn / eta) if eta > 0 else None
    return ReachingRegion(_label(d), delta, float(growth), float(radius), how, initial_error_bound, need, t_s, warnings)


def unstable_mode_warnings(d) -> list[str]:
    """A warning when N has eigenvalues with Re ≥ 0 (they lie outside N22, which is Hurwitz):
    the error converges only because the switching term keeps e_y on the surface.

    Parameters
    ----------
    d : ObserverDesign

    Returns
    -------
    list of str
    """
    N = d.matrices["N"]
    bad = linalg.closed_rhp(np.linalg.eigvals(N), float(np.linalg.norm(N, 2)) if N.size else 1.0)
    if not bad:
        return []
    return [
        f"N has eigenvalue(s) {fmt_modes(bad, 4)} with Re >= 0 outside N22: the error converges only while "
        "the switching term keeps e_y = 0 (see reaching)"
    ]


def _label(d) -> str:
    return getattr(d.spec, "reaching_label", "") or "the reaching condition"


def _norm(M) -> float:
    return float(np.linalg.norm(M, 2)) if M.size else 0.0
