"""The symbolic re-derivations as claims of their chapters (kind "derivation").

A ``symbolic`` Step's status decides the verdict by the rules of
:mod:`replication.claims`: "verified as printed" → REPRODUCED; "verified after
correction" → ERRATUM (the correction is shown); "fails" → ERRATUM (the counterexample is
shown); "not verified" → NOT CHECKABLE.  The kind of each erratum is recorded once in
``derivations.toml``.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from . import PrintedClaim, Recomputed, decide

__all__ = ["claim_id", "derivation_verdicts", "agreements"]

_FILE = Path(__file__).parent / "derivations.toml"


def agreements() -> dict[str, str]:
    """Derivation claim id → the numerical claim it must agree with (``agrees_with`` in derivations.toml)."""
    return {claim_id(k): v["agrees_with"] for k, v in _judgements().items() if "agrees_with" in v}


def claim_id(step_id: str) -> str:
    """The claim id of a symbolic step: ``ch3.x`` → ``ch3.proof.x``.

    Parameters
    ----------
    step_id : str

    Returns
    -------
    str
    """
    chapter, rest = step_id.split(".", 1)
    return f"{chapter}.proof.{rest}"


def _judgements() -> dict:
    with open(_FILE, "rb") as fh:
        return {s["id"]: s for s in tomllib.load(fh)["step"]}


def derivation_verdicts(steps) -> dict[str, list]:
    """Chapter id → the verdicts of its derivation steps, in the order of ``steps``.

    Parameters
    ----------
    steps : list of dict
        ``symbolic.Step.as_dict()`` records.

    Returns
    -------
    dict[str, list of Verdict]

    Raises
    ------
    KeyError
        A step that does not hold as printed but has no judgement in derivations.toml.
    """
    judged = _judgements()
    step_ids = _known_step_ids(steps)
    out: dict[str, list] = {}
    for st in (_with_claim_ids(st, step_ids) for st in steps):
        j = judged.get(st["id"], {})
        if st["status"] in ("verified after correction", "fails") and "erratum_kind" not in j:
            raise KeyError(f"derivations.toml: no erratum_kind for step {st['id']} ({st['status']})")
        claim = PrintedClaim(
            claim_id(st["id"]),
            st["labels"],
            "holds",
            "derivation",
            st["title"],
            erratum_kind=j.get("erratum_kind"),
            headline=j.get("headline", False),
            short=j.get("short"),
        )
        rc = _recomputed(st)
        if "agrees_with" in j:  # the audit view: the symbolic step and the numerical claim that agrees with it
            rc.checked_by = (
                f"sympy re-derivation of the step ({j['module']})",
                f"the numerical computation of {j['agrees_with']} (the same verdict, another route)",
            )
        out.setdefault(st["chapter"], []).append(decide(claim, rc))
    return out


def _known_step_ids(steps) -> set:
    """The ids a step may mention: the steps given and, when the ``symbolic`` package is there,
    every step of its registry (so a run of some chapters' steps writes them as a full run does)."""
    ids = {st["id"] for st in steps}
    try:
        from symbolic import STEP_IDS
    except ImportError:
        return ids
    return ids | {i for group in STEP_IDS.values() for i in group}


def _with_claim_ids(st: dict, step_ids: set) -> dict:
    """The step with its mentions of other steps ("see ch6.cond2_equiv") written as the claim
    ids the report knows (``ch6.proof.cond2_equiv``)."""
    pattern = re.compile(r"\b(" + "|".join(re.escape(i) for i in sorted(step_ids, key=len, reverse=True)) + r")\b")
    fix = {
        k: pattern.sub(lambda m: claim_id(m.group(1)), v) if isinstance(v, str) and k != "id" else v
        for k, v in st.items()
    }
    return fix


def _recomputed(st: dict) -> Recomputed:
    status = st["status"]
    value = None if status == "not verified" else status != "fails"
    correction = st.get("correction") if status in ("verified after correction", "fails") else None
    # the verdict rule already states a correction ("Holds only after correction: ...", "Fails: ..."), so the
    # note carries the step's detail only when there is none (else the report would say it twice)
    note = None if status == "verified as printed" or correction else st["detail"]
    evidence = " ".join(
        x for x in (st["detail"], st.get("counterexample") and f"Counterexample: {st['counterexample']}") if x
    )
    return Recomputed(
        value, display=status, note=_first_sentence(note), evidence=evidence, correction=correction, counterexample=None
    )


def _first_sentence(text: str | None) -> str | None:
    if not text:
        return None
    cut = text.find(". ")
    return text if cut < 0 or cut > 240 else text[: cut + 1]
