"""Exact equivalences of a system, and a normalised representative on which to decide.

An observer exists for a system iff it exists for every equivalent one (issue 17, item 10):

* z → S_L z (L → S_L L, any invertible diagonal S_L: the functionals' units),
* y → S_C y (C → S_C C: the outputs' units),
* a change of time scale t → t/τ (A, B, D, A_d → τ A, τ B, τ D, τ A_d; E and F̃ stay) —
  continuous time only: in discrete time (a system with ``dt``) A is a one-step map whose
  spectrum decides Schur stability, so τ = 1 there,
* the state equation multiplied by ρ (E, A, B, … → ρ E, ρ A, ρ B, … in Ch. 3 and 6),
* the unknown inputs' units (the columns of D in Ch. 4),
* in Ch. 5 only uniform output and functional units (ξ = [y; z] → s ξ, γ → τ γ / s),
  because the Lipschitz constant of (5.19) is measured in the norm of ξ.

Floating-point rank decisions are not invariant under them: a time unit 2⁴⁰ too small
puts C A and C in Σ forty binary orders apart, beyond any rank tolerance.  :func:`normalise`
chooses every factor as a power of two from the data (row and block sizes brought to
[1/√2, √2)), so the scaling is exact in floating point and two systems that differ by
powers of two normalise to the same matrices bit for bit (by other factors, to matrices
within a factor √2 blockwise).  The design core decides on this representative when the
user's data give no trustworthy answer, designs on it, and maps the observer back
(:meth:`Normalisation.map_back`): with ẑ' = S_L ẑ, y' = S_C y and d/dt' = τ d/dt,

    N = S_L⁻¹ N' S_L / τ,   J = S_L⁻¹ J' S_C / τ,   H = S_L⁻¹ H' / τ,   Γ = S_L⁻¹ Γ' / τ,
    E (Ch. 2, 4, 5) = S_L⁻¹ E' S_C,   M = S_L⁻¹ M' S_C,   P = ρ S_L⁻¹ P',
    K_surface = K_surface' S_L,   G = G' S_C,

so every Theorem 1 equation of the original holds exactly when it holds for the
representative (and is verified again on the user's data).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Normalisation", "normalise", "power_of_two"]


def power_of_two(x: float) -> float:
    """The power of two 2^k nearest to 1/x on a log scale (1 for x = 0): x·2^k ∈ [1/√2, √2).

    Parameters
    ----------
    x : float
        A positive size (a norm), or 0.

    Returns
    -------
    float
    """
    if not (x > 0 and math.isfinite(x)):
        return 1.0
    m, e = math.frexp(x)  # x = m 2^e, m in [0.5, 1)
    k = e if m >= 2**-0.5 else e - 1  # round(log2 x)
    return math.ldexp(1.0, -k)


def _row_factors(M: np.ndarray) -> np.ndarray:
    return np.array([power_of_two(float(np.max(np.abs(r)))) if r.size else 1.0 for r in M])


def _col_factors(M: np.ndarray) -> np.ndarray:
    return _row_factors(M.T)


def _size(*Ms) -> float:
    return max((float(np.max(np.abs(M))) for M in Ms if M.size), default=0.0)


@dataclass(frozen=True)
class Normalisation:
    """A normalised representative of a system and the factors that lead to it.

    Attributes
    ----------
    system : object
        The normalised system (same class as the original).
    SL, SC : ndarray
        Diagonals of S_L (functionals) and S_C (outputs); powers of two.
    tau : float
        Time factor τ (d/dt' = τ d/dt).
    rho : float
        Factor of the state equation (Ch. 3 and 6; 1 otherwise).
    other : dict
        Other factors (unknown inputs' columns, Lipschitz constant), for the notes.
    """

    system: object
    SL: np.ndarray
    SC: np.ndarray
    tau: float = 1.0
    rho: float = 1.0
    other: dict = field(default_factory=dict)

    @property
    def trivial(self) -> bool:
        """Every factor is 1: the representative is the user's system itself."""
        ones = all(np.all(np.asarray(v) == 1.0) for v in self.other.values())
        return bool(np.all(self.SL == 1.0) and np.all(self.SC == 1.0) and self.tau == 1.0 and self.rho == 1.0 and ones)

    def describe(self) -> str:
        """The factors in one line (for the notes)."""

        def span(v):
            v = np.asarray(v, dtype=float).ravel()
            lo, hi = (int(round(math.log2(x))) for x in (v.min(), v.max())) if v.size else (0, 0)
            return f"2^{lo}" if lo == hi else f"2^{lo}..2^{hi}"

        parts = [f"L rows x {span(self.SL)}", f"C rows x {span(self.SC)}", f"time x {span([self.tau])}"]
        if self.rho != 1.0:
            parts.append(f"state equation x {span([self.rho])}")
        parts += [f"{k} x {span(v)}" for k, v in self.other.items()]
        return ", ".join(parts)

    def poles_in(self, poles):
        """Requested poles in the representative's time: τ p (eig N = eig N' / τ)."""
        return None if poles is None else [complex(z) * self.tau for z in poles]

    def gain_in(self, sliding_gain):
        """The sliding gain in the representative's time: τ g (Γ1 = Γ1' / τ)."""
        return None if sliding_gain is None else float(sliding_gain) * self.tau

    def map_back(self, d, system):
        """The representative's design as an observer of ``system`` (module docstring).

        Parameters
        ----------
        d : ObserverDesign
            Designed for :attr:`system`.
        system : object
            The user's system.

        Returns
        -------
        ObserverDesign
            Not yet verified (the caller verifies it on the user's data).  Its ``Q`` is the
            partition map [e_y; e_1] = Q e, no longer orthogonal; the blocks F11 … Z2 and an
            LMI certificate refer to the representative.
        """
        iSL = 1.0 / self.SL
        Ltau = iSL[:, None] / self.tau
        fwd = {
            "N": lambda M: Ltau * M * self.SL[None, :],
            "J": lambda M: Ltau * M * self.SC[None, :],
            "Jd": lambda M: Ltau * M * self.SC[None, :],
            "T": lambda M: Ltau * M * self.SC[None, :],
            "K": None,
            "H": lambda M: Ltau * M,
            "Gamma": lambda M: Ltau * M,
            "E": lambda M: iSL[:, None] * M * self.SC[None, :],
            "M": lambda M: iSL[:, None] * M * self.SC[None, :],
            "P": lambda M: self.rho * iSL[:, None] * M,
            "K_surface": lambda M: M * self.SL[None, :],
        }
        feedthrough = d.spec.feedthrough
        out = {}
        for k, M in d.matrices.items():
            if k == "K":  # J − N E in Ch. 2, 4, 5 (a gain); the surface selector in Ch. 3, 6
                f = fwd["K_surface"] if d.spec.surface_name == "K" else fwd["J"]
            elif k == "E" and feedthrough != "E":
                f = None
            else:
                f = fwd.get(k)
            out[k] = M if f is None else f(np.asarray(M, dtype=float))
        V = d.Q * self.SL[None, :]  # [e_y; e_1] = Q' S_L e
        st = d.stabilisation
        st_back = dataclasses.replace(
            st,
            N22=st.N22 / self.tau,
            requested=tuple(z / self.tau for z in st.requested),
            achieved=tuple(z / self.tau for z in st.achieved),
            fixed_modes=tuple(z / self.tau for z in st.fixed_modes),
        )
        note = (
            f"decided and designed on normalised data (powers of two: {self.describe()}), because the data as "
            "given were not decided reliably; the blocks F11 ... Z2, Q and any LMI certificate refer to them"
        )
        return dataclasses.replace(
            d,
            system=system,
            matrices=out,
            Q=V,
            G=d.G * self.SC[None, :],
            stabilisation=st_back,
            partition_orthogonal=False,
            notes=tuple(d.notes) + (note,),
        )


def normalise(spec, system) -> Normalisation:
    """The normalised representative of ``system`` for ``spec``'s kind (module docstring).

    Parameters
    ----------
    spec : Spec
    system : object

    Returns
    -------
    Normalisation
    """
    kind = spec.kind
    if kind == "lipschitz":
        return _lipschitz(system)
    SL, SC = _row_factors(system.L), _row_factors(system.C)
    sc = {"L": (SL, None), "C": (SC, None)}
    if kind == "neutral":
        rho = (
            power_of_two(_size(system.E, system.F))
            if _size(system.E, system.F)
            else power_of_two(_size(system.A, system.Ad))
        )
        tau = power_of_two(_size(system.A, system.Ad) / _size(system.E, system.F)) if _size(system.E, system.F) else 1.0
        r = np.full(system.n, rho)
        sc.update(E=(r, None), F=(r, None), A=(r * tau, None), Ad=(r * tau, None), B=(r * tau, None))
        return Normalisation(system.rescaled(sc), SL, SC, tau, rho)
    if kind == "descriptor":
        rho = power_of_two(_size(system.E))
        tau = 1.0 if system.dt is not None else power_of_two(_size(system.A) / _size(system.E))
        r = np.full(system.n, rho)
        sc.update(E=(r, None), A=(r * tau, None), B=(r * tau, None))
        return Normalisation(system.rescaled(sc), SL, SC, tau, rho)
    tau = 1.0 if system.dt is not None else power_of_two(_size(system.A))
    t = np.full(system.n, tau)
    sc.update(A=(t, None), B=(t, None))
    other = {}
    if kind == "unknown-input":
        SD = _col_factors(system.D * tau) if system.D.size else np.ones(system.D.shape[1])
        sc["D"] = (t, SD)
        other["D columns"] = SD
    return Normalisation(system.rescaled(sc), SL, SC, tau, 1.0, other)


def _lipschitz(system) -> Normalisation:
    """Ch. 5: time (γ → τγ) and one unit for y and z together (γ → γ/s), so that (5.19) keeps its meaning."""
    tau = 1.0 if system.dt is not None else power_of_two(_size(system.A))
    s = power_of_two(_size(system.C, system.L))
    t = np.full(system.n, tau)
    sc = {"A": (t, None), "B": (t, None), "C": (np.full(system.r, s), None), "L": (np.full(system.p, s), None)}
    gamma = system.gamma * tau / s
    norm = system.rescaled(sc, gamma=gamma)
    return Normalisation(
        norm,
        np.full(system.p, s),
        np.full(system.r, s),
        tau,
        1.0,
        {"gamma": np.array([tau / s])} if tau / s != 1.0 else {},
    )
