"""The observers compared in §2.3.5: Khalil's high-gain observer, Utkin's sliding-mode observer and
the linear ESO in one linear form, and the gains and fal() nonlinearity of Han's NESO."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .data import FAL_ALPHAS, FAL_DELTA, NOMINAL, OMEGA_HGO, SMO_M, Plant

__all__ = ["LinearObserver", "hgo", "leso", "smo", "neso_gains", "fal", "linear_observer"]


@dataclass(frozen=True)
class LinearObserver:
    """x̂' = F x̂ + G_u u + G_y y_m + Γ_o σ, σ ∈ Sgn(x̂_0 − y_m) when ``sliding``; x̂_0, x̂_1 estimate y, y'."""

    name: str
    F: np.ndarray
    Gu: np.ndarray
    Gy: np.ndarray
    Gamma: np.ndarray | None = None  # SMO injection direction times M
    params: dict | None = None


def hgo(eps: float | None = None, plant: Plant = NOMINAL) -> LinearObserver:
    """Khalil's high-gain observer with the nominal model (§2.3.2): gains 2/ε, 1/ε².

    Parameters
    ----------
    eps : float, optional
        Default 1/OMEGA_HGO.
    plant : Plant
        The model the observer assumes.

    Returns
    -------
    LinearObserver
    """
    eps = 1.0 / OMEGA_HGO if eps is None else eps
    a, b = plant.a, plant.b
    return LinearObserver(
        "HGO",
        np.array([[-2 / eps, 1.0], [-1 / eps**2, -a]]),
        np.array([0.0, b]),
        np.array([2 / eps, 1 / eps**2]),
        params={"eps": eps, "h1": 2 / eps, "h2": 1 / eps**2},
    )


def leso(omega: float, plant: Plant = NOMINAL) -> LinearObserver:
    """The linear extended state observer, all poles at −ω (gains 3ω, 3ω², ω³), b0 = b.

    Parameters
    ----------
    omega : float
    plant : Plant
        Supplies b0 only.

    Returns
    -------
    LinearObserver
    """
    b1, b2, b3 = 3 * omega, 3 * omega**2, omega**3
    F = np.array([[-b1, 1.0, 0.0], [-b2, 0.0, 1.0], [-b3, 0.0, 0.0]])
    return LinearObserver(
        "LESO",
        F,
        np.array([0.0, plant.b, 0.0]),
        np.array([b1, b2, b3]),
        params={"omega": omega, "beta1": b1, "beta2": b2, "beta3": b3},
    )


def smo(lam: float, M: float | None = None, plant: Plant = NOMINAL) -> LinearObserver:
    """Utkin's observer (2.67)–(2.69) for y = position: ŷ' = ŵ − v, ŵ' = −a ŵ + b u + L1 v, v = M sgn(ŷ − y_m).

    L1 = a − λ puts the pole of the sliding dynamics (2.74), A11 + L1 A21 = −a + L1, at −λ.

    Parameters
    ----------
    lam : float
    M : float, optional
        Default SMO_M.
    plant : Plant
        The model the observer assumes.

    Returns
    -------
    LinearObserver
    """
    M = SMO_M if M is None else M
    a, b = plant.a, plant.b
    L1 = a - lam
    return LinearObserver(
        "SMO",
        np.array([[0.0, 1.0], [0.0, -a]]),
        np.array([0.0, b]),
        np.zeros(2),
        Gamma=np.array([-M, L1 * M]),
        params={"lambda": lam, "L1": L1, "M": M},
    )


def neso_gains(omega: float, delta: float | None = None) -> tuple[float, float, float]:
    """β1, β2, β3 of the NESO: inside |e| ≤ δ it equals the LESO with poles at −ω.

    Parameters
    ----------
    omega : float
    delta : float, optional
        Default FAL_DELTA.

    Returns
    -------
    tuple of float
    """
    delta = FAL_DELTA if delta is None else delta
    return (
        3 * omega / delta ** (1 - FAL_ALPHAS[0]),
        3 * omega**2 * delta ** (1 - FAL_ALPHAS[1]),
        omega**3 * delta ** (1 - FAL_ALPHAS[2]),
    )


def fal(e: float, alpha: float, delta: float) -> float:
    """Han's fal(e, α, δ): e/δ^(1−α) for |e| ≤ δ, |e|^α sgn(e) beyond (continuous at |e| = δ).

    Parameters
    ----------
    e, alpha, delta : float

    Returns
    -------
    float
    """
    if abs(e) <= delta:
        return e / delta ** (1.0 - alpha)
    return math.copysign(abs(e) ** alpha, e)


def linear_observer(name: str, bandwidth: float) -> LinearObserver:
    """The observer ``name`` ("HGO", "LESO", "SMO") at its one bandwidth parameter (1/ε, ω, λ).

    Parameters
    ----------
    name : str
    bandwidth : float

    Returns
    -------
    LinearObserver
    """
    return {"HGO": lambda w: hgo(1.0 / w), "LESO": leso, "SMO": smo}[name](bandwidth)
