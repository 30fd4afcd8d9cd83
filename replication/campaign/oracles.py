"""The campaign's independent oracles: a Hurwitz N22 decided from the direct solution set only
(:func:`independent_detectability`), PBH tests written here, and the checks of a returned design
(:func:`multiset_contains`, :func:`lyapunov_decreases`).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..tolerances import DIRECT_RTOL

__all__ = [
    "DEFECTIVE_RTOL",
    "ORACLE_AXIS_RTOL",
    "PBH_RTOL",
    "independent_detectability",
    "thesis_form",
    "multiset_contains",
    "lyapunov_decreases",
    "pbh_detectable",
]


#: fixed modes are compared to this relative accuracy: an eigenvalue of a Jordan block of size m
#: is computed only to about eps^(1/m) (7e-4 for m = 5, the largest block drawn here); the planted
#: eigenvalues are integers or −a ± i√(bc), at least 0.5 apart, so this still tells them apart
DEFECTIVE_RTOL = 1e-3
#: an eigenvalue of the oracle's N0 with |Re| below this (relative to ‖N0‖) is too close to the axis
#: for the oracle to decide: ten times NEAR_AXIS_RTOL, since N0 comes from a least-squares solve
ORACLE_AXIS_RTOL = 1e-6
#: a PBH rank test in :func:`independent_detectability` counts σ_min/σ_max ≤ this as rank
#: loss, and needs two decades of clearance (like RELIABLE_MARGIN) to call it reliable
PBH_RTOL = 1e-9


def _row_basis(M: np.ndarray, tol: float) -> np.ndarray:
    """Orthonormal rows spanning the rows of M (singular values above ``tol``)."""
    if M.size == 0:
        return np.zeros((0, M.shape[1] if M.ndim == 2 else 0))
    _, s, Vt = np.linalg.svd(M, full_matrices=False)
    return Vt[: int(np.sum(s > tol))]


def independent_detectability(dsol: direct.DirectSolution, r_tilde: int) -> dict:
    """Does a Hurwitz N22 exist, decided from the direct solution set only?

    The attainable N22 are N0 + span of the N22 blocks of the homogeneous solutions; those
    blocks are exactly the matrices Z G (all rows in the row space of one matrix G), so G
    is recovered as a basis of all their rows and the question is the detectability of
    (N0, G): a PBH test at the eigenvalues of N0 with Re λ ≥ −tol, written here.

    Parameters
    ----------
    dsol : replication.direct.DirectSolution
    r_tilde : int

    Returns
    -------
    dict
        ``exists`` (bool), ``reliable`` (bool: no eigenvalue near the axis and every rank
        decision clear by two decades), ``fixed`` (number of modes no Z moves) and
        ``fixed_modes`` (their values, the eigenvalues of N0 on the unobservable part).
    """
    k = dsol.N0.shape[0] - r_tilde
    if not dsol.solvable:
        return dict(exists=False, reliable=True, fixed=None, fixed_modes=())
    if k == 0:
        return dict(exists=True, reliable=True, fixed=0, fixed_modes=())
    N0 = dsol.N0[r_tilde:, r_tilde:]
    dirs = [np.asarray(D) for D in dsol.N22_directions]
    # the homogeneous solutions are unit vectors of the whole unknown: an N22 block below
    # direct's own threshold (DIRECT_RTOL relative to the stacked system) is rounding
    G = _row_basis(np.vstack(dirs), DIRECT_RTOL * dsol.scale) if dirs else np.zeros((0, k))
    scale = max(1.0, float(np.linalg.norm(N0, 2)))
    eig = np.linalg.eigvals(N0)
    exists, reliable = True, True
    for lam in eig:
        if lam.real < -ORACLE_AXIS_RTOL * scale:
            continue
        if abs(lam.real) <= ORACLE_AXIS_RTOL * scale:
            reliable = False
        s = np.linalg.svd(np.vstack([lam * np.eye(k) - N0, G.astype(complex)]), compute_uv=False)
        ratio = s[-1] / s[0] if s[0] > 0 else 0.0
        if ratio <= PBH_RTOL:
            exists = False
        if PBH_RTOL / 100 < ratio < PBH_RTOL * 100:
            reliable = False
    fixed_modes = _unobservable_modes(N0, G, DIRECT_RTOL * dsol.scale)
    return dict(exists=exists, reliable=reliable, fixed=len(fixed_modes), fixed_modes=tuple(fixed_modes))


def _unobservable_modes(F: np.ndarray, G: np.ndarray, tol: float) -> list[complex]:
    """Eigenvalues of F on the unobservable subspace of (F, G) (kernel of [G; GF; …]);
    G has orthonormal rows, so ``tol`` is absolute."""
    k = F.shape[0]
    blocks, Gi = [], G
    for _ in range(k):
        blocks.append(Gi)
        Gi = Gi @ F
    O = np.vstack(blocks) if G.shape[0] else np.zeros((0, k))
    rank = _row_basis(O, tol * max(1.0, float(np.linalg.norm(F, 2))) ** k).shape[0] if O.size else 0
    if rank == k:
        return []
    _, _, Vt = np.linalg.svd(O if O.size else np.zeros((1, k)))
    U = Vt[rank:].T  # orthonormal basis of the unobservable subspace (F-invariant)
    return [complex(z) for z in np.linalg.eigvals(U.T @ F @ U)]


def thesis_form(system):
    """The system with L replaced by Q L (first r̃ rows in the row space of C), and r̃: the
    direct oracle reads N22 off the last p − r̃ rows.  Existence does not change.

    Parameters
    ----------
    system : object

    Returns
    -------
    (object, int)
    """
    from ..observers.partition import partition_L

    part = partition_L(system.L, system.C)
    return (system.with_L(part.Q @ system.L) if part.transformed else system), part.r_tilde


def multiset_contains(spectrum, modes, tol: float = None) -> bool:
    """Every mode (with multiplicity) matched by a distinct element of ``spectrum`` to
    DEFECTIVE_RTOL (relative, at least 1).

    Parameters
    ----------
    spectrum, modes : sequence of complex
    tol : float, optional
        Relative tolerance (default DEFECTIVE_RTOL).

    Returns
    -------
    bool
    """
    tol = DEFECTIVE_RTOL if tol is None else tol
    rest = [complex(z) for z in spectrum]
    for z in modes:
        if not rest:
            return False
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - z))
        if abs(rest[j] - z) > tol * max(1.0, abs(z)):
            return False
        rest.pop(j)
    return True


def lyapunov_decreases(d, s) -> bool:
    """Θ = R N22 + N22ᵀ R + R P_q P_qᵀ R/β + γ² β I ≺ 0 (5.51) from the returned design's
    N, P and certificate (R, β1 + β2): V = e_1ᵀ R e_1 decreases on the surface.

    Parameters
    ----------
    d : ObserverDesign
        A Lipschitz design with p − r̃ ≥ 1.
    s : LipschitzSystem

    Returns
    -------
    bool
    """
    rt = d.r_tilde
    cert = d.stabilisation.certificate
    R, beta = np.asarray(cert["R"]), cert["beta1"] + cert["beta2"]
    Nb = d.Q @ d.matrices["N"] @ d.Q.T
    N22, Pq = Nb[rt:, rt:], (d.Q @ d.matrices["P"])[rt:]
    Th = R @ N22 + N22.T @ R + R @ Pq @ Pq.T @ R / beta + s.gamma**2 * beta * np.eye(N22.shape[0])
    return bool(np.max(np.linalg.eigvalsh((Th + Th.T) / 2)) < 0)


def pbh_detectable(A, C) -> bool:
    """(C, A) detectable: PBH at the eigenvalues of A with Re ≥ 0 (written here, independent).

    Parameters
    ----------
    A, C : ndarray

    Returns
    -------
    bool
    """
    n = A.shape[0]
    for lam in np.linalg.eigvals(A):
        if lam.real >= -PBH_RTOL * max(1.0, np.linalg.norm(A, 2)):
            sv = np.linalg.svd(np.vstack([lam * np.eye(n) - A, C.astype(complex)]), compute_uv=False)
            if sv[-1] <= PBH_RTOL * sv[0]:
                return False
    return True
