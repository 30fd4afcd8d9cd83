"""The PMSM of §4.4: Tables 4.1 and 4.2 as printed, the per-unit values of Table 4.3
derived from them, and the matrices A, B, D of (4.57a) built from a parameter set.

The printed numbers are read from ``replication/claims/ch4.toml`` (transcribed once);
this module adds only their units and the formulas that connect the tables.

Conventions and their sources
-----------------------------
* Base values are peak phase quantities, ψ_b = U_b/ω_b, Z_b = U_b/I_b,
  L_b = Z_b/ω_b = U_b/(I_b ω_b), P_b = (3/2) U_b I_b, T_b = n_p P_b/ω_b: the convention
  of the Aalto ``motulator`` drive simulator (``BaseValues.from_nominal`` in
  motulator/common/utils/_utils.py: u = √(2/3) U_nom, i = √2 I_nom, psi = u/w,
  p = 1.5 u i, Z = u/i, L = Z/w, tau = n_p p/w).  The inertia and damping bases of
  MathWorks' Machine Inertia block (T_base = S_rated/Ω_base, D_base = T_base/Ω_base with Ω
  mechanical) are among the combinations of :func:`inertia_candidates`.
  motulator takes U_b = √(2/3)·U_rated; Table 4.2
  does not (103 V ≠ √(2/3)·230 V = 187.8 V): 103 V is the peak phase back-emf at rated
  speed, U_b = ψ_m ω_b = √(2/3)·42 V·3000/1000 = 102.9 V, which makes ψ_m = 1 pu.
* A star-connected winding measured between two terminals shows two phases in series:
  R_s = R_ll/2, and for a non-salient machine L_ll = 2(L_self − M) = 2 L_s (the
  synchronous inductance), so L_d = L_q = L_ll/2.  The thesis states neither the winding
  connection nor the measurement; this is the assumption behind every derived electrical
  value here.
* Time in the thesis' per-unit model is in units of t_b = 1/ω_b (Table 4.2 prints
  t_base = 0.00106 s/rad), so every per-unit coefficient of (4.57a) is a rate per t_b.
* Mechanics: the rotor obeys J dΩ/dt = T_m − T_l − B Ω with Ω = ω/n_p the mechanical
  speed.  (4.53d) writes it with the electrical speed ω and without n_p, which is exact
  only for an "electrical" inertia J/n_p; a per-unit J_m can absorb that, so the
  definitions of J_pu in :func:`inertia_candidates` cover both readings.

Table 4.1 gives no friction coefficient, so B_m = 0.1256 cannot be derived; only the
mechanical time constant it implies with J_m, t_b·J_m/B_m, can be computed.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..claims import load

__all__ = [
    "TABLE_4_1_UNITS",
    "TABLE_4_2_UNITS",
    "TABLE_4_3_UNITS",
    "printed_table",
    "Machine",
    "Bases",
    "PerUnit",
    "machine_from_table_4_1",
    "bases_from_table_4_2",
    "bases_from_table_4_1",
    "per_unit_electrical",
    "inertia_candidates",
    "speed_current_coefficient",
    "mechanical_time_constant",
    "per_unit_from_table_4_3",
    "state_space",
]

#: units of the printed entries, keyed as in the claim ids ``ch4.table41_<key>`` etc.
TABLE_4_1_UNITS = {
    "rated_voltage": "V (printed 'VAC'; rms line-to-line assumed)",
    "emf": "V rms line-to-line per 1000 rpm",
    "rated_current": "A rms",
    "rated_torque": "N m",
    "rated_speed": "rpm (mechanical)",
    "poles": "poles (not pole pairs)",
    "inertia": "kg m^2",
    "resistance": "ohm line-to-line",
    "inductance": "mH line-to-line",
}
TABLE_4_2_UNITS = {"Ubase": "V", "Ibase": "A", "wbase": "rad/s (electrical)", "tbase": "s/rad"}
TABLE_4_3_UNITS = {"Rs": "pu", "Ld": "pu", "Lq": "pu", "psim": "pu", "Jm": "pu", "Bm": "pu"}
_UNITS = {"41": TABLE_4_1_UNITS, "42": TABLE_4_2_UNITS, "43": TABLE_4_3_UNITS}

#: rad/s per rpm
_RPM = 2 * math.pi / 60


@cache
def _printed_claims() -> dict[str, str]:
    return {c.id: c.printed for c in load("ch4")}


def printed_table(table: str) -> dict[str, float]:
    """The entries of Table 4.1, 4.2 or 4.3 as printed (read from the ch4 claims).

    Parameters
    ----------
    table : str
        ``"4.1"``, ``"4.2"`` or ``"4.3"``.

    Returns
    -------
    dict
        key → printed value (units in ``TABLE_4_x_UNITS``).

    Raises
    ------
    KeyError
        For another table name, or when a claim of the table is missing from ch4.toml.
    """
    tag = table.replace(".", "")
    units = _UNITS[tag]
    printed = _printed_claims()
    return {k: float(printed[f"ch4.table{tag}_{k}"]) for k in units}


@dataclass(frozen=True)
class Machine:
    """SI parameters of one phase of the machine (the model (4.53))."""

    R_s: float  # ohm, per phase
    L_d: float  # H
    L_q: float  # H
    psi_m: float  # V s, peak phase flux linkage of the magnets
    n_p: int  # pole pairs
    J: float  # kg m^2
    rated_speed: float  # rad/s, electrical
    rated_current: float  # A, peak


@dataclass(frozen=True)
class Bases:
    """Primary base values (peak phase quantities) and those derived from them."""

    U: float  # V
    I: float  # A
    w: float  # rad/s, electrical
    t: float  # s/rad

    @property
    def Z(self) -> float:
        """Impedance base U/I (ohm)."""
        return self.U / self.I

    @property
    def L(self) -> float:
        """Inductance base U/(I ω) (H)."""
        return self.U / (self.I * self.w)

    @property
    def psi(self) -> float:
        """Flux-linkage base U/ω (V s)."""
        return self.U / self.w

    @property
    def P(self) -> float:
        """Power base (3/2) U I (W), peak phase quantities."""
        return 1.5 * self.U * self.I


@dataclass(frozen=True)
class PerUnit:
    """The per-unit parameters of Table 4.3 (the entries of (4.57a))."""

    R_s: float
    L_d: float
    L_q: float
    psi_m: float
    J_m: float
    B_m: float
    n_p: int = 3


def machine_from_table_4_1(t41: dict | None = None) -> Machine:
    """Per-phase SI parameters from the data sheet of Table 4.1.

    Parameters
    ----------
    t41 : dict, optional
        Table 4.1 entries (default: as printed).

    Returns
    -------
    Machine
        n_p = poles/2; R_s = R_ll/2, L_d = L_q = L_ll/2 (star connection, non-salient);
        ψ_m = √(2/3)·k_e/(n_p·1000 rpm in rad/s): the peak phase emf per electrical rad/s;
        rated speed n_p·N·2π/60 (electrical); rated current √2·I_rms (peak).
    """
    t = printed_table("4.1") if t41 is None else t41
    n_p = int(t["poles"]) // 2
    L_s = t["inductance"] * 1e-3 / 2
    psi_m = math.sqrt(2 / 3) * t["emf"] / (n_p * 1000 * _RPM)
    return Machine(
        R_s=t["resistance"] / 2,
        L_d=L_s,
        L_q=L_s,
        psi_m=psi_m,
        n_p=n_p,
        J=t["inertia"],
        rated_speed=n_p * t["rated_speed"] * _RPM,
        rated_current=math.sqrt(2) * t["rated_current"],
    )


def bases_from_table_4_2(t42: dict | None = None) -> Bases:
    """The base values as printed in Table 4.2.

    Parameters
    ----------
    t42 : dict, optional
        Table 4.2 entries (default: as printed).

    Returns
    -------
    Bases
    """
    t = printed_table("4.2") if t42 is None else t42
    return Bases(U=t["Ubase"], I=t["Ibase"], w=t["wbase"], t=t["tbase"])


def bases_from_table_4_1(machine: Machine, *, voltage: str = "emf", rated_voltage: float | None = None) -> Bases:
    """Base values derived from the machine data (what Table 4.2 should be).

    Parameters
    ----------
    machine : Machine
        From :func:`machine_from_table_4_1`.
    voltage : {"emf", "rated"}
        ``"emf"``: U_b = ψ_m ω_b, the peak phase back-emf at rated speed;
        ``"rated"``: U_b = √(2/3)·U_rated (motulator's convention), needs ``rated_voltage``.
    rated_voltage : float, optional
        rms line-to-line rated voltage (Table 4.1) for ``voltage="rated"``.

    Returns
    -------
    Bases
        I_b = peak rated current, ω_b = rated electrical speed, t_b = 1/ω_b.

    Raises
    ------
    ValueError
        For an unknown ``voltage`` or a missing ``rated_voltage``.
    """
    w = machine.rated_speed
    if voltage == "emf":
        U = machine.psi_m * w
    elif voltage == "rated" and rated_voltage is not None:
        U = math.sqrt(2 / 3) * rated_voltage
    else:
        raise ValueError(f"voltage must be 'emf' or 'rated' (with rated_voltage), got {voltage!r}")
    return Bases(U=U, I=machine.rated_current, w=w, t=1 / w)


def per_unit_electrical(machine: Machine, bases: Bases) -> dict[str, float]:
    """R_s, L_d, L_q, ψ_m of Table 4.3 from SI values: R/Z_b, L/L_b, ψ/ψ_b.

    Parameters
    ----------
    machine : Machine
    bases : Bases

    Returns
    -------
    dict
        keys ``Rs, Ld, Lq, psim`` (as in the claim ids ``ch4.table43_<key>``).
    """
    return {
        "Rs": machine.R_s / bases.Z,
        "Ld": machine.L_d / bases.L,
        "Lq": machine.L_q / bases.L,
        "psim": machine.psi_m / bases.psi,
    }


def inertia_candidates(machine: Machine, bases: Bases, t41: dict | None = None) -> dict[str, float]:
    """J in per unit under every combination of the usual base definitions.

    J_pu = J·Ω_b/(T_b·t_b) makes J dΩ/dt = T dimensionless (J_pu dω_pu/dτ = T_pu); the
    choices are the speed base Ω_b, the torque base T_b, the time base and whether the
    inertia is one rotor or the two back-to-back machines of the rig (§4.4.3).

    Parameters
    ----------
    machine : Machine
    bases : Bases
    t41 : dict, optional
        Table 4.1 entries (default: as printed), for the rated torque and the rated
        apparent power √3·U_rated·I_rated used as torque bases.

    Returns
    -------
    dict
        ``"speed=…, torque=…, time=…, inertia=…"`` → J_pu. Speed: ``mech`` (ω_b/n_p, the
        physical rotor equation) or ``elec`` (ω_b, (4.53d) read literally). Torque:
        ``n_p*P_b/w_b`` (Harnefors; T_pu = ψ i), ``psi_b*I_b`` (the base for which the
        factor 3/2 n_p printed in (4.57a) is right), ``n_p*U_b*I_b/w_b`` (P_b without 3/2),
        ``S_rated/w_mech`` (MathWorks' Machine Inertia block), ``rated`` (Table 4.1).
        Time: ``pu`` (t_b) or ``s`` (J_pu then in seconds).
    """
    t = printed_table("4.1") if t41 is None else t41
    s_rated = math.sqrt(3) * t["rated_voltage"] * t["rated_current"]
    speeds = {"mech": bases.w / machine.n_p, "elec": bases.w}
    torques = {
        "n_p*P_b/w_b": machine.n_p * bases.P / bases.w,
        "psi_b*I_b": bases.psi * bases.I,
        "n_p*U_b*I_b/w_b": machine.n_p * bases.U * bases.I / bases.w,
        "S_rated/w_mech": s_rated * machine.n_p / bases.w,
        "rated": t["rated_torque"],
    }
    times = {"pu": bases.t, "s": 1.0}
    inertias = {"rotor": machine.J, "two machines": 2 * machine.J}
    out = {}
    for (sk, W), (tk, T), (hk, t), (jk, J) in itertools.product(
        speeds.items(), torques.items(), times.items(), inertias.items()
    ):
        out[f"speed={sk}, torque={tk}, time={hk}, inertia={jk}"] = J * W / (T * t)
    return out


def speed_current_coefficient(machine: Machine, bases: Bases, *, literal_4_53d: bool = False) -> float:
    """The coefficient of i_q,pu in dω_pu/dτ: the entry A[2,1] of (4.57a), whatever the
    voltage, torque or inertia bases (only I_b, ω_b, t_b enter).

    From J dΩ/dt = (3/2) n_p ψ_m i_q with ω = n_p Ω, ω = ω_b ω_pu, i = I_b i_pu, t = t_b τ:
    A[2,1] = (3/2) n_p² ψ_m I_b t_b/(J ω_b).

    Parameters
    ----------
    machine : Machine
    bases : Bases
    literal_4_53d : bool
        Use (4.53d) as printed (dω/dt = T_m/J with ω electrical: one factor n_p less).

    Returns
    -------
    float
    """
    n = machine.n_p if literal_4_53d else machine.n_p**2
    return 1.5 * n * machine.psi_m * bases.I * bases.t / (machine.J * bases.w)


def mechanical_time_constant(J_m: float, B_m: float, bases: Bases) -> float:
    """J/B in seconds implied by per-unit J_m, B_m: the rate B_m/J_m is per t_b.

    Parameters
    ----------
    J_m, B_m : float
        Per-unit inertia and damping (Table 4.3).
    bases : Bases

    Returns
    -------
    float
        t_b·J_m/B_m (s).
    """
    return bases.t * J_m / B_m


def per_unit_from_table_4_3(t43: dict | None = None, n_p: int | None = None) -> PerUnit:
    """Table 4.3 as printed (or a variant) as a :class:`PerUnit`.

    Parameters
    ----------
    t43 : dict, optional
        Table 4.3 entries (default: as printed).
    n_p : int, optional
        Pole pairs (default: poles/2 from Table 4.1 as printed).

    Returns
    -------
    PerUnit
    """
    t = printed_table("4.3") if t43 is None else t43
    n_p = int(printed_table("4.1")["poles"]) // 2 if n_p is None else n_p
    return PerUnit(R_s=t["Rs"], L_d=t["Ld"], L_q=t["Lq"], psi_m=t["psim"], J_m=t["Jm"], B_m=t["Bm"], n_p=n_p)


def state_space(par: PerUnit, n_d: float = 0.0, n_q: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, B, D of (4.57a) (with D's current entries n_d, n_q of §4.4.2).

    Parameters
    ----------
    par : PerUnit
        The parameters (Table 4.3 or a variant).
    n_d, n_q : float
        The entries of D in the current equations (§4.4.4 uses 0.0001).

    Returns
    -------
    A : (3, 3) ndarray
        [−R_s/L_d 0 0; 0 −R_s/L_q −ψ_m/L_q; 0 (3/(2J_m)) n_p ψ_m −B_m/J_m]
    B : (3, 2) ndarray
        [1/L_d 0; 0 1/L_q; 0 0]
    D : (3, 1) ndarray
        [n_d; n_q; −1/J_m]
    """
    p = par
    A = np.array(
        [
            [-p.R_s / p.L_d, 0.0, 0.0],
            [0.0, -p.R_s / p.L_q, -p.psi_m / p.L_q],
            [0.0, 1.5 * p.n_p * p.psi_m / p.J_m, -p.B_m / p.J_m],
        ]
    )
    B = np.array([[1 / p.L_d, 0.0], [0.0, 1 / p.L_q], [0.0, 0.0]])
    D = np.array([[n_d], [n_q], [-1 / p.J_m]])
    return A, B, D
