"""Drawing a case of the campaign: a KIND's construction (through its family), possibly in other
bases, from a *source* (:class:`RngSource` here, hypothesis primitives in the tests).
"""

from __future__ import annotations

import numpy as np

from .. import planted
from ..errors import InvalidSystem
from ..families import FAMILIES, Case

__all__ = ["KINDS", "ENTRY", "Reject", "RngSource", "Case", "draw_case", "change_basis", "draw_poles"]


#: the KINDs in thesis order (those of the family registry; the constructions of :func:`draw_case`
#: are :data:`CONSTRUCTIONS`, the "families" of CAMPAIGN.json)
KINDS = tuple(FAMILIES)
#: entries of the drawn blocks are integers in [-ENTRY, ENTRY] (small, so every system is
#: exact data and a counterexample is readable)
ENTRY = 2


class Reject(Exception):
    """A draw that the construction cannot use (a rank condition failed); draw again."""


class RngSource:
    """Draws from a numpy Generator (the campaign); the tests' source draws with hypothesis.

    Parameters
    ----------
    rng : numpy.random.Generator
    """

    def __init__(self, rng: np.random.Generator):
        self.rng = rng

    def integer(self, lo: int, hi: int) -> int:
        """An integer in [lo, hi]."""
        return int(self.rng.integers(lo, hi + 1))

    def matrix(self, rows: int, cols: int, lo: int = -ENTRY, hi: int = ENTRY) -> np.ndarray:
        """A rows × cols matrix of integers in [lo, hi] (a fifth of them zero, at least)."""
        a = self.rng.integers(lo, hi + 1, size=(rows, cols)).astype(float)
        a[self.rng.random((rows, cols)) < 0.2] = 0.0
        return a

    def reject(self):
        """Give up this draw (:class:`Reject`)."""
        raise Reject()


def draw_case(src, kind: str, family: str, transform: bool | None = None) -> Case:
    """A system of KIND from the construction FAMILY (module docstring), possibly in other bases.

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    kind : str
        One of :data:`KINDS`.
    family : str
        One of the KIND family's constructions (:data:`CONSTRUCTIONS`; "lmi-gamma" only for
        KIND lipschitz).
    transform : bool, optional
        Apply a change of basis (default: drawn, about half the time).

    Returns
    -------
    Case

    Raises
    ------
    Reject
        Through ``src.reject()``.
    ValueError
        A construction the KIND does not have (e.g. "lmi-gamma" for another KIND).
    KeyError
        An unknown KIND.
    """
    case = FAMILIES[kind].draw(src, family)
    if transform if transform is not None else src.integer(0, 1):
        case = change_basis(src, case)
    return case


def _shears(src, n: int) -> tuple[np.ndarray, np.ndarray]:
    """1–3 shears I + c e_i e_jᵀ (i ≠ j, c = ±1, ±2) and the inverse of their product."""
    out = []
    for _ in range(src.integer(1, 3) if n > 1 else 0):
        i = src.integer(0, n - 1)
        j = (i + 1 + src.integer(0, n - 2)) % n
        out.append((i, j, (-2, -1, 1, 2)[src.integer(0, 3)]))
    return planted.shear_product(n, out)


def change_basis(src, case: Case) -> Case:
    """The case in other bases: state (x = T x̂), outputs (W y), inputs (u = V û) and, for the
    implicit forms (3.1), (6.2), the equations (S ·), each an integer unimodular product of
    shears (so the data stay integer and exact).

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    case : Case

    Returns
    -------
    Case
        With ``transforms`` naming what changed and ``base`` the system before.

    Raises
    ------
    Reject
        Through ``src.reject()`` (a change that makes an entry too large).
    """
    s = case.system
    T, Ti = _shears(src, s.C.shape[1])
    W, _ = _shears(src, s.C.shape[0])
    V, _ = _shears(src, s.B.shape[1])
    S = _shears(src, s.E.shape[0])[0] if FAMILIES[case.kind].implicit else None
    try:
        new = planted.transformed(s, T=T, T_inv=Ti, W=W, V=V, S=S)
    except InvalidSystem:
        src.reject()
    names = tuple(
        nm
        for nm, M in (("state", T), ("output", W), ("input", V), ("equations", S))
        if M is not None and not np.array_equal(M, np.eye(M.shape[0]))
    )
    return Case(
        case.kind,
        case.family,
        new,
        case.r_tilde,
        case.expect,
        case.planted_N22,
        case.redundant,
        names,
        case.system,
        {**case.extra},
    )


def draw_poles(src, count: int) -> list[complex]:
    """``count`` distinct poles in the open left half-plane: −a/2 (a = 1..12) and pairs
    −a/2 ± i b/2 (b = 1..6), complex ones in conjugate pairs.

    Parameters
    ----------
    src : RngSource or the tests' hypothesis source
    count : int

    Returns
    -------
    list of complex
    """
    out: list[complex] = []
    while len(out) < count:
        re = -src.integer(1, 12) / 2
        if count - len(out) >= 2 and src.integer(0, 1):
            z = complex(re, src.integer(1, 6) / 2)
            cand = [z, z.conjugate()]
        else:
            cand = [complex(re, 0.0)]
        if all(abs(c - o) > 0.25 for c in cand for o in out):
            out += cand
        else:
            out.append(complex(-(len(out) + 7), 0.0))  # a distinct real pole; never loops for long
    return out
