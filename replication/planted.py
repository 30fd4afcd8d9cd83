"""The pieces every KIND's planted construction shares, the violations and the changes of basis.

A planted system has an observer by construction: the observer is chosen first — N with a
prescribed Hurwitz N22, P, M, T (Chapters 3 and 6) or E, J (Chapters 2, 4, 5) — and the
plant is then solved for, so that Theorem 1's equations hold exactly in real arithmetic
and p − r̃ ≥ 1 sliding-free functionals exist.  The first r̃ rows of P are zero, which puts
the first r̃ rows of L in the row space of C (L1 = M1 C): the form (3.9)/(4.9)/(6.9).

Each KIND's builders — ``from_blocks`` (exact for integer blocks) and ``sized`` (standard
normal blocks, for the benchmark) — are in its family, :mod:`replication.families`; this
module holds what they share (:class:`Planted`, :func:`observer_rows` of the ODE
constructions, :func:`check_partition`, :func:`normal_blocks`), and what applies to every
KIND: :func:`with_hidden_input` and :func:`with_hidden_mode` make one existence condition
fail by construction, and :func:`transformed` changes bases (the conditions are invariant).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .systems import DescriptorSystem, NeutralSystem

__all__ = [
    "Planted",
    "hurwitz_block",
    "free_rows",
    "implicit_observer_blocks",
    "as_matrix",
    "check_partition",
    "observer_rows",
    "normal_blocks",
    "augmented",
    "with_hidden_input",
    "with_hidden_mode",
    "shear_product",
    "transformed",
]


@dataclass(frozen=True)
class Planted:
    """A planted system and the observer blocks it was built from.

    Attributes
    ----------
    system : object
    r_tilde : int
    N22 : ndarray
        The planted (attainable) N22; its eigenvalues are Hurwitz.
    """

    system: object
    r_tilde: int
    N22: np.ndarray


def hurwitz_block(rng: np.random.Generator, k: int) -> np.ndarray:
    """A k × k real matrix with eigenvalues in [−3, −0.5] (a random similarity of a diagonal).

    Parameters
    ----------
    rng : numpy.random.Generator
    k : int

    Returns
    -------
    ndarray
    """
    T = rng.standard_normal((k, k)) + 3 * np.eye(k)
    return T @ np.diag(-rng.uniform(0.5, 3.0, k)) @ np.linalg.inv(T)


def free_rows(rng, P2, cols):
    """A matrix X with P2 X = 0 (columns in the null space of P2), random.

    Parameters
    ----------
    rng : numpy.random.Generator
    P2 : ndarray
    cols : int

    Returns
    -------
    ndarray
    """
    Pp = np.linalg.pinv(P2)
    return (np.eye(P2.shape[1]) - Pp @ P2) @ rng.standard_normal((P2.shape[1], cols))


def implicit_observer_blocks(rng: np.random.Generator, E: np.ndarray, r: int, p: int, r_tilde: int) -> dict:
    """The standard normal blocks of an implicit construction ((3.1), (6.2)) given E: C, P2, M,
    N21, N22 (Hurwitz), T2 drawn, then P1 = 0, N12 = 0, T1 = −N11 M1, L = [M1 C; P2 E + M2 C]
    and A = P2⁺(N21 L1 + N22 L2 + T2 C) + (I − P2⁺P2) Y, which solve (3.16)/(6.16) and
    (3.19)/(6.18) with T = J − N M.

    Parameters
    ----------
    rng : numpy.random.Generator
    E : (n, N) ndarray
    r, p, r_tilde : int

    Returns
    -------
    dict
        C, P2, P2_pinv, L, N22, A.
    """
    k = p - r_tilde
    C = rng.standard_normal((r, E.shape[1]))
    P2 = rng.standard_normal((k, E.shape[0]))
    M = rng.standard_normal((p, r))
    L1 = M[:r_tilde] @ C
    L2 = P2 @ E + M[r_tilde:] @ C
    N21, N22, T2 = rng.standard_normal((k, r_tilde)), hurwitz_block(rng, k), rng.standard_normal((k, r))
    Pp = np.linalg.pinv(P2)
    A = Pp @ (N21 @ L1 + N22 @ L2 + T2 @ C) + free_rows(rng, P2, E.shape[1])
    return dict(C=C, P2=P2, P2_pinv=Pp, L=np.vstack([L1, L2]), N22=N22, A=A)


# ------------------------------------------------------------------------------------------
# Building from given blocks (exact for integer blocks)
#
# The families' ``from_blocks`` builders take every block as an argument and only assemble,
# so that property tests can draw the blocks entry by entry (hypothesis shrinks a failure to
# small integers) and the seeded campaign (``replication.campaign``) can draw the same blocks
# from a seed.  With integer blocks every system is integer data, decided exactly where it matters.
#
# In each construction the observer's P has the form [0; P2] with P2 = [I_k 0] (k = p − r̃),
# so the first k state equations carry the observer: they are solved for, the others are
# free (``A_rest`` …).  A *redundant measurement* (``redundant=...``) makes one of the
# free equations a measured relation (its left-hand side in the row space of C, its
# right-hand side in the row space of [L; C]): it gives Σ a left null vector, hence
# G2 ≠ 0 and N22 modes that Z2 can move.  Without it the modes are usually all fixed.
# ------------------------------------------------------------------------------------------


def as_matrix(M, rows=None, cols=None) -> np.ndarray:
    """M as a 2-D float array; an empty block given flat is reshaped to rows × cols.

    Parameters
    ----------
    M : array_like
    rows, cols : int, optional

    Returns
    -------
    ndarray
    """
    a = np.asarray(M, dtype=float)
    if a.ndim != 2:
        a = a.reshape(rows if rows is not None else -1, cols if cols is not None else 0)
    return a


def check_partition(C: np.ndarray, L: np.ndarray, r_tilde: int) -> None:
    """The planted r̃ must be the partition's: rank [C; L] = r + p − r̃, decided with margin.

    Parameters
    ----------
    C, L : ndarray
    r_tilde : int

    Raises
    ------
    ValueError
        An empty L, or a rank of [C; L] other than r + p − r̃ (or not decided with margin).
    """
    from . import linalg

    if L.shape[0] == 0:
        raise ValueError("planted: empty functional")
    d = linalg.rank_decision(np.vstack([C, L]))
    want = C.shape[0] + L.shape[0] - r_tilde
    if d.rank != want or not d.reliable:
        raise ValueError(f"planted: rank [C; L] = {d.rank} (margin {d.margin:.3g}), the construction needs {want}")


def observer_rows(C, Eg, N22, J2, A_rest, redundant):
    """The ODE constructions (Ch. 2, 4, 5): P = L − E C = [0; P2], P2 = [I_k 0], so
    L = [E1 C; P2 + E2 C] and A[:k] = N22 P2 + J2 C solve P A − N P − J C = 0 (N12 = 0,
    J1 = 0).

    Parameters
    ----------
    C, Eg, N22, J2, A_rest : array_like
        As in :func:`replication.families.unknown_input.from_blocks`.
    redundant : (alpha, beta) or None
        State k is measured (C[0] = e_k) and x_k' = (alpha L + beta C) x.

    Returns
    -------
    (C, L, A, r_tilde)
        C possibly with its first row replaced.

    Raises
    ------
    ValueError
        Sizes for which the construction does not apply.
    """
    C, Eg = np.array(C, dtype=float), np.array(Eg, dtype=float)
    N22 = as_matrix(N22)
    k, p, n, r = N22.shape[0], Eg.shape[0], C.shape[1], C.shape[0]
    rt = p - k
    if not (0 <= k <= n and rt >= 0):
        raise ValueError("planted: need 0 <= p - r~ <= n")
    if redundant is not None:
        if k >= n:
            raise ValueError("planted: a redundant measurement needs p - r~ < n")
        C[0] = np.eye(n)[k]  # state k is measured ...
    P2 = np.eye(n)[:k]
    L = np.vstack([Eg[:rt] @ C, P2 + Eg[rt:] @ C])
    A = np.vstack([N22 @ P2 + as_matrix(J2, k, r) @ C, as_matrix(A_rest, n - k, n)])
    if redundant is not None:
        alpha, beta = (np.asarray(v, dtype=float) for v in redundant)
        A[k] = alpha @ L + beta @ C  # ... and its derivative is a combination of z and y
    return C, L, A, rt


# ------------------------------------------------------------------------------------------
# Blocks of the benchmark's sized systems (standard normal, from a numpy Generator)
# ------------------------------------------------------------------------------------------


def normal_blocks(rng, n: int, r: int, p: int, r_tilde: int) -> dict:
    """Standard normal blocks C, Eg, N22 (Hurwitz), J2, A_rest, B of an ODE construction of size n.

    Parameters
    ----------
    rng : numpy.random.Generator
    n, r, p, r_tilde : int

    Returns
    -------
    dict

    Raises
    ------
    ValueError
        Sizes for which the construction does not apply.
    """
    k = p - r_tilde
    if not (1 <= k < n and r_tilde <= r <= n):
        raise ValueError("planted: need 1 <= p - r~ < n and r~ <= r <= n")
    return dict(
        C=rng.standard_normal((r, n)),
        Eg=rng.standard_normal((p, r)),
        N22=hurwitz_block(rng, k),
        J2=rng.standard_normal((k, r)),
        A_rest=rng.standard_normal((n - k, n)) / np.sqrt(n),
        B=rng.standard_normal((n, 1)),
    )


# ------------------------------------------------------------------------------------------
# Systems violating exactly one condition, and changes of basis
# ------------------------------------------------------------------------------------------


def augmented(system, A_ext, L_ext):
    """The system with extra states x_e, x_e' = A_ext x_e, decoupled from the rest, unmeasured,
    and extra functionals z_e = L_ext x_e.

    Parameters
    ----------
    system : NeutralSystem, DescriptorSystem, UnknownInputSystem, LinearSystem or LipschitzSystem
    A_ext : (e, e) array_like
    L_ext : (l, e) array_like

    Returns
    -------
    object
        A system of the same class (γ kept for a Lipschitz system).

    Raises
    ------
    TypeError
        Not one of the system classes.
    """
    from .systems import LinearSystem, LipschitzSystem, UnknownInputSystem

    Ae, Le = np.asarray(A_ext, dtype=float), np.asarray(L_ext, dtype=float)
    e = Ae.shape[0]
    s = system

    def diag(X, Y):
        return np.block([[X, np.zeros((X.shape[0], Y.shape[1]))], [np.zeros((Y.shape[0], X.shape[1])), Y]])

    B = np.vstack([s.B, np.zeros((e, s.B.shape[1]))])
    C = np.hstack([s.C, np.zeros((s.C.shape[0], e))])
    L = diag(s.L, Le)
    if isinstance(s, NeutralSystem):
        Z = np.zeros((e, e))
        return NeutralSystem.from_matrices(diag(s.E, np.eye(e)), diag(s.A, Ae), diag(s.Ad, Z), diag(s.F, Z), B, C, L)
    if isinstance(s, DescriptorSystem):
        return DescriptorSystem.from_matrices(diag(s.E, np.eye(e)), diag(s.A, Ae), B, C, L)
    if isinstance(s, UnknownInputSystem):
        return UnknownInputSystem.from_matrices(diag(s.A, Ae), B, C, np.vstack([s.D, np.zeros((e, s.q))]), L)
    if isinstance(s, LipschitzSystem):
        return LipschitzSystem.from_matrices(diag(s.A, Ae), B, C, L, s.gamma)
    if isinstance(s, LinearSystem):
        return LinearSystem.from_matrices(diag(s.A, Ae), B, C, L)
    raise TypeError(f"augmented: unknown system class {type(s).__name__}")


def with_hidden_input(system):
    """Solvability fails by construction: z gains x_b with x_b' = x_c, where x_c is a free,
    unmeasured signal (x_c' = 0, invisible in y and z).

    Every P of Theorem 1 has coefficient 1 on the x_b equation (the functional row e_b) and
    nothing can cancel the x_c column of P A (no row of L, C, or of the other equations has
    an x_c entry), so (3.16)/(4.17)/(6.16)/(2.14a) have no solution.

    Parameters
    ----------
    system : object

    Returns
    -------
    object
    """
    return augmented(system, [[0.0, 1.0], [0.0, 0.0]], [[1.0, 0.0]])


def with_hidden_mode(system, A_ext):
    """Detectability fails by construction when A_ext is not Hurwitz: z gains x_e with
    x_e' = A_ext x_e, decoupled and unmeasured.  Solvability still holds (block-diagonal
    solution: P_e = I, N_e = A_ext), but z_e(t) = e^{A_ext t} x_e(0) is not determined by
    y and u, so no N22 is Hurwitz.  A_ext on or near the imaginary axis gives invariant
    zeros on or near it.

    Parameters
    ----------
    system : object
    A_ext : (e, e) array_like

    Returns
    -------
    object
    """
    A_ext = np.asarray(A_ext, dtype=float)
    return augmented(system, A_ext, np.eye(A_ext.shape[0]))


def shear_product(n: int, shears) -> tuple[np.ndarray, np.ndarray]:
    """T = ∏ (I + c e_i e_jᵀ) and its exact inverse (integer, det 1).

    Parameters
    ----------
    n : int
    shears : iterable of (i, j, c)
        i ≠ j (pairs with i = j are skipped).

    Returns
    -------
    (T, T⁻¹)
    """
    T, Ti = np.eye(n), np.eye(n)
    for i, j, c in shears:
        if i == j or not (0 <= i < n and 0 <= j < n):
            continue
        S = np.eye(n)
        S[i, j] = c
        Sinv = np.eye(n)
        Sinv[i, j] = -c
        T, Ti = T @ S, Sinv @ Ti
    return T, Ti


def transformed(system, *, T=None, T_inv=None, W=None, V=None, S=None):
    """The same system in other bases: state x = T x̂, outputs ŷ = W y, inputs u = V û and,
    for the implicit forms (3.1) and (6.2), the equations multiplied by S.

    Existence of an observer, r̃ and the attainable N22 spectra are invariant.

    Parameters
    ----------
    system : object
    T, T_inv : (N, N) array_like, optional
        The state change and its inverse (T_inv is needed for x' = A x systems).
    W : (r, r) array_like, optional
    V : (m, m) array_like, optional
    S : (n, n) array_like, optional
        Only for NeutralSystem and DescriptorSystem.

    Returns
    -------
    object

    Raises
    ------
    TypeError
        Not one of the system classes.
    """
    from .systems import LinearSystem, LipschitzSystem, UnknownInputSystem

    s = system
    Nn = s.C.shape[1]
    T = np.eye(Nn) if T is None else np.asarray(T, dtype=float)
    Ti = np.linalg.inv(T) if T_inv is None else np.asarray(T_inv, dtype=float)
    W = np.eye(s.C.shape[0]) if W is None else np.asarray(W, dtype=float)
    V = np.eye(s.B.shape[1]) if V is None else np.asarray(V, dtype=float)
    C, L = W @ s.C @ T, s.L @ T
    if isinstance(s, (NeutralSystem, DescriptorSystem)):
        S = np.eye(s.E.shape[0]) if S is None else np.asarray(S, dtype=float)
        B = S @ s.B @ V
        if isinstance(s, NeutralSystem):
            return NeutralSystem.from_matrices(S @ s.E @ T, S @ s.A @ T, S @ s.Ad @ T, S @ s.F @ T, B, C, L)
        return DescriptorSystem.from_matrices(S @ s.E @ T, S @ s.A @ T, B, C, L)
    A, B = Ti @ s.A @ T, Ti @ s.B @ V
    if isinstance(s, UnknownInputSystem):
        return UnknownInputSystem.from_matrices(A, B, C, Ti @ s.D, L)
    if isinstance(s, LipschitzSystem):
        return LipschitzSystem.from_matrices(A, B, C, L, s.gamma)
    if isinstance(s, LinearSystem):
        return LinearSystem.from_matrices(A, B, C, L)
    raise TypeError(f"transformed: unknown system class {type(s).__name__}")
