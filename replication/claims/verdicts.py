"""The verdict rules: printed (:class:`PrintedClaim`) vs recomputed (:class:`Recomputed`) → a
:class:`Verdict` (computed, never written by hand).

* ``REPRODUCED``: the recomputed value agrees with the printed one within tolerance, and
  the printed statement needs no correction.  Tolerance of a printed number: half a
  unit of its last printed digit, unless the claim says otherwise; a printed integer (no
  decimal point) is compared *exactly* with the exact rational recomputation when one
  exists.  Behaviours and theorems are REPRODUCED when the independent test confirms
  them as printed (``PrintedClaim.printed_holds`` says whether the thesis asserts that the
  statement holds or that it fails); a derivation step when it is verified as printed.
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
decides a verdict.  Entries that are not claims (:class:`Uncounted`) are kept apart and
never counted: ``choice`` (a value the thesis chooses freely, e.g. Z1 = 0), ``data`` (input
data taken from elsewhere, e.g. a data sheet) and ``not printed`` values (what the thesis
does not print, recomputed for the reader).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ..formatting import fmt_num, fmt_value
from ..tolerances import CLAIM_RESIDUAL_TOL, PRINTED_SLACK
from .parsing import parse_matrix, parse_set
from .readings import reading
from .records import (
    DESIGN_CHOICE,
    DIFFERS,
    ERRATUM,
    GIVEN_DATA,
    NOT_CHECKABLE,
    NOT_PRINTED,
    REPRODUCED,
    SEVERITY,
    STATEMENT_KINDS,
    VERDICTS,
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

__all__ = ["decide", "derive"]

#: what one rule gives: the verdict and why (the sentence that starts its note; "" for none)
Ruling = tuple[Outcome | Uncounted, str]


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


# ------------------------------------------------------------- one recomputation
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
    return Verdict(
        claim.id,
        claim.where,
        claim.printed,
        shown,
        verdict,
        note,
        claim.statement,
        rc.depends_on,
        category(claim.kind),
        erratum_kind=kind if verdict == ERRATUM else None,
        headline=claim.headline,
        evidence=rc.evidence,
        correction=rc.correction,
        value=rc.exact if rc.exact is not None else rc.value,
        differs_kind=differs_kind,
        checked_by=tuple(rc.checked_by),
        choices=rc.choices.summary() if rc.choices else None,
        derived_from=claim.derived_from,
        witness=rc.witness,
        short=claim.short,
    )


def _choice_rule(verdict, why: str, rc: Recomputed) -> tuple[Outcome | Uncounted, str, DiffersKind | None]:
    """A counted verdict that is not the same for every choice checked becomes DIFFERS
    (choice-dependent), with the range of outcomes."""
    ch = rc.choices
    value = bool(rc.value) if isinstance(rc.value, (bool, np.bool_)) else None  # statements: their test's outcome
    if ch is None or verdict not in VERDICTS or verdict == NOT_CHECKABLE or ch.invariant(value):
        return verdict, why, None
    return DIFFERS, f"Choice-dependent: {ch.summary()}.", DiffersKind.CHOICE


def _decide(claim: PrintedClaim, rc: Recomputed) -> Ruling:
    """The rule for the claim's kind: uncounted entries, NOT CHECKABLE, statements, sets, values."""
    kind = claim.kind
    if kind in ("choice", "data"):
        return (DESIGN_CHOICE if kind == "choice" else GIVEN_DATA), ""
    if claim.printed.strip() == "not printed":
        return NOT_PRINTED, ""
    if rc.value is None and rc.exact is None:
        return NOT_CHECKABLE, ""
    if kind in STATEMENT_KINDS:
        return _decide_statement(claim, rc)
    if kind == "set":
        return _decide_set(claim, rc)
    return _decide_matrix(claim, rc)


def _decide_statement(claim: PrintedClaim, rc: Recomputed) -> Ruling:
    """A statement: its test's outcome against what the thesis asserts (``printed_holds``)."""
    if bool(rc.value) == claim.printed_holds:
        if rc.correction:
            return ERRATUM, f"Holds only after correction: {rc.correction}"
        return REPRODUCED, ""
    if rc.counterexample:
        return ERRATUM, f"Counterexample: {rc.counterexample}."
    if claim.kind == "derivation":
        return ERRATUM, f"Fails: {rc.correction}" if rc.correction else "Fails."
    err, why = _residual_erratum(rc)
    return (ERRATUM, why) if err else (DIFFERS, "")


def _decide_set(claim: PrintedClaim, rc: Recomputed) -> Ruling:
    """A printed set of eigenvalues: the same values, each within its half unit, real where printed real."""
    pv, pt = parse_set(claim.printed)
    got = np.array(sorted(np.asarray(rc.value, dtype=complex), key=lambda z: (z.real, z.imag)))
    tol = (claim.tol or 0) + pt
    if got.shape == pv.shape and np.all(np.abs(got.imag) <= pt) and np.all(np.abs(got.real - pv) <= tol):
        return REPRODUCED, ""
    return DIFFERS, ""


def _decide_matrix(claim: PrintedClaim, rc: Recomputed) -> Ruling:
    """A printed matrix or number: entrywise within half a unit (printed integers exactly against
    the exact recomputation); a mismatch is an ERRATUM only when the residual rule shows it."""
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


def _exact_entry_equal(e, printed: float) -> bool:
    """A printed integer entry against its exact recomputation, in rationals."""
    import sympy as sp

    return sp.nsimplify(e) == sp.Rational(Fraction(repr(float(printed))))


def _residual_erratum(rc: Recomputed) -> tuple[bool, str]:
    """The residual rule: the printed value violates a constraint the recomputed one satisfies."""
    if not rc.residual_printed:
        return False, ""
    bad = {k: v for k, v in rc.residual_printed.items() if v > CLAIM_RESIDUAL_TOL}
    ok = all(v <= CLAIM_RESIDUAL_TOL for v in (rc.residual_recomputed or {}).values())
    if bad and ok and rc.residual_recomputed is not None:
        parts = ", ".join(
            f"{k}: {fmt_num(v, 3)} (recomputed: {fmt_num(rc.residual_recomputed.get(k, 0.0), 3)})"
            for k, v in sorted(bad.items())
        )
        return True, f"Printed value violates {parts}."
    return False, ""


# ------------------------------------------------------------------ readings
def _decide_readings(claim: PrintedClaim, rc: Recomputed) -> Verdict:
    """Judge the claim under each declared reading and combine (module docstring)."""
    under = rc.under or {}
    if set(under) != set(claim.readings):
        raise ValueError(
            f"claim {claim.id}: declares readings {list(claim.readings)}, recomputed under {sorted(under)}"
        )
    each = {rid: _decide_one(claim, under[rid]) for rid in claim.readings}
    outs = tuple(
        ReadingOutcome(rid, v.verdict, v.erratum_kind, v.recomputed, v.note, v.checked_by) for rid, v in each.items()
    )
    verdict, kind, differs, note = _combine_readings(claim, each, outs)
    first, same = next(iter(each.values())), len({v.verdict for v in each.values()}) == 1
    shown = "; ".join(f"{reading(rid).label}: {v.recomputed}" for rid, v in each.items())
    return Verdict(
        claim.id,
        claim.where,
        claim.printed,
        shown,
        verdict,
        note,
        claim.statement,
        rc.depends_on,
        category(claim.kind),
        erratum_kind=kind,
        headline=claim.headline,
        evidence=_readings_evidence(each),
        correction=first.correction if same else None,
        differs_kind=differs,
        readings=outs,
        checked_by=tuple(dict.fromkeys(c for v in each.values() for c in v.checked_by)),
        derived_from=claim.derived_from,
        short=claim.short,
    )


def _combine_readings(claim: PrintedClaim, each: dict, outs: tuple) -> tuple:
    """(verdict, erratum kind, DIFFERS kind, note): the common verdict, or DIFFERS (reading-dependent)."""
    verdicts = {v.verdict for v in each.values()}
    first = next(iter(each.values()))
    listed = "; ".join(f"{reading(o.reading).label}: {_label(o.verdict, o.erratum_kind)}" for o in outs)
    if len(verdicts) == 1 and first.verdict in VERDICTS:
        same = f"The same under every reading ({listed}). {first.note or ''}".strip()
        return first.verdict, first.erratum_kind, first.differs_kind, None if first.verdict == REPRODUCED else same
    if len(verdicts) == 1:  # an uncounted entry (choice, data, not printed) does not depend on a reading
        raise ValueError(f"claim {claim.id}: an uncounted entry ({first.verdict}) cannot have readings")
    return DIFFERS, None, DiffersKind.READING, f"Reading-dependent: {listed}."


def _label(verdict, kind) -> str:
    return f"{verdict} ({kind})" if kind else str(verdict)


def _readings_evidence(each: dict) -> str:
    """Every reading's recomputation, verdict, note and evidence, one paragraph each."""
    parts = []
    for rid, v in each.items():
        r = reading(rid)
        body = " ".join(
            x
            for x in (
                v.note,
                v.correction and f"Correction: {v.correction}",
                v.evidence,
                v.checked_by and f"Checked by: {'; '.join(v.checked_by)}.",
            )
            if x
        )
        parts.append(
            f"Under the reading '{r.label}' ({rid}): {v.recomputed} → {_label(v.verdict, v.erratum_kind)}."
            + (f" {body}" if body else "")
        )
    return " ".join(parts)


# ------------------------------------------------------------------ derived
def derive(claim: PrintedClaim, verdicts: dict[str, Verdict]) -> Recomputed:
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
    return Recomputed(
        all(v.verdict == REPRODUCED for v in src),
        display=f"derived from {shown}",
        counterexample=cex or None,
        inherited=None if inherited is None else str(inherited),
        note=None
        if bad or not open_
        else f"Not shown: {', '.join(v.id for v in open_)} neither reproduced nor refuted.",
    )
