"""The reaching arc of the ideal loop in closed form, its first root, and its sensitivity to each
printed datum."""

from __future__ import annotations

import numpy as np
import scipy.optimize

from ...tolerances import ARRIVAL_XTOL
from .data import A_PLANT, B_PLANT, D_TERMS, M_GAIN, X0

__all__ = ["reaching_arc", "reaching_time_closed_form", "reaching_sensitivity"]


def reaching_arc(t, x0: float = X0, a: float = A_PLANT, b: float = B_PLANT, M: float = M_GAIN, d_terms=D_TERMS):
    """s(t) before the first arrival, in closed form: (C.1) with w ≡ M sign(s(0)).

    x(t) = e^{at} x0 + b w (e^{at} − 1)/a + ∫₀ᵗ e^{a(t−τ)} d(τ) dτ, each harmonic of d from
    ∫₀ᵗ e^{a(t−τ)} e^{ikτ} dτ = (e^{ikt} − e^{at})/(ik − a).

    Parameters
    ----------
    t : float or ndarray
    x0, a, b, M : float
        x(0) and the data of (C.1), (C.5) (default: as printed).
    d_terms : tuple
        The harmonics of d(t) as (amplitude, angular frequency, "sin" | "cos").

    Returns
    -------
    float or ndarray
        s(t) = sin t − x(t).
    """
    t = np.asarray(t, dtype=float)
    w = M * np.sign(np.sin(0.0) - x0)
    x = np.exp(a * t) * x0 + b * w * np.expm1(a * t) / a
    for amp, k, kind in d_terms:
        z = (np.exp(1j * k * t) - np.exp(a * t)) / (1j * k - a)
        x = x + amp * (z.imag if kind == "sin" else z.real)
    return np.sin(t) - x


def reaching_time_closed_form(x0: float = X0, t_max: float = 2.0, **data) -> float:
    """First root of :func:`reaching_arc` (scanned on a 1 ms grid, refined by brentq).

    Parameters
    ----------
    x0, t_max : float
    **data
        Passed to :func:`reaching_arc` (a, b, M, d_terms).

    Returns
    -------
    float
        The reaching time t_s of the ideal loop (nan if none before ``t_max``).
    """
    grid = np.linspace(0.0, t_max, int(t_max * 1000) + 1)
    sa = reaching_arc(grid, x0, **data)
    change = np.nonzero(np.sign(sa[1:]) != np.sign(sa[:-1]))[0]
    if not change.size:
        return float("nan")
    i = int(change[0])
    return float(
        scipy.optimize.brentq(lambda t: float(reaching_arc(t, x0, **data)), grid[i], grid[i + 1], xtol=ARRIVAL_XTOL)
    )


def reaching_sensitivity() -> dict[str, float]:
    """t_s with one printed datum moved by one unit of its last printed digit (both ways).

    Returns
    -------
    dict of str to float
        Label of the change -> reaching time (closed form).
    """
    (a1, k1, f1), (a2, k2, f2) = D_TERMS
    cases = {}
    for sgn in (-1, 1):
        cases[f"a = {A_PLANT + 0.1 * sgn:g}"] = dict(a=A_PLANT + 0.1 * sgn)
        cases[f"b = {B_PLANT + 0.1 * sgn:g}"] = dict(b=B_PLANT + 0.1 * sgn)
        cases[f"M = {M_GAIN + 0.01 * sgn:g}"] = dict(M=M_GAIN + 0.01 * sgn)
        cases[f"x(0) = {X0 + 0.1 * sgn:g}"] = dict(x0=X0 + 0.1 * sgn)
        cases[f"{a1 + 0.1 * sgn:g} sin {k1:g}t"] = dict(d_terms=((a1 + 0.1 * sgn, k1, f1), (a2, k2, f2)))
        cases[f"{a2 + 0.1 * sgn:g} cos {k2:g}t"] = dict(d_terms=((a1, k1, f1), (a2 + 0.1 * sgn, k2, f2)))
        cases[f"sin {k1 + sgn:g}t"] = dict(d_terms=((a1, k1 + sgn, f1), (a2, k2, f2)))
        cases[f"cos {k2 + sgn:g}t"] = dict(d_terms=((a1, k1, f1), (a2, k2 + sgn, f2)))
    return {lab: reaching_time_closed_form(**kw) for lab, kw in cases.items()}
