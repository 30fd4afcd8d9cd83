"""Readings: the named, consistent interpretations of what the thesis leaves ambiguous.

A :class:`Reading` answers one *question* the text leaves open (which speed feeds the
decoupling (4.55); whether the simulated plant is the machine or the design model; whether
"N22 is Hurwitz" means "is" or "can be made").  The readings of one question are siblings;
a claim that depends on a question declares all of its readings (``readings = [...]`` in its
claims file) and is recomputed under every one of them.  The verdict rules
(:func:`replication.claims.decide`) then judge it under each reading and combine: the same
verdict under all of them is the verdict; a split is DIFFERS (reading-dependent) with every
result shown.  ERRATUM (false statement) therefore needs failure under every reading.

A reading that interprets a *wording* carries it as a regular expression: every claim whose
statement matches must be judged under that reading and its siblings, so that the same
words get the same reading everywhere (a test checks it over all claims files).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["Reading", "READINGS", "QUESTIONS", "reading", "siblings", "wording_matches"]


@dataclass(frozen=True)
class Reading:
    """One consistent interpretation of an ambiguous point of the thesis.

    Attributes
    ----------
    id : str
        ``<scope>.reading.<name>``.
    question : str
        What the thesis leaves open (the readings of one question are siblings).
    label : str
        A few words for table cells.
    text : str
        The interpretation.
    why : str
        What in the thesis supports it.
    wording : str, optional
        A regular expression over claim statements: the words this reading interprets.
    """

    id: str
    question: str
    label: str
    text: str
    why: str
    wording: str | None = None


#: what each question asks (question id → one sentence)
QUESTIONS = {
    "ch4.drive": "Which speed feeds the decoupling (4.55) in the simulated drive of §4.4.5, and is the simulated plant "
    "the machine (4.53) or the design model (4.57a) with its D?",
    "n22_hurwitz": '"N22 is Hurwitz (stable) iff ...": N22 = F22 − Z2 G2 is a function of the free Z2; does the '
    "statement speak of N22 for whichever Z2 is in hand, or of an N22 that some Z2 achieves?",
    "ch6.thm2_scope": 'Theorem 2 of §6.3 ("(6.16)-(6.18) are completely solvable iff (6.23), (6.24)"): does it state '
    "solvability only, as printed, or solvability while ensuring N22 Hurwitz (6.15), as its Ch. 3 "
    "twin and its proof have it?",
}

_N22_WORDING = r"N22 is (?:Hurwitz|stable),? (?:iff|if and only if)"

READINGS = {
    r.id: r
    for r in (
        Reading(
            "ch4.reading.sensorless",
            "ch4.drive",
            "ω̂ in (4.55), machine",
            "The simulated plant is the machine (4.53); the decoupling (4.55) is evaluated with the observer's "
            "estimate ω̂, the load enters the speed equation only (D = [0; 0; −1/J_m] of (4.57a)).",
            "§4.4.5: 'controlled in closed loop using the measured d and q axis currents and estimated speed as "
            "feedbacks'; a speed-sensorless drive has no ω to decouple with.",
        ),
        Reading(
            "ch4.reading.measured_speed",
            "ch4.drive",
            "ω in (4.55), machine",
            "The simulated plant is the machine (4.53); (4.55) is evaluated as printed, with the machine's ω (only a "
            "simulation can supply it), so the linear model (4.56) holds up to the reluctance torque; the load enters "
            "the speed equation only.",
            "(4.55) is printed with ω(t); the observer is designed for (4.56), which only this decoupling yields.",
        ),
        Reading(
            "ch4.reading.design_model",
            "ch4.drive",
            "design model (4.57a) with its D",
            "The simulated plant is the design model: (4.56) exactly (decoupling with ω) and the load entering "
            "through the D the observer is designed for, D = [n_d; n_q; −1/J_m] with n_d = n_q = 0.0001 (§4.4.4).",
            "The text's load-insensitivity remark ('Both e_y(t) and e_1(t) do not show any significant change due "
            "to the load torque disturbance') holds only for the disturbance direction the observer decouples, "
            "which is the design model's D.",
        ),
        Reading(
            "n22.for_any_z2",
            "n22_hurwitz",
            "N22 is Hurwitz (any Z2)",
            "Literally: the N22 = F22 − Z2 G2 of the design, for whichever Z2 the free parameter is, is Hurwitz iff "
            "the condition holds.",
            "The words 'N22 is Hurwitz' / 'is stable', with Z2 still free at that point.",
            _N22_WORDING,
        ),
        Reading(
            "n22.some_z2",
            "n22_hurwitz",
            "N22 can be made Hurwitz",
            "Charitably: some Z2 makes N22 = F22 − Z2 G2 Hurwitz iff the condition holds.",
            "The Design Algorithms (step 3: 'otherwise N22 cannot be made Hurwitz') and §4.4.4 ('N22 can be made "
            "Hurwitz') use this meaning.",
            _N22_WORDING,
        ),
        Reading(
            "ch6.reading.thm2_solvability",
            "ch6.thm2_scope",
            "solvability only (as printed)",
            "Literally: (6.16)-(6.18) have a solution (N, P, J, H, M, any N22) iff (6.23) and (6.24) hold.",
            "Theorem 2 of Ch. 6 is printed without the clause 'while ensuring (6.15)'; Remark 1 before it announces "
            "conditions 'for the solvability of matrix Equations (6.16)-(6.18)'; step 3 of the Design Algorithm "
            "checks the detectability of (F22, G2) separately.",
        ),
        Reading(
            "ch6.reading.thm2_hurwitz",
            "ch6.thm2_scope",
            "solvable with N22 Hurwitz",
            "As the proof uses it: (6.16)-(6.18) have a solution with N22 Hurwitz (6.15) iff (6.23) and (6.24) hold.",
            "Its Ch. 3 twin carries 'while ensuring (3.15)'; the proof says Condition 2 'provides the necessary and "
            "sufficient condition for matrix N22 to be Hurwitz'.",
        ),
    )
}


def reading(reading_id: str) -> Reading:
    """The reading with id ``reading_id``.

    Parameters
    ----------
    reading_id : str

    Returns
    -------
    Reading

    Raises
    ------
    KeyError
        No such reading.
    """
    try:
        return READINGS[reading_id]
    except KeyError:
        raise KeyError(f"unknown reading {reading_id!r}; defined: {', '.join(READINGS)}") from None


def siblings(reading_id: str) -> tuple[str, ...]:
    """The readings of the same question as ``reading_id`` (itself included), in definition order.

    Parameters
    ----------
    reading_id : str

    Returns
    -------
    tuple of str
    """
    q = reading(reading_id).question
    return tuple(r.id for r in READINGS.values() if r.question == q)


def wording_matches(statement: str) -> tuple[str, ...]:
    """The readings whose wording occurs in ``statement``.

    Parameters
    ----------
    statement : str

    Returns
    -------
    tuple of str
    """
    return tuple(r.id for r in READINGS.values() if r.wording and re.search(r.wording, statement))
