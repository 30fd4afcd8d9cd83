"""§4.4.4: the observer design for the PMSM, recomputed from the matrices as printed.

Every printed quantity is recomputed by the Chapter 4 spec from the printed A, B, C, D, L
(with the thesis' choices: pole −0.15, Z1 = 0, Moore–Penrose inverses, the minimum-norm
Z2 of pole placement).  Where a printed value disagrees, the evidence is of two kinds:

* **attainability** — the printed matrix is fixed and the other unknowns of Theorem 1's
  linear equations ((4.17), (4.19), with P = L − E C, K = J − N E) are solved for: a
  least-squares residual larger than any rounding of the printed digits could cause
  proves that *no* observer for the printed system has that matrix, whatever the free
  choices (:func:`attainability`);
* **consistency** — the relations §4.4.4 uses (N22 = F22 − Z2 G2, P = L − E C, H = P B,
  J = K + N E, P D = 0, P A − N P − J C = 0) evaluated with the printed values, against
  the first-order rounding allowance of their printed digits (:func:`consistency`).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..claims import ChoiceCheck, Recomputed, load, parse_matrix, printed_matrix
from ..formatting import fmt_matrix, fmt_num
from ..observers import unknown_input
from ..systems import UnknownInputSystem
from ..tolerances import FIT_RANK_RTOL, FIT_STRUCTURAL
from ._common import matrix_claim

__all__ = [
    "printed",
    "half_units",
    "system",
    "design",
    "theorem1_system",
    "attainability_evidence",
    "consistency",
    "design_claims",
    "consistency_claims",
]

CH = "ch4"
#: the pole chosen for N22 in §4.4.4 and the sliding gain of §4.4.5 (choices of the thesis)
POLE, GAMMA1 = -0.15, 1e-4


def printed(name: str) -> np.ndarray:
    """The printed value of ``ch4.<name>`` (transcribed once, in ch4.toml).

    Parameters
    ----------
    name : str
        The claim's name within Chapter 4 (``A``, ``N``, ``F22``, …).

    Returns
    -------
    ndarray
    """
    return printed_matrix(CH, f"{CH}.{name}")


def half_units(name: str) -> np.ndarray:
    """Half a unit of the last printed digit of each entry of ``ch4.<name>`` — the rounding a
    printed entry can carry.  Entries printed as integers (0, 1) are structural and exact,
    and so are the entries n_d = n_q = 0.0001 of D, which §4.4.4 gives exactly.

    Parameters
    ----------
    name : str
        The claim's name within Chapter 4 (``A``, ``N``, ``F22``, …).

    Returns
    -------
    ndarray
        The half-units, of the printed value's shape (0 where exact).
    """
    claim = next(c for c in load(CH) if c.id == f"{CH}.{name}")
    text = claim.printed if claim.printed.strip().startswith("[") else f"[{claim.printed}]"
    _, h, integer, _ = parse_matrix(text)
    h = np.where(integer, 0.0, h)
    if name == "D":
        h[:2] = 0.0  # n_d = n_q = 0.0001 exactly ("with n_d = n_q = 0.0001")
    return h


def system() -> UnknownInputSystem:
    """(4.57a), (4.58) with the matrices as printed in §4.4.4.

    Returns
    -------
    UnknownInputSystem
    """
    return UnknownInputSystem.from_matrices(*(printed(k) for k in ("A", "B", "C", "D", "L")))


def design(sys_: UnknownInputSystem):
    """The Design Algorithm with the thesis' choices (pole −0.15, Z1 = 0, Γ1 = 0.0001).

    Parameters
    ----------
    sys_ : UnknownInputSystem
        The system (4.57a), (4.58) (:func:`system`).

    Returns
    -------
    ObserverDesign
    """
    return unknown_input.design(sys_, poles=[POLE], sliding_gain=GAMMA1)


# --------------------------------------------------------------- attainability
def theorem1_system(sys_: UnknownInputSystem):
    """Theorem 1's linear equations for the printed system with P and H as unknowns too:
    N L + E C A + K C = L A (4.17), E C D = L D (4.19), E C + P = L (4.24), E C B + H = L B (4.25).

    Parameters
    ----------
    sys_ : UnknownInputSystem
        The system (4.57a), (4.58) (:func:`system`).

    Returns
    -------
    (list, dict)
        The equations and the unknowns' shapes, as :func:`replication.direct.solve_direct` takes them.
    """
    eqs, shapes = direct.unknown_input_equations(sys_)
    p = sys_.p
    shapes = {**shapes, "P": (p, sys_.n), "H": (p, sys_.B.shape[1])}
    eqs = list(eqs) + [
        ([("E", sys_.C), ("P", np.eye(sys_.n))], sys_.L),
        ([("E", sys_.C @ sys_.B), ("H", np.eye(sys_.B.shape[1]))], sys_.L @ sys_.B),
    ]
    return eqs, shapes


def attainability_evidence(sys_: UnknownInputSystem, name: str) -> tuple[dict, str]:
    """For a printed E, K, N, P or H: the certificate of :func:`direct.fixed_residual_certificate`
    as residuals for the verdict rules (the excess over the rounding allowance) and a sentence.

    Parameters
    ----------
    sys_ : UnknownInputSystem
        The system (4.57a), (4.58) (:func:`system`).
    name : str
        The claim's name within Chapter 4 (``A``, ``N``, ``F22``, …).

    Returns
    -------
    (dict, str)
        The residual (the excess) by its label, and the sentence for the evidence.
    """
    eqs, shapes = theorem1_system(sys_)
    rho, allow = direct.fixed_residual_certificate(sys_.p, eqs, shapes, {name: printed(name)}, {name: half_units(name)})
    excess = max(rho - allow, 0.0)
    text = (
        f"With the printed {name} held fixed, Theorem 1's equations (4.17), (4.19), (4.24), (4.25) for the printed "
        f"system leave a least-squares residual {rho:.3g} (2-norm) that no rounding of the printed digits of {name} "
        f"can remove beyond {allow:.2g}: "
        + (
            "no observer for the printed system has this matrix, whatever Z1, Z2 and the generalized inverses."
            if excess > 0
            else "the printed value is attainable within its rounding (it may belong to a solution "
            "with other free choices)."
        )
    )
    return {f"(4.17)-(4.25) with the printed {name}": excess}, text


# ------------------------------------------------------------------ consistency
def consistency(relation, names: tuple[str, ...]) -> tuple[float, float]:
    """(max |relation(printed)|, its largest excess over the first-order rounding allowance) for a
    relation among printed values.

    The allowance is Σ_k |∂R/∂p_k| h_k over every printed entry p_k with half-unit h_k
    (derivatives by a symmetric difference of size h_k; the relations are at most
    bilinear, so this is exact to second order in h).

    Parameters
    ----------
    relation : callable
        The relation's residual as a function of the printed matrices, passed by name.
    names : tuple of str
        The printed matrices it reads.

    Returns
    -------
    (float, float)
        The largest residual entry, and the largest excess of an entry over its allowance (0: the
        relation holds within the printed rounding).
    """
    vals = {k: printed(k) for k in names}
    R0 = np.asarray(relation(**vals), dtype=float)
    allow = np.zeros_like(R0)
    for k in names:
        h = half_units(k)
        for idx in np.ndindex(vals[k].shape):
            if h[idx] == 0:
                continue
            up, dn = dict(vals), dict(vals)
            up[k] = vals[k].copy()
            up[k][idx] += h[idx]
            dn[k] = vals[k].copy()
            dn[k][idx] -= h[idx]
            allow += np.abs(np.asarray(relation(**up)) - np.asarray(relation(**dn))) / 2
    excess = np.maximum(np.abs(R0) - allow, 0.0)
    return float(np.max(np.abs(R0))), float(np.max(excess))


RELATIONS = {
    "ch4.consistent_N22": (lambda N22, F22, Z2, G2: N22 - (F22 - Z2 @ G2), ("N22", "F22", "Z2", "G2")),
    "ch4.consistent_N21": (lambda N21, F21, Z2, G1: N21 - (F21 - Z2 @ G1), ("N21", "F21", "Z2", "G1")),
    "ch4.consistent_N1": (lambda N11, N12, G1, G2: np.hstack([N11 + G1[:1], N12 + G2[:1]]), ("N11", "N12", "G1", "G2")),
    "ch4.consistent_P": (lambda P, L, E, C: P - (L - E @ C), ("P", "L", "E", "C")),
    "ch4.consistent_H": (lambda H, P, B: H - P @ B, ("H", "P", "B")),
    "ch4.consistent_J": (lambda J, K, N, E: J - (K + N @ E), ("J", "K", "N", "E")),
    "ch4.consistent_PD": (lambda P, D: P @ D, ("P", "D")),
    "ch4.consistent_4_17": (lambda P, A, N, J, C: P @ A - N @ P - J @ C, ("P", "A", "N", "J", "C")),
}


def consistency_claims(des) -> dict[str, Recomputed]:
    """One claim per relation of :data:`RELATIONS`, with the recomputed design's residual beside it.

    Parameters
    ----------
    des : ObserverDesign
        The recomputed design (:func:`design`).

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    ours = {
        "ch4.consistent_N22": lambda d: d.N_blocks[1:, 1:] - (d.F22 - d.Z2 @ d.G2),
        "ch4.consistent_N21": lambda d: d.N_blocks[1:, :1] - (d.F21 - d.Z2 @ d.G1),
        "ch4.consistent_N1": lambda d: d.N_blocks[:1] - np.hstack([d.F11, d.F12]),
        "ch4.consistent_P": lambda d: d.P - (d.system.L - d.E @ d.system.C),
        "ch4.consistent_H": lambda d: d.H - d.P @ d.system.B,
        "ch4.consistent_J": lambda d: d.J - (d.K + d.N @ d.E),
        "ch4.consistent_PD": lambda d: d.P @ d.system.D,
        "ch4.consistent_4_17": lambda d: d.P @ d.system.A - d.N @ d.P - d.J @ d.system.C,
    }
    from .ch4_intervals import relation_excludes_zero

    out = {}
    for cid, (rel, names) in RELATIONS.items():
        size, excess = consistency(rel, names)
        box = relation_excludes_zero(rel, names)
        own = float(np.max(np.abs(ours[cid](des))))
        agree = (excess > 0) == box["inconsistent"]
        note = (
            None
            if excess == 0 and agree
            else (
                "The printed values violate the relation by more than their rounding allows."
                if agree
                else "The first-order allowance and the interval evaluation disagree, "
                "so the printed values are not shown inconsistent."
            )
        )
        out[cid] = Recomputed(
            excess == 0.0,
            display=f"max |residual| {fmt_num(size, 3)} with the printed values; beyond their rounding: "
            f"{fmt_num(excess, 3)} (recomputed design: {own:.1e})",
            residual_printed={cid: excess if agree else 0.0},
            residual_recomputed={cid: own},
            note=note,
            checked_by=(
                f"first-order rounding allowance of the printed digits (consistency): excess {fmt_num(excess, 3)}",
                f"interval arithmetic over the printed digits (mpmath.iv, ch4_intervals): "
                f"{len(box['entries'])} residual entr{'y' if len(box['entries']) == 1 else 'ies'} exclude 0, by up "
                f"to {fmt_num(box['worst'], 3)}",
            )
            if excess > 0 or box["inconsistent"]
            else (),
        )
    return out


# -------------------------------------------------------------- the printed design
def design_claims(sys_, des) -> dict[str, Recomputed]:
    """The quantities printed in §4.4.4, recomputed from the printed system.

    Parameters
    ----------
    sys_ : UnknownInputSystem
        The system (4.57a), (4.58) (:func:`system`).
    des : ObserverDesign
        Its design (:func:`design`).

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    rc: dict[str, Recomputed] = {}
    conds = {c.label: c for c in unknown_input.conditions(sys_, exact=True)}
    from ._common import cond_claim

    rc["ch4.cond_4_45"] = cond_claim(conds["(4.45)"])
    rc["ch4.cond_4_48"] = cond_claim(conds["(4.48)"])
    rc["ch4.G"] = matrix_claim(des.G)
    rc["ch4.K_surface"] = matrix_claim(des.K_surface)
    rc["ch4.pole"] = Recomputed(list(des.n22_eigenvalues))
    rc["ch4.dim_e"] = matrix_claim([[des.r_tilde, sys_.p - des.r_tilde]])
    for k in ("F22", "G2", "F21", "G1", "Z2"):
        rc[f"ch4.{k}"] = matrix_claim(des.blocks[k], depends_on=("ch4.pinv",), note=_intermediate_note(k))
    Nb = des.N_blocks
    for k, blk in (("N22", Nb[1:, 1:]), ("N21", Nb[1:, :1]), ("N11", Nb[:1, :1]), ("N12", Nb[:1, 1:]), ("N", Nb)):
        rc[f"ch4.{k}"] = _with_attainability(sys_, "N", matrix_claim(blk, depends_on=("ch4.pinv",)), k)
    for k in ("E", "K", "P", "H"):
        rc[f"ch4.{k}"] = _with_attainability(sys_, k, matrix_claim(des.matrices[k], depends_on=("ch4.pinv",)), k)
    rc["ch4.J"] = matrix_claim(
        des.J,
        depends_on=("ch4.pinv",),
        note="J = K + N E is bilinear in the unknowns; see ch4.consistent_J and ch4.consistent_4_17.",
    )
    rc["ch4.one_current"] = one_current_claim(sys_, des)
    return rc


def _intermediate_note(k: str) -> str:
    return (
        f"{k} is an intermediate quantity of the parametrization (it depends on the generalized inverses), so "
        "no Theorem 1 equation can show the printed value wrong; the printed intermediate quantities reproduce "
        "from another model than the printed A, B, D (ch4.finding.printed_model)."
    )


def _with_attainability(sys_, name: str, rc: Recomputed, shown: str) -> Recomputed:
    res, text = attainability_evidence(sys_, name)
    if name in ("E", "P", "H") and shown == name:
        res, rc.checked_by = _second_row_check(name, res)
        rc.choices = ChoiceCheck(
            "Z1, Z2 and the generalised inverses",
            "the attainability certificate solves Theorem "
            "1's equations over all of them, and the second row is fixed whatever they are",
            analytic=True,
        )
    rc.residual_printed = res
    rc.residual_recomputed = {k: 0.0 for k in res}  # the recomputed design satisfies (4.17), (4.19) (verified)
    rc.evidence = text if shown == name else f"For N as a whole: {text}"
    attainable = all(v == 0.0 for v in res.values())
    if rc.note is None and attainable:
        rc.note = (
            f"The printed {name} is attainable within its rounding (evidence): the difference can come from the "
            "free choices (Z2, the generalized inverses), so it is not shown wrong."
        )
    if shown != name:
        rc.residual_printed = None  # a block alone is not tested; the note says what the whole N shows
        rc.note = "A block of N: what the printed N as a whole shows is in ch4.N."
    return rc


def _second_row_check(name: str, res: dict) -> tuple[dict, tuple[str, ...]]:
    """The closed form of the printed matrix's second row (:func:`ch4_intervals.second_row_intervals`)
    as the second computation beside the attainability certificate; an erratum needs both."""
    from .ch4_intervals import second_row_intervals

    sr = second_row_intervals()[name]
    excess = max(res.values())
    if (excess > 0) != sr["unattainable"]:
        return {k: 0.0 for k in res}, ()
    if excess == 0:
        return res, ()
    lo, hi = sr["closed"][0]
    return res, (
        f"least-squares attainability certificate of Theorem 1's equations with the printed {name} fixed "
        f"(replication.direct): residual beyond rounding {fmt_num(excess, 3)}",
        f"closed form of its second row from the printed A, D and N22 ((4.17) third column, (4.19)), in interval "
        f"arithmetic: {name}[2,1] in [{fmt_num(lo, 5)}, {fmt_num(hi, 5)}], printed {fmt_num(sr['printed'][0][0], 6)}",
    )


def one_current_claim(sys_, des) -> Recomputed:
    """'A reduced order observer which uses only one current information': is there any
    solution of Theorem 1's equations whose E and K (hence J = K + N E) ignore i_d?"""
    e1 = np.array([[1.0], [0.0]])
    eqs, shapes = direct.unknown_input_equations(sys_)
    eqs = list(eqs) + [([("E", e1)], np.zeros((sys_.p, 1))), ([("K", e1)], np.zeros((sys_.p, 1)))]
    sol = direct.solve_direct(sys_.p, eqs, shapes, des.r_tilde)
    return Recomputed(
        bool(sol.solvable),
        residual_printed={"(4.17), (4.19) with E e1 = K e1 = 0": sol.residual},
        residual_recomputed={"(4.17), (4.19) with E e1 = K e1 = 0": 0.0},
        display=(
            "a solution with E e1 = K e1 = 0 exists"
            if sol.solvable
            else f"no solution ignores i_d (least-squares residual {sol.residual:.2g} with E e1 = K e1 = 0); "
            f"the design's J = {fmt_matrix(des.J, 4)} and E = {fmt_matrix(des.E, 4)} use both currents"
        ),
        note=None
        if sol.solvable
        else "The sliding surface uses only i_q, but the observer's input "
        "terms J y and E y need i_d as well, because the unknown input enters i_d through n_d = 0.0001.",
    )


# ------------------------------------------------- what the printed quantities come from
#: the intermediate quantities §4.4.4 prints, fitted at once by :func:`printed_model_fit`
FIT_GROUPS = ("F22", "G2", "Z2", "N22", "F21", "G1", "N21", "N11", "N12", "E", "K", "P", "H", "J")
#: the parameters fitted: the per-unit machine (n_p = 3 of Table 4.1 kept) and the third entry of D,
#: d3 (printed −0.0091, i.e. −1/J_m); n_d = n_q = 0.0001 are kept as printed
FIT_PARAMS = ("R_s", "L_d", "L_q", "psi_m", "J_m", "B_m", "d3")
#: n_d = n_q as printed ("with n_d = n_q = 0.0001")
FIT_ND = 1e-4


def fit_model(theta) -> dict:
    """A, B, C, D, L for fitted parameters ``theta`` (:data:`FIT_PARAMS`): (4.57a) with the machine
    of ``theta`` and D = [n_d; n_q; d3]."""
    from . import pmsm_data as pm

    *machine, d3 = theta
    A, B, D = pm.state_space(pm.PerUnit(*machine, n_p=3), FIT_ND, FIT_ND)
    D[2, 0] = d3
    return dict(A=A, B=B, C=printed("C"), D=D, L=printed("L"))


def _fit_quantities(theta) -> dict:
    d = design(UnknownInputSystem.from_matrices(**fit_model(theta)))
    Nb = d.N_blocks
    q = {k: d.blocks[k] for k in ("F22", "G2", "F21", "G1", "Z2")}
    q.update(N22=Nb[1:, 1:], N21=Nb[1:, :1], N11=Nb[:1, :1], N12=Nb[:1, 1:], J=d.J)
    q.update({k: d.matrices[k] for k in ("E", "K", "P", "H")})
    return q


def _fit_errors(theta, target: dict) -> dict:
    """Group → errors of the design for ``theta`` against the printed entries, in half-units of
    their last printed digit (``target``: group → (printed, half-units); entries printed as exact
    integers must match to FIT_STRUCTURAL)."""
    q = _fit_quantities(theta)
    return {
        k: ((np.asarray(q[k], dtype=float).reshape(v.shape) - v) / np.where(h > 0, h, FIT_STRUCTURAL)).ravel()
        for k, (v, h) in target.items()
    }


def fit_start() -> np.ndarray:
    """A starting point from closed forms of the design's structure on printed entries only:
    H = P B gives L_d = P11/H11, L_q = P12/H12; G2 ∝ [1, −1, R_s/L_d, 0] with G2[0] =
    (ψ_m/L_q)/(2 + (R_s/L_d)²) gives R_s, ψ_m; P2 D = 0 (4.19) gives d3 = n_d (E21 + E22); the
    third column of (4.17) gives B_m/J_m = E22 ψ_m/L_q − N22; J_m from Table 4.3."""
    P, H, G2, E, N22 = (printed(k) for k in ("P", "H", "G2", "E", "N22"))
    Ld, Lq = P[0, 0] / H[0, 0], P[0, 1] / H[0, 1]
    a = G2[2, 0] / G2[0, 0]  # R_s/L_d
    Rs, psi = a * Ld, G2[0, 0] * (2 + a * a) * Lq
    from . import pmsm_data as pm

    Jm = pm.printed_table("4.3")["Jm"]
    Bm = (E[1, 1] * psi / Lq - N22[0, 0]) * Jm
    return np.array([Rs, Ld, Lq, psi, Jm, Bm, FIT_ND * (E[1, 0] + E[1, 1])])


def printed_model_fit() -> dict:
    """Search for the model the printed intermediate quantities of §4.4.4 come from.

    The parameters of :data:`FIT_PARAMS` are fitted so that the same design algorithm with the
    thesis' choices (pole −0.15, Z1 = 0, Moore–Penrose inverses, minimum-norm Z2) reproduces
    every printed group of :data:`FIT_GROUPS` at once: least squares
    (``scipy.optimize.least_squares``; log-parameters, d3 through its magnitude) on the errors
    in half-units of the printed digits, from :func:`fit_start`.

    Returns
    -------
    dict
        theta (the fitted parameters), worst (group → largest |error| in half-units; ≤ 1 means
        the group reproduces), reproduces (every group does), entries (how many), rank and
        condition of the fit's Jacobian (local uniqueness), table43 (parameter → (fitted,
        printed)), A, B, D of the fitted model and their largest relative difference from the
        printed ones (ABD), nfev.
    """
    from scipy.optimize import least_squares

    from . import pmsm_data as pm

    target = {k: (printed(k), half_units(k)) for k in FIT_GROUPS}
    sign = np.array([1, 1, 1, 1, 1, 1, -1.0])  # d3 < 0

    def residual(log_theta):
        return np.concatenate(list(_fit_errors(sign * np.exp(log_theta), target).values()))

    sol = least_squares(residual, np.log(sign * fit_start()))
    theta = sign * np.exp(sol.x)
    err = _fit_errors(theta, target)
    worst = {k: float(np.max(np.abs(v))) for k, v in err.items()}
    sv = np.linalg.svd(sol.jac, compute_uv=False)
    t43 = pm.printed_table("4.3")
    printed_t = [t43[k] for k in ("Rs", "Ld", "Lq", "psim", "Jm", "Bm")] + [float(printed("D")[2, 0])]
    m = fit_model(theta)
    abd = {k: float(np.max(np.abs(m[k] - printed(k))) / np.max(np.abs(printed(k)))) for k in ("A", "B", "D")}
    return dict(
        theta=dict(zip(FIT_PARAMS, theta)),
        worst=worst,
        reproduces=bool(max(worst.values()) <= 1.0),
        entries=sum(v.size for v in err.values()),
        rank=int(np.sum(sv > sv[0] * FIT_RANK_RTOL)),
        condition=float(sv[0] / sv[-1]),
        table43=dict(zip(FIT_PARAMS, zip(theta, printed_t))),
        ABD=abd,
        model=m,
        nfev=int(sol.nfev),
    )
