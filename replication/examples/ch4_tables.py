"""§4.4.3–4.4.4: Tables 4.2 and 4.3 derived from the data sheet, and the matrices of
(4.57a) built from Table 4.3, against what §4.4.4 prints.

The per-unit conventions (star connection, peak phase bases) are those of
:mod:`replication.examples.pmsm_data`, which reproduce Table 4.2, R_s and ψ_m.
"""

from __future__ import annotations

import numpy as np

from ..claims import Recomputed
from ..formatting import fmt_matrix, fmt_num
from . import pmsm_data as pm
from .ch4_design import half_units, printed

__all__ = ["table_claims", "matrix_claims", "implied_inductances"]


def table_claims() -> dict[str, Recomputed]:
    """Table 4.2 from Table 4.1; Table 4.3 from Tables 4.1 and 4.2.

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    machine = pm.machine_from_table_4_1()
    derived = pm.bases_from_table_4_1(machine)
    rc = {
        "ch4.table42_Ubase": Recomputed(derived.U, depends_on=("ch4.per_unit",)),
        "ch4.table42_Ibase": Recomputed(derived.I, depends_on=("ch4.per_unit",)),
        "ch4.table42_wbase": Recomputed(derived.w, depends_on=("ch4.per_unit",)),
        "ch4.table42_tbase": Recomputed(derived.t, depends_on=("ch4.per_unit",)),
    }
    elec = pm.per_unit_electrical(machine, pm.bases_from_table_4_2())
    Ld_A, Lq_A = implied_inductances()
    for key in ("Rs", "psim"):
        rc[f"ch4.table43_{key}"] = Recomputed(elec[key], depends_on=("ch4.per_unit",))
    for key, implied in (("Ld", Ld_A), ("Lq", Lq_A)):
        rc[f"ch4.table43_{key}"] = Recomputed(
            elec[key],
            depends_on=("ch4.per_unit",),
            note=f"The data sheet gives {fmt_num(elec[key], 4)} (3.2 mH line-to-line, one inductance for both axes); "
            f"the printed A and B of §4.4.4 imply {fmt_num(implied, 4)}, about 10 times the printed value "
            "(see ch4.table43_vs_4_57a).",
        )
    cands = pm.inertia_candidates(machine, pm.bases_from_table_4_2())
    best = min(cands.items(), key=lambda kv: abs(kv[1] - 109.3))
    rc["ch4.table43_Jm"] = Recomputed(
        best[1],
        depends_on=("ch4.per_unit",),
        note=f"No combination of {len(cands)} usual base definitions gives 109.3; the "
        f"closest is {fmt_num(best[1], 4)} ({best[0]}). The thesis does not state "
        "its inertia base.",
    )
    rc["ch4.table43_Bm"] = Recomputed(None, note="Table 4.1 gives no friction coefficient, so B_m cannot be derived.")
    return rc


def implied_inductances() -> tuple[float, float]:
    """L_d, L_q implied by the printed A and B of §4.4.4 (means of the entries that contain them).

    Returns
    -------
    (float, float)
        L_d and L_q.
    """
    A, B = printed("A"), printed("B")
    Rs = 0.037
    Ld = np.mean([Rs / -A[0, 0], 1 / B[0, 0]])
    Lq = np.mean([Rs / -A[1, 1], 1 / -A[1, 2], 1 / B[1, 1]])
    return float(Ld), float(Lq)


def _abd(Ld: float, Lq: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = dict(pm.printed_table("4.3"), Ld=Ld, Lq=Lq)
    return pm.state_space(pm.per_unit_from_table_4_3(t), 1e-4, 1e-4)


def _excess(M: np.ndarray, name: str) -> float:
    """max(|M − printed| − half-unit of the printed digits, 0): zero when M rounds to the print."""
    return float(np.max(np.maximum(np.abs(M - printed(name)) - half_units(name), 0.0)))


def matrix_claims() -> dict[str, Recomputed]:
    """A, B, D of (4.57a) from Table 4.3 as printed, and whether Table 4.3 is what §4.4.4 used.

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    t43 = pm.printed_table("4.3")
    A, B, D = _abd(t43["Ld"], t43["Lq"])
    Ld_A, Lq_A = implied_inductances()
    Ai, Bi, Di = _abd(round(Ld_A, 2), round(Lq_A, 2))
    rc = {
        "ch4.A": Recomputed(A, note="(4.57a) with Table 4.3 as printed; see ch4.table43_vs_4_57a."),
        "ch4.B": Recomputed(B, note="(4.57a) with Table 4.3 as printed; see ch4.table43_vs_4_57a."),
        "ch4.D": Recomputed(D),
    }
    printed_excess = max(_excess(A, "A"), _excess(B, "B"))
    implied_excess = max(_excess(Ai, "A"), _excess(Bi, "B"), _excess(Di, "D"))
    from .ch4_intervals import table43_intervals

    boxes = table43_intervals()
    disjoint = [k for k, (_, _, d) in boxes.items() if d]
    if (printed_excess > 0) != bool(disjoint):  # the two computations must agree for an erratum
        printed_excess = 0.0
    rc["ch4.table43_vs_4_57a"] = Recomputed(
        printed_excess == 0.0,
        display=(
            f"(4.57a) with Table 4.3 as printed gives A = {fmt_matrix(A, 5)}, B = {fmt_matrix(B, 5)}: "
            f"off the printed A, B by up to {fmt_num(printed_excess, 3)} beyond their rounding; with "
            f"L_d = {fmt_num(round(Ld_A, 2))}, L_q = {fmt_num(round(Lq_A, 2))} every entry of the printed A, B, D "
            + ("follows" if implied_excess == 0 else f"is off by {fmt_num(implied_excess, 3)}")
        ),
        residual_printed={"(4.57a) against the printed A, B": printed_excess},
        residual_recomputed={"(4.57a) against the printed A, B": implied_excess},
        checked_by=(
            f"(4.57a) evaluated on Table 4.3 against the printed A, B with the half-unit rule: excess "
            f"{fmt_num(printed_excess, 3)}",
            f"interval arithmetic on Table 4.3's and the printed A, B's digits (ch4_intervals): "
            f"{len(disjoint)} of {len(boxes)} entries disjoint ({', '.join(disjoint)})",
        )
        if disjoint
        else (),
        note="Table 4.3's L_d, L_q are a tenth of the values the printed matrices use.",
    )
    return rc
