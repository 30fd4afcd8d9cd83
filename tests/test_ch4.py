"""Chapter 4 as a whole: the claims of §4.4.5 come from the runs, the analytic findings agree with
the simulator, and the verdicts are the ones the evidence supports."""
from __future__ import annotations

import numpy as np
import pytest

from replication import ObserverDoesNotExist, claims
from replication.examples import ch4_drive
from replication.observers import unknown_input
from replication.simulate import pmsm
from replication.systems import UnknownInputSystem


@pytest.fixture(scope="module")
def result(ch4_chapter):
    return ch4_chapter.result  # the session's run (tests/conftest.py), shared with test_counterexamples


@pytest.fixture(scope="module")
def verdicts(ch4_chapter):
    return {v.id: v for v in ch4_chapter.verdicts}


def test_every_claim_recomputed_and_noted(verdicts):
    assert set(verdicts) == {c.id for c in claims.load("ch4")}
    for v in verdicts.values():
        if v.counted and v.verdict != claims.REPRODUCED:
            assert v.note and v.note.strip(), v.id


# ---------------------------------------------------------------- the sensorless finding
@pytest.mark.parametrize("iq", [0.0, 0.02, 0.3])
@pytest.mark.parametrize("mode", ["estimate", "true"])
def test_instability_coefficient_matches_the_simulator(iq, mode):
    """d(ė_1)/d(e_1) on the surface (e_y = 0, i_d = 0) from the drive's right-hand side equals
    N22 − E21 (L_q/L_d) i_q with ω̂ decoupling, and N22 with ω decoupling (the formula of
    :func:`ch4_drive.decoupling_instability`, which uses no simulator)."""
    des = ch4_drive.drive_design()
    ob = ch4_drive.drive_observer(des)
    model = pmsm.DriveModel(pmsm.DriveSetup(ob, decouple_with=mode))
    E = ob["E"]

    def e1_dot(e1):
        x = model.initial_state(0.0, e1, plant_state=(0.0, iq, 0.5))
        f = model.rhs(0.0, x)
        # ė_1 = ω' − (ẇ2 + E21 i_d' + E22 i_q')
        return f[2] - (f[7] + E[1, 0] * f[0] + E[1, 1] * f[1])

    h = 1e-6
    slope = (e1_dot(h) - e1_dot(-h)) / (2 * h)
    inst = ch4_drive.decoupling_instability(E, des.N_blocks[1, 1])
    want = inst["N22"] + (inst["coefficient"] * iq if mode == "estimate" else 0.0)
    assert slope == pytest.approx(want, rel=1e-6, abs=1e-9)


def test_threshold_numbers():
    des = ch4_drive.drive_design()
    inst = ch4_drive.decoupling_instability(des.matrices["E"], des.N_blocks[1, 1])
    assert inst["iq_star"] == pytest.approx(0.15 / inst["coefficient"])
    assert inst["omega_star"] == pytest.approx(pmsm.NOMINAL.k_T * inst["iq_star"] / pmsm.NOMINAL.Bm)
    assert 0 < inst["omega_star"] < 0.1 < 1.0  # far below the 1 pu step of §4.4.5
    assert inst["growth_at_set_speed"] > 0


def test_machine_load_direction_admits_no_observer():
    m = pmsm.linear_model(pmsm.NOMINAL, 0.0, 0.0)
    s = UnknownInputSystem.from_matrices(m["A"], m["B"], m["C"], m["D"], m["L"])
    c = ch4_drive.physical_load_conditions()["(4.45)"]
    assert not c.holds and c.exact_holds is False and c.margin > 1e3
    with pytest.raises(ObserverDoesNotExist, match=r"\(4\.4[15]\)"):
        unknown_input.design(s, poles=[-0.15], sliding_gain=1e-4)


# ---------------------------------------------------------------- verdicts follow the evidence
def _under(v, reading):
    return next(o for o in v.readings if o.reading == reading)


def test_fig42_and_the_reaching_bound_hold_under_every_reading(verdicts):
    for cid in ("ch4.fig42_sliding", "ch4.fig42_finite_time", "ch4.fig42_convergence", "ch4.thm1_reaching_bound"):
        v = verdicts[cid]
        assert v.verdict == claims.REPRODUCED and len(v.readings) == 3, (cid, v.recomputed)
    # the reaching bound is timed at the onset of sustained sliding, and Fig. 4.2's run is outside its hypothesis
    assert "sustained sliding from" in verdicts["ch4.thm1_reaching_bound"].recomputed


def test_the_sensorless_reading_alone_fails_the_drive_claims(verdicts):
    """ERRATUM under (4.55) with ω̂ only: every such claim is DIFFERS (reading-dependent)."""
    for cid in ("ch4.current_rise_time", "ch4.speed_rise_time", "ch4.fig45_recovery", "ch4.fig47_robust",
                "ch4.low_speed", "ch4.fig46_load_no_effect"):
        v = verdicts[cid]
        assert (v.verdict, v.differs_kind) == (claims.DIFFERS, "reading-dependent"), cid
        sens = _under(v, ch4_drive.SENSORLESS)
        assert sens.verdict == claims.ERRATUM and "sensorless loop" in sens.note and "stopped at" in sens.recomputed
        assert len(sens.checked_by) == 2  # the closed form and the event-located simulation
    assert _under(verdicts["ch4.current_rise_time"], ch4_drive.MEASURED).verdict == claims.REPRODUCED
    assert _under(verdicts["ch4.speed_rise_time"], ch4_drive.MEASURED).verdict == claims.DIFFERS  # controllers
    load = verdicts["ch4.fig46_load_no_effect"]
    assert _under(load, ch4_drive.MEASURED).verdict == claims.ERRATUM  # the machine's load is not decoupled
    assert _under(load, ch4_drive.DESIGN_MODEL).verdict == claims.REPRODUCED  # the design's own D is


def test_kinds_that_fit(verdicts):
    """A departure from the text's own recommendation is an inconsistency, a notation slip a typo,
    and the sampled sliding term does make the saw-tooth."""
    assert verdicts["ch4.tuning_decades"].label == "ERRATUM (inconsistency)"
    assert verdicts["ch4.tuning_gamma_rule"].label == "ERRATUM (inconsistency)"
    assert verdicts["ch4.tuning_order"].label == "ERRATUM (typo)" and verdicts["ch4.tuning_order"].correction
    assert verdicts["ch4.fig45_set_speed"].erratum_kind == "typo"
    assert verdicts["ch4.fig46_sawtooth"].verdict == claims.REPRODUCED
    assert not [v.id for v in verdicts.values() if v.erratum_kind == "false statement"]


def test_n22_wording_is_judged_under_both_readings(verdicts):
    for cid in ("ch4.n22_iff_detectable", "ch4.thm3_iff"):
        v = verdicts[cid]
        assert v.differs_kind == "reading-dependent", cid
        assert _under(v, "n22.some_z2").verdict == claims.REPRODUCED
        assert _under(v, "n22.for_any_z2").verdict == claims.ERRATUM


def test_the_design_model_reading_shares_the_runs_without_load(result):
    """Without load, with (4.55) fed by ω, i_d stays 0 (to rounding: the decoupling cancels the ω i_q
    term in floating point), so the reluctance torque vanishes and the machine is the design model:
    the no-load runs of the two readings agree to rounding."""
    ob = ch4_drive.drive_observer(ch4_drive.drive_design())
    machine = pmsm.speed_step_fig4_3(ob, step=1.0, t_end_s=0.05, decouple_with="true")
    model = pmsm.simulate_drive(pmsm.DriveSetup(ob, speed_ref=((0.0, 1.0),), decouple_with="true",
                                                load_leak=ch4_drive.DESIGN_LEAK, reluctance=False), 0.05)
    assert np.max(np.abs(machine["i_d"])) <= 1e-15
    # the sample times are the same output grid plus each run's own located events
    common, i, j = np.intersect1d(machine.t_s, model.t_s, return_indices=True)
    assert len(common) >= 0.95 * len(machine.t_s)
    for k in ("omega", "e_1", "e_y", "i_q"):
        np.testing.assert_allclose(machine[k][i], model[k][j], rtol=0, atol=1e-12, err_msg=k)


def test_tuning_claims_follow_the_numbers(monkeypatch):
    monkeypatch.setattr(ch4_drive, "ALPHA_S", 0.015)  # |p|/α_s = 10: now a decade apart
    assert ch4_drive.tuning_claims()["ch4.tuning_decades"].value is True
    monkeypatch.setattr(ch4_drive, "ALPHA_S", 0.02)
    monkeypatch.setattr(ch4_drive, "GAMMA1", 0.0015)
    assert ch4_drive.tuning_claims()["ch4.tuning_gamma_rule"].value is True


def test_sampled_sawtooth_scales_with_the_step():
    des = ch4_drive.drive_design()
    a = ch4_drive.sampled_relay_sawtooth(des, h_s=1e-4)
    b = ch4_drive.sampled_relay_sawtooth(des, h_s=5e-5)
    assert a["band"] == pytest.approx(2 * b["band"], rel=0.05)
    assert a["band"] <= a["gamma_h"]


def test_until_is_a_prefix(result):
    run = result.data["variant"]["fig45"]
    cut = ch4_drive.until(run, 1.5)
    assert cut.t_s[-1] <= 1.5 and len(cut.t_s) < len(run.t_s)
    np.testing.assert_array_equal(cut["omega"], run["omega"][: len(cut.t_s)])


def test_figures_draw_headless(result, tmp_path):
    from replication import figures

    for f in result.figures:
        figures.make(f.name, result, tmp_path)
        assert (tmp_path / "figures" / "pdf" / f"{f.name}.pdf").stat().st_size > 1000
        assert (tmp_path / "figures" / "svg" / f"{f.name}.svg").stat().st_size > 1000


def check_ch4_claim_rows(rows) -> None:
    """The ch4 rows of ``claims``: one per claim in file order, the readings inside each row, then (when
    the symbolic steps were run, as by the CLI) the chapter's derivation steps, ``ch4.proof.*``."""
    own = [c.id for c in claims.load("ch4")]
    ids = [r["id"] for r in rows]
    assert ids[:len(own)] == own
    assert all(i.startswith("ch4.proof.") for i in ids[len(own):]) and len(set(ids)) == len(ids)
    by = {r["id"]: r for r in rows}
    rise = by["ch4.current_rise_time"]
    assert rise["verdict"] == "DIFFERS" and rise["differs_kind"] == "reading-dependent"
    assert [o["reading"] for o in rise["readings"]] == ["ch4.reading.sensorless", "ch4.reading.measured_speed",
                                                        "ch4.reading.design_model"]
    assert [o["verdict"] for o in rise["readings"]][:2] == ["ERRATUM", "REPRODUCED"]
    assert len(rise["readings"][0]["checked_by"]) == 2
    assert all(r["readings"] == [] for r in rows if r["id"].startswith("ch4.table4"))
    assert all(isinstance(r["checked_by"], list) for r in rows)


def test_claims_rows_carry_readings_and_checked_by(result, verdicts):
    """What ``python -m replication claims --chapter ch4 --format json`` prints (``claims_rows``),
    on this module's run (end to end as a process: test_cli's slow tier)."""
    from replication.pipeline import ChapterRun, claims_rows

    chapter = ChapterRun(result, [verdicts[c.id] for c in claims.load("ch4")])
    check_ch4_claim_rows(claims_rows([chapter], [], ["ch4"]))


# ---------------------------------------------------------------- the project's findings
@pytest.mark.parametrize("pole, n_d, n_q", [(-0.15, 1e-4, 1e-4), (-1.5, 1e-4, 3e-4), (-0.15, 1e-2, 1e-2)])
def test_threshold_formula_is_the_design_algorithms(pole, n_d, n_q):
    """E21, E22 in closed form (fixed by (4.17), (4.19) whatever Z1, Z2) equal the design's, and the
    threshold equals decoupling_instability's on that design."""
    des = ch4_drive.drive_design(n_d=n_d, n_q=n_q, pole=pole)
    th = ch4_drive.sensorless_threshold(pole, n_d, n_q)
    E = des.matrices["E"]
    assert th["E21"] == pytest.approx(E[1, 0], rel=1e-9) and th["E22"] == pytest.approx(E[1, 1], rel=1e-9)
    inst = ch4_drive.decoupling_instability(E, des.N_blocks[1, 1])
    assert th["iq_star"] == pytest.approx(inst["iq_star"], rel=1e-9)
    # ≈ |p| n_d J_m L_d/L_q, off by the factor 1/(1 + E22 n_q J_m)
    assert th["iq_star"] == pytest.approx(th["iq_star_approx"] / (1 + th["E22"] * n_q * pmsm.NOMINAL.Jm), rel=1e-9)


def test_viability_scope(result):
    v = result.data["viability"]
    assert v["threshold"]["omega_star"] < 0.06
    held = {h["speed"]: h for h in v["holds"]}
    assert held[0.05]["sliding"] and not np.isfinite(held[0.05]["diverged_at_s"])
    assert not held[0.1]["sliding"] and not np.isfinite(held[0.1]["diverged_at_s"])  # a bounded limit cycle
    assert np.isfinite(held[0.12]["diverged_at_s"])
    m = v["alt_metrics"]  # the other design passes the 1 pu step with ω̂ in (4.55)
    assert not np.isfinite(m["diverged_at_s"]) and abs(m["omega_end"] - 1.0) < 0.05 and m["sliding_fraction"] > 0.99
    f = next(x for x in result.findings if getattr(x, "id", "") == "ch4.finding.sensorless_viability")
    assert f.headline and "p, n_d, n_q only" in f.text


def test_printed_intermediate_quantities_come_from_another_model():
    """Item 7: the fitted model reproduces every printed group of §4.4.4 within half a unit, and is not
    the printed (4.57a)."""
    from replication.examples import ch4_design

    fit = ch4_design.printed_model_fit()
    assert fit["reproduces"] and fit["entries"] == 40 and fit["rank"] == len(ch4_design.FIT_PARAMS)
    assert fit["ABD"]["A"] > 1.0  # the printed A is far from it (A[1, 2] = -psi/L_q)
    # its design reproduces the printed F22 to its printed digits, which the printed system's design does not
    from replication.systems import UnknownInputSystem

    d = ch4_design.design(UnknownInputSystem.from_matrices(**fit["model"]))
    assert abs(d.blocks["F22"][0, 0] - ch4_design.printed("F22")[0, 0]) <= 0.5e-4
    assert abs(ch4_design.design(ch4_design.system()).blocks["F22"][0, 0] - ch4_design.printed("F22")[0, 0]) > 1
