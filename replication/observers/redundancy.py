"""Redundant sensors and redundant unknown inputs: compress, design, map back.

The chapters assume Rank(C) = r (§3.2, §4.2, §5.2, §6.2, §2.2.2).  Fault-diagnosis systems
have redundant sensors as a rule (the jet engine of Chen, Patton & Zhang (1996): 6 sensors,
C of rank 3), and an observer exists for them exactly when it exists for the independent
outputs: y lies in the column space of C, so with W (k × r, k = rank C) whose rows span it,

    y_c = W y,   C_c = W C (full row rank),   y = W⁺ y_c for every output the plant can give.

:func:`compress_outputs` takes W orthonormal (the left singular vectors of C: |y_c| = |y|,
which keeps the Lipschitz constant of (5.19) meaningful), or, for exact arithmetic, the
selection of linearly independent rows of C (an exact rational map).  The observer designed
for C_c reads y_c = W y; :func:`map_back` folds W into its output gains (J, J_d, M or E, T,
K = J − N E, G: X_user = X W), so that it reads the user's y, and the design is verified
again with the user's own C: J_user C = J W C = J C_c, so every Theorem 1 equation holds as
before.

Chapter 6 in the form (6.1) assumes r ≥ q; an unknown input d with dependent columns of
[D; W] enters only through d_c = V1ᵀ d ([D; W] = [D; W] V1 V1ᵀ, V1 orthonormal), so d is
compressed when the functional does not ask for the component that enters nowhere
(L_d V2 = 0): :func:`compress_unknown_inputs`.  (In Ch. 4 dependent columns of D need no
compression: the conditions see D only through its column space.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..errors import InvalidSystem
from ..lazy import lazy_import
from ..tolerances import RANK_RTOL, TINY

sp = lazy_import("sympy")

__all__ = [
    "OutputCompression",
    "Prepared",
    "prepare",
    "compress_outputs",
    "compress_unknown_inputs",
    "map_back",
    "OUTPUT_GAINS",
]

#: the observer matrices that multiply y, per KIND (X_user = X W); G is common to all
OUTPUT_GAINS = {
    "darouach": ("J", "E", "K"),
    "neutral": ("J", "Jd", "M", "T"),
    "unknown-input": ("J", "E", "K"),
    "lipschitz": ("J", "E", "K"),
    "descriptor": ("J", "M", "T"),
}


@dataclass(frozen=True)
class OutputCompression:
    """y_c = W y for outputs with dependent rows of C.

    Attributes
    ----------
    W : ndarray
        k × r: orthonormal rows spanning the column space of C, or a row selection (exact).
    C : ndarray
        The user's C (in the system's own form: [C̄ W] for (6.1)).
    rank : linalg.RankDecision
        rank C = k with its margin.
    how : str
        "orthogonal" or "selection".
    """

    W: np.ndarray
    C: np.ndarray
    rank: object
    how: str

    def note(self) -> str:
        """One line for the design's notes."""
        r, k = self.C.shape[0], self.W.shape[0]
        map_ = (
            "y_c = W y with W = U1^T (orthonormal rows, the left singular vectors of C)"
            if self.how == "orthogonal"
            else "y_c = W y with W selecting independent rows of C (exact)"
        )
        return (
            f"redundant outputs: rank C = {k} < r = {r} ({self.rank.describe()}); designed for {map_}, and the "
            "output gains multiplied by W so that the observer reads your y; verified with your C"
        )


def compress_outputs(C, *, exact_C=None, rtol=None) -> OutputCompression | None:
    """The compression of dependent output rows, or None when C has full row rank.

    Parameters
    ----------
    C : (r, N) array_like
    exact_C : sympy.Matrix, optional
        The exact C: then W selects independent rows (found exactly) instead of U1ᵀ.
    rtol : float, optional

    Returns
    -------
    OutputCompression or None

    Raises
    ------
    InvalidSystem
        C is zero, or its rank is not decided reliably (the sensors are neither clearly
        independent nor clearly redundant).
    """
    C = np.asarray(C, dtype=float)
    d = linalg.rank_decision(C, rtol)
    if d.rank == C.shape[0]:
        return None
    if d.rank == 0:
        raise InvalidSystem("C: is zero, so the outputs measure nothing")
    if not d.reliable:
        raise InvalidSystem(
            f"C: its rank is not decided reliably ({d.describe()}): are the outputs redundant? "
            "Remove or combine the near-duplicate sensors"
        )
    if exact_C is not None:
        pivots = sp.Matrix(exact_C).T.rref()[1]
        if len(pivots) != d.rank:
            raise InvalidSystem(f"C: exact rank {len(pivots)} differs from the floating-point rank {d.rank}")
        W = np.eye(C.shape[0])[list(pivots)]
        return OutputCompression(W, C, d, "selection")
    U, _, _ = np.linalg.svd(C, full_matrices=False)
    return OutputCompression(U[:, : d.rank].T.copy(), C, d, "orthogonal")


def compress_unknown_inputs(D, W, L, rtol=None):
    """(6.1): V1 (q × k) with [D; W] = [D; W] V1 V1ᵀ when [D; W] has dependent columns and L
    does not ask for the component of d that enters nowhere; else None.

    Parameters
    ----------
    D : (n, q) ndarray
    W : (r, q) ndarray
    L : (p, n + q) ndarray
    rtol : float, optional

    Returns
    -------
    ndarray or None
    """
    DW = np.vstack([np.asarray(D, dtype=float), np.asarray(W, dtype=float)])
    q = DW.shape[1]
    dec = linalg.rank_decision(DW, rtol)
    if q == 0 or dec.rank == q or dec.rank == 0 or not dec.reliable:
        return None
    _, _, Vt = np.linalg.svd(DW)
    V1, V2 = Vt[: dec.rank].T, Vt[dec.rank :].T
    Ld = np.asarray(L, dtype=float)[:, -q:]
    if np.linalg.norm(Ld @ V2) > RANK_RTOL * max(float(np.linalg.norm(Ld)), TINY):
        return None  # L asks for a part of d that the system never sees: left to the design, which refuses
    return V1


@dataclass(frozen=True)
class Prepared:
    """A user's matrices made into a system the chapter accepts, and how to undo it.

    Attributes
    ----------
    system : object
        The system designed for (outputs, and in (6.1) unknown inputs, compressed).
    user_system : object or None
        The same system with the user's C (and E, A, L) put back, for the verification;
        None when nothing was compressed.
    outputs : OutputCompression or None
    inputs_note : str or None
        What the compression of d did ((6.1)), for the notes.
    """

    system: object
    user_system: object = None
    outputs: OutputCompression | None = None
    inputs_note: str | None = None

    @property
    def notes(self) -> tuple:
        return tuple(x for x in ((self.outputs.note() if self.outputs else None), self.inputs_note) if x)

    def design_back(self, d, kind: str):
        """:func:`map_back` when something was compressed, else ``d`` itself (not re-verified)."""
        if self.user_system is None:
            return d
        import dataclasses

        if self.outputs is None:
            return dataclasses.replace(d, system=self.user_system, notes=tuple(d.notes) + self.notes)
        return map_back(d, self.outputs, self.user_system, kind, self.inputs_note)


def prepare(spec, factory: str, floats: dict, exact: dict | None = None) -> Prepared:
    """Build ``spec``'s system from a user's matrices, compressing redundant outputs (and, in
    the (6.1) form, redundant unknown inputs) first (module docstring).

    Parameters
    ----------
    spec : Spec
    factory : str
        The system class' factory ("from_matrices" or "from_unknown_input").
    floats : dict
        Key → float matrix (scalars such as gamma as numbers).
    exact : dict, optional
        Key → exact sympy matrix (``--exact``): outputs are then compressed by an exact row selection
        (except in Ch. 5, whose Lipschitz constant needs the norm-preserving map).

    Returns
    -------
    Prepared

    Raises
    ------
    InvalidSystem
    """
    build = getattr(spec.system_class, factory)
    six_one = factory == "from_unknown_input"
    keys_C = ("Cbar", "W") if six_one else ("C",)
    mats = dict(exact if exact is not None else floats)
    if not all(k in floats for k in keys_C):
        return Prepared(build(**mats))
    C_user = np.hstack([np.asarray(floats[k], dtype=float) for k in keys_C])
    use_exact = exact is not None and spec.kind != "lipschitz"
    C_ex = sp.Matrix.hstack(*[exact[k] for k in keys_C]) if use_exact else None
    comp = compress_outputs(C_user, exact_C=C_ex) if C_user.size else None
    for k in keys_C if comp is not None else ():
        mats[k] = (sp.Matrix(comp.W.astype(int)) * exact[k]) if use_exact else comp.W @ np.asarray(floats[k], float)
    note_d = None
    if six_one:
        fl = {
            k: (np.asarray(mats[k], dtype=float) if k in ("Cbar", "W") else np.asarray(floats[k], dtype=float))
            for k in ("D", "W", "L")
        }
        if fl["D"].shape[1] > fl["W"].shape[0]:  # q > r: the (6.1) assumption r >= q fails unless d is redundant
            V1 = compress_unknown_inputs(fl["D"], fl["W"], fl["L"])
            if V1 is not None:
                n = fl["D"].shape[0]
                mats.update(D=fl["D"] @ V1, W=fl["W"] @ V1, L=np.hstack([fl["L"][:, :n], fl["L"][:, n:] @ V1]))
                note_d = (
                    f"redundant unknown inputs: [D; W] has rank {V1.shape[1]} < q = {fl['D'].shape[1]}; "
                    "designed for d_c = V1^T d (V1 orthonormal; the rest of d enters nowhere)"
                )
    if comp is None and note_d is None:
        return Prepared(build(**mats))
    system = build(**mats)
    return Prepared(system, _with_user_data(system, floats, C_user, six_one), comp, note_d)


def _with_user_data(system, floats, C_user, six_one: bool):
    """``system`` with the user's C (and, for (6.1), E, A, L) in place, unvalidated: only the
    verification reads it."""
    import dataclasses

    fields = {"C": C_user}
    if six_one:
        n = np.asarray(floats["Abar"]).shape[0]
        D, L = np.asarray(floats["D"], dtype=float), np.asarray(floats["L"], dtype=float)
        fields.update(
            E=np.hstack([np.eye(n), np.zeros((n, D.shape[1]))]),
            A=np.hstack([np.asarray(floats["Abar"], dtype=float), D]),
            L=L,
        )
    return dataclasses.replace(system, **fields)


def map_back(d, comp: OutputCompression, system_user, kind: str, note_extra: str | None = None):
    """The design for y_c as an observer that reads the user's y (module docstring).

    Parameters
    ----------
    d : ObserverDesign
        Designed for the compressed system.
    comp : OutputCompression
    system_user : object
        The compressed system with the user's C put back (for the verification).
    kind : str
    note_extra : str, optional

    Returns
    -------
    ObserverDesign
        Not verified yet (the caller verifies it with the user's C).
    """
    import dataclasses

    W = comp.W
    gains = set(OUTPUT_GAINS[kind]) - ({"K"} if d.spec.surface_name == "K" else set())
    mats = {k: (np.asarray(M) @ W if k in gains else M) for k, M in d.matrices.items()}
    notes = tuple(d.notes) + (comp.note(),) + ((note_extra,) if note_extra else ())
    return dataclasses.replace(d, system=system_user, matrices=mats, G=d.G @ W, notes=notes)
