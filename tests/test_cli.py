"""The CLI contract: exit statuses 0/1/2, JSON output, no traceback ever.

``run`` calls ``main(argv)`` in this process (the code path of ``python -m replication`` without
a fresh interpreter's start-up per call); ``run_process`` starts ``python -m replication`` for the
end-to-end tests (slow tier, and those of test_cli_fuzz)."""
import contextlib
import io
import json
import subprocess
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from replication.__main__ import main

ROOT = Path(__file__).resolve().parent.parent


@dataclass
class Completed:
    returncode: int
    stdout: str
    stderr: str


def run(*args):
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(list(args))
        except SystemExit as exc:  # argparse: --help, usage errors
            rc = exc.code
    p = Completed(rc, out.getvalue(), err.getvalue())
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout
    return p


def run_process(*args):
    p = subprocess.run([sys.executable, "-m", "replication", *args], cwd=ROOT, capture_output=True, text=True,
                       timeout=600)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout
    return p


def write(tmp_path, obj, name="sys.json"):
    f = tmp_path / name
    f.write_text(json.dumps(obj) if not isinstance(obj, str) else obj)
    return str(f)


UNSEEN = {  # a 3rd-order neutral system not from the thesis, L not in the form (3.9)
    "E": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    "A": [[0, 2, 0], [-2, 0, 2], [2, 2, 0]],
    "Ad": [[2, 0, 0], [0, -1, 1], [0, 0, 0]],
    "F": [[0.5, 0, 0.5], [0, 0, 0], [0, 0, 0]],
    "B": [[-1], [2], [0]],
    "C": [[-1, -2, 0], [-1, -1, -1]],
    "L": [[0, -2, 0], [1, -1, 1]],
}


def residual_check(sys_json, obs):
    """(3.16)–(3.19) recomputed here from the JSON output."""
    n = len(sys_json["A"])
    M = {k: np.array(v, dtype=float) for k, v in obs.items()}
    Z = np.zeros((n, n))
    E = np.hstack([np.array(sys_json["E"], float), Z])
    A = np.hstack([np.array(sys_json["A"], float), Z])
    Ad = np.hstack([np.array(sys_json["Ad"], float), np.array(sys_json["F"], float)])
    C = np.hstack([np.array(sys_json["C"], float), np.zeros((len(sys_json["C"]), n))])
    L = np.hstack([np.array(sys_json["L"], float), np.zeros((len(sys_json["L"]), n))])
    B = np.array(sys_json["B"], float)
    P = M["P"]
    return max(np.abs(M["N"] @ P @ E + M["J"] @ C - P @ A).max(), np.abs(M["Jd"] @ C - P @ Ad).max(),
               np.abs(M["H"] - P @ B).max(), np.abs(P @ E + M["M"] @ C - L).max())


def test_design_neutral_unseen_system(tmp_path):
    f = write(tmp_path, {**UNSEEN, "poles": [-2.5]})
    p = run("design", "neutral", "--system", f)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["exists"] and out["kind"] == "neutral"
    assert residual_check(UNSEEN, out["observer"]) < 1e-9
    assert all(v < 1e-9 for v in out["residuals"].values())
    assert np.allclose([complex(*z) for z in out["n22_eigenvalues"]], [-2.5], atol=1e-8)


def test_design_neutral_no_observer_exits_1_naming_the_condition(tmp_path):
    # §3.4 with Ã22 = +1: G2 = 0 and F22 = +1, so N22 is fixed and unstable
    bad = {"E": [[1, 0], [0, 1]], "A": [[-2, 3], [0.5, 1]], "Ad": [[1, -0.5], [0, 0]], "F": [[2, 1], [0, 0]],
           "B": [[1], [1]], "C": [[1, 0]], "L": [[1, 0], [1, 1]]}
    f = write(tmp_path, bad)
    p = run("design", "neutral", "--system", f)
    if p.returncode == 0:
        pytest.fail("expected no observer for this system")
    assert p.returncode == 1
    out = json.loads(p.stdout)
    # the deciding form that failed, and the thesis' condition it stands for; the JSON agrees
    assert out["exists"] is False and out["failing_condition"] == "(3.51)" and out["thesis_condition"] == "(3.25)"
    assert not {c["label"]: c["holds"] for c in out["conditions"]}["(3.51)"]
    assert "(3.25)" in p.stderr


@pytest.mark.parametrize("content,needle", [
    ("{not json", "not valid JSON"),
    (json.dumps({**UNSEEN, "A": [[1, 2], [3, 4]]}), "expected 2 rows"),
    (json.dumps({k: v for k, v in UNSEEN.items() if k != "F"}), "missing F"),
    (json.dumps({**UNSEEN, "L": [[1, 0, 0], [2, 0, 0]]}), "Rank(L)"),
    (json.dumps({**UNSEEN, "poles": [1.0]}), "left half-plane"),
    (json.dumps({**UNSEEN, "Ad": [["a", 0, 0], [0, 0, 0], [0, 0, 0]]}), "is not a number"),
    (json.dumps({**UNSEEN, "bogus": 1}), "unknown key"),
    ('{"E": [[NaN]]}', "NaN"),
])
def test_invalid_input_exits_2_with_one_line(tmp_path, content, needle):
    f = write(tmp_path, content)
    p = run("design", "neutral", "--system", f)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert needle in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_nan_entries_are_invalid(tmp_path):
    f = write(tmp_path, json.dumps(UNSEEN).replace("0.5", "NaN", 1))
    p = run("design", "neutral", "--system", f)
    assert p.returncode == 2 and "NaN" in p.stderr


def test_conditions_command(tmp_path):
    """`conditions` lists the deciding forms under `conditions` (all_hold over them) and the thesis'
    printed and equivalent forms apart, under `printed_forms`, each with its verdict."""
    p = run("conditions", "neutral", "--system", write(tmp_path, UNSEEN))
    assert p.returncode == 0
    out = json.loads(p.stdout)
    assert {c["label"] for c in out["conditions"]} == {"(3.41)", "(3.51)"}
    assert all(c["form"] == "deciding" for c in out["conditions"])
    assert {"(3.24)", "(3.25)", "(3.42)", "(3.52)"} <= {c["label"] for c in out["printed_forms"]}
    assert all(c["form"] != "deciding" and c["verdict"] in (True, False, None) for c in out["printed_forms"])
    assert out["observer_exists"] is True and out["all_hold"] is True and out["reliable"] is True
    assert out["r_tilde"] == 1 and out["n22_size"] == 1  # how many poles a user gives


CLAIM_KEYS = {"id", "where", "printed", "recomputed", "verdict", "note", "kind", "erratum_kind", "differs_kind",
              "depends_on", "value", "correction", "headline", "readings", "checked_by", "choices", "derived_from",
              "counted"}


# claims --chapter ch2_comparison end to end in this process (JSON keys, the table, the progress lines,
# the cache): tests/test_claims_cache.py


def test_claims_json_for_ch3(ch3_chapter, symbolic_steps):
    """The rows ``claims --chapter ch3 --format json`` prints (``claims_rows`` on the shared run)."""
    from replication.pipeline import claims_rows

    rows = json.loads(json.dumps(claims_rows([ch3_chapter], [s.as_dict() for s in symbolic_steps], ["ch3"])))
    assert rows and all(set(r) == CLAIM_KEYS for r in rows)
    assert all(r["kind"] in ("number", "behaviour", "theorem", "derivation", "choice", "data") for r in rows)
    assert all(r["erratum_kind"] is not None for r in rows if r["verdict"] == "ERRATUM")
    ids = {r["id"] for r in rows}
    for k in ("G", "F22", "G2", "Z2", "N22", "F21", "G1", "N21", "Z1", "N11", "N12", "M", "T", "Jd", "P", "J", "H",
              "eig_N", "cond_3_24", "cond_3_25"):
        assert f"ch3.{k}" in ids
    assert any(r["id"].startswith("ch3.proof.") for r in rows) and all(r["id"].startswith("ch3.") for r in rows)


def test_unknown_chapter_and_kind_exit_2(tmp_path):
    assert run("claims", "--chapter", "ch9").returncode == 2
    assert run("design", "lipschitz-typo", "--system", write(tmp_path, UNSEEN)).returncode == 2


DESCRIPTOR_UNSEEN = {  # 3 x 5 E (not [I 0]); L's first row is -2 times C's second row minus nothing else
    "E": [[-1, -1, 0, 0, 0], [0, 2, 2, 0, 0], [-1, -1, -2, 0, 0]],
    "A": [[-1, 0, -2, -2, 0], [1, -2, 0, -2, 0], [0, 0, -2, 0, 0]],
    "B": [[0], [0], [2]],
    "C": [[0, 2, 0, 0, 0], [1, 2, 1, 1, 0]],
    "L": [[1, 0, 0, 0, 0], [-2, -4, -2, -2, 0]],  # rows swapped: not in the form (6.9)
}


def test_design_descriptor_unseen_system(tmp_path):
    p = run("design", "descriptor", "--system", write(tmp_path, {**DESCRIPTOR_UNSEEN, "poles": [-3.0]}))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    M = {k: np.array(v, dtype=float) for k, v in out["observer"].items()}
    E, A, B, C, L = (np.array(DESCRIPTOR_UNSEEN[k], dtype=float) for k in "EABCL")
    res = max(np.abs(M["N"] @ M["P"] @ E + M["J"] @ C - M["P"] @ A).max(), np.abs(M["H"] - M["P"] @ B).max(),
              np.abs(M["P"] @ E + M["M"] @ C - L).max())
    assert res < 1e-9
    assert np.allclose([complex(*z) for z in out["n22_eigenvalues"]], [-3.0], atol=1e-8)


def test_design_descriptor_printed_conditions_hold_but_no_observer(tmp_path):
    """w' = w unmeasured, y = d: (6.23) and (6.24) as printed hold, no Hurwitz N22 exists."""
    sysj = {"E": [[1, 0]], "A": [[1, 0]], "B": [[0]], "C": [[0, 1]], "L": [[1, 0]]}
    p = run("design", "descriptor", "--system", write(tmp_path, sysj), "--printed-forms")
    assert p.returncode == 1
    out = json.loads(p.stdout)
    assert out["exists"] is False and out["failing_condition"] == "(6.52)" and out["thesis_condition"] == "(6.24)"
    printed = {c["label"]: c["holds"] for c in out["printed_forms"]}
    assert printed["(6.23)"] and printed["(6.24)"] and not {c["label"]: c["holds"] for c in out["conditions"]}["(6.52)"]
    assert "(6.24)" in p.stderr


def test_claims_json_for_ch6(ch6_chapter, symbolic_steps):
    """The rows ``claims --chapter ch6 --format json`` prints (``claims_rows`` on the shared run)."""
    from replication.pipeline import claims_rows

    rows = json.loads(json.dumps(claims_rows([ch6_chapter], [s.as_dict() for s in symbolic_steps], ["ch6"])))
    ids = {r["id"] for r in rows}
    for k in ("G", "cond_6_23", "cond_6_24", "F22", "G2", "Z2", "N22", "F21", "G1", "N21", "Z1", "N11", "N12", "J",
              "H", "eig_N", "thm2_iff", "cor1", "cor2", "cor3"):
        assert f"ch6.{k}" in ids
    # the same counts as the committed report's scoreboard row (derivation steps included)
    row = next(line for line in (ROOT / "REPORT.md").read_text(encoding="utf-8").splitlines()
               if line.startswith("| [Chapter 6:"))
    claims_, repro, err = (int(x) for x in row.split("|")[2:5])
    counted = [r for r in rows if r["counted"]]
    assert all(r["verdict"] in ("REPRODUCED", "ERRATUM", "DIFFERS", "NOT CHECKABLE") for r in counted)
    assert (len(counted), sum(r["verdict"] == "REPRODUCED" for r in counted),
            sum(r["verdict"] == "ERRATUM" for r in counted)) == (claims_, repro, err)


def test_design_descriptor_from_the_unknown_input_form(tmp_path):
    """(6.1) with n = 2, q = 1, r = 2 and L = I: a full-order observer of the state and the unknown input."""
    sysj = {"Abar": [[-1, 1], [0, -2]], "B": [[1], [0]], "D": [[1], [0]], "Cbar": [[1, 0], [0, 1]], "W": [[0], [1]],
            "L": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}
    p = run("design", "descriptor", "--system", write(tmp_path, sysj))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["exists"] and all(v < 1e-12 for v in out["residuals"].values())


PMSM = {  # §4.4.4 as printed
    "A": [[-0.1121, 0, 0], [0, -0.1057, -2.8571], [0, 0.0412, -0.0011]], "B": [[3.0303, 0], [0, 2.8571], [0, 0]],
    "C": [[1, 0, 0], [0, 1, 0]], "D": [[0.0001], [0.0001], [-0.0091]], "L": [[0, 1, 0], [0, 0, 1]],
}
UI_UNSEEN = {  # 4 states, 2 unknown inputs, C not of the form [I 0], L not in the form (4.9)
    "A": [[-1, 2, 0, 1], [0, -3, 1, 0], [1, 0, -2, 1], [0, 1, 0, -1]], "B": [[1], [0], [0], [1]],
    "C": [[1, 1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 1]], "D": [[1, 0], [0, 0], [0, 1], [0, 0]],
    "L": [[1, 2, 1, 1], [0, 1, 0, 0]],
}


def ui_residuals(sysj, obs):
    """(4.17)-(4.19) and P = L - E C recomputed here from the JSON output."""
    A, B, C, D, L = (np.array(sysj[k], dtype=float) for k in "ABCDL")
    M = {k: np.array(v, dtype=float) for k, v in obs.items()}
    P = M["P"]
    return max(np.abs(P @ A - M["N"] @ P - M["J"] @ C).max(), np.abs(M["H"] - P @ B).max(), np.abs(P @ D).max(),
               np.abs(P - (L - M["E"] @ C)).max())


@pytest.mark.parametrize("sysj,poles", [(PMSM, [-0.15]), (UI_UNSEEN, None)])
def test_design_unknown_input(tmp_path, sysj, poles):
    body = {**sysj, "sliding_gain": 0.0001} if poles is None else {**sysj, "poles": poles, "sliding_gain": 0.0001}
    p = run("design", "unknown-input", "--system", write(tmp_path, body))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert ui_residuals(sysj, out["observer"]) < 1e-9
    gamma = np.array(out["observer"]["Gamma"], dtype=float)
    assert np.all(gamma[np.abs(gamma) > 0] > 0)  # Chapter 4's sign: a stabilising Gamma1 is positive
    if poles:
        assert np.allclose([complex(*z) for z in out["n22_eigenvalues"]], poles, atol=1e-8)


def test_unknown_input_no_observer_names_4_45(tmp_path):
    # the unknown input enters the unmeasured functional directly and is not seen by the output: (4.45) fails
    sysj = {"A": [[-1, 0], [0, -1]], "B": [[1], [1]], "C": [[1, 0]], "D": [[0], [1]], "L": [[0, 1]]}
    p = run("design", "unknown-input", "--system", write(tmp_path, sysj))
    assert p.returncode == 1, p.stderr
    out = json.loads(p.stdout)
    assert out["thesis_condition"] == "(4.45)" and out["failing_condition"] == "(4.41)"
    assert "(4.45)" in p.stderr


def test_design_darouach(tmp_path):
    sysj = {"A": [[-2, 1, 0], [1, -3, 1], [0, 0, -1]], "B": [[0], [0], [1]], "C": [[1, 0, 0], [0, 1, 0]],
            "L": [[0, 0, 1]], "poles": [-3]}
    p = run("design", "darouach", "--system", write(tmp_path, sysj))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    M = {k: np.array(v, dtype=float) for k, v in out["observer"].items()}
    A, B, C, L = (np.array(sysj[k], dtype=float) for k in "ABCL")
    P = M["P"]
    assert max(np.abs(M["J"] @ C - (P @ A - M["N"] @ P)).max(), np.abs(M["H"] - P @ B).max(),
               np.abs(L - P - M["E"] @ C).max()) < 1e-9  # (2.14a)-(2.14c) with D = I
    assert np.allclose(np.linalg.eigvals(M["N"]), [-3], atol=1e-8)


ROBOT = {"A": [[0, 1, 0, 0], [-48.6, -1.25, 48.6, 0], [0, 0, 0, 1], [19.5, 0, -19.5, 0]], "B": [[0], [21.6], [0], [0]],
         "C": [[1, 0, 0, 0], [0, 1, 0, 0]], "L": [[0, 0, 1, 0], [0, 0, 0, 1]]}


def test_lipschitz_infeasible_lmi_exits_5_not_certified(tmp_path):
    """The robot at the published gamma = 3.33: (5.18a), (5.18b) hold, the derived LMI (sufficient
    only) is infeasible: exit 5, `exists: null` (not 'does not exist'), `certified: false`."""
    p = run("design", "lipschitz", "--system", write(tmp_path, {**ROBOT, "gamma": 3.33}))
    assert p.returncode == 5, p.stderr
    out = json.loads(p.stdout)
    assert out["failing_condition"] == "(5.20) derived" and "LMI" in p.stderr and "not certified" in p.stderr
    assert out["exists"] is None and out["certified"] is False
    linear = [c for c in out["conditions"] if c["role"] != "lmi"]
    assert linear and all(c["verdict"] is True for c in linear)
    p = run("conditions", "lipschitz", "--system", write(tmp_path, {**ROBOT, "gamma": 3.33}))
    out = json.loads(p.stdout)
    assert p.returncode == 0 and out["observer_exists"] is None and out["certified"] is False
    assert out["all_hold"] is False and out["reliable"] is True


def test_lipschitz_feasible_returns_a_rechecked_certificate(tmp_path):
    p = run("design", "lipschitz", "--system", write(tmp_path, {**ROBOT, "gamma": 0.5}))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    cert = out["stabilisation"]["certificate"]
    R = np.array(cert["R"], dtype=float)
    assert np.min(np.linalg.eigvalsh(R)) > 0 and cert["max_eig_M"] < 0
    M = {k: np.array(v, dtype=float) for k, v in out["observer"].items()}
    A, C = np.array(ROBOT["A"], float), np.array(ROBOT["C"], float)
    assert np.abs(M["P"] @ A - M["N"] @ M["P"] - M["J"] @ C).max() < 1e-8
    assert all(z[0] < 0 for z in out["n22_eigenvalues"])


def test_gamma_is_the_lipschitz_constant_only(tmp_path):
    p = run("design", "neutral", "--system", write(tmp_path, {**UNSEEN, "gamma": 0.3}))
    assert p.returncode == 2 and "sliding_gain" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    p = run("design", "lipschitz", "--system", write(tmp_path, ROBOT))
    assert p.returncode == 2 and "gamma" in p.stderr


def test_explicit_Z2_is_honoured_and_checked(tmp_path):
    """A given Z2 is used (N22 = F22 - Z2 G2) and checked: one that makes N22 = +5 is refused, exit 4."""
    out = json.loads(run("design", "neutral", "--system", write(tmp_path, {**UNSEEN, "poles": [-2.5]})).stdout)
    F22, G2 = np.array(out["observer"]["F22"], float), np.array(out["observer"]["G2"], float)
    assert np.linalg.norm(G2) > 1e-3  # the unseen system has a movable mode
    p = run("design", "neutral", "--system", write(tmp_path, {**UNSEEN, "Z2": out["observer"]["Z2"]}))
    assert p.returncode == 0, p.stderr
    assert np.allclose([complex(*z) for z in json.loads(p.stdout)["n22_eigenvalues"]], [-2.5], atol=1e-8)
    bad = ((F22 - 5.0) / (G2.T @ G2).item()) @ G2.T  # F22 - bad G2 = 5
    p = run("design", "neutral", "--system", write(tmp_path, {**UNSEEN, "Z2": bad.tolist()}))
    assert p.returncode == 4 and "not Hurwitz" in p.stderr and len(p.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_replicate_output_does_not_depend_on_the_number_of_workers(tmp_path):
    """Chapters and symbolic checks run in worker processes; the report's pages must be the same bytes."""
    outs = []
    for jobs in ("1", "2"):
        d = tmp_path / f"jobs{jobs}"
        p = run_process("replicate", "--only", "ch2_comparison,ch3", "--stage", "report", "--out", str(d),
                        "--jobs", jobs)
        assert p.returncode == 0, p.stderr
        outs.append({p.relative_to(d).as_posix(): p.read_bytes()
                     for p in [d / "REPORT.md", *sorted(d.glob("report/*.md"))]})
    assert outs[0] == outs[1] and "report/ch3.md" in outs[0]


@pytest.mark.slow
def test_claims_json_carries_readings_and_checked_by():
    """End to end as a process (``claims_rows`` on the shared ch4 run is tested in test_ch4.py)."""
    from test_ch4 import check_ch4_claim_rows

    p = run_process("claims", "--chapter", "ch4", "--format", "json")
    assert p.returncode == 0, p.stderr
    check_ch4_claim_rows(json.loads(p.stdout))


def test_jobs_must_be_positive():
    p = run("replicate", "--jobs", "0")
    assert p.returncode == 2 and "positive integer" in p.stderr


def test_the_campaign_section_renders_the_counts_it_is_given():
    from replication.campaign_report import campaign_section

    assert "Not run" in "\n".join(campaign_section(None))
    camp = {"generated_by": "python -m replication.campaign", "seed": 1, "count_per_family": 2,
            "count_per_special_case": 3, "entries": "integers in [-2, 2]",
            "claims": [{"id": "x: a iff b", "statement": "a | b", "tried": 7, "agreed": 6, "undecided": 1,
                        "counterexample": {"system": {"A": [[1]], "class": "LinearSystem"}, "detail": "d"}}],
            "drawn": {"neutral": {"planted": {"drawn": 2, "rejected draws": 0, "p - r~ = 1": 2, "N22: empty": 2,
                                              "outcome: exists": 2}}}}
    text = "\n".join(campaign_section(camp))
    assert "| **x: a iff b**: a \\| b | 7 | 6 | 1 | LinearSystem: A = [[1]] (d) |" in text
    assert "1 statement(s) with a disagreement" in text
    assert "| neutral | planted | 2 | 1: 2 | empty: 2 | exists: 2 |" in text
