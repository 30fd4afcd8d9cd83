"""The special cases: §4.3 with L = I_n (the matching condition (4.51), the observability
condition (4.52), Utkin's observer) and Corollaries 1–3 of §6.3, drawn and checked against existence.
"""

from __future__ import annotations

import numpy as np

from ..conditions import Role
from ..errors import InvalidSystem
from ..families import FAMILIES
from ..families.blocks import full_rank_rows, output_matrix
from ..systems import DescriptorSystem
from .oracles import independent_detectability, pbh_detectable, thesis_form
from .tally import Tally

__all__ = ["draw_identity_functional", "draw_unknown_input_form", "evaluate_identity_functional", "evaluate_corollary"]


def draw_identity_functional(src, with_D: bool):
    """A system (4.1) with L = I_n (the special cases after the Design Algorithm of §4.3):
    A free, C = [X I_r] (r < n) or I_n, D free with q ≤ r columns (none when not ``with_D``).

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    with_D : bool

    Returns
    -------
    UnknownInputSystem

    Raises
    ------
    Reject
        Through ``src.reject()``.
    """
    from ..systems import UnknownInputSystem

    n = src.integer(2, 4)
    r = src.integer(1, n)
    q = src.integer(1, min(r, 2)) if with_D else 0
    C = output_matrix(src, r, n) if r < n else np.eye(n)
    D = src.matrix(n, q)
    if q and r < n and src.integer(0, 2) == 0:  # an unknown input C does not see: the matching condition fails
        j = src.integer(0, n - r - 1)
        D[:, 0] = np.concatenate([np.eye(n - r)[j], -C[:, : n - r][:, j]])  # C [e_j; -X e_j] = X e_j - X e_j = 0
    try:
        return UnknownInputSystem.from_matrices(src.matrix(n, n), src.matrix(n, src.integer(1, 2)), C, D, np.eye(n))
    except InvalidSystem:
        src.reject()


def draw_unknown_input_form(src, case: int, w_deficient: bool = False):
    """A system (6.1) → (6.2) for the special cases of §6.3: case 1 L = I_{n+q}; case 2
    rank [C; L] = n + q; case 3 W of full column rank and a general functional.
    ``w_deficient`` (cases 1, 2) makes W rank deficient, so that (6.58) fails.

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    case : int
        1, 2 or 3.
    w_deficient : bool

    Returns
    -------
    DescriptorSystem

    Raises
    ------
    Reject
        Through ``src.reject()``.
    """
    from .. import linalg

    n = src.integer(1, 3)
    q = src.integer(1, min(2, n))
    r = src.integer(q, n)  # (6.1): rank C̄ = r (so r <= n) and r >= q
    N = n + q
    W = src.matrix(r, q)
    if w_deficient and case < 3:
        W[:, -1] = W[:, 0] if q > 1 else 0.0
    elif linalg.rank_decision(W).rank < q:
        W[:q] += np.eye(q) * (1 + np.abs(W[:q]).sum())  # full column rank (diagonally dominant head)
    Ab, D, Cb = src.matrix(n, n), src.matrix(n, q), output_matrix(src, r, n)
    C = np.hstack([Cb, W])
    if case == 1:
        L = np.eye(N)
    elif case == 2:
        rt = src.integer(0, r)
        L = np.vstack([full_rank_rows(src, rt, r) @ C, src.matrix(N - r, N)]) if N > r else None
        if L is None or linalg.rank_decision(np.vstack([C, L])).rank != N:
            src.reject()
    else:
        p = src.integer(1, N)
        rt = src.integer(max(0, r + p - N), min(r, p)) if max(0, r + p - N) <= min(r, p) else src.reject()
        L = np.vstack([full_rank_rows(src, rt, r) @ C, src.matrix(p - rt, N)])
        if linalg.rank_decision(L).rank != p or linalg.rank_decision(np.vstack([C, L])).rank != r + p - rt:
            src.reject()
    try:
        return DescriptorSystem.from_unknown_input(Ab, src.matrix(n, 1), D, Cb, W, L)
    except InvalidSystem:
        src.reject()


def evaluate_identity_functional(s, tally: Tally) -> None:
    """The special cases of §4.3 with L = I_n (module docstring), recorded in ``tally``.

    Parameters
    ----------
    s : UnknownInputSystem
        With L = I_n.
    tally : Tally
    """
    from .. import linalg
    from ..observers import SPECS, core, unknown_input

    spec = SPECS["unknown-input"]  # §4.3: KIND unknown-input
    conds = {c.label: c for c in core.conditions(spec, s)}
    sc = {c.label: c for c in unknown_input.special_case_conditions(s)}
    exists = all(conds[spec.deciding_labels[role]].holds for role in (Role.SOLVABILITY, Role.DETECTABILITY))
    rel = all(c.reliable for c in conds.values() if c.decides)

    def rec(cid, statement, agree, used):
        tally.record("ch4 L = I: " + cid, statement, agree if rel and all(sc[u].reliable for u in used) else None, s)

    rec(
        "(4.45) iff (4.51)",
        "with L = L2 = I, Theorem 2 (4.45) is the matching condition (4.51)",
        sc["(4.45) with L2 = I"].holds == sc["(4.51)"].holds,
        ["(4.45) with L2 = I", "(4.51)"],
    )
    rec(
        "exists iff (4.45), (4.48) with L2 = I",
        "with L = I the sliding observer exists iff Theorems 2 and 3 hold with L2 = I",
        exists == (sc["(4.45) with L2 = I"].holds and sc["(4.48) with L2 = I"].holds),
        ["(4.45) with L2 = I", "(4.48) with L2 = I"],
    )
    if s.q == 0:
        rec(
            "D = 0: exists iff (C, A) detectable",
            "with L = I and D = 0 an observer exists iff (C, A) is detectable (the Utkin observer's condition)",
            exists == pbh_detectable(s.A, s.C),
            [],
        )
    elif sc["(4.51)"].holds and linalg.rank_decision(s.D).rank == s.q:
        for label in ("(4.52) as printed", "(4.52) with n + q"):
            rec(
                f"(4.48) iff {label}",
                f"given (4.51) and rank D = q, Theorem 3 with L2 = I (4.48) is {label}",
                sc["(4.48) with L2 = I"].holds == sc[label].holds,
                ["(4.48) with L2 = I", label],
            )


def evaluate_corollary(s, case_no: int, tally: Tally) -> None:
    """Corollaries 1–3 of §6.3 against existence (the direct oracle), recorded in ``tally``.

    Parameters
    ----------
    s : DescriptorSystem
        In the form (6.1) → (6.2).
    case_no : int
        1, 2 or 3.
    tally : Tally
    """
    from ..observers import descriptor_corollaries as cor

    sx, rt = thesis_form(s)
    ind = independent_detectability(FAMILIES["descriptor"].direct(sx, rt), rt)  # §6.3: KIND descriptor
    exists = ind["exists"] if ind["reliable"] else None

    def rec(cid, statement, conds):
        agree = None if exists is None else all(c.holds for c in conds) == exists
        tally.record("ch6 " + cid, statement, agree, s)

    if case_no == 1:
        rec(
            "Corollary 1 as printed",
            "Special Case 1 (L = I): (6.58) and (6.59) as printed hold iff an observer exists",
            cor.corollary1_printed(s),
        )
    if case_no == 2:
        rec(
            "Corollary 1 (second) as printed",
            "Special Case 2 (rank [C; L] = n + q): (6.65) and (6.66) as printed hold iff an observer exists",
            cor.corollary2_printed(s),
        )
    if case_no < 3:
        rec(
            f"Special Case {case_no} corrected",
            "Rank W = q and Rank [sE - A; C] = n + q on Re s >= 0 hold iff an observer exists",
            cor.corrected_special_case_1_2(s),
        )
    else:
        rec(
            "Corollary 3 as printed",
            "Special Case 3 (rank W = q): (6.72) and its Condition 2 hold iff an observer exists",
            cor.corollary3_printed(s),
        )
