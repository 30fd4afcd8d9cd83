"""The records of the claims registry: a printed claim as transcribed (:class:`PrintedClaim`),
what running the code gives for it (:class:`Recomputed`), the decided :class:`Verdict`, and
the enums they are typed by (:class:`Outcome`, :class:`ErratumKind`, :class:`DiffersKind`,
:class:`Uncounted`).  The rules that turn one into the other are in
:mod:`replication.claims.verdicts`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from ..formatting import to_json
from .readings import siblings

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
    "category",
    "ChoiceCheck",
    "Recomputed",
    "ReadingOutcome",
    "Verdict",
]


class Outcome(StrEnum):
    """The four counted verdicts (:mod:`replication.claims.verdicts` states their rules)."""

    REPRODUCED = "REPRODUCED"
    ERRATUM = "ERRATUM"
    DIFFERS = "DIFFERS"
    NOT_CHECKABLE = "NOT CHECKABLE"


class ErratumKind(StrEnum):
    """What kind of error an ERRATUM is (defined in :mod:`replication.claims.verdicts` and the README)."""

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
SEVERITY = (
    ErratumKind.TYPO,
    ErratumKind.INCONSISTENCY,
    ErratumKind.PROOF_GAP,
    ErratumKind.DATA_ERROR,
    ErratumKind.FALSE_STATEMENT,
)


class Uncounted(StrEnum):
    """The pseudo-verdicts of entries that are not claims (shown apart, never counted)."""

    DESIGN_CHOICE = "DESIGN CHOICE"
    GIVEN_DATA = "DATA"
    NOT_PRINTED = "NOT PRINTED"


DESIGN_CHOICE, GIVEN_DATA, NOT_PRINTED = Uncounted
UNCOUNTED = tuple(Uncounted)
#: claim kinds (how the printed text is read) → category (what kind of statement it is)
_CATEGORY = {
    "matrix": "number",
    "set": "number",
    "number": "number",
    "holds": "number",
    "behaviour": "behaviour",
    "theorem": "theorem",
    "derivation": "derivation",
    "choice": "choice",
    "data": "data",
}
#: the claim kinds that are statements: judged by their test's outcome (a bool), not by a value
STATEMENT_KINDS = ("holds", "behaviour", "theorem", "derivation")
#: printed texts that say a statement fails (they must declare ``printed_holds = false``)
_SAYS_FAILS = ("fails", "false", "does not hold")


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
    printed_holds : bool
        For a statement (kinds holds, behaviour, theorem, derivation): what the thesis asserts
        of it, True (the default) when it says the statement holds, False when it says it fails
        (its test then reproduces the thesis by failing).  Declared in the claims file, never
        read from the printed text.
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
    printed_holds: bool = True

    def __post_init__(self):
        object.__setattr__(self, "derived_from", tuple(self.derived_from))
        object.__setattr__(self, "readings", tuple(self.readings))
        if self.kind not in _CATEGORY:
            raise ValueError(f"claim {self.id}: unknown kind {self.kind!r}")
        if self.erratum_kind is not None:
            if self.erratum_kind not in ERRATUM_KINDS:
                raise ValueError(f"claim {self.id}: erratum_kind must be one of {', '.join(ERRATUM_KINDS)}")
            object.__setattr__(self, "erratum_kind", ErratumKind(self.erratum_kind))
        self._check_printed_holds()
        for rid in self.readings:
            missing = set(siblings(rid)) - set(self.readings)  # raises KeyError for an unknown reading
            if missing:
                raise ValueError(
                    f"claim {self.id}: reading {rid} without its siblings {sorted(missing)} (a claim is "
                    "judged under every reading of a question)"
                )

    def _check_printed_holds(self) -> None:
        """``printed_holds`` belongs to statements, and a printed text that says "fails" declares it
        (so that no transcription relies on the words of its printed text to be judged)."""
        if not isinstance(self.printed_holds, bool):
            raise ValueError(f"claim {self.id}: printed_holds must be true or false")
        if not self.printed_holds and self.kind not in STATEMENT_KINDS:
            raise ValueError(
                f"claim {self.id}: printed_holds = false is for a statement "
                f"({', '.join(STATEMENT_KINDS)}), not a {self.kind}"
            )
        if self.printed_holds and self.printed.strip().lower() in _SAYS_FAILS and self.kind in STATEMENT_KINDS:
            raise ValueError(
                f"claim {self.id}: printed {self.printed!r} says the statement fails: declare printed_holds = false"
            )


def category(kind: str) -> str:
    """number / behaviour / theorem / derivation / choice / data for a claim kind.

    Parameters
    ----------
    kind : str
        A claim kind (matrix, set, number, holds, behaviour, theorem, derivation, choice, data).

    Returns
    -------
    str
    """
    return _CATEGORY[kind]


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
        return f"{self.what}, {self.how}: holds for {len(held)} of {len(self.outcomes)} choices" + (
            f" ({'; '.join(lab + (': holds' if v else ': fails') for lab, v in self.outcomes)})"
            if 0 < len(held) < len(self.outcomes)
            else ""
        )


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
    def by_reading(cls, results: dict) -> Recomputed:
        """A claim recomputed under each of its readings (reading id → Recomputed)."""
        deps = tuple(dict.fromkeys(d for rc in results.values() for d in rc.depends_on))
        return cls(None, under=dict(results), depends_on=deps)


@dataclass(frozen=True)
class ReadingOutcome:
    """A claim's verdict under one reading (shown beside the combined verdict)."""

    reading: str
    verdict: Outcome
    erratum_kind: ErratumKind | None
    recomputed: str
    note: str | None
    checked_by: tuple[str, ...] = ()

    def as_dict(self) -> dict:
        return {
            "reading": self.reading,
            "verdict": str(self.verdict),
            "erratum_kind": None if self.erratum_kind is None else str(self.erratum_kind),
            "recomputed": self.recomputed,
            "note": self.note,
            "checked_by": list(self.checked_by),
        }


@dataclass(frozen=True)
class Verdict:
    """A decided claim (or an uncounted entry: choice, data, not printed, a derived summary).

    ``verdict``, ``erratum_kind`` and ``differs_kind`` are enums (:class:`Outcome` or
    :class:`Uncounted`, :class:`ErratumKind`, :class:`DiffersKind`); their plain strings are
    accepted and converted, an unknown one is refused.
    """

    id: str
    where: str
    printed: str
    recomputed: str
    verdict: Outcome | Uncounted
    note: str | None
    statement: str = ""
    depends_on: tuple[str, ...] = ()
    kind: str = "number"
    erratum_kind: ErratumKind | None = None
    headline: bool | str = False
    evidence: str | None = None
    correction: str | None = None
    value: object = field(default=None, repr=False)
    differs_kind: DiffersKind | None = None
    readings: tuple[ReadingOutcome, ...] = ()
    checked_by: tuple[str, ...] = ()
    choices: str | None = None
    derived_from: tuple[str, ...] = ()
    witness: dict | None = field(default=None, repr=False)
    short: str | None = None

    def __post_init__(self):
        verdict = Outcome(self.verdict) if self.verdict in VERDICTS else Uncounted(self.verdict)
        object.__setattr__(self, "verdict", verdict)
        if self.erratum_kind is not None:
            object.__setattr__(self, "erratum_kind", ErratumKind(self.erratum_kind))
        if self.differs_kind is not None:
            object.__setattr__(self, "differs_kind", DiffersKind(self.differs_kind))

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
        return {
            "id": self.id,
            "where": self.where,
            "printed": self.printed,
            "recomputed": self.recomputed,
            "verdict": s(self.verdict),
            "note": self.note,
            "kind": self.kind,
            "erratum_kind": s(self.erratum_kind),
            "differs_kind": s(self.differs_kind),
            "depends_on": list(self.depends_on),
            "value": to_json(self.value),
            "correction": self.correction,
            "headline": self.headline,
            "readings": [r.as_dict() for r in self.readings],
            "checked_by": list(self.checked_by),
            "choices": self.choices,
            "derived_from": list(self.derived_from),
            "counted": self.counted,
        }
