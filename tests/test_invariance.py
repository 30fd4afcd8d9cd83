"""The answer for a system is the answer for every exactly equivalent one (issue 17, item 10).

Drawn for every KIND: a system with an observer by construction, or one violating a condition
(the families of ``replication.campaign``), and a chain of exact equivalences with factors up
to 2^±60 (powers of two and not): z → αz (L → αL), y → βy (C → βC), the state equation times
γ (Ch. 3, 6), a change of time scale (A, B, D, A_d → τ·, γ → τγ in Ch. 5), u → u/δ (B → δB),
the unknown inputs' units (D → D diag(d)), uniform output and functional units in Ch. 5
(C, L → s·, γ → γ/s), and changes of state, output, input and equation basis (integer
unimodular shears).  The CLI must give the same answer for both, or exit 4 (no trustworthy
answer) for one of them — never the opposite answer.
"""
from __future__ import annotations

import collections
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from replication import campaign
from replication.families import FAMILIES

from strategies import DrawSource, cases
from test_cli_fuzz import run_file, run_inprocess, system_json

KINDS = campaign.KINDS
#: which matrices a change of time scale multiplies, per KIND
TIME = {"darouach": ("A", "B"), "neutral": ("A", "Ad", "B"), "unknown-input": ("A", "B", "D"), "lipschitz": ("A", "B"),
        "descriptor": ("A", "B")}
#: the state equation's matrices (an equation multiplied by γ), for the implicit forms
EQUATION = {"neutral": ("E", "A", "Ad", "F", "B"), "descriptor": ("E", "A", "B")}
OUTCOME = {0: "exists", 1: "no observer", 4: "unreliable", 5: "not certified"}


@st.composite
def factors(draw):
    """2^k · m with |k| <= 60 and m a power of two or not."""
    k = draw(st.integers(-60, 60))
    m = draw(st.sampled_from([1.0, 1.0, 1.5, 0.7, 3.0]))
    return float(np.ldexp(m, k))


def _scale(sysj, keys, f):
    return {k: ([[x * f for x in row] for row in v] if k in keys else v) for k, v in sysj.items()}


@st.composite
def equivalents(draw, kind: str, sysj: dict):
    """An exactly equivalent system (as JSON) and what was applied."""
    out, done = dict(sysj), []
    ops = ["L", "time", "B"] + (["C"] if kind != "lipschitz" else ["yz"]) + (["equation"] if kind in EQUATION else [])
    ops += ["D"] if kind == "unknown-input" and np.size(sysj["D"]) else []
    for op in draw(st.lists(st.sampled_from(ops), min_size=1, max_size=4, unique=True)):
        f = draw(factors())
        if op == "L":
            out = _scale(out, ("L",), f)
        elif op == "C":
            out = _scale(out, ("C",), f)
        elif op == "time":
            out = _scale(out, TIME[kind], f)
            if kind == "lipschitz":
                out["gamma"] = out["gamma"] * f
        elif op == "B":
            out = _scale(out, ("B",), f)
        elif op == "equation":
            out = _scale(out, EQUATION[kind], f)
        elif op == "D":
            D = np.array(out["D"], dtype=float)
            d = np.array([draw(factors()) for _ in range(D.shape[1])])
            out["D"] = (D * d).tolist()
        elif op == "yz":  # Ch. 5: one unit for y and z, so (5.19) keeps its constant up to 1/s
            out = _scale(out, ("C", "L"), f)
            out["gamma"] = out["gamma"] / f
        done.append(f"{op} x 2^{np.log2(f):.2f}")
    return out, done


def _answer(tmp_path, kind, sysj) -> int:
    rc, out, err = run_file(tmp_path, "design", kind, json.dumps(sysj).encode())
    assert rc in OUTCOME or rc == 2, (rc, err)
    return rc


@pytest.mark.parametrize("kind", KINDS)
def test_equivalent_systems_never_get_opposite_answers(tmp_path, kind):
    families = ("planted", "hidden-input", "hidden-mode") + tuple(FAMILIES[kind].extra_constructions)
    stats = collections.Counter()

    @settings(max_examples=12, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
    @given(data=st.data())
    def prop(data):
        case = data.draw(cases(kind, families))
        if kind == "lipschitz" and case.system.p == case.r_tilde:
            return
        if data.draw(st.booleans()):
            case = campaign.change_basis(DrawSource(data.draw), case)
        base = system_json(case.system)
        other, applied = data.draw(equivalents(kind, base))
        rc0, rc1 = _answer(tmp_path, kind, base), _answer(tmp_path, kind, other)
        if 2 in (rc0, rc1):  # an equivalence pushed an entry out of DATA_RANGE: not a system to compare
            stats["outside the data range"] += 1
            return
        assert rc0 == rc1 or 4 in (rc0, rc1), (case.family, applied, OUTCOME[rc0], OUTCOME[rc1])
        key = f"{case.family}: {OUTCOME[rc0]} -> {OUTCOME[rc1]}"
        stats[key] += 1
        event(key)

    prop()
    print(f"\n[invariance {kind}] " + ", ".join(f"{k}: {v}" for k, v in sorted(stats.items())))
    same = sum(v for k, v in stats.items() if "->" in k and k.split(": ")[1].split(" -> ")[0] == k.split(" -> ")[1])
    assert same >= 6  # most equivalent pairs get the same answer, not just "unreliable"


#: a (6.1)-form system that had an observer while the same system with Abar, B, D, Cbar, W, L
#: all multiplied by 2^20 (a change of time and signal units) was answered "does not exist"
SIX_ONE = {"Abar": [[-2, 0], [1, 1]], "B": [[2], [-1]], "D": [[0], [2]], "Cbar": [[-1, -1], [2, 0]], "W": [[0], [1]],
           "L": [[2, 1, -2], [-2, 0, 2]]}


@pytest.mark.parametrize("exponent", [0, 20, -20, 40])
def test_the_descriptor_example_scaled_by_powers_of_two_is_designed(tmp_path, exponent):
    from test_cli_fuzz import theorem1_max_residual

    sysj = _scale(SIX_ONE, tuple(SIX_ONE), 2.0 ** exponent)
    rc, out, err = run_file(tmp_path, "design", "descriptor", json.dumps(sysj).encode())
    assert rc == 0, err
    res = json.loads(out)
    n, q = 2, 1
    plant = {"E": np.hstack([np.eye(n), np.zeros((n, q))]).tolist(),
             "A": np.hstack([sysj["Abar"], sysj["D"]]).tolist(), "B": sysj["B"],
             "C": np.hstack([sysj["Cbar"], sysj["W"]]).tolist(), "L": sysj["L"]}
    worst, scale = theorem1_max_residual("descriptor", plant, res["observer"])
    assert worst <= 1e-6 * scale


#: integer systems whose data × 2^k (exact in binary) were refused "fails exactly": the escalation to
#: exact arithmetic read 5 * 2^-31 back as the decimal 2.3283064365386963e-09, a different system
#: (the planted neutral case in another state basis, C × 2^-31; a planted descriptor case, E, A, B × 2^-35)
SCALED_REFUSED = [
    (
        "neutral",
        {
            "E": [[1, 0, 0], [0, 1, 2], [0, 0, 1]],
            "A": [[-1, 0, 0], [0, -1, -2], [0, 0, 0]],
            "Ad": [[0, 2, 5], [0, 0, 0], [0, 0, 0]],
            "F": [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
            "B": [[], [], []],
            "C": [[0, 2, 5]],
            "L": [[1, 0, 0], [0, 1, 2]],
        },
        ("C",),
        -31,
    ),
    (
        "descriptor",
        {
            "E": [[1, 0, 2, 0], [0, 1, 2, 0], [2, 1, 2, 0]],
            "A": [[-6, 3, -11, 5], [-4, 2, -8, 4], [0, 2, -1, 0]],
            "B": [[2], [1], [0]],
            "C": [[-1, 1, -1, 1]],
            "L": [[0, 1, 1, 1], [2, -1, 4, -2]],
        },
        ("E", "A", "B"),
        -35,
    ),
]


@pytest.mark.parametrize("kind, sysj, keys, k", SCALED_REFUSED, ids=["neutral", "descriptor"])
def test_a_power_of_two_scaling_is_not_refused_for_its_decimal_reading(tmp_path, kind, sysj, keys, k):
    assert _answer(tmp_path, kind, sysj) == 0
    scaled = _scale(sysj, keys, 2.0**k)
    assert all(float(repr(x)) == x for v in scaled.values() for row in v for x in row)
    rc, out, err = run_file(tmp_path, "design", kind, json.dumps(scaled).encode())
    assert rc == 0, err
    # with --exact the numbers as typed decide: the shortest decimals are a different exact system
    rc, _, err = run_inprocess(["design", kind, "--exact", "--system", str(tmp_path / "system.json")])
    assert rc == 1 and "fails exactly" in err, (rc, err)
