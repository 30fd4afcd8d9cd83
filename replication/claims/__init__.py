"""The claims registry: printed values (transcribed once, as printed, in one TOML file
per chapter), read into :class:`PrintedClaim` records and judged against what the code
recomputes (:class:`Recomputed`) by the verdict rules of :mod:`replication.claims.verdicts`.

The modules: :mod:`~replication.claims.records` (the records and the enums that type them:
:class:`Outcome`, :class:`ErratumKind`, :class:`DiffersKind`, :class:`Uncounted`),
:mod:`~replication.claims.parsing` (printed matrices and sets with their half-unit
tolerances), :mod:`~replication.claims.verdicts` (the rules, stated in its docstring),
:mod:`~replication.claims.readings` (the readings of ambiguous text) and
:mod:`~replication.claims.derivations` (the derivation steps as claims).  This package
reads the claims files and re-exports the public names of all of them.
"""

from __future__ import annotations

import functools
import tomllib
from pathlib import Path

import numpy as np

from .parsing import parse_matrix, parse_set
from .records import (
    DESIGN_CHOICE,
    DIFFERS,
    DIFFERS_KINDS,
    ERRATUM,
    ERRATUM_KINDS,
    GIVEN_DATA,
    NOT_CHECKABLE,
    NOT_PRINTED,
    REPRODUCED,
    SEVERITY,
    STATEMENT_KINDS,
    UNCOUNTED,
    VERDICTS,
    ChoiceCheck,
    DiffersKind,
    ErratumKind,
    Outcome,
    PrintedClaim,
    ReadingOutcome,
    Recomputed,
    Uncounted,
    Verdict,
    category,
)
from .verdicts import decide, derive

__all__ = [
    "Outcome",
    "ErratumKind",
    "DiffersKind",
    "Uncounted",
    "REPRODUCED",
    "ERRATUM",
    "DIFFERS",
    "NOT_CHECKABLE",
    "DESIGN_CHOICE",
    "GIVEN_DATA",
    "NOT_PRINTED",
    "VERDICTS",
    "ERRATUM_KINDS",
    "DIFFERS_KINDS",
    "SEVERITY",
    "UNCOUNTED",
    "STATEMENT_KINDS",
    "PrintedClaim",
    "Recomputed",
    "ChoiceCheck",
    "ReadingOutcome",
    "Verdict",
    "load",
    "printed_matrix",
    "parse_matrix",
    "parse_set",
    "decide",
    "evaluate",
    "derive",
    "category",
]

_DIR = Path(__file__).parent


def load(chapter: str) -> list[PrintedClaim]:
    """The printed claims of a chapter (``claims/<chapter>.toml``), in file order.

    Parameters
    ----------
    chapter : str

    Returns
    -------
    list of PrintedClaim

    Raises
    ------
    ValueError
        Duplicate ids in the file.
    """
    return list(_parse_claims(chapter, (_DIR / f"{chapter}.toml").read_bytes()))


@functools.lru_cache(maxsize=64)
def _parse_claims(chapter: str, text: bytes) -> tuple[PrintedClaim, ...]:
    """The claims of one claims file's contents, parsed once per process (keyed on the bytes, so an
    edited file is parsed again; Chapter 4's run reads its file some 300 times)."""
    out = tuple(PrintedClaim(**c) for c in tomllib.loads(text.decode("utf-8"))["claim"])
    ids = [c.id for c in out]
    if len(set(ids)) != len(ids):
        raise ValueError(f"duplicate claim ids in {chapter}.toml")
    return out


def printed_matrix(chapter: str, claim_id: str) -> np.ndarray:
    """The printed value of a matrix claim, parsed from the claims file (so that code that
    substitutes a printed value into an equation never transcribes it a second time).

    Parameters
    ----------
    chapter, claim_id : str

    Returns
    -------
    ndarray

    Raises
    ------
    KeyError
        No such matrix/number claim.
    """
    claim = next((c for c in load(chapter) if c.id == claim_id), None)
    if claim is None or claim.kind not in ("matrix", "number", "choice", "data"):
        raise KeyError(f"{chapter}: no printed matrix claim {claim_id!r}")
    text = claim.printed if claim.printed.strip().startswith("[") else f"[{claim.printed}]"
    return parse_matrix(text)[0]


def evaluate(chapter: str, recomputed: dict[str, Recomputed]) -> list[Verdict]:
    """Verdicts for every entry of the chapter's claims file, in file order.

    Every entry must have a recomputed value produced by running the code (choices and
    data too: they are shown with what the code used); a missing one is a bug, not a NOT
    CHECKABLE verdict.

    Parameters
    ----------
    chapter : str
    recomputed : dict[str, Recomputed]

    Returns
    -------
    list of Verdict

    Raises
    ------
    KeyError
        A claim without recomputation, or a recomputation without claim.
    """
    claims = load(chapter)
    missing = [c.id for c in claims if c.id not in recomputed]
    extra = sorted(set(recomputed) - {c.id for c in claims})
    if missing or extra:
        raise KeyError(f"{chapter}: claims without recomputation {missing}, recomputations without claim {extra}")
    return [decide(c, recomputed[c.id]) for c in claims]
