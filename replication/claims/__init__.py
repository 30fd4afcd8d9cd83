"""The claims registry: printed values (transcribed once, as printed, in one TOML file
per chapter) and the rules that turn printed vs recomputed into a verdict.

Verdict rules (computed, never written by hand):

* ``REPRODUCED``: the recomputed value agrees with the printed one within tolerance, and
  the printed statement needs no correction.  Tolerance of a printed number: half a
  unit of its last printed digit, unless the claim says otherwise; a printed integer (no
  decimal point) is compared *exactly* with the exact rational recomputation when one
  exists.  Behaviours and theorems are REPRODUCED when the independent test confirms
  them as printed; a derivation step when it is verified as printed.
* ``ERRATUM``: the printed value is shown wrong — substituted into a constraint the
  theorem requires it leaves a residual the recomputed value does not (both residuals are
  shown); for a theorem, a counterexample is exhibited; for a statement or derivation,
  it holds only after a correction (``Recomputed.correction``), or fails.  Every ERRATUM
  carries a kind: typo, proof gap, false statement or data error (from the claims file).
* ``DIFFERS``: they disagree and neither is shown wrong (e.g. the value depends on a free
  choice or on data the thesis does not give); the note says what was tried.
* ``NOT CHECKABLE``: the thesis lacks what is needed; the note says what is missing.

Three rules refine these (issue 16):

* **Readings.** A claim that depends on an ambiguity of the text declares the readings of
  it (:mod:`replication.claims.readings`) and is recomputed under every one
  (``Recomputed.under``).  Each reading is judged by the rules above; the same verdict
  under all of them is the verdict, a split is DIFFERS (reading-dependent) with every result
  shown.  So ERRATUM needs failure under every consistent reading.
* **Choice invariance.** A verdict that rests on a non-unique object (an LMI certificate,
  Z2, a generalised inverse, a controller structure, a horizon, a tolerance) records the
  set of choices it was checked over (``Recomputed.choices``); when the outcome is not the
  same for all of them the verdict is DIFFERS (choice-dependent) with the range.
* **Derived verdicts.** A summary judged by the verdicts of the claims it summarises
  (``derived_from``) is shown with its sources and is not counted: it would count their
  errors a second time.

Erratum kinds (:class:`ErratumKind`): typo (a slip of notation, sign, index or
dimension: the statement holds once it is fixed), proof gap (the argument does not
establish the step; it holds for another reason or with another hypothesis), false
statement (wrong as stated under every reading: a counterexample exists), data error (a
printed number of a worked example is wrong), inconsistency (the text's own choice departs
from its own stated rule or recommendation; no mathematical statement is false).

Any verdict other than REPRODUCED must carry a note (a test enforces it); a note never
decides a verdict.  Entries that are not claims are kept apart and never counted:
``choice`` (a value the thesis chooses freely, e.g. Z1 = 0), ``data`` (input data taken
from elsewhere, e.g. a data sheet) and ``not printed`` values (what the thesis does not
print, recomputed for the reader).
"""
from __future__ import annotations

import functools
import re
import tomllib
from dataclasses import dataclass, field
from enum import StrEnum
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..formatting import fmt_num, fmt_value, to_json
from ..tolerances import CLAIM_RESIDUAL_TOL, PRINTED_SLACK
from .readings import READINGS, reading, siblings

__all__ = ["Outcome", "ErratumKind", "DiffersKind", "REPRODUCED", "ERRATUM", "DIFFERS", "NOT_CHECKABLE", "VERDICTS",
           "ERRATUM_KINDS", "DIFFERS_KINDS", "UNCOUNTED", "PrintedClaim", "Recomputed", "ChoiceCheck", "ReadingOutcome",
           "Verdict", "load", "printed_matrix", "parse_matrix", "parse_set", "decide", "evaluate", "derive", "category"]


class Outcome(StrEnum):
    """The four counted verdicts (module docstring)."""

    REPRODUCED = "REPRODUCED"
    ERRATUM = "ERRATUM"
    DIFFERS = "DIFFERS"
    NOT_CHECKABLE = "NOT CHECKABLE"


class ErratumKind(StrEnum):
    """What kind of error an ERRATUM is (defined in the module docstring and the README)."""

    TYPO = "typo"
    PROOF_GAP = "proof gap"
    FALSE_STATEMENT = "false statement"
    DATA_ERROR = "data error"
    INCONSISTENCY = "inconsistency"


class DiffersKind(StrEnum):
    """Why a DIFFERS is one: the outcome depends on a reading of the text or on a free choice."""

    READING = "reading-dependent"
    CHOICE = "choice-dependent"


REPRODUCED, ERRATUM, DIFFERS, NOT_CHECKABLE = Outcome
VERDICTS = tuple(Outcome)
ERRATUM_KINDS = tuple(ErratumKind)
DIFFERS_KINDS = tuple(DiffersKind)
#: erratum kinds from the mildest to the most severe (what a derived summary inherits)
SEVERITY = (ErratumKind.TYPO, ErratumKind.INCONSISTENCY, ErratumKind.PROOF_GAP, ErratumKind.DATA_ERROR,
            ErratumKind.FALSE_STATEMENT)
#: pseudo-verdicts of entries that are not claims (shown apart, never counted)
DESIGN_CHOICE, GIVEN_DATA, NOT_PRINTED = "DESIGN CHOICE", "DATA", "NOT PRINTED"
UNCOUNTED = (DESIGN_CHOICE, GIVEN_DATA, NOT_PRINTED)
#: claim kinds (how the printed text is read) → category (what kind of statement it is)
_CATEGORY = {"matrix": "number", "set": "number", "number": "number", "holds": "number", "behaviour": "behaviour",
             "theorem": "theorem", "derivation": "derivation", "choice": "choice", "data": "data"}

_DIR = Path(__file__).parent


@dataclass(frozen=True)
class PrintedClaim:
    """One entry of a claims file, as printed.

    Attributes
    ----------
    id, where, printed, kind, statement : str
        ``kind`` says how ``printed`` is read: matrix, set, number, holds, behaviour,
        theorem, derivation, choice, data.
    tol : float, optional
        Overrides the half-unit rule.
    erratum_kind : str, optional
        typo | proof gap | false statement | data error: what kind of error it is if the
        verdict is ERRATUM (a judgement recorded once, with the transcription).
    headline : bool or str
        A finding for the first screen of the report: the sentence it is stated in there (one
        whole sentence of at most about 300 characters; ``true`` alone is not enough).
    short : str, optional
        The statement written for a table cell where the printed text is long (the full printed
        text stays in the evidence; a cell never holds a cut piece of it).
    derived_from : tuple of str
        For a summary statement (Chapter 7): the claims it summarises; see :func:`derive`.
    readings : tuple of str
        The readings (:mod:`replication.claims.readings`) the claim is judged under: all
        the readings of each question it depends on.
    """

    id: str
    where: str
    printed: str
    kind: str
    statement: str = ""
    tol: float | None = None
    erratum_kind: ErratumKind | None = None
    headline: bool | str = False
    derived_from: tuple[str, ...] = ()
    readings: tuple[str, ...] = ()
    short: str | None = None

    def __post_init__(self):
        object.__setattr__(self, "derived_from", tuple(self.derived_from))
        object.__setattr__(self, "readings", tuple(self.readings))
        if self.kind not in _CATEGORY:
            raise ValueError(f"claim {self.id}: unknown kind {self.kind!r}")
        if self.erratum_kind is not None:
            if self.erratum_kind not in ERRATUM_KINDS:
                raise ValueError(f"claim {self.id}: erratum_kind must be one of {', '.join(ERRATUM_KINDS)}")
            object.__setattr__(self, "erratum_kind", ErratumKind(self.erratum_kind))
        for rid in self.readings:
            missing = set(siblings(rid)) - set(self.readings)  # raises KeyError for an unknown reading
            if missing:
                raise ValueError(f"claim {self.id}: reading {rid} without its siblings {sorted(missing)} (a claim is "
                                 "judged under every reading of a question)")


def category(kind: str) -> str:
    """number / behaviour / theorem / derivation / choice / data for a claim kind."""
    return _CATEGORY[kind]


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


# ----------------------------------------------------------------- parsing
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def _token_tol(tok: str) -> tuple[float, bool]:
    """(half a unit of the last printed digit, printed as an integer?)"""
    t = tok.lstrip("+-")
    if "e" in t.lower():
        mant, exp = re.split("[eE]", t)
        dec = len(mant.split(".")[1]) if "." in mant else 0
        return 0.5 * 10.0 ** (int(exp) - dec), False
    if "." in t:
        return 0.5 * 10.0 ** (-len(t.split(".")[1])), False
    return 0.5, True


def parse_matrix(text: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[list[str]]]:
    """'[1 1; 0 0]', '[0 0.5]^T' → (values, half-unit tolerances, integer mask, tokens).

    Parameters
    ----------
    text : str

    Returns
    -------
    (ndarray, ndarray, ndarray, list of list of str)

    Raises
    ------
    ValueError
        Not of the form [a b; c d] or ragged.
    """
    s = text.strip()
    transpose = s.endswith("^T")
    if transpose:
        s = s[:-2].strip()
    if not (s.startswith("[") and s.endswith("]")):
        raise ValueError(f"printed matrix must look like [a b; c d], got {text!r}")
    rows = [r.split() for r in s[1:-1].split(";")]
    if len({len(r) for r in rows}) != 1:
        raise ValueError(f"ragged printed matrix {text!r}")
    vals = np.array([[float(x) for x in r] for r in rows])
    tt = [[_token_tol(x) for x in r] for r in rows]
    tol = np.array([[a for a, _ in r] for r in tt])
    intmask = np.array([[b for _, b in r] for r in tt])
    if transpose:
        vals, tol, intmask = vals.T, tol.T, intmask.T
        rows = [list(x) for x in zip(*rows)]
    return vals, tol, intmask, rows


def parse_set(text: str) -> tuple[np.ndarray, np.ndarray]:
    """'{0, -4}' → sorted values and tolerances.

    Parameters
    ----------
    text : str

    Returns
    -------
    (ndarray, ndarray)

    Raises
    ------
    ValueError
        Not of the form {a, b}.
    """
    s = text.strip()
    if not (s.startswith("{") and s.endswith("}")):
        raise ValueError(f"printed set must look like {{a, b}}, got {text!r}")
    toks = [t.strip() for t in s[1:-1].split(",")]
    pairs = sorted(((float(t), _token_tol(t)[0]) for t in toks), key=lambda p: p[0])
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


# ----------------------------------------------------------------- verdicts
@dataclass(frozen=True)
class ChoiceCheck:
    """The set of choices of a non-unique object a claim's outcome was checked over.

    Attributes
    ----------
    what : str
        The non-unique object (e.g. "the LMI certificate (R, T, β1, β2)").
    how : str
        How the set was formed: the stated sample, or the analytic argument that covers
        every choice.
    outcomes : tuple of (str, bool)
        Each choice sampled (a label) and whether the claim's test holds with it; empty
        when ``analytic`` covers them all.
    analytic : bool
        The outcome is shown to be the same for every choice (``how`` says why).
    """

    what: str
    how: str
    outcomes: tuple[tuple[str, bool], ...] = ()
    analytic: bool = False

    def invariant(self, value: bool | None = None) -> bool:
        """Do all sampled choices give the same outcome (and, when given, ``value``)?"""
        got = {bool(v) for _, v in self.outcomes}
        return len(got) <= 1 and (value is None or not got or got == {bool(value)})

    def summary(self) -> str:
        """One line: what was varied, over which set, and with what outcome."""
        if self.analytic:
            return f"{self.what}: the same for every choice ({self.how})"
        held = [lab for lab, v in self.outcomes if v]
        return (f"{self.what}, {self.how}: holds for {len(held)} of {len(self.outcomes)} choices"
                + (f" ({'; '.join(lab + (': holds' if v else ': fails') for lab, v in self.outcomes)})"
                   if 0 < len(held) < len(self.outcomes) else ""))


@dataclass
class Recomputed:
    """What running the code gives for one claim (never stored, always produced).

    Attributes
    ----------
    value : object
        ndarray, list of eigenvalues, bool, float, or None (not checkable).
    exact : object
        sympy Matrix when computed exactly.
    display : str, optional
        How to show the recomputed value (else formatted from value).
    residual_printed, residual_recomputed : dict, optional
        Constraint label → residual with the printed and the recomputed value.
    counterexample : str, optional
        For theorem claims that fail.
    depends_on : tuple of str
        Assumption ids.
    note : str, optional
        One or two sentences: why the verdict is what it is.
    evidence : str, optional
        The full evidence (shown once, in its own paragraph, linked from everywhere).
    correction : str, optional
        The corrected statement or value when the printed one needs correction (then the
        claim cannot be REPRODUCED).
    under : dict[str, Recomputed], optional
        For a claim with readings: the recomputation under each reading (reading id →
        Recomputed); the other fields are then unused (see :meth:`by_reading`).
    choices : ChoiceCheck, optional
        The choices of a non-unique object the outcome was checked over.
    checked_by : tuple of str
        The independent computations that establish the outcome (for an erratum: at least
        two that agree, e.g. "closed form", "event-located ODE", "exact rationals").
    witness : dict, optional
        The data of a counterexample (arrays, numbers), for re-checking it independently.
    inherited : str, optional
        For a derived summary (:func:`derive`): the erratum or DIFFERS kind of its sources.
    """

    value: object
    exact: object = None
    display: str | None = None
    residual_printed: dict | None = None
    residual_recomputed: dict | None = None
    counterexample: str | None = None
    depends_on: tuple[str, ...] = ()
    note: str | None = None
    evidence: str | None = None
    correction: str | None = None
    under: dict | None = None
    choices: ChoiceCheck | None = None
    checked_by: tuple[str, ...] = ()
    witness: dict | None = None
    inherited: str | None = None

    @classmethod
    def by_reading(cls, results: dict) -> "Recomputed":
        """A claim recomputed under each of its readings (reading id → Recomputed)."""
        deps = tuple(dict.fromkeys(d for rc in results.values() for d in rc.depends_on))
        return cls(None, under=dict(results), depends_on=deps)


@dataclass(frozen=True)
class ReadingOutcome:
    """A claim's verdict under one reading (shown beside the combined verdict)."""

    reading: str
    verdict: str
    erratum_kind: str | None
    recomputed: str
    note: str | None
    checked_by: tuple[str, ...] = ()

    def as_dict(self) -> dict:
        return {"reading": self.reading, "verdict": str(self.verdict),
                "erratum_kind": None if self.erratum_kind is None else str(self.erratum_kind),
                "recomputed": self.recomputed, "note": self.note, "checked_by": list(self.checked_by)}


@dataclass(frozen=True)
class Verdict:
    """A decided claim (or an uncounted entry: choice, data, not printed, a derived summary)."""

    id: str
    where: str
    printed: str
    recomputed: str
    verdict: str
    note: str | None
    statement: str = ""
    depends_on: tuple[str, ...] = ()
    kind: str = "number"
    erratum_kind: str | None = None
    headline: bool | str = False
    evidence: str | None = None
    correction: str | None = None
    value: object = field(default=None, repr=False)
    differs_kind: str | None = None
    readings: tuple[ReadingOutcome, ...] = ()
    checked_by: tuple[str, ...] = ()
    choices: str | None = None
    derived_from: tuple[str, ...] = ()
    witness: dict | None = field(default=None, repr=False)
    short: str | None = None

    @property
    def counted(self) -> bool:
        """Counted in the scoreboard: a claim's own verdict (not a derived summary's)."""
        return self.verdict in VERDICTS and not self.derived_from

    @property
    def label(self) -> str:
        """The verdict with its kind, e.g. "ERRATUM (typo)", "DIFFERS (reading-dependent)"."""
        kind = self.erratum_kind or self.differs_kind
        return f"{self.verdict} ({kind})" if kind else str(self.verdict)

    def as_dict(self) -> dict:
        """JSON fields: the human strings plus ``value`` (numbers; exact rationals as "p/q"),
        ``kind``, ``erratum_kind``, ``differs_kind``, ``depends_on``, ``readings`` (the verdict
        under each reading), ``checked_by`` (the independent computations), ``choices`` (the
        choice set checked over), ``derived_from`` and ``counted``."""
        s = lambda x: None if x is None else str(x)  # noqa: E731  (plain strings, not enum names)
        return {"id": self.id, "where": self.where, "printed": self.printed, "recomputed": self.recomputed,
                "verdict": s(self.verdict), "note": self.note, "kind": self.kind, "erratum_kind": s(self.erratum_kind),
                "differs_kind": s(self.differs_kind), "depends_on": list(self.depends_on),
                "value": to_json(self.value), "correction": self.correction, "headline": self.headline,
                "readings": [r.as_dict() for r in self.readings], "checked_by": list(self.checked_by),
                "choices": self.choices, "derived_from": list(self.derived_from), "counted": self.counted}


def _exact_entry_equal(e, printed: float) -> bool:
    import sympy as sp

    return sp.nsimplify(e) == sp.Rational(Fraction(repr(float(printed))))


def decide(claim: PrintedClaim, rc: Recomputed) -> Verdict:
    """Apply the verdict rules of the module docstring.

    Parameters
    ----------
    claim : PrintedClaim
    rc : Recomputed
        For a claim with readings, :meth:`Recomputed.by_reading` with one recomputation
        per declared reading.

    Returns
    -------
    Verdict

    Raises
    ------
    ValueError
        An ERRATUM whose claim has no ``erratum_kind`` (every erratum must say what kind
        of error it is); readings recomputed that the claim does not declare, or the other
        way round.
    """
    if claim.readings or rc.under:
        return _decide_readings(claim, rc)
    return _decide_one(claim, rc)


def _decide_one(claim: PrintedClaim, rc: Recomputed) -> Verdict:
    """The verdict of one recomputation (no readings), with the choice-invariance rule."""
    shown = rc.display if rc.display is not None else fmt_value(rc.exact if rc.exact is not None else rc.value)
    verdict, why = _decide(claim, rc)
    verdict, why, differs_kind = _choice_rule(verdict, why, rc)
    note = rc.note
    if why and verdict != REPRODUCED:
        note = f"{why} {note}" if note else why
    kind = claim.erratum_kind
    if claim.derived_from and rc.inherited:  # a summary takes the kind of the verdicts it is derived from
        kind = ErratumKind(rc.inherited) if verdict == ERRATUM else kind
        differs_kind = DiffersKind(rc.inherited) if verdict == DIFFERS else differs_kind
    if verdict == ERRATUM and kind is None:
        raise ValueError(f"claim {claim.id}: verdict ERRATUM but its claims file gives no erratum_kind")
    value = rc.exact if rc.exact is not None else rc.value
    return Verdict(claim.id, claim.where, claim.printed, shown, verdict, note, claim.statement, rc.depends_on,
                   category(claim.kind), kind if verdict == ERRATUM else None, claim.headline,
                   rc.evidence, rc.correction, value, differs_kind, (), tuple(rc.checked_by),
                   rc.choices.summary() if rc.choices else None, claim.derived_from, rc.witness,
                   short=claim.short)


def _choice_rule(verdict: str, why: str, rc: Recomputed) -> tuple[str, str, str | None]:
    """A counted verdict that is not the same for every choice checked becomes DIFFERS
    (choice-dependent), with the range of outcomes."""
    ch = rc.choices
    value = bool(rc.value) if isinstance(rc.value, (bool, np.bool_)) else None  # statements: their test's outcome
    if ch is None or verdict not in VERDICTS or verdict == NOT_CHECKABLE or ch.invariant(value):
        return verdict, why, None
    return DIFFERS, f"Choice-dependent: {ch.summary()}.", DiffersKind.CHOICE


def _decide_readings(claim: PrintedClaim, rc: Recomputed) -> Verdict:
    """Judge the claim under each declared reading and combine (module docstring)."""
    under = rc.under or {}
    if set(under) != set(claim.readings):
        raise ValueError(f"claim {claim.id}: declares readings {list(claim.readings)}, recomputed under "
                         f"{sorted(under)}")
    each = {rid: _decide_one(claim, under[rid]) for rid in claim.readings}
    outs = tuple(ReadingOutcome(rid, v.verdict, v.erratum_kind, v.recomputed, v.note, v.checked_by)
                 for rid, v in each.items())
    verdicts = {v.verdict for v in each.values()}
    first = next(iter(each.values()))
    shown = "; ".join(f"{reading(rid).label}: {v.recomputed}" for rid, v in each.items())
    listed = "; ".join(f"{reading(o.reading).label}: {_label(o.verdict, o.erratum_kind)}" for o in outs)
    if len(verdicts) == 1 and first.verdict in VERDICTS:
        verdict, kind, differs = first.verdict, first.erratum_kind, first.differs_kind
        note = None if verdict == REPRODUCED else f"The same under every reading ({listed}). {first.note or ''}".strip()
    elif len(verdicts) == 1:  # an uncounted entry (choice, data, not printed) does not depend on a reading
        raise ValueError(f"claim {claim.id}: an uncounted entry ({first.verdict}) cannot have readings")
    else:
        verdict, kind, differs = DIFFERS, None, DiffersKind.READING
        note = f"Reading-dependent: {listed}."
    return Verdict(claim.id, claim.where, claim.printed, shown, verdict, note, claim.statement, rc.depends_on,
                   category(claim.kind), kind, claim.headline, _readings_evidence(each),
                   first.correction if len(verdicts) == 1 else None, None, differs, outs,
                   tuple(dict.fromkeys(c for v in each.values() for c in v.checked_by)), None, claim.derived_from,
                   short=claim.short)


def _label(verdict: str, kind: str | None) -> str:
    return f"{verdict} ({kind})" if kind else str(verdict)


def _readings_evidence(each: dict) -> str:
    """Every reading's recomputation, verdict, note and evidence, one paragraph each."""
    parts = []
    for rid, v in each.items():
        r = reading(rid)
        body = " ".join(x for x in (v.note, v.correction and f"Correction: {v.correction}", v.evidence,
                                    v.checked_by and f"Checked by: {'; '.join(v.checked_by)}.") if x)
        parts.append(f"Under the reading '{r.label}' ({rid}): {v.recomputed} → {_label(v.verdict, v.erratum_kind)}."
                     + (f" {body}" if body else ""))
    return " ".join(parts)


def _residual_erratum(rc: Recomputed) -> tuple[bool, str]:
    if not rc.residual_printed:
        return False, ""
    bad = {k: v for k, v in rc.residual_printed.items() if v > CLAIM_RESIDUAL_TOL}
    ok = all(v <= CLAIM_RESIDUAL_TOL for v in (rc.residual_recomputed or {}).values())
    if bad and ok and rc.residual_recomputed is not None:
        parts = ", ".join(f"{k}: {fmt_num(v, 3)} (recomputed: {fmt_num(rc.residual_recomputed.get(k, 0.0), 3)})"
                          for k, v in sorted(bad.items()))
        return True, f"Printed value violates {parts}."
    return False, ""


def _decide(claim: PrintedClaim, rc: Recomputed) -> tuple[str, str]:
    kind = claim.kind
    if kind in ("choice", "data"):
        return (DESIGN_CHOICE if kind == "choice" else GIVEN_DATA), ""
    if claim.printed.strip() == "not printed":
        return NOT_PRINTED, ""
    if rc.value is None and rc.exact is None:
        return NOT_CHECKABLE, ""
    if kind in ("holds", "behaviour", "theorem", "derivation"):
        return _decide_statement(claim, rc)
    if kind == "set":
        return _decide_set(claim, rc)
    return _decide_matrix(claim, rc)


def _decide_statement(claim: PrintedClaim, rc: Recomputed) -> tuple[str, str]:
    expected = claim.printed.strip().lower() not in ("fails", "false", "does not hold")
    if bool(rc.value) == expected:
        if rc.correction:
            return ERRATUM, f"Holds only after correction: {rc.correction}"
        return REPRODUCED, ""
    if rc.counterexample:
        return ERRATUM, f"Counterexample: {rc.counterexample}."
    if claim.kind == "derivation":
        return ERRATUM, f"Fails: {rc.correction}" if rc.correction else "Fails."
    err, why = _residual_erratum(rc)
    return (ERRATUM, why) if err else (DIFFERS, "")


def _decide_set(claim: PrintedClaim, rc: Recomputed) -> tuple[str, str]:
    pv, pt = parse_set(claim.printed)
    got = np.array(sorted(np.asarray(rc.value, dtype=complex), key=lambda z: (z.real, z.imag)))
    tol = (claim.tol or 0) + pt
    if got.shape == pv.shape and np.all(np.abs(got.imag) <= pt) and np.all(np.abs(got.real - pv) <= tol):
        return REPRODUCED, ""
    return DIFFERS, ""


def _decide_matrix(claim: PrintedClaim, rc: Recomputed) -> tuple[str, str]:
    printed = claim.printed if claim.kind == "matrix" else f"[{claim.printed}]"
    pv, pt, pint, _ = parse_matrix(printed)
    val = np.atleast_2d(np.asarray(rc.value, dtype=float))
    if val.shape != pv.shape:
        err, why = _residual_erratum(rc)
        shape_note = f"Printed shape {pv.shape[0]}x{pv.shape[1]}, recomputed {val.shape[0]}x{val.shape[1]}."
        return (ERRATUM, f"{shape_note} {why}") if err else (DIFFERS, shape_note)
    tol = pt if claim.tol is None else np.full(pt.shape, claim.tol)
    ok = np.abs(val - pv) <= tol * (1 + PRINTED_SLACK)
    if rc.exact is not None and claim.tol is None:
        for i, j in zip(*np.nonzero(pint)):
            ok[i, j] = _exact_entry_equal(rc.exact[i, j], pv[i, j])
    if ok.all():
        return (ERRATUM, f"Holds only after correction: {rc.correction}") if rc.correction else (REPRODUCED, "")
    err, why = _residual_erratum(rc)
    return (ERRATUM, why) if err else (DIFFERS, "")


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


def derive(claim: PrintedClaim, verdicts: dict[str, "Verdict"]) -> Recomputed:
    """A summary statement judged by the verdicts of the claims it summarises.

    It holds when every claim of ``claim.derived_from`` is REPRODUCED; an ERRATUM among
    them is its counterexample and gives it the most severe kind among them
    (:data:`SEVERITY`); otherwise (DIFFERS, NOT
    CHECKABLE among them) it is not shown, with the kind of the first DIFFERS.  The result
    is not counted (:attr:`Verdict.counted`): it would count its sources a second time.

    Parameters
    ----------
    claim : PrintedClaim
    verdicts : dict[str, Verdict]
        At least the claims it is derived from.

    Returns
    -------
    Recomputed

    Raises
    ------
    KeyError
        A source claim without a verdict.
    """
    src = [verdicts[c] for c in claim.derived_from]
    bad = [v for v in src if v.verdict == ERRATUM]
    shown = "; ".join(f"{v.id}: {v.label}" for v in src)
    cex = "; ".join(f"{v.id} is ERRATUM ({v.erratum_kind})" for v in bad) + (" (their evidence)" if bad else "")
    open_ = [v for v in src if v.verdict not in (REPRODUCED, ERRATUM)]
    worst = max(bad, key=lambda v: SEVERITY.index(v.erratum_kind), default=None)
    inherited = worst.erratum_kind if worst else next((v.differs_kind for v in open_ if v.differs_kind), None)
    return Recomputed(all(v.verdict == REPRODUCED for v in src), display=f"derived from {shown}",
                      counterexample=cex or None, inherited=None if inherited is None else str(inherited),
                      note=None if bad or not open_ else
                      f"Not shown: {', '.join(v.id for v in open_)} neither reproduced nor refuted.")
