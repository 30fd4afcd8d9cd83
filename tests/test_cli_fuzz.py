"""The CLI under bad and adversarial input (issue 12, part 4).

`design` and `conditions` for every KIND, run in-process (``replication.__main__.main``, with
a watchdog timer) on hypothesis-generated malformed files: every one must exit 2 with
exactly one line on stderr naming the key (or the file) and the problem — never a traceback,
a hang or exit 0.  Valid systems (the planted families of ``replication.campaign``, as the
JSON a user would write) must never exit 3, and adversarial valid inputs (scaled by 1e-300
or 2^500, huge Z1, poles next to −1e15 or −1e-320) may exit 0 only if the JSON's own
residuals, N22 spectrum and poles agree with the matrices it prints, recomputed here.
A few subprocess runs check exit codes and the absence of tracebacks end to end.
"""
from __future__ import annotations

import collections
import contextlib
import io
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from replication import campaign
from replication.__main__ import main
from replication.families import FAMILIES
from replication.tolerances import POLE_RTOL, VERIFY_RTOL

from strategies import cases

ROOT = Path(__file__).resolve().parent.parent
KINDS = campaign.KINDS
#: a CLI run in-process gets this long before the watchdog calls it a hang (the slowest valid
#: input here, a Lipschitz LMI, takes ~0.1 s)
HANG_SECONDS = 30

BASE = {  # one valid system per KIND (small, not from the thesis)
    "darouach": {"A": [[-2, 1, 0], [1, -3, 1], [0, 0, -1]], "B": [[0], [0], [1]], "C": [[1, 0, 0], [0, 1, 0]],
                 "L": [[0, 0, 1]]},
    "neutral": {"E": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "A": [[0, 2, 0], [-2, 0, 2], [2, 2, 0]],
                "Ad": [[2, 0, 0], [0, -1, 1], [0, 0, 0]], "F": [[0.5, 0, 0.5], [0, 0, 0], [0, 0, 0]],
                "B": [[-1], [2], [0]], "C": [[-1, -2, 0], [-1, -1, -1]], "L": [[0, -2, 0], [1, -1, 1]]},
    "unknown-input": {"A": [[-1, 2, 0, 1], [0, -3, 1, 0], [1, 0, -2, 1], [0, 1, 0, -1]], "B": [[1], [0], [0], [1]],
                      "C": [[1, 1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 1]], "D": [[1, 0], [0, 0], [0, 1], [0, 0]],
                      "L": [[1, 2, 1, 1], [0, 1, 0, 0]]},
    "lipschitz": {"A": [[0, 1, 0, 0], [-48.6, -1.25, 48.6, 0], [0, 0, 0, 1], [19.5, 0, -19.5, 0]],
                  "B": [[0], [21.6], [0], [0]], "C": [[1, 0, 0, 0], [0, 1, 0, 0]], "L": [[0, 0, 1, 0], [0, 0, 0, 1]],
                  "gamma": 0.5},
    "descriptor": {"E": [[-1, -1, 0, 0, 0], [0, 2, 2, 0, 0], [-1, -1, -2, 0, 0]],
                   "A": [[-1, 0, -2, -2, 0], [1, -2, 0, -2, 0], [0, 0, -2, 0, 0]], "B": [[0], [0], [2]],
                   "C": [[0, 2, 0, 0, 0], [1, 2, 1, 1, 0]], "L": [[1, 0, 0, 0, 0], [-2, -4, -2, -2, 0]]},
}
#: keys whose number of columns must be the state dimension, and whose number of rows must be
ROW_BOUND = {"darouach": ("A", "B"), "neutral": ("E", "A", "Ad", "F", "B"), "unknown-input": ("A", "B", "D"),
             "lipschitz": ("A", "B"), "descriptor": ("A", "B")}
COL_BOUND = {"darouach": ("A", "C", "L"), "neutral": ("E", "A", "Ad", "F", "C", "L"),
             "unknown-input": ("A", "C", "L"), "lipschitz": ("A", "C", "L"), "descriptor": ("A", "C", "L")}
OPTIONS = ("poles", "Z1", "Z2", "tol", "sliding_gain", "Gamma1")


# ------------------------------------------------------------------------- running
class Hang(BaseException):
    """Raised by the watchdog; a BaseException so that main()'s `except Exception` cannot eat it."""


def _alarm(signum, frame):
    raise Hang()


def run_inprocess(argv) -> tuple[int, str, str]:
    """main(argv) with stdout/stderr captured and a watchdog of HANG_SECONDS."""
    out, err = io.StringIO(), io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(argv)
            except SystemExit as exc:
                rc = exc.code
    except Hang:
        pytest.fail(f"hang: {argv} ran for more than {HANG_SECONDS} s")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    return rc, out.getvalue(), err.getvalue()


def run_file(tmp_path, cmd: str, kind: str, content: bytes, name: str = "system.json"):
    f = tmp_path / name
    f.write_bytes(content)
    return run_inprocess([cmd, kind, "--system", str(f)])


def assert_one_line_exit_2(rc, out, err, needles=()):
    lines = err.strip().splitlines()
    assert rc == 2, (rc, err)
    assert len(lines) == 1 and lines[0].startswith("invalid input: "), err
    assert "Traceback" not in err and out == ""
    for n in needles:
        assert n in err, (n, err)


def dumps(obj) -> bytes:
    return json.dumps(obj).encode()


# ----------------------------------------------------------------- malformed inputs
SENTINEL = "__RAW__"
#: values that are not numbers; ones *containing* numbers ({"a": 1}, [1]) crash: see
#: test_an_entry_containing_numbers_is_invalid_input
NOT_NUMBERS = st.sampled_from(['"1"', '"-2.5"', "true", "false", "null", "{}", '{"a": "b"}', "[]", '"NaN"', '"1e3"'])
BAD_LITERALS = st.sampled_from(["NaN", "Infinity", "-Infinity", "1e400", "-1e999", "1" + "0" * 401, "-" + "9" * 5000])
KEY_TEXT = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), min_size=1, max_size=12)


def with_raw(obj, raw: str) -> bytes:
    """JSON text of obj with the sentinel string replaced by a raw token (NaN, 1e400, …)."""
    return json.dumps(obj).replace(json.dumps(SENTINEL), raw).encode()


@st.composite
def malformed(draw, kind: str):
    """(file bytes, texts the one-line message must contain): each is invalid by construction."""
    base = BASE[kind]
    keys = list(base)
    mats = [k for k in keys if k != "gamma"]
    how = draw(st.sampled_from(["missing", "unknown", "not a matrix", "bad entry", "ragged", "empty rows",
                                "extra row", "extra column", "duplicate", "rank", "bad option", "top level",
                                "truncated", "not utf-8", "bad literal"]))
    event(how)
    if how == "missing":
        k = draw(st.sampled_from(keys))
        return dumps({kk: v for kk, v in base.items() if kk != k}), ["missing", k]
    if how == "unknown":
        k = draw(KEY_TEXT.filter(lambda t: t not in base and t not in OPTIONS and t != "gamma"))
        return dumps({**base, k: 1}), ["unknown key", json.dumps(k, ensure_ascii=True)[:20].rstrip('"')]
    if how == "not a matrix":
        k = draw(st.sampled_from(mats))
        raw = draw(NOT_NUMBERS | st.sampled_from(["1", "[1, 2]"]))
        return with_raw({**base, k: SENTINEL}, raw), ([k] if raw != "[]" else [])  # [] is 0x0: a size mismatch
    if how == "bad entry":
        k = draw(st.sampled_from(mats))
        M = [list(r) for r in base[k]]
        i, j = draw(st.integers(0, len(M) - 1)), draw(st.integers(0, len(M[0]) - 1))
        M[i][j] = SENTINEL
        return with_raw({**base, k: M}, draw(NOT_NUMBERS)), [k, "not a number"]
    if how == "bad literal":  # the key is not named yet: test_a_bad_number_literal_names_its_key
        k = draw(st.sampled_from(mats))
        M = [list(r) for r in base[k]]
        M[draw(st.integers(0, len(M) - 1))][0] = SENTINEL
        return with_raw({**base, k: M}, draw(BAD_LITERALS)), []
    if how == "ragged":
        k = draw(st.sampled_from([m for m in mats if len(base[m]) > 1 and len(base[m][0]) > 1]))
        M = [list(r) for r in base[k]]
        M[draw(st.integers(0, len(M) - 1))].pop()
        return dumps({**base, k: M}), [k, "rows of different lengths"]
    if how == "empty rows":
        k = draw(st.sampled_from([m for m in mats if m != "B"]))
        return dumps({**base, k: draw(st.sampled_from([[], [[]], [[], []]]))}), []
    if how in ("extra row", "extra column"):
        k = draw(st.sampled_from(ROW_BOUND[kind] if how == "extra row" else COL_BOUND[kind]))
        M = [list(r) for r in base[k]]
        M = M + [[0] * len(M[0])] if how == "extra row" else [r + [0] for r in M]
        return dumps({**base, k: M}), []
    if how == "duplicate":
        k = draw(st.sampled_from(keys))
        text = json.dumps(base)
        return (text[:-1] + ", " + json.dumps(k) + ": " + json.dumps(base[k]) + "}").encode(), ["duplicate key", k]
    if how == "rank":  # L with a repeated row: rank(L) < p, a standing assumption (a repeated row of C is a
        # redundant sensor, compressed: tests/test_design_tool.py)
        L = [list(r) for r in base["L"]]
        return dumps({**base, "L": L + [L[0]]}), ["L", "Rank(L)"]
    if how == "bad option":
        k = draw(st.sampled_from(["poles", "tol", "sliding_gain", "Z1", "Z2", "Gamma1"] +
                                 (["gamma"] if kind == "lipschitz" else [])))
        return with_raw({**base, k: SENTINEL}, draw(st.sampled_from(['"1"', "true", "{}", '[["a"]]', '"x"']))), [k]
    if how == "top level":
        return draw(st.sampled_from([b"[1, 2]", b"3", b'"text"', b"null", b"true", b"[]"])), ["expected a JSON object"]
    if how == "truncated":
        text = json.dumps(base).encode()
        return text[: draw(st.integers(0, len(text) - 1))], []
    pos = draw(st.integers(0, len(json.dumps(base))))
    text = json.dumps(base).encode()
    return text[:pos] + draw(st.sampled_from([b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\x80"])) + text[pos:], ["UTF-8"]


@pytest.mark.parametrize("cmd", ["design", "conditions"])
@pytest.mark.parametrize("kind", KINDS)
def test_malformed_input_exits_2_with_one_line_naming_the_problem(tmp_path, kind, cmd):
    stats = collections.Counter()

    @settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
    @given(case=malformed(kind))
    def prop(case):
        content, needles = case
        rc, out, err = run_file(tmp_path, cmd, kind, content)
        assert_one_line_exit_2(rc, out, err, needles)
        stats[err.split(":")[1].strip()[:25] if ":" in err else err] += 1

    prop()
    print(f"\n[malformed {kind} {cmd}] " + ", ".join(f"{k}: {v}" for k, v in sorted(stats.items())))
    assert sum(stats.values()) >= 20


# ------------------------------------------------------------------ bad paths, argv
def test_bad_paths_and_arguments_exit_2_with_one_line(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(BASE["neutral"]))
    cases_ = [
        (["design", "neutral", "--system", str(tmp_path)], "is a directory"),
        (["design", "neutral", "--system", str(f) + "/inner.json"], "not a directory"),
        (["design", "neutral", "--system", str(tmp_path / ("a" * 300))], "File name too long"),
        (["design", "neutral", "--system", str(tmp_path / "missing.json")], "no such file"),
        (["design", "neutral", "--system", str(tmp_path / "new\nline.json")], "no such file"),
        (["design", "neutral", "--system", "/dev/null"], "empty"),
        (["design", "neutral"], "--system"),
        (["design"], "required"),
        ([], "required"),
        (["design", "neu\ntral", "--system", str(f)], "unknown KIND"),
        (["design", "neutral", "--system", str(f), "--bogus"], "unrecognized"),
        (["conditions", "lipschitz-typo", "--system", str(f)], "unknown KIND"),
    ]
    for argv, needle in cases_:
        rc, out, err = run_inprocess(argv)
        assert_one_line_exit_2(rc, out, err, [needle])
    (tmp_path / "empty.json").write_bytes(b"")
    assert_one_line_exit_2(*run_inprocess(["design", "neutral", "--system", str(tmp_path / "empty.json")]), ["empty"])
    (tmp_path / "deep.json").write_text("[" * 100000 + "]" * 100000)
    assert_one_line_exit_2(*run_inprocess(["design", "neutral", "--system", str(tmp_path / "deep.json")]), ["deeply"])
    (tmp_path / "deepobj.json").write_text('{"A": ' + "[" * 100000 + "]" * 100000 + "}")
    assert_one_line_exit_2(*run_inprocess(["design", "neutral", "--system", str(tmp_path / "deepobj.json")]), ["deeply"])


# -------------------------------------------------------- valid inputs, checked answers
def theorem1_max_residual(kind: str, sysj: dict, obs: dict) -> tuple[float, float]:
    """(max |R| over Theorem 1's equations, the data's scale ‖L‖·max‖data‖) from the JSON."""
    M = {k: np.array(v, dtype=float) for k, v in obs.items() if isinstance(v, list)}
    S = {k: np.array(v, dtype=float) for k, v in sysj.items() if isinstance(v, list) and k not in OPTIONS}
    if kind == "neutral":
        n = S["A"].shape[0]
        Z = np.zeros((n, n))
        E, A = np.hstack([S["E"], Z]), np.hstack([S["A"], Z])
        Ad, C = np.hstack([S["Ad"], S["F"]]), np.hstack([S["C"], np.zeros((S["C"].shape[0], n))])
        L = np.hstack([S["L"], np.zeros((S["L"].shape[0], n))])
        R = [M["N"] @ M["P"] @ E + M["J"] @ C - M["P"] @ A, M["Jd"] @ C - M["P"] @ Ad, M["H"] - M["P"] @ S["B"],
             M["P"] @ E + M["M"] @ C - L]
    elif kind == "descriptor":
        R = [M["N"] @ M["P"] @ S["E"] + M["J"] @ S["C"] - M["P"] @ S["A"], M["H"] - M["P"] @ S["B"],
             M["P"] @ S["E"] + M["M"] @ S["C"] - S["L"]]
    else:
        R = [M["P"] @ S["A"] - M["N"] @ M["P"] - M["J"] @ S["C"], M["H"] - M["P"] @ S["B"],
             M["P"] - S["L"] + M["E"] @ S["C"]]
        if "D" in S:
            R.append(M["P"] @ S["D"])
    scale = np.linalg.norm(S["L"], 2) * max([1.0] + [np.linalg.norm(X, 2) for X in S.values() if X.size])
    return max(float(np.abs(r).max()) if r.size else 0.0 for r in R), float(scale)


def check_answer(kind: str, sysj: dict, rc: int, out: str, err: str, requested=None) -> None:
    """The contract on a valid input: never 3; exit 0 only with a JSON that agrees with itself."""
    assert rc in (0, 1, 4, 5), (rc, err)
    assert "Traceback" not in err
    if rc != 0:
        assert len(err.strip().splitlines()) == 1
    res = json.loads(out)
    if rc in (1, 5):
        failing = {c["label"]: c for c in res["conditions"]}[res["failing_condition"]]
        assert failing["form"] == "deciding" and failing["verdict"] is False
        assert (res["exists"], res["certified"]) == ((False, False) if rc == 1 else (None, False))
        assert rc == 1 or kind == "lipschitz"
        return
    if rc == 4:
        assert res["unreliable"] is True and res["observer"] is None
        return
    obs = res["observer"]
    worst, scale = theorem1_max_residual(kind, sysj, obs)
    assert worst <= 1e-6 * scale, (worst, scale)  # VERIFY_RTOL = 1e-8 relative to terms the size of `scale`
    assert all(v <= VERIFY_RTOL for v in res["relative_residuals"].values())
    assert max(res["residuals"].values(), default=0.0) <= max(worst * 10, 1e-300) or worst == 0
    Q, N = np.array(obs["Q"], dtype=float), np.array(obs["N"], dtype=float)
    rt = np.array(obs["Gamma"], dtype=float).reshape(N.shape[0], -1).shape[1]
    Nb = Q @ N @ np.linalg.inv(Q)  # Q is the partition map, orthogonal unless designed on normalised data
    eig = np.linalg.eigvals(Nb[rt:, rt:]) if N.shape[0] > rt else np.zeros(0)
    printed = [complex(*z) for z in res["n22_eigenvalues"]]
    assert len(printed) == eig.size and all(np.min(np.abs(eig - z)) <= 1e-9 * max(1, abs(z)) for z in printed)
    assert all(z.real < 0 for z in printed)
    if requested:
        asked = [complex(*z) for z in res["requested_poles"]]
        for z in asked:
            assert np.min(np.abs(eig - z)) <= 10 * POLE_RTOL * max(abs(z), 1e-300), (z, eig)


def system_json(s) -> dict:
    """A system as the JSON a user writes (the kind's own keys; integers stay integers)."""
    data = campaign.system_data(s)
    data.pop("class")
    return data


@pytest.mark.parametrize("kind", KINDS)
def test_valid_systems_never_exit_3_and_exit_0_only_with_a_consistent_answer(tmp_path, kind):
    stats = collections.Counter()

    @settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
    @given(case=cases(kind, ("planted", "hidden-stable", "hidden-input", "hidden-mode", "axis", "near-axis")),
           cmd=st.sampled_from(["design", "conditions"]))
    def prop(case, cmd):
        if FAMILIES[kind].lmi and case.system.p == case.r_tilde:
            return  # exits 3: see test_properties_special.py::test_lipschitz_without_n22_is_designed
        sysj = system_json(case.system)
        rc, out, err = run_file(tmp_path, cmd, kind, dumps(sysj))
        if cmd == "conditions":
            assert rc == 0, err
            json.loads(out)
        else:
            check_answer(kind, sysj, rc, out, err)
        stats[f"{cmd} exit {rc}"] += 1
        event(f"{cmd} exit {rc}")

    prop()
    print(f"\n[valid {kind}] " + ", ".join(f"{k}: {v}" for k, v in sorted(stats.items())))
    assert stats["design exit 0"] >= 3 and stats["design exit 1"] >= 3


def scaled(obj: dict, factor: float, keys) -> dict:
    return {k: ([[x * factor for x in r] for r in v] if k in keys else v) for k, v in obj.items()}



#: matrix keys of each kind's BASE system (the scalings apply to all of them)
_MATRICES = {k: tuple(key for key, v in sysj.items() if isinstance(v, list)) for k, sysj in BASE.items()}


def _adversarial():
    """Valid but hostile inputs: C scaled by 1e-100, the whole system scaled by 1e100 and by
    1e-100, and a pole at −1e15 (neutral, unknown-input): each may be designed, refused or
    reported unreliable, but exit 0 only with a JSON that agrees with itself."""
    out = []
    for kind, sysj in BASE.items():
        out.append(pytest.param("C scaled by 1e-100", kind, scaled(sysj, 1e-100, ("C",)), None))
        out.append(pytest.param("system scaled by 1e100", kind, scaled(sysj, 1e100, _MATRICES[kind]), None))
        out.append(pytest.param("system scaled by 1e-100", kind, scaled(sysj, 1e-100, _MATRICES[kind]), None))
    for kind in ("neutral", "unknown-input"):
        out.append(pytest.param("pole -1e15", kind, {**BASE[kind], "poles": [-1e15]}, [-1e15]))
    return out


def test_data_outside_the_double_precision_range_is_invalid(tmp_path):
    """Entries whose products leave the normal double range are refused, naming the key."""
    for factor, key in ((1e-300, "C"), (2.0 ** 600, "A")):
        sysj = scaled(BASE["neutral"], factor, (key,))
        rc, out, err = run_file(tmp_path, "design", "neutral", dumps(sysj))
        assert_one_line_exit_2(rc, out, err, [key, "range"])


@pytest.mark.parametrize("kind", sorted(BASE))
@pytest.mark.parametrize("factor", [1e-50, 1e-20, 1e-8, 1e8, 1e10, 1e20, 1e50])
def test_uniform_scaling_never_changes_the_answer(tmp_path, kind, factor):
    """Every matrix times the same factor changes neither existence nor Hurwitz-ness: the
    answer is the unscaled one (exit 0), or unreliable (exit 4) — never 'does not exist'.
    (Once the unknown-input system scaled by 1e50 was reported as having no observer: the
    C rows of Sigma vanished under C A; core.check_block_scales now refuses such data.)"""
    rc0, *_ = run_file(tmp_path, "design", kind, dumps(BASE[kind]))
    assert rc0 == 0
    sysj = scaled(BASE[kind], factor, _MATRICES[kind])
    rc, out, err = run_file(tmp_path, "design", kind, dumps(sysj))
    check_answer(kind, sysj, rc, out, err)
    assert rc in (0, 4), (factor, rc, err)


ADVERSARIAL = _adversarial()


def _adv_id(a):
    v = a.values if hasattr(a, "values") else a
    return f"{v[1]}: {v[0]}"


@pytest.mark.parametrize("name,kind,sysj,poles", ADVERSARIAL, ids=[_adv_id(a) for a in ADVERSARIAL])
def test_adversarial_valid_inputs_exit_0_only_when_the_json_agrees_with_itself(tmp_path, name, kind, sysj, poles):
    rc, out, err = run_file(tmp_path, "design", kind, dumps(sysj))
    check_answer(kind, sysj, rc, out, err, poles)


def test_a_pole_at_minus_1e_minus_320_is_refused(tmp_path):
    rc, out, err = run_file(tmp_path, "design", "neutral", dumps({**BASE["neutral"], "poles": [-1e-320]}))
    assert_one_line_exit_2(rc, out, err, ["poles", "range"])  # a subnormal pole is outside the data domain


# ------------------------------------------------------- former internal errors (regressions)
#: valid inputs that once ended in exit 3 (a crash); each must now get a checked answer
FORMER_INTERNAL_ERRORS = [
    ("the neutral example scaled by 3e4: 'no regular projection of the pencil found' in "
     "linalg.pencil_rank_drop_candidates", "neutral", dumps(scaled(BASE["neutral"], 3e4, "EAdFBCL"))),
    ("p - r~ = 0 for lipschitz: ValueError from cvxpy (empty N22)", "lipschitz",
     dumps({"A": [[-1, 0], [0, -2]], "B": [[1], [0]], "C": [[1, 0]], "L": [[1, 0]], "gamma": 0.1})),
]


@pytest.mark.parametrize("reason,kind,content", FORMER_INTERNAL_ERRORS, ids=[x[0][:40] for x in FORMER_INTERNAL_ERRORS])
def test_former_internal_errors_get_a_checked_answer(tmp_path, reason, kind, content):
    rc, out, err = run_file(tmp_path, "design", kind, content)
    check_answer(kind, json.loads(content), rc, out, err)


@pytest.mark.parametrize("key", ["poles", "tol", "Z1", "sliding_gain"])
def test_an_option_given_as_null_is_invalid(tmp_path, key):
    rc, out, err = run_file(tmp_path, "design", "neutral", dumps({**BASE["neutral"], key: None}))
    assert_one_line_exit_2(rc, out, err, [key])


@pytest.mark.parametrize("raw", ["NaN", "Infinity", "1e400", "1" + "0" * 401])
def test_a_bad_number_literal_names_its_key(tmp_path, raw):
    M = [list(r) for r in BASE["neutral"]["A"]]
    M[0][0] = SENTINEL
    rc, out, err = run_file(tmp_path, "design", "neutral", with_raw({**BASE["neutral"], "A": M}, raw))
    assert_one_line_exit_2(rc, out, err, ['"A"'])


@pytest.mark.parametrize("value", [[[[1]]], [[{"a": 1}]], [[[1, 2]]]])
def test_an_entry_containing_numbers_is_invalid_input(tmp_path, value):
    rc, out, err = run_file(tmp_path, "design", "darouach", dumps({**BASE["darouach"], "A": value}))
    assert_one_line_exit_2(rc, out, err, ["A"])


def test_conditions_lipschitz_includes_the_lmi(tmp_path):
    content = dumps({**BASE["lipschitz"], "gamma": 3.33})
    rc, out, err = run_file(tmp_path, "design", "lipschitz", content)
    assert rc == 5 and json.loads(out)["failing_condition"] == "(5.20) derived"
    rc, out, err = run_file(tmp_path, "conditions", "lipschitz", content)
    res = json.loads(out)
    assert "(5.20) derived" in [c["label"] for c in res["conditions"]]
    assert res["observer_exists"] is None and res["certified"] is False  # the LMI is sufficient only


def test_a_top_level_number_is_described_as_a_number(tmp_path):
    rc, out, err = run_file(tmp_path, "design", "neutral", b"3")
    assert_one_line_exit_2(rc, out, err, ["expected a JSON object"])
    assert "_Number" not in err


def test_a_path_with_a_nul_byte_is_invalid_input():
    assert_one_line_exit_2(*run_inprocess(["design", "neutral", "--system", "x\x00y.json"]), ["x"])


# -------------------------------------------------------------------- end to end
def run_subprocess(args, timeout=120):
    p = subprocess.run([sys.executable, "-m", "replication", *args], cwd=ROOT, capture_output=True, text=True,
                       timeout=timeout, env={**os.environ, "PYTHONWARNINGS": "ignore"})
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout
    return p


def test_end_to_end_exit_codes_without_tracebacks(tmp_path):
    good, bad, directory = tmp_path / "good.json", tmp_path / "bad.json", tmp_path / "dir"
    good.write_text(json.dumps({**BASE["neutral"], "poles": [-2.5]}))
    bad.write_bytes(b'{"E": [[1]], "E": [[NaN]]')
    directory.mkdir()
    p = run_subprocess(["design", "neutral", "--system", str(good)])
    assert p.returncode == 0 and json.loads(p.stdout)["exists"] is True
    for target in (bad, directory, tmp_path / "missing.json"):
        p = run_subprocess(["design", "neutral", "--system", str(target)])
        assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and p.stdout == ""
    p = run_subprocess(["conditions", "descriptor", "--system", str(good)])
    assert p.returncode == 2 and "missing" not in p.stderr or "unknown key" in p.stderr


def test_end_to_end_scaled_example_is_not_an_internal_error(tmp_path):
    f = tmp_path / "scaled.json"
    f.write_text(json.dumps(scaled(BASE["neutral"], 3e4, "EAdFBCL")))
    p = run_subprocess(["design", "neutral", "--system", str(f)])
    assert p.returncode in (0, 1, 4), p.stderr


@pytest.mark.slow
def test_replicate_figures_stage_runs(tmp_path):
    p = run_subprocess(["replicate", "--only", "ch3", "--stage", "figures", "--out", str(tmp_path)], timeout=300)
    assert p.returncode == 0, p.stderr
    assert list((tmp_path / "figures" / "pdf").glob("*.pdf"))


@pytest.mark.parametrize("kind,key", [("neutral", "A"), ("descriptor", "E"), ("darouach", "A"),
                                      ("unknown-input", "A"), ("lipschitz", "A")])
def test_an_empty_state_matrix_is_named(tmp_path, kind, key):
    """[] for the state matrix (n = 0) is reported under its own key, not as a size mismatch
    of the next matrix read."""
    rc, out, err = run_file(tmp_path, "design", kind, dumps({**BASE[kind], key: []}))
    assert_one_line_exit_2(rc, out, err, [key, "empty"])
