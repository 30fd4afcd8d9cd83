"""Appendix C, the chattering example: every claim recomputed and decided, the simulations
checked against independent references (closed form, scipy's solve_ivp with events), step-size
independence, discretization chatter, and deterministic figures."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from replication import claims
from replication.claims import DIFFERS, ERRATUM, REPRODUCED
from replication.examples import appc

EXPECTED = {
    "appc.plant_unstable": ERRATUM, "appc.d_bound": REPRODUCED, "appc.xd_plus": REPRODUCED,
    "appc.vd_plus": REPRODUCED, "appc.epsilon": REPRODUCED, "appc.C3": ERRATUM, "appc.C8": REPRODUCED,
    "appc.g_plus": REPRODUCED, "appc.g_bound": REPRODUCED, "appc.alpha": REPRODUCED, "appc.C11": REPRODUCED,
    "appc.C12": ERRATUM, "appc.tsm_sign": ERRATUM, "appc.tsm_conservative": REPRODUCED,
    "appc.reaching_time": ERRATUM, "appc.exact_tracking": REPRODUCED, "appc.C14": REPRODUCED,
    "appc.C15": REPRODUCED, "appc.weq_average": REPRODUCED, "appc.weq_in_band": REPRODUCED,
    "appc.slow_convergence": DIFFERS, "appc.figC2_switching": REPRODUCED,
    "appc.discretization_chatter": REPRODUCED, "appc.figC4_onset": DIFFERS,
    "appc.figC4_oscillation": REPRODUCED, "appc.no_sliding_actuator": REPRODUCED,
    "appc.figC4_finite_freq": REPRODUCED, "appc.figC4_w_lags": REPRODUCED,
    "appc.bandwidth_frequency": REPRODUCED, "appc.bandwidth_oscillations_remain": REPRODUCED,
}


@pytest.fixture(scope="module")
def appc_run(appc_chapter):
    # the session's run (tests/conftest.py), shared with test_counterexamples
    return appc_chapter.result, {v.id: v for v in appc_chapter.verdicts}


def test_every_claim_is_recomputed_and_decided_as_expected(appc_run):
    res, ver = appc_run
    assert res.chapter == "appc" and set(ver) == set(EXPECTED)
    assert all(c.id.startswith("appc.") for c in claims.load("appc"))
    got = {k: v.verdict for k, v in ver.items()}
    assert got == EXPECTED


def test_non_reproduced_verdicts_carry_notes_and_errata_their_kind(appc_run):
    _, ver = appc_run
    for v in ver.values():
        if v.verdict != REPRODUCED:
            assert v.note and v.note.strip(), v.id
        if v.verdict == ERRATUM:
            assert v.erratum_kind in claims.ERRATUM_KINDS, v.id


def test_printed_numbers_and_bounds(appc_run):
    res, _ = appc_run
    rc = res.recomputed
    assert rc["appc.g_plus"].value == 2.0 and rc["appc.alpha"].value == pytest.approx(np.sqrt(2) / 100, abs=1e-15)
    # brute force: sup |d| = 0.5 on a fine grid of one period (2π/10), and min d = −1/2 exactly where sin 10t = −1
    t = np.linspace(0, 2 * np.pi / 10, 200001)
    assert np.max(np.abs(appc.disturbance(t))) == pytest.approx(0.5, abs=1e-9)
    assert appc.disturbance(3 * np.pi / 20) == pytest.approx(-0.5, abs=1e-15)


def test_reaching_time_three_ways():
    """Integrator, closed form and scipy's solve_ivp with an event agree; the printed 0.45 s does not."""
    ts_sim = appc.ideal_loop(1e-3, t_end=1.0).reaching_times[0]
    ts_cf = appc.reaching_time_closed_form()
    ev = lambda t, x: np.sin(t) - x[0]
    ev.terminal = True
    ref = solve_ivp(lambda t, x: [appc.A_PLANT * x[0] + appc.disturbance(t) - appc.B_PLANT * appc.M_GAIN],
                    (0, 2), [appc.X0], events=ev, rtol=1e-12, atol=1e-14)
    ts_ivp = ref.t_events[0][0]
    print(f"t_s: integrator {ts_sim!r}, closed form {ts_cf!r}, solve_ivp {ts_ivp!r}")
    assert abs(ts_sim - ts_cf) < 1e-10 and abs(ts_ivp - ts_cf) < 1e-8
    assert abs(ts_cf - 0.45) > 0.005  # outside the printed digits' tolerance


def test_recomputed_values_follow_the_data(monkeypatch):
    """x(0) = 1.1 instead of 1: the reaching time moves (values come from running the code)."""
    base = appc.reaching_time_closed_form()
    monkeypatch.setattr(appc, "X0", 1.1)
    moved = appc.ideal_loop(1e-3, t_end=1.0, x0=appc.X0).reaching_times[0]
    assert moved == pytest.approx(appc.reaching_time_closed_form(x0=1.1), abs=1e-10) and moved > base + 0.02


def test_ideal_loop_slides_without_chattering_and_euler_chatters():
    sim = appc.ideal_loop(1e-3, t_end=3.0)
    ts = sim.reaching_times[0]
    assert np.max(np.abs(sim.s[sim.t > ts])) <= 1e-14
    bands = {h: appc.euler_stats(appc.euler_loop(h, t_end=3.0), window=(1.0, 3.0))["band"] for h in (1e-3, 1e-4)}
    print("Euler chattering band by step:", bands)
    assert bands[1e-4] > 1e-6 and 8 < bands[1e-3] / bands[1e-4] < 12  # O(h)


def _relay_reference(omega, t_end):
    """Fig. C.4 loop by solve_ivp between switchings: u held, terminal event s = 0, then u flips."""
    M, a, b = appc.M_GAIN, appc.A_PLANT, appc.B_PLANT
    t0, y, u, switches = 0.0, np.array([appc.X0, 0.0, 0.0]), -M, []
    while t0 < t_end:
        f = lambda t, z, u=u: [a * z[0] + b * z[1] + appc.disturbance(t), z[2], omega ** 2 * (u - z[1]) - 2 * omega * z[2]]
        ev = lambda t, z: np.sin(t) - z[0]
        ev.terminal, ev.direction = True, -np.sign(u)
        sol = solve_ivp(f, (t0, t_end), y, events=ev, rtol=1e-12, atol=1e-14, method="DOP853")
        if not sol.t_events[0].size:
            break
        t0, y, u = sol.t_events[0][0], sol.y_events[0][0], -u
        switches.append(t0)
    return np.array(switches)


def test_actuator_loop_against_independent_reference_and_step_size():
    sim = appc.actuator_loop(appc.OMEGA, 1e-3, t_end=2.0)
    sim2 = appc.actuator_loop(appc.OMEGA, 5e-4, t_end=2.0)
    sw = sim.t[np.nonzero(np.diff(sim.sigma[:, 0]))[0]]
    sw2 = sim2.t[np.nonzero(np.diff(sim2.sigma[:, 0]))[0]]
    ref = _relay_reference(appc.OMEGA, 2.0)
    print(f"{len(sw)} switchings on [0, 2] s; max deviation from solve_ivp {np.max(np.abs(sw - ref)):.2e} s")
    assert len(sw) == len(sw2) == len(ref) > 20
    assert np.max(np.abs(sw - sw2)) < appc.STEP_AGREEMENT
    assert np.max(np.abs(sw - ref)) < 1e-7
    st = appc.switching_stats(sim, window=(1.0, 2.0))
    assert st["interior"] == 0 and st["amplitude"] > appc.CHATTER_FLOOR


def test_findings_and_assumptions(appc_run):
    res, ver = appc_run
    ids = {a.id for a in res.assumptions}
    assert {"appc.horizon", "appc.step", "appc.actuator_ic", "appc.window", "appc.omegas", "appc.euler"} <= ids
    for f in res.figures:
        assert set(f.assumptions) <= ids and set(f.claims) <= set(ver)
    assert ver["appc.figC4_onset"].depends_on == ("appc.actuator_ic",)
    assert any("Step size does not matter" in f for f in res.findings)


def test_figures_are_written_deterministically(appc_run, tmp_path):
    """Both figures are written as PDF and SVG without absolute paths; Fig. C.2 (the larger: the
    sampled control) is written twice and compared byte for byte."""
    from replication.figures import figC_2, figC_4, style

    res, _ = appc_run
    for mod, name in ((figC_2, "figC_2"), (figC_4, "figC_4")):
        mod.make(res, tmp_path / "a", name)
        for path in (style.pdf_path, style.svg_path):
            assert len(path(tmp_path / "a", name).read_bytes()) > 10000
        assert str(tmp_path) not in style.svg_path(tmp_path / "a", name).read_text()
    figC_2.make(res, tmp_path / "b", "figC_2")
    for path in (style.pdf_path, style.svg_path):
        assert path(tmp_path / "a", "figC_2").read_bytes() == path(tmp_path / "b", "figC_2").read_bytes()
