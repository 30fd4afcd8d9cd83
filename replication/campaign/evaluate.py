"""Every claim one drawn case can test: the design's outcome against what its construction
guarantees, each condition against the direct oracle, the design's fixed modes or certificate,
and the invariance under a change of basis.
"""

from __future__ import annotations

import numpy as np

from ..conditions import Role
from ..families import FAMILIES, Case
from ..families.violations import NEAR_AXIS_MODES
from ..tolerances import LMI_MARGIN
from .oracles import independent_detectability, lyapunov_decreases, multiset_contains, thesis_form
from .tally import Tally

__all__ = ["DECIDED", "EXPECTED", "evaluate_case", "deciding_decisions"]


def _outcome(spec, system):
    from ..errors import NotCertified, NumericallyUnreliable, ObserverDoesNotExist
    from ..observers import core

    try:
        return "exists", core.design(spec, system)
    except (ObserverDoesNotExist, NotCertified) as exc:  # NotCertified: the Ch. 5 LMI (role LMI)
        c = exc.condition
        role = c.role.name.lower()
        return (role if c.reliable else f"{role} (exact)" if c.exact_holds is not None else f"{role} (fragile)"), None
    except NumericallyUnreliable:
        return "unreliable", None
    except Exception as exc:  # noqa: BLE001 — an internal error is a finding, recorded with its data
        return f"error: {type(exc).__name__}: {exc}", None


#: outcomes decided reliably in floating point
DECIDED = ("exists", "solvability", "detectability", "lmi")
#: outcomes that agree with what a family guarantees ("unreliable": refused as unreliable, or
#: settled in exact arithmetic with the floating-point decision flagged as fragile)
EXPECTED = {
    "exists": ("exists",),
    "solvability": ("solvability",),
    "detectability": ("detectability",),
    "lmi": ("lmi",),
    "unreliable": ("unreliable", "detectability (exact)"),
    "any": ("exists", "lmi"),
}


def _expected_outcome(case: Case, got: str) -> bool | None:
    """Whether ``got`` is what the family guarantees; None where the construction decides nothing.

    A Lipschitz system of the near-axis family whose fixed mode λ is stable, |Re λ| ≤ 5e-9,
    can be refused by the LMI: on λ's eigenvector the LMI's (1,1) block gives t ≤ |Re λ|/γ²
    (as for :data:`replication.families.lipschitz.LMI_GAMMA_FACTOR`).  That proves
    infeasibility at LMI_MARGIN only when max |NEAR_AXIS_MODES|/γ² < LMI_MARGIN; for a
    smaller γ the construction does not say.
    """
    if got in EXPECTED[case.expect]:
        return True
    if FAMILIES[case.kind].lmi and case.family == "near-axis" and got == "lmi":
        bound = max(abs(m) for m in NEAR_AXIS_MODES) / case.system.gamma**2
        return True if bound < LMI_MARGIN else None
    return False


def evaluate_case(case: Case, tally: Tally, dist: dict) -> None:
    """Every claim one drawn system can test (module docstring), recorded in ``tally``.

    Parameters
    ----------
    case : Case
    tally : Tally
    dist : dict
        Counters of what was drawn, filled in.
    """
    from ..observers import core

    fam, s, kind = FAMILIES[case.kind], case.system, case.kind
    spec = fam.spec
    out, d = _outcome(spec, s)
    k = s.p - case.r_tilde
    dist["outcome: " + out.split(":")[0]] = dist.get("outcome: " + out.split(":")[0], 0) + 1
    dist[f"p - r~ = {k}"] = dist.get(f"p - r~ = {k}", 0) + 1
    role = out.split(" (")[0]
    got = out if case.expect == "unreliable" else role
    tally.record(
        f"{kind}: {case.family} gives {case.expect}",
        f"the design's outcome for the {case.family} family is what its construction guarantees "
        f"({' or '.join(EXPECTED[case.expect])}"
        + (
            ", or the LMI refused where t <= |Re lambda|/gamma^2 < LMI_MARGIN proves it infeasible)"
            if fam.lmi and case.family == "near-axis"
            else ")"
        ),
        _expected_outcome(case, got),
        s,
        f"outcome {out}",
    )
    if case.expect in ("solvability", "detectability", "lmi") and role == case.expect:
        tally.record(
            f"{kind}: a violation by construction is a reliable refusal",
            "the refused condition of a clear violation is flagged reliable (not fragile)",
            not out.endswith("(fragile)"),
            s,
            f"outcome {out}",
        )
    sx, rt = thesis_form(s)
    ds = fam.direct(sx, rt)
    ind = independent_detectability(ds, rt)
    try:
        conds = core.conditions(spec, s)
    except Exception as exc:  # noqa: BLE001 — recorded as a disagreement with its data
        tally.record(
            f"{kind}: conditions() runs",
            "conditions() returns for every drawn system",
            False,
            s,
            f"{type(exc).__name__}: {exc}",
        )
        conds = []
    for c in conds:
        _record_condition(tally, kind, c, ds, ind, s)
    deciding = [c for c in conds if c.decides and c.role is Role.DETECTABILITY]
    if ds.solvable and k == 1 and deciding:
        agree = None if not deciding[0].reliable else ds.hurwitz_n22_exists(rt) == deciding[0].holds
        tally.record(
            f"{kind}: p - r~ = 1, direct",
            "for p - r~ = 1 the direct solution decides a Hurwitz N22 as the deciding detectability form does",
            agree,
            s,
        )
    if d is not None:
        _record_design(tally, case, d, ind, dist)
    if case.transforms and not fam.lmi:
        out_b, d_b = _outcome(spec, case.base)
        same = out_b == out and (
            d is None
            or multiset_contains(d.fixed_modes, d_b.fixed_modes)
            and len(d.fixed_modes) == len(d_b.fixed_modes)
        )
        decided = out in DECIDED and out_b in DECIDED  # both decided reliably in floating point
        tally.record(
            f"{kind}: change of basis",
            "a change of state, output, input (and equation) basis keeps the "
            "outcome and the fixed modes of N22 (when both are decided reliably in floating point)",
            same if decided else None,
            s,
            f"{out_b} -> {out}",
        )
    elif case.transforms:  # the LMI is not invariant: f's Lipschitz constant changes with the bases
        before, after = _condition_a(core.conditions(spec, case.base)), _condition_a(conds)
        tally.record(
            f"{kind}: change of basis",
            "a change of state, output or input basis keeps Condition A "
            "(the deciding solvability and, when solvable, detectability forms)",
            None if None in before + after else before == after,
            s,
            f"{before} -> {after}",
        )


def deciding_decisions(conds) -> tuple:
    """(role, decision) of the deciding solvability and detectability forms: the exact decision
    when there is one, the floating-point one when it is reliable, else None.

    Parameters
    ----------
    conds : iterable of Condition

    Returns
    -------
    tuple of (str, bool or None)
        The role's name and its decision.
    """
    return tuple(
        (c.role.name, c.exact_holds if c.exact_holds is not None else c.holds if c.reliable else None)
        for c in conds
        if c.decides and c.role in (Role.SOLVABILITY, Role.DETECTABILITY)
    )


def _condition_a(conds) -> tuple:
    d = dict(deciding_decisions(conds))
    solv = d.get("SOLVABILITY")
    return solv, (d.get("DETECTABILITY") if solv else False)


def _record_condition(tally, kind, c, ds, ind, s) -> None:
    if c.role is Role.SOLVABILITY:
        agree = (c.holds == ds.solvable) if c.reliable else None
        tally.record(
            f"{kind}: {c.label} iff solvable",
            f"{c.label} ({c.form.name.lower()}) holds iff Theorem 1's "
            "equations have a solution (direct Kronecker solve)",
            agree,
            s,
            f"{c.label} {'holds' if c.holds else 'fails'}, direct: {'solvable' if ds.solvable else 'unsolvable'}",
        )
    elif c.role is Role.DETECTABILITY and ds.solvable:
        agree = (c.holds == ind["exists"]) if (c.reliable and ind["reliable"]) else None
        tally.record(
            f"{kind}: {c.label} iff Hurwitz N22",
            f"given solvability, {c.label} ({c.form.name.lower()}) holds "
            "iff some N22 is Hurwitz (PBH on the direct solution set)",
            agree,
            s,
            f"{c.label} {'holds' if c.holds else 'fails'}, direct: Hurwitz N22 "
            f"{'exists' if ind['exists'] else 'does not exist'}",
        )


def _record_design(tally, case, d, ind, dist) -> None:
    kind, s = case.kind, case.system
    k = s.p - d.r_tilde
    if not FAMILIES[kind].lmi:
        fixed = len(d.fixed_modes)
        ok = fixed == ind["fixed"] and (
            case.planted_N22 is None or multiset_contains(np.linalg.eigvals(case.planted_N22), d.fixed_modes)
        )
        tally.record(
            f"{kind}: fixed modes",
            "the design's fixed modes are as many as the direct solution set's and are eigenvalues of the planted N22",
            ok,
            s,
            f"design {len(d.fixed_modes)}, direct {ind['fixed']}",
        )
    else:
        fixed = ind["fixed"] or 0
        if k:
            tally.record(
                f"{kind}: certificate",
                "a feasible LMI makes V = e1' R e1 decrease on the surface for every "
                "f with |f~| <= gamma |e1| (from the returned N, P, R, beta1, beta2)",
                lyapunov_decreases(d, s),
                s,
            )
    key = (
        "movable and fixed" if fixed and k - fixed else "movable only" if k - fixed else "fixed only" if k else "empty"
    )
    dist[f"N22: {key}"] = dist.get(f"N22: {key}", 0) + 1
