"""The campaign's counts per claim (:class:`Tally`) and a counterexample as JSON data (:func:`system_data`)."""

from __future__ import annotations

import numpy as np

from ..families import family_of

__all__ = ["Tally", "system_data"]


class Tally:
    """Per claim: systems tried, agreeing, undecidable in floating point, and the smallest
    disagreement (by number of entries, then by the sum of |entries|)."""

    def __init__(self):
        self.claims: dict[str, dict] = {}

    def record(self, cid: str, statement: str, agreed: bool | None, system=None, detail: str = "") -> None:
        c = self.claims.setdefault(
            cid, dict(id=cid, statement=statement, tried=0, agreed=0, undecided=0, counterexample=None)
        )
        if agreed is None:
            c["undecided"] += 1
            return
        c["tried"] += 1
        c["agreed"] += bool(agreed)
        if not agreed and system is not None:
            cand = dict(size=_size(system), system=system_data(system), detail=detail)
            old = c["counterexample"]
            if old is None or cand["size"] < old["size"]:
                c["counterexample"] = cand

    def as_list(self) -> list:
        return [self.claims[k] for k in sorted(self.claims)]


def system_data(system) -> dict:
    """The system's matrices as JSON numbers: integers where integral, else floats (which JSON
    writes as their shortest decimal, so the data are exact as written), plus the class name.

    Parameters
    ----------
    system : object

    Returns
    -------
    dict
    """

    def num(x):
        x = float(x)
        return int(x) if x == int(x) and abs(x) < 2**53 else x

    out = {name: [[num(v) for v in row] for row in np.atleast_2d(M)] for name, M in system.floats.items()}
    for key in family_of(system).spec.scalar_keys:  # γ of (5.19)
        out[key] = num(getattr(system, key))
    out["class"] = type(system).__name__
    return out


def _size(system) -> tuple:
    mats = [np.asarray(M) for M in system.floats.values()]
    return (sum(M.size for M in mats), float(sum(np.abs(M).sum() for M in mats)))
