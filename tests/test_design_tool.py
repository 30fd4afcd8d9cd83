"""The design tool as a user meets it (issue 17): readable output, help, honest outcomes,
messages, defaults, the reaching region, redundant sensors and python-control both ways.

CLI runs are in-process (``replication.__main__.main``) except where the start-up itself is
part of what is checked.
"""
from __future__ import annotations

import contextlib
import io
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from replication.__main__ import main

ROOT = Path(__file__).resolve().parent.parent

README_NEUTRAL = {"E": [[1, 0], [0, 1]], "A": [[-2, 3], [0.5, -4]], "Ad": [[1, -0.5], [0, 0]],
                  "F": [[2, 1], [0, 0]], "B": [[1], [1]], "C": [[1, 0]], "L": [[1, 0], [1, 1]], "sliding_gain": 0.3}
UI = {"A": [[-1, 2, 0, 1], [0, -3, 1, 0], [1, 0, -2, 1], [0, 1, 0, -1]], "B": [[1], [0], [0], [1]],
      "C": [[1, 1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 1]], "D": [[1, 0], [0, 0], [0, 1], [0, 0]],
      "L": [[1, 2, 1, 1], [0, 1, 0, 0]]}
ROBOT = {"A": [[0, 1, 0, 0], [-48.6, -1.25, 48.6, 0], [0, 0, 0, 1], [19.5, 0, -19.5, 0]], "B": [[0], [21.6], [0], [0]],
         "C": [[1, 0, 0, 0], [0, 1, 0, 0]], "L": [[0, 0, 1, 0], [0, 0, 0, 1]]}
#: Darouach, L = I, a double eigenvalue 0.47 with one unobservable direction (exact unobservable
#: part s - 47/100): floating point misses the unobservable mode next to its twin
DAROUACH_047 = {"A": [[-0.53, 1], [-1, 1.47]], "B": [[1], [0]], "C": [[-1, 1]], "L": [[1, 0], [0, 1]]}
#: the jet engine of Chen, Patton & Zhang (1996), Int. J. Control 63(1): 6 sensors, C of rank 3;
#: the unknown input enters the first two states (E = [I2; 0] reproduces the published
#: H = E[(CE)^T CE]^-1 (CE)^T to 4 digits)
JET = {"A": [[-1.5581, 0.6925, 0.3974], [0.2619, -2.2228, 0.2238], [0, 0, -10]], "B": [[0], [0], [10]],
       "C": [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.55107, 0.13320, 0.30603], [0.55217, 0.13526, 0.32912],
             [-0.25693, -0.23625, 0.61299]],
       "D": [[1, 0], [0, 1], [0, 0]], "L": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}
JET_H = [[0.6117, -0.1170, 0, 0.3215, 0.3220, -0.1295], [-0.1170, 0.9382, 0, 0.0605, 0.0623, -0.1916],
         [0, 0, 0, 0, 0, 0]]


def cli(tmp_path, *args, system=None):
    """(exit status, stdout, stderr) of the CLI run in-process."""
    argv = list(args)
    if system is not None:
        f = tmp_path / "system.json"
        f.write_text(json.dumps(system))
        argv += ["--system", str(f)]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(argv)
        except SystemExit as exc:
            rc = exc.code
    assert "Traceback" not in err.getvalue()
    return rc, out.getvalue(), err.getvalue()


def one_short_line(err: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and len(lines[0]) <= 160, (len(lines[0]) if lines else 0, err)


# ------------------------------------------------------------------ readable output
def test_the_readme_example_as_text_is_a_short_summary_with_the_equations(tmp_path):
    rc, out, err = cli(tmp_path, "design", "neutral", "--format", "text", system=README_NEUTRAL)
    assert rc == 0, err
    lines = out.strip().splitlines()
    assert len(lines) <= 60
    assert "(3.2a)" in out and "(3.2c)" in out and "e = ẑ - z" in out and "sliding surface e_y = 0" in out
    assert "N = [0 0; 4.5 -4]" in out  # 4 digits, rounding noise (-8.9e-16) shown as 0
    assert "Reaching:" in out and "Warning: N has eigenvalue(s) {0}" in out


def test_the_json_has_equations_error_definition_and_a_legend_for_every_key(tmp_path):
    rc, out, _ = cli(tmp_path, "design", "unknown-input", system=UI)
    assert rc == 0
    res = json.loads(out)
    assert list(res)[:7] == ["kind", "title", "error_definition", "equations", "exists", "certified", "message"]
    assert res["error_definition"].startswith("e = z - z^") and any("(4.4)" in e for e in res["equations"])
    assert set(res["observer"]) == set(res["legend"])
    assert "NOT the sliding-surface selector" in res["legend"]["K"]["role"]  # Ch. 4's K = J - N E
    assert "observer matrix" in res["legend"]["E"]["role"]  # the feedthrough, not a plant matrix
    for key in ("residuals", "relative_residuals", "n22_eigenvalues", "requested_poles", "fixed_modes",
                "stabilisation", "verification", "conditions", "reaching", "warnings", "notes", "printed_forms"):
        assert key in res
    # matrices are written one row a line, not one number a line
    assert len(out.splitlines()) < 200


def test_the_descriptor_legend_says_E_is_the_plant(tmp_path):
    from replication.observers import SPECS

    leg = SPECS["descriptor"].legend(["P", "K", "M"])
    assert "plant's E" in leg["P"]["role"] and "surface selector" in leg["K"]["role"]
    assert SPECS["neutral"].error_definition.startswith("e = z^ - z")
    assert SPECS["lipschitz"].error_definition.startswith("e = z - z^")


def test_help_lists_kinds_keys_defaults_and_exit_codes(tmp_path):
    for cmd in ("design", "conditions"):
        rc, out, _ = cli(tmp_path, cmd, "--help")
        assert rc == 0
        for kind in ("darouach", "neutral", "unknown-input", "lipschitz", "descriptor"):
            assert kind in out
        assert "Abar, B, D, Cbar, W, L" in out and "gamma" in out and "Default: 1e-10" in out
        assert re.search(r"^\s+4\s+numerically unreliable", out, re.M)
    rc, out, _ = cli(tmp_path, "design", "--help")
    assert re.search(r"^\s+5\s+not certified", out, re.M) and "--printed-forms" in out
    rc, out, _ = cli(tmp_path, "--help")
    assert "ARCHITECTURE.md" not in out and "--help" in out
    rc, out, _ = cli(tmp_path, "claims", "--help")
    assert "comma-separated chapters" in " ".join(out.split()) and "table (default)" in out
    rc, out, _ = cli(tmp_path, "replicate", "--help")
    assert "report: REPORT.md without drawing figures" in " ".join(out.split())


# ---------------------------------------------------------------- honest outcomes
@pytest.mark.parametrize("exact", [False, True])
def test_conditions_never_contradict_their_own_exact_evidence(tmp_path, exact):
    """The unobservable mode at 0.47 is missed in floating point (fragile) and found exactly:
    the answer follows the exact decision, for `conditions` and for `design`, with or without
    --exact (which must not exit 4 there)."""
    flag = ["--exact"] if exact else []
    rc, out, _ = cli(tmp_path, "conditions", "darouach", *flag, system=DAROUACH_047)
    res = json.loads(out)
    det = {c["label"]: c for c in res["conditions"]}["(2.38)-(2.39)"]
    assert det["exact_holds"] is False and det["verdict"] is False and "s - 47/100" in det["detail"]
    assert res["observer_exists"] is False and res["all_hold"] is False and res["reliable"] is True
    rc, out, err = cli(tmp_path, "design", "darouach", *flag, system=DAROUACH_047)
    assert rc == 1, err
    assert json.loads(out)["failing_condition"] == "(2.38)-(2.39)" and "exactly" in err
    one_short_line(err)


@pytest.mark.parametrize("gamma", [3.33, 1e6, 1e8])
def test_an_infeasible_lmi_with_the_linear_conditions_holding_is_not_certified(tmp_path, gamma):
    """Exit 5 at every gamma, including those where Clarabel fails (1e8 on the robot): the
    infeasibility found at a smaller gamma holds at gamma (M grows with gamma)."""
    rc, out, err = cli(tmp_path, "design", "lipschitz", system={**ROBOT, "gamma": gamma})
    assert rc == 5, err
    res = json.loads(out)
    assert res["exists"] is None and res["certified"] is False and res["failing_condition"] == "(5.20) derived"
    one_short_line(err)


def test_conditions_keep_deciding_forms_apart_from_printed_forms(tmp_path):
    rc, out, _ = cli(tmp_path, "conditions", "descriptor",
                     system={"E": [[1, 0]], "A": [[1, 0]], "B": [[0]], "C": [[0, 1]], "L": [[1, 0]]})
    res = json.loads(out)
    assert rc == 0 and res["observer_exists"] is False and res["all_hold"] is False
    assert {c["label"] for c in res["conditions"]} == {"(6.48)", "(6.52)"}
    printed = {c["label"]: c["verdict"] for c in res["printed_forms"]}
    assert printed["(6.23)"] is True and printed["(6.24)"] is True  # the printed Theorem 2 holds here: see REPORT


# ------------------------------------------------------------------ messages, defaults
@pytest.mark.parametrize("system,needles", [
    ({**README_NEUTRAL, "c": [[1, 0]]}, ['unknown key "c"', 'did you mean "C"']),
    ({**{k: v for k, v in README_NEUTRAL.items() if k != "C"}, "c": [[1, 0]]},
     ['unknown key "c"', 'did you mean "C"', "missing C"]),
    ({**README_NEUTRAL, "Sliding_gain": 1}, ['did you mean "sliding_gain"']),
])
def test_an_unknown_key_is_named_first_with_a_suggestion(tmp_path, system, needles):
    rc, out, err = cli(tmp_path, "design", "neutral", system=system)
    assert rc == 2 and out == ""
    for n in needles:
        assert n in err, (n, err)
    one_short_line(err)


def test_every_outcome_message_is_one_short_line(tmp_path):
    cases = [("neutral", {**README_NEUTRAL, "A": [[-2, 3], [0.5, 1]]}, 1),  # (3.51) fails
             ("unknown-input", {"A": [[-1, 0], [0, -1]], "B": [[1], [1]], "C": [[1, 0]], "D": [[0], [1]],
                                "L": [[0, 1]]}, 1),
             ("lipschitz", {**ROBOT, "gamma": 3.33}, 5), ("darouach", DAROUACH_047, 1),
             ("descriptor", {"Abar": [[1, 0], [0, 1]], "B": [[1], [0]], "D": [[1, 0], [0, 1], ],
                             "Cbar": [[1, 0]], "W": [[0, 0]], "L": [[1, 0, 0, 0]]}, 2)]
    for kind, sysj, want in cases:
        rc, _, err = cli(tmp_path, "design", kind, system=sysj)
        assert rc == want, (kind, rc, err)
        one_short_line(err)


def test_requested_poles_are_null_when_none_were_asked_for(tmp_path):
    rc, out, _ = cli(tmp_path, "design", "unknown-input", system=UI)
    res = json.loads(out)
    assert res["requested_poles"] is None and res["default_poles"] and len(res["default_poles"]) == res["n22_size"]
    rc, out, _ = cli(tmp_path, "design", "unknown-input", system={**UI, "poles": [-2.5] * json.loads(out)["n22_size"]})
    res = json.loads(out)
    assert np.allclose([complex(*z) for z in res["requested_poles"]], -2.5) and res["default_poles"] is None
    rc, out, _ = cli(tmp_path, "conditions", "unknown-input", "--format", "text", system=UI)
    assert f"N22 is {res['n22_size']}x{res['n22_size']}" in out


# ------------------------------------------------------------------- reaching region
def test_the_reaching_region_is_a_guarantee_checked_by_simulation():
    """From initial errors on the guaranteed sphere |e(0)| = 0.99 radius (random directions, and
    e(0) along the worst coordinate directions) the exact sliding integrator reaches e_y = 0
    within the reported time bound, and stays there; the gain needed for a bound rho, used,
    reaches from |e(0)| = rho."""
    from replication.observers import unknown_input
    from replication.simulate.sliding import simulate_sliding
    from replication.systems import UnknownInputSystem

    s = UnknownInputSystem.from_matrices(**UI)  # N12 = -1/3: a finite region
    d = unknown_input.design(s, sliding_gain=1.0)
    reg = d.reaching_region(initial_error_bound=2.0)
    assert 0 < reg.radius < np.inf and reg.gain_needed == pytest.approx(2.0 * reg.growth)
    Nb, B = d.error_equation()
    rt = d.r_tilde
    K = np.hstack([np.eye(rt), np.zeros((rt, Nb.shape[0] - rt))])
    rng = np.random.default_rng(17)
    dirs = [v / np.linalg.norm(v) for v in rng.standard_normal((6, Nb.shape[0]))] + list(np.eye(Nb.shape[0]))
    for v in dirs:
        e0 = 0.99 * reg.radius * v
        t_bound = np.linalg.norm(e0[:rt]) / (reg.switching_margin - 0.99 * reg.radius * reg.growth)
        sim = simulate_sliding(Nb, B, K, e0, 2 * t_bound + 1.0, t_bound / 200 + 1e-3)
        if np.linalg.norm(e0[:rt]) > 0:
            assert sim.reaching_times and max(sim.reaching_times) <= t_bound * (1 + 1e-6) + 1e-9
        assert np.max(np.abs(sim.s[sim.t > t_bound + 1e-6])) <= 1e-9
    d2 = unknown_input.design(s, sliding_gain=1.01 * reg.gain_needed)
    B2 = d2.error_equation()[1]
    for v in dirs:
        sim = simulate_sliding(Nb, B2, K, 2.0 * v, 20.0, 0.01)
        assert np.max(np.abs(sim.s[sim.t > 19.0])) <= 1e-9


def test_the_thesis_example_reaches_from_every_initial_error(tmp_path):
    rc, out, _ = cli(tmp_path, "design", "neutral", system={**README_NEUTRAL, "initial_error_bound": 10.0})
    reach = json.loads(out)["reaching"]
    assert reach["unbounded"] and reach["radius"] is None and reach["sliding_gain_needed"] == 0.0
    assert reach["reaching_time_bound"] == pytest.approx(10.0 / 0.3)


# ------------------------------------------------------------------- redundant sensors
def test_the_published_jet_engine_with_six_sensors_of_rank_three_is_designed(tmp_path):
    """Chen, Patton & Zhang (1996): refused before ("Rank(C) = 6 violated"); now designed on
    the compressed outputs, mapped back to the user's 6 sensors and checked here with the
    user's own C: P = L - E C, P D = 0 (the unknown input decoupled), P A - N P - J C = 0."""
    rc, out, err = cli(tmp_path, "design", "unknown-input", system=JET)
    assert rc == 0, err
    res = json.loads(out)
    M = {k: np.array(v, dtype=float) for k, v in res["observer"].items()}
    A, B, C, D, L = (np.array(JET[k], dtype=float) for k in "ABCDL")
    assert M["J"].shape == (3, 6) and M["E"].shape == (3, 6) and M["G"].shape[1] == 6
    P = L - M["E"] @ C
    assert np.allclose(P, M["P"], atol=1e-12)
    for R in (P @ D, P @ A - M["N"] @ P - M["J"] @ C, M["H"] - P @ B):
        assert np.max(np.abs(R)) < 1e-10
    assert any("redundant outputs: rank C = 3 < r = 6" in n for n in res["notes"])
    # the published UIO's H = E (CE)^+ is the least-squares feedthrough for this E: ours reads all 6 sensors
    Dm = np.array(JET["D"], dtype=float)
    assert np.allclose(Dm @ np.linalg.pinv(C @ Dm), JET_H, atol=5e-5)


#: the unknown-input observer example of Chen & Patton, Robust Model-Based Fault Diagnosis for
#: Dynamic Systems (1999): rank(CE) = rank(E) = 1 and (C, A1) detectable, so a full-order UIO exists
BOOK_UIO = {"A": [[-1, 1, 0], [-1, 0, 0], [0, -1, -1]], "B": [[-1], [0], [0]], "C": [[1, 0, 0], [0, 0, 1]],
            "D": [[-1], [0], [0]], "L": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}


def test_the_published_uio_example_is_designed_and_checked_with_the_users_data(tmp_path):
    rc, out, err = cli(tmp_path, "design", "unknown-input", system=BOOK_UIO)
    assert rc == 0, err
    M = {k: np.array(v, dtype=float) for k, v in json.loads(out)["observer"].items()}
    A, B, C, D, L = (np.array(BOOK_UIO[k], dtype=float) for k in "ABCDL")
    P = L - M["E"] @ C
    for R in (P @ D, P @ A - M["N"] @ P - M["J"] @ C, M["H"] - P @ B):
        assert np.max(np.abs(R)) < 1e-12
    # and a sensor that sees only the unknown input's state removed: CE = 0, the matching condition fails
    rc, out, err = cli(tmp_path, "design", "unknown-input", system={**BOOK_UIO, "C": [[0, 1, 0], [0, 0, 1]]})
    assert rc == 1 and json.loads(out)["thesis_condition"] == "(4.45)", err


def _observer_residuals(sysj: dict, obs: dict) -> list:
    """The observer equations of (2.44)-(2.45) / (4.4)-(4.5) recomputed here from the user's own
    matrices: with P = L - E C, e = z - ẑ obeys e' = N e + (P A - N P - J C) x + (P B - H) u
    - P D d, so each of these must vanish (and N the returned P)."""
    A, B, C, L = (np.array(sysj[k], dtype=float) for k in "ABCL")
    M = {k: np.array(v, dtype=float) for k, v in obs.items()}
    P = L - M["E"] @ C
    out = [P - M["P"], P @ A - M["N"] @ P - M["J"] @ C, M["H"] - P @ B]
    if "D" in sysj:
        out.append(P @ np.array(sysj["D"], dtype=float))
    return [float(np.max(np.abs(R))) for R in out]


#: Example 1 of Darouach & Fernando, "On the existence and design of functional observers", IEEE
#: TAC 65(6), 2020 (data as in the public reimplementation of the example): z = x1 + x2 of a
#: system with an unstabilisable mode, a first-order functional observer with its pole at -3
DAROUACH_FERNANDO = {"A": [[-2, 1, 0], [1, -3, 1], [0, 0, -1]], "B": [[0], [0], [1]], "C": [[1, 0, 0], [0, 1, 0]],
                     "L": [[1, 1, 0]], "poles": [-3]}


def test_the_published_first_order_functional_observer_is_designed(tmp_path):
    """Published: Darouach's conditions hold and an observer of order p = 1 exists with N = -3.
    Ours: designed, N = [-3], and the equations (2.44)-(2.45) hold with the user's matrices."""
    rc, out, err = cli(tmp_path, "design", "darouach", system=DAROUACH_FERNANDO)
    assert rc == 0, err
    res = json.loads(out)
    assert res["n22_size"] == 1 and np.allclose(res["observer"]["N"], [[-3]], atol=1e-12)
    assert not any("surface" in eq for eq in res["equations"])  # §2.2.3 has no sliding part
    assert max(_observer_residuals(DAROUACH_FERNANDO, res["observer"])) < 1e-12
    rc, out, err = cli(tmp_path, "conditions", "darouach", system=DAROUACH_FERNANDO)
    res = json.loads(out)
    assert rc == 0 and res["observer_exists"] is True and res["all_hold"] is True, err


#: Edwards & Spurgeon, Sliding Mode Control: Theory and Applications (1998), §6.2.2 (data as in the
#: public reimplementation of the example): Utkin's sliding mode observer of the whole state of
#: x' = A x + B u, y = x1 + x2, in the coordinates T_c = [-1 1; 1 1] with the gain L = -1
EDWARDS_UTKIN = {"A": [[0, 1], [-2, 0]], "B": [[0], [1]], "C": [[1, 1]], "D": [[0], [0]], "L": [[1, 0], [0, 1]]}


def test_the_published_utkin_observer_is_designed_with_the_published_sliding_motion(tmp_path):
    """Published: the reduced-order motion on the sliding surface is e_1' = (A11 + L A21) e_1 in
    the coordinates T_c A T_c^-1, with L = -1. Ours (z = x, no poles given): designed, N22 has
    that eigenvalue (here the default spectrum happens to be it), the surface is the output
    error (K_surface L = G C), and (4.4)-(4.5) hold with the user's matrices."""
    rc, out, err = cli(tmp_path, "design", "unknown-input", system=EDWARDS_UTKIN)
    assert rc == 0, err
    res = json.loads(out)
    Tc = np.array([[-1.0, 1.0], [1.0, 1.0]])
    At = Tc @ np.array(EDWARDS_UTKIN["A"], dtype=float) @ np.linalg.inv(Tc)
    published = At[0, 0] + (-1.0) * At[1, 0]
    assert published == pytest.approx(-1.0)
    eig = np.array(res["n22_eigenvalues"], dtype=float)
    assert eig.shape == (1, 2) and eig[0] == pytest.approx([published, 0.0], abs=1e-12)
    obs = {k: np.array(v, dtype=float) for k, v in res["observer"].items()}
    assert np.allclose(obs["K_surface"] @ np.eye(2), obs["G"] @ np.array(EDWARDS_UTKIN["C"], dtype=float), atol=1e-12)
    assert max(_observer_residuals(EDWARDS_UTKIN, res["observer"])) < 1e-12


def test_redundant_unknown_inputs_of_the_6_1_form_are_compressed(tmp_path):
    """q = 2 > r = 1 breaks the assumption r >= q of (6.1), but [D; W] has rank 1: d enters
    only through d1 + d2, and z = omega2 does not ask for the rest."""
    sysj = {"Abar": [[-1, 0], [1, -2]], "B": [[0], [1]], "D": [[1, 1], [0, 0]], "Cbar": [[1, 0]], "W": [[0, 0]],
            "L": [[0, 1, 0, 0]]}
    rc, out, err = cli(tmp_path, "design", "descriptor", system=sysj)
    assert rc == 0, err
    res = json.loads(out)
    assert any("redundant unknown inputs" in n for n in res["notes"])
    from test_cli_fuzz import theorem1_max_residual

    worst, scale = theorem1_max_residual("descriptor", _plant_form(sysj), res["observer"])
    assert worst <= 1e-9 * scale
    rc, _, err = cli(tmp_path, "design", "descriptor", system={**sysj, "L": [[0, 1, 1, -1]]})  # asks for d1 - d2
    assert rc == 2 and "r >= q" in err


def _duplicated(C: np.ndarray, rng) -> tuple[np.ndarray, np.ndarray]:
    """C_user = S C with S = [I; random combinations of the rows] (duplicated and combined sensors)."""
    r = C.shape[0]
    extra = rng.integers(-2, 3, (rng.integers(1, 3), r)).astype(float)
    extra[0] = np.eye(r)[rng.integers(r)]  # one exact duplicate
    S = np.vstack([np.eye(r), extra])
    return S @ C, S


@pytest.mark.parametrize("kind", ["darouach", "neutral", "unknown-input", "lipschitz", "descriptor"])
def test_duplicated_and_combined_sensors_get_the_answer_of_the_independent_ones(tmp_path, kind):
    """Planted systems (an observer by construction) and ones violating a condition, their C
    replaced by duplicated and combined sensors: the answer is the same, and an observer reads
    the user's y and satisfies Theorem 1 with the user's C (recomputed here from the JSON)."""
    from replication import campaign

    from test_cli_fuzz import system_json, theorem1_max_residual

    rng = np.random.default_rng([17, len(kind)])
    seen = {0: 0, 1: 0}
    for i in range(12):
        family = ("planted", "hidden-mode")[i % 2]
        try:
            case = campaign.draw_case(campaign.RngSource(rng), kind, family)
        except campaign.Reject:
            continue
        base = system_json(case.system)
        key = "Cbar" if "Cbar" in base else "C"
        Cu, S = _duplicated(np.array(base[key], dtype=float), rng)
        user = {**base, key: Cu.tolist()}
        if key == "Cbar":
            user["W"] = (S @ np.array(base["W"], dtype=float)).tolist()
        rc0, _, _ = cli(tmp_path, "design", kind, system=base)
        rc, out, err = cli(tmp_path, "design", kind, system=user)
        assert rc == rc0 or 4 in (rc, rc0), (kind, family, rc0, rc, err)
        if rc == 0:
            res = json.loads(out)
            obs = res["observer"]
            assert np.array(obs["J"]).shape[1] == Cu.shape[0]
            worst, scale = theorem1_max_residual(kind, _plant_form(user), obs)
            assert worst <= 1e-6 * scale, (worst, scale)
            assert any("redundant outputs" in n for n in res["notes"])
        seen[min(rc, 1)] = seen.get(min(rc, 1), 0) + 1
    assert seen[0] >= 2


def _plant_form(sysj: dict) -> dict:
    """(6.1) → (6.2) for the residual check: E = [I 0], A = [Abar D], C = [Cbar W]."""
    if "Abar" not in sysj:
        return sysj
    n, q = len(sysj["Abar"]), len(sysj["D"][0])
    return {"E": np.hstack([np.eye(n), np.zeros((n, q))]).tolist(), "A": np.hstack([sysj["Abar"], sysj["D"]]).tolist(),
            "B": sysj["B"], "C": np.hstack([sysj["Cbar"], sysj["W"]]).tolist(), "L": sysj["L"]}


# ---------------------------------------------------------------- python-control, both ways
def test_the_readme_python_control_example_runs_and_converges():
    control = pytest.importorskip("control")
    del control
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = text.split("<!-- python-control example -->", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    first, last = (float(x) for x in re.findall(r": ([0-9.e+-]+)", out.getvalue()))
    assert first > 0.5 and last < 1e-3 * first, out.getvalue()


def test_to_statespace_names_its_signals_and_from_statespace_reads_a_plant():
    control = pytest.importorskip("control")
    import scipy.signal

    from replication.interop import from_statespace
    from replication.observers import lipschitz, unknown_input

    plant = control.ss(UI["A"], np.hstack([UI["B"], UI["D"]]), UI["C"], 0, inputs=["u", "v1", "v2"])
    s = from_statespace(plant, UI["L"], "unknown-input", unknown_inputs=["v1", "v2"])
    assert np.array_equal(s.D, np.array(UI["D"], dtype=float)) and np.array_equal(s.B, np.array(UI["B"], dtype=float))
    d = unknown_input.design(s)
    ss = d.to_statespace()
    assert list(ss.input_labels) == ["y[0]", "y[1]", "y[2]", "u[0]", "sgn[0]"]
    assert list(ss.output_labels) == ["zhat[0]", "zhat[1]"]
    # the same plant from scipy.signal, and a Lipschitz plant with its gamma
    sc = scipy.signal.StateSpace(np.array(UI["A"], float), np.hstack([UI["B"], UI["D"]]).astype(float),
                                 np.array(UI["C"], float), np.zeros((3, 3)))
    s2 = from_statespace(sc, UI["L"], "unknown-input", unknown_inputs=[1, 2])
    assert np.array_equal(s2.A, s.A) and np.array_equal(s2.D, s.D)
    rob = from_statespace(control.ss(ROBOT["A"], ROBOT["B"], ROBOT["C"], 0), ROBOT["L"], "lipschitz", gamma=0.5)
    assert lipschitz.design(rob).verification.ok
    from replication import InvalidSystem

    with pytest.raises(InvalidSystem, match="feeds through"):
        from_statespace(control.ss(UI["A"], UI["B"], UI["C"], [[1], [0], [0]]), UI["L"], "unknown-input")
    with pytest.raises(InvalidSystem, match="neutral"):
        from_statespace(plant, UI["L"], "neutral")
    with pytest.raises(InvalidSystem, match="not inputs"):
        from_statespace(plant, UI["L"], "unknown-input", unknown_inputs=["w"])


# ------------------------------------------------------------------- start-up
def test_design_does_not_import_sympy_cvxpy_or_scipy_signal_unless_used(tmp_path):
    """A floating-point design that places no pole needs neither sympy nor cvxpy nor scipy.signal."""
    f = tmp_path / "s.json"
    f.write_text(json.dumps(README_NEUTRAL))
    code = ("import sys; from replication.__main__ import main; rc = main(['design', 'neutral', '--system', "
            f"{str(f)!r}]); print([m for m in ('sympy', 'cvxpy', 'scipy.signal') if m in sys.modules], file=sys.stderr);"
            " sys.exit(rc)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert p.returncode == 0 and p.stderr.strip().splitlines()[-1] == "[]", p.stderr


def test_the_cli_sets_single_threaded_blas_for_itself():
    """`python -m replication` and the `replication` script set OPENBLAS/OMP/MKL threads to 1
    unless the user set them; a library import (or numpy already imported) leaves them alone."""
    from replication import _cli_blas_threads

    env = {"OMP_NUM_THREADS": "4"}
    applied = _cli_blas_threads(["python3", "-X", "importtime", "-m", "replication"], "-m", env)
    if applied:  # (numpy is imported in this test process, so only a fresh process shows it)
        assert env == {"OMP_NUM_THREADS": "4", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    assert _cli_blas_threads(["python", "-c", "import replication"], "-c", {}) is False
    code = "import os, replication; print(os.environ.get('OPENBLAS_NUM_THREADS'))"
    clean = {k: v for k, v in __import__("os").environ.items() if not k.endswith("_NUM_THREADS")}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=clean, timeout=120)
    assert p.stdout.strip() == "None"
    code = ("import sys; sys.orig_argv = [sys.executable, '-m', 'replication']; import os, replication; "
            "print(os.environ.get('OPENBLAS_NUM_THREADS'))")  # what python -m replication sees at import
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=clean, timeout=120)
    assert p.stdout.strip() == "1", p.stderr
