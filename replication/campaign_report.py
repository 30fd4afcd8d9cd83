"""The report's "Campaign" section: the counts of ``CAMPAIGN.json`` (``make campaign``).

The campaign (:mod:`replication.campaign`) is too long for ``make replicate``; it writes its
counts to ``CAMPAIGN.json`` next to REPORT.md, and the report renders the file that is there.
When there is none the section says so (and how to make it) instead of showing old numbers.
"""

from __future__ import annotations

import json
from pathlib import Path

from .formatting import fmt_num

__all__ = ["load_campaign", "campaign_section"]


def load_campaign(root: Path) -> dict | None:
    """``root/CAMPAIGN.json`` parsed, or None when there is no such file."""
    f = Path(root) / "CAMPAIGN.json"
    return json.loads(f.read_text(encoding="utf-8")) if f.is_file() else None


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _counterexample(c: dict) -> str:
    ce = c.get("counterexample")
    if not ce:
        return ""
    data = {k: v for k, v in ce["system"].items() if k != "class"}
    shown = "; ".join(f"{k} = {json.dumps(v, separators=(',', ' '))}" for k, v in data.items())
    return _cell(f"{ce['system']['class']}: {shown}" + (f" ({ce['detail']})" if ce.get("detail") else ""))


def _claims_table(claims: list) -> list[str]:
    L = ["| statement checked | tried | agreed | undecided | smallest disagreement |", "|---|---:|---:|---:|---|"]
    for c in claims:
        L.append(
            f"| **{_cell(c['id'])}**: {_cell(c['statement'])} | {c['tried']} | {c['agreed']} | "
            f"{c['undecided']} | {_counterexample(c)} |"
        )
    return L


def _distribution_table(drawn: dict) -> list[str]:
    """Per KIND and family: systems drawn, p − r̃, the make-up of N22 and the outcomes."""
    L = ["| KIND | family | drawn | p - r~ | N22 | outcome |", "|---|---|---:|---|---|---|"]
    for kind in drawn:
        for fam, d in drawn[kind].items():

            def part(prefix, d=d):
                return ", ".join(f"{k[len(prefix) :]}: {v}" for k, v in sorted(d.items()) if k.startswith(prefix))

            L.append(
                f"| {kind} | {fam} | {d['drawn']} | {_cell(part('p - r~ = '))} | {_cell(part('N22: '))} | "
                f"{_cell(part('outcome: '))} |"
            )
    return L


def campaign_section(campaign: dict | None) -> list[str]:
    """The section's lines (numbers from the file, nothing recomputed here)."""
    L = ["## Campaign", ""]
    if campaign is None:
        return L + [
            "Not run for this report: `make campaign` writes `CAMPAIGN.json`, and the next `make replicate` "
            "shows its counts here.",
            "",
        ]
    claims = campaign["claims"]
    tried = sum(c["tried"] for c in claims)
    bad = [c for c in claims if c["tried"] != c["agreed"]]
    L += [
        f"`{campaign['generated_by']}` (`make campaign`; seed {campaign['seed']}, "
        f"{campaign['count_per_family']} systems per KIND and family, {campaign['count_per_special_case']} per "
        f"special case, entries {campaign['entries']}): {len(claims)} statements, {fmt_num(tried, 6)} "
        f"comparisons, {len(bad)} statement(s) with a disagreement. *Undecided* counts systems on which a side "
        "could not be decided (reliably in floating point, or by the construction: see the statement); they are not "
        "among the comparisons. Disagreements on a statement *as printed* are findings about the thesis (its "
        "claims on the chapters' pages show the counterexamples); any other disagreement would be a bug of this "
        "code.",
        "",
    ]
    L += _claims_table(claims) + ["", "What was drawn (so that an empty case is visible):", ""]
    return L + _distribution_table(campaign["drawn"]) + [""]
