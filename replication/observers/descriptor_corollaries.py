"""Chapter 6, Special Cases 1–3: the simplified conditions of Corollaries 1–3
((6.58)–(6.76)), exactly as printed, and the corrected statements.

All three are stated for systems of the form (6.1) → (6.2): E = [I_n 0], A = [Ā D],
C = [C̄ W], so W = C[:, n:] and q = N − n.

* Special Case 1 (L = I_{n+q}), Corollary 1: (6.58) Rank W = q and
  (6.59) Rank(sI − A_u) = Rank(W) − q for all Re s ≥ 0.
* Special Case 2 (Rank [C; L] = n + q), the second "Corollary 1": (6.65) Rank W = q and
  (6.66) Rank(s[L2; C] − [L2; C]A_u) = Rank(W) − q for all Re s ≥ 0.
* Special Case 3 (Rank W = q, so Rank [E; C] = n + q), Corollary 3: (6.72) and its
  Condition 2 (unnumbered, after (6.72)), in terms of Q1, Q2, Q_u1, Q_u2 of (6.71).

(6.59) and (6.66) ask a rank to be Rank(W) − q ≤ 0, which a nonzero pencil never is:
as printed the two corollaries say that no observer ever exists.  Redoing the proofs
with the corrected (6.24) (no [L2 0] row, see ``descriptor``) gives for Special Cases 1
and 2 the same pair of conditions,

    Rank W = q   and   Rank [sE − A; C] = n + q  for all Re s ≥ 0,

i.e. W of full column rank and the system (E, A, C) strongly detectable.  Corollary 3's
printed conditions are what the *corrected* Theorem 2 reduces to (its Condition 2 has
no [L2 0] row).
"""

from __future__ import annotations

import numpy as np

from .. import linalg
from ..conditions import Condition, crhp_rank_equality, discrete, rank_equality, region_text
from ..errors import InvalidSystem
from ..systems import DescriptorSystem
from .backends import FloatOps
from .descriptor import solve_Au
from .partition import partition_L

__all__ = [
    "unknown_input_parts",
    "applies",
    "corollary1_printed",
    "corollary2_printed",
    "q_matrices",
    "corollary3_printed",
    "corrected_special_case_1_2",
]


def unknown_input_parts(system: DescriptorSystem, rtol=None):
    """n, q, C̄, W of (6.1), or InvalidSystem if E is not [I_n 0].

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    (int, int, ndarray, ndarray)
        n, q, C̄ and W.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0].
    """
    n, N = system.E.shape
    if not np.allclose(system.E, np.hstack([np.eye(n), np.zeros((n, N - n))]), atol=0):
        raise InvalidSystem("the special cases of §6.3 are stated for E = [I_n 0] (systems (6.1)); this E is not")
    return n, N - n, system.C[:, :n], system.C[:, n:]


def applies(system: DescriptorSystem, rtol=None) -> dict[str, bool]:
    """Which of §6.3's special cases the system is: L = I (case 1), Rank [C; L] = n + q (case 2),
    Rank W = q (case 3).

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    dict[str, bool]
        ``case1``, ``case2``, ``case3``.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0].
    """
    n, q, _, W = unknown_input_parts(system)
    N = n + q
    rank_CL = linalg.rank_decision(np.vstack([system.C, system.L]), rtol).rank
    return {
        "case1": system.L.shape == (N, N) and np.allclose(system.L, np.eye(N)),
        "case2": rank_CL == N,
        "case3": linalg.rank_decision(W, rtol).rank == q,
    }


def corollary1_printed(system: DescriptorSystem, rtol=None) -> list[Condition]:
    """(6.58) Rank W = q; (6.59) Rank(sI − A_u) = Rank(W) − q ∀ Re s ≥ 0 (as printed).

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    list of Condition
        The two conditions, each with its rank margin.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0].
    """
    n, q, _, W = unknown_input_parts(system)
    dW = linalg.rank_decision(W, rtol)
    Au = solve_Au(system.E, system.A, FloatOps(rtol))
    N = n + q
    c1 = Condition("(6.58)", "Rank(W) = q", dW.rank == q, dW.rank, q, dW.margin)
    c2 = _pencil_equals(
        "(6.59)", "Rank(sI - A_u) = Rank(W) - q for all Re s >= 0", np.eye(N), Au, dW.rank - q, system.domain
    )
    return [c1, c2]


def corollary2_printed(system: DescriptorSystem, rtol=None) -> list[Condition]:
    """(6.65) Rank W = q; (6.66) Rank(s[L2; C] − [L2; C]A_u) = Rank(W) − q (as printed).

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    list of Condition
        The two conditions, each with its rank margin.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0].
    """
    n, q, _, W = unknown_input_parts(system)
    dW = linalg.rank_decision(W, rtol)
    Au = solve_Au(system.E, system.A, FloatOps(rtol))
    part = partition_L(system.L, system.C, rtol)
    T = np.vstack([part.L2, system.C])
    c1 = Condition("(6.65)", "Rank(W) = q", dW.rank == q, dW.rank, q, dW.margin)
    c2 = _pencil_equals(
        "(6.66)", "Rank(s[L2; C] - [L2; C] A_u) = Rank(W) - q for all Re s >= 0", T, T @ Au, dW.rank - q, system.domain
    )
    return [c1, c2]


def _pencil_equals(label, description, X, Y, target: int, domain=None) -> Condition:
    """rank(sX − Y) = target for all Re s ≥ 0 (|z| ≥ 1 for a discrete-time system), for a
    target that need not be a rank of anything (as in (6.59), (6.66)): decided by the normal
    rank and the finite candidate set of :func:`linalg.crhp_pencil_rank`."""
    d = _pencil_rank(X, Y, target, domain)
    detail = f"normal rank {d.normal_rank}, required {target}"
    return Condition(label, region_text(description, domain), d.holds, d.normal_rank, target, d.margin, detail)


def _pencil_rank(X, Y, target: int, domain):
    """The pencil decision in the system's domain (the closed RHP, or |z| ≥ 1)."""
    dom = discrete(domain)
    return linalg.crhp_pencil_rank(X, Y, target) if dom is None else dom.pencil_rank(X, Y, target)


def q_matrices(system: DescriptorSystem, rtol=None) -> dict:
    """(6.70)–(6.71): a nonsingular Q with Q W = [W1; G W1], W1 ∈ R^{q×q} nonsingular, and
    Q1, Q2, Q_u1, Q_u2.  Q is the row permutation that puts q independent rows of W first
    (chosen by QR with column pivoting on Wᵀ), so G = W2 W1⁻¹.

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    dict
        Q, Q1, Q2, Qu1, Qu2, A_u and W1.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0], or W is not of full column rank q (6.70).
    """
    import scipy.linalg

    n, q, _, W = unknown_input_parts(system)
    r = system.C.shape[0]
    if linalg.rank_decision(W, rtol).rank != q:
        raise InvalidSystem("Special Case 3 needs W of full column rank q (6.70)")
    _, _, piv = scipy.linalg.qr(W.T, pivoting=True)
    order = list(piv[:q]) + [i for i in range(r) if i not in piv[:q]]
    Q = np.eye(r)[order]
    Au = solve_Au(system.E, system.A, FloatOps(rtol))
    QC, QCA = Q @ system.C, Q @ system.C @ Au
    Q1 = np.vstack([system.E, QC[:q]])  # [I_n 0; C̄1 W1]
    Q2 = QC[q:]
    Qu1 = np.vstack([np.zeros((n, system.N)), QCA[:q]])
    Qu2 = QCA[q:]
    return dict(Q=Q, Q1=Q1, Q2=Q2, Qu1=Qu1, Qu2=Qu2, Au=Au, W1=(Q @ W)[:q])


def corollary3_printed(system: DescriptorSystem, rtol=None) -> list[Condition]:
    """(6.72) and Corollary 3's Condition 2, as printed (with Q2 Q1⁻¹ Q_u1 as in (6.72)).

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    list of Condition
        The two conditions, each with its rank margin.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0], or (Corollary 3) W not of full column rank.
    """
    m = q_matrices(system, rtol)
    part = partition_L(system.L, system.C, rtol)
    L2 = part.L2
    Q1inv_Qu1 = np.linalg.solve(m["Q1"], m["Qu1"])
    R = m["Qu2"] - m["Q2"] @ Q1inv_Qu1
    Ared = m["Au"] - Q1inv_Qu1
    rhs = np.vstack([R, system.C, L2])
    c1 = rank_equality("(6.72)", "Corollary 3 Condition 1", np.vstack([R, L2 @ Ared, system.C, L2]), rhs, rtol=rtol)
    X = np.vstack([L2, np.zeros((R.shape[0] + system.C.shape[0], system.N))])
    Y = np.vstack([L2 @ Ared, -R, -system.C])
    c2 = crhp_rank_equality(
        "(6.73)",
        region_text("Corollary 3 Condition 2, for all Re s >= 0", system.domain),
        X,
        Y,
        rhs,
        rtol=rtol,
        domain=system.domain,
    )
    return [c1, c2]


def corrected_special_case_1_2(system: DescriptorSystem, rtol=None) -> list[Condition]:
    """The corrected Corollaries 1 and 2: Rank W = q and Rank [sE − A; C] = n + q ∀ Re s ≥ 0.

    Parameters
    ----------
    system : DescriptorSystem
        A system (6.1): E = [I_n 0], C = [C̄ W].
    rtol : float, optional
        Relative rank tolerance (default ``tolerances.RANK_RTOL``).

    Returns
    -------
    list of Condition
        The two conditions, each with its rank margin.

    Raises
    ------
    InvalidSystem
        E is not [I_n 0].
    """
    n, q, _, W = unknown_input_parts(system)
    dW = linalg.rank_decision(W, rtol)
    c1 = Condition("(6.58)/(6.65)", "Rank(W) = q", dW.rank == q, dW.rank, q, dW.margin)
    X = np.vstack([system.E, np.zeros_like(system.C)])
    Y = np.vstack([system.A, -system.C])
    d = _pencil_rank(X, Y, n + q, system.domain)
    c2 = Condition(
        "(6.59)/(6.66) corrected",
        region_text("Rank [sE - A; C] = n + q for all Re s >= 0", system.domain),
        d.holds,
        d.normal_rank,
        n + q,
        d.margin,
        "rank drops at " + ", ".join(f"{z:.6g}" for z in d.drops) if d.drops else "",
    )
    return [c1, c2]
