"""Discrete-time designs through the one design core (issue 21, phase 2).

* planted discrete systems of every supported kind (darouach, unknown-input, lipschitz,
  descriptor) designed or refused against the direct oracle (Kronecker-vectorised Theorem 1
  equations, :mod:`replication.direct`) with the unit-disk region; Theorem 1 recomputed here;
* a published continuous system (the PMSM of §4.4, the seventh-order system of §6.4) sampled
  with a ZOH and designed with ``"sample"`` / ``"dt"`` through the CLI: the observer satisfies
  the chapter's equations with the sampled matrices (recomputed here by Van Loan's exponential,
  not scipy's cont2discrete), N22 is Schur, the output says discrete time;
* every bad time-domain input: one line, exit 2, nothing written;
* python-control: a discrete ``StateSpace`` gives a discrete system, its observer a discrete one.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.linalg
from hypothesis import assume, given, reject, settings
from hypothesis import strategies as st

from replication import direct
from replication.domain import Domain, sample_system
from replication.errors import InvalidSystem, NotCertified, ObserverDoesNotExist
from replication.families import darouach, descriptor, lipschitz, unknown_input
from replication.observers import SPECS, core

from strategies import int_matrices
from test_cli import run, write

H = 0.1  # the sample time of the planted systems (only the region matters for them)


# ------------------------------------------------------------------ planted systems
def _n22(draw):
    """A scalar planted N22 = k/4: inside, on or outside the unit circle."""
    return [[draw(st.integers(-6, 6)) / 4]]


@st.composite
def planted_discrete(draw, kind: str):
    """A planted system of ``kind`` with p − r̃ = 1 (the oracle decides Schur existence
    directly), integer blocks, read in discrete time with dt = H."""
    C = np.hstack([np.zeros((2, 1)), np.eye(2)])  # x1 (the planted P2 = [1 0 0]) is not measured
    hidden = draw(st.booleans())  # x1 enters nothing measured: N22 cannot be moved (refusals for |N22| >= 1)
    A_rest = draw(int_matrices(2, 3, -2, 2)) / 4
    if hidden:
        A_rest[:, 0] = 0.0
    common = dict(C=C, N22=_n22(draw), J2=draw(int_matrices(1, 2, -2, 2)) / 4, A_rest=A_rest,
                  B=draw(int_matrices(3, 1, -2, 2)))
    try:
        if kind == "darouach":  # r~ = 0, p = 1: N = N22
            pl = darouach.from_blocks(Eg=draw(int_matrices(1, 2, -2, 2)), **common)
        elif kind == "unknown-input":
            pl = unknown_input.from_blocks(Eg=draw(int_matrices(2, 2, -2, 2)),
                                          D_rest=draw(int_matrices(2, 1, -2, 2)), **common)
        elif kind == "lipschitz":
            pl = lipschitz.from_blocks(Eg=draw(int_matrices(2, 2, -2, 2)), gamma=1e-3, **common)
        else:  # descriptor: n = 2 equations, N = 3 variables (q = 1), r = 2, p = 2
            E = np.hstack([np.eye(2), np.zeros((2, 1))])
            Cd, Ad_rest = draw(int_matrices(2, 3, -2, 2)), draw(int_matrices(1, 3, -2, 2)) / 4
            if hidden:  # omega_1 is neither measured nor felt by the other equation
                Cd[:, 0], Ad_rest[:, 0] = 0.0, 0.0
            pl = descriptor.from_blocks(E, Cd, draw(int_matrices(2, 2, -2, 2)), draw(int_matrices(1, 1, -2, 2)) / 4,
                                        _n22(draw), draw(int_matrices(1, 2, -2, 2)) / 4, Ad_rest,
                                        draw(int_matrices(2, 1, -2, 2)))
    except (ValueError, InvalidSystem):
        reject()
    return pl


def _oracle(kind, s, rt):
    if kind == "descriptor":
        return direct.descriptor_direct(s, rt)
    if kind == "unknown-input":
        return direct.unknown_input_direct(s, rt)
    return direct.linear_direct(s, rt)


def theorem1_residual(kind, s, d) -> float:
    """Theorem 1's equations of the chapter recomputed from the design's matrices and the
    discrete system's (the same equations as in continuous time: the shift for the derivative)."""
    M = d.matrices
    if kind == "descriptor":  # (6.16)–(6.18)
        P = M["P"]
        Rs = (M["N"] @ P @ s.E + M["J"] @ s.C - P @ s.A, M["H"] - P @ s.B, P @ s.E + M["M"] @ s.C - s.L)
    else:  # (2.14), (4.13)/(4.17)–(4.19), Theorem 1 Condition 3 of Ch. 5: P = L − E C
        P = s.L - M["E"] @ s.C
        Rs = [P @ s.A - M["N"] @ P - M["J"] @ s.C, M["H"] - P @ s.B]
        if kind == "unknown-input":
            Rs.append(P @ s.D)
    scale = max(1.0, max(float(np.max(np.abs(m))) for m in M.values() if np.size(m)))
    return max(float(np.max(np.abs(R))) for R in Rs) / scale


@pytest.mark.parametrize("kind", ["darouach", "unknown-input", "lipschitz", "descriptor"])
@settings(max_examples=25)
@given(data=st.data())
def test_planted_discrete_systems_are_designed_or_refused_as_the_oracle_says(kind, data):
    pl = data.draw(planted_discrete(kind))
    s = pl.system.in_discrete_time(H)
    sol = _oracle(kind, s, pl.r_tilde)
    rt = pl.r_tilde
    moves = any(np.max(np.abs(B)) > 1e-9 * sol.scale for B in sol.N22_directions)
    assume(moves or not sol.solvable or abs(abs(float(sol.N0[rt:, rt:][0, 0])) - 1) > 1e-6)  # off the circle
    exists = sol.schur_n22_exists(rt)
    try:
        d = core.design(SPECS[kind], s)
    except ObserverDoesNotExist:
        assert exists is False
        return
    except NotCertified:  # the Stein LMI is sufficient only: never a proof of non-existence
        assert kind == "lipschitz" and exists is True
        return
    assert exists is True
    assert theorem1_residual(kind, s, d) <= 1e-8
    assert np.max(np.abs(d.n22_eigenvalues)) < 1 and d.verification.schur.stable
    # the continuous reading of the same matrices is decided by the closed RHP instead
    cont = sol.hurwitz_n22_exists(rt)
    if cont is False and kind != "lipschitz":
        with pytest.raises(ObserverDoesNotExist):
            core.design(SPECS[kind], pl.system)


def test_discrete_refusal_names_schur_and_the_unit_disk():
    """An unmeasured mode x1' = -1.5 x1 that the functional asks for: N22 = -1.5 is fixed (no Z2
    moves it), Hurwitz, so continuous time designs it, and outside the unit disk, so the same
    matrices read in discrete time are refused by the detectability on |z| >= 1."""
    C = np.hstack([np.zeros((2, 1)), np.eye(2)])
    s = unknown_input.from_blocks(C=C, Eg=np.array([[1.0, 0], [0, 0]]), N22=[[-1.5]], J2=np.zeros((1, 2)),
                                  A_rest=np.array([[0, 1, 0], [0, 0, 1.0]]) / 4, D_rest=np.ones((2, 1)),
                                  B=np.ones((3, 1))).system
    sol = direct.unknown_input_direct(s, 1)
    assert not any(np.max(np.abs(B)) > 1e-9 * sol.scale for B in sol.N22_directions)  # fixed
    d = core.design(SPECS["unknown-input"], s)
    assert d.n22_eigenvalues[0] == pytest.approx(-1.5)
    with pytest.raises(ObserverDoesNotExist, match=r"Schur \(an unobservable mode with \|z\| >= 1\)"):
        core.design(SPECS["unknown-input"], s.in_discrete_time(H))


def test_exact_discrete_detectability_agrees_with_floating_point():
    """--exact on a discrete system: the unobservable part's polynomial decided Schur exactly."""
    from replication.examples import ch4_design

    ds, _ = sample_system(ch4_design.system(), 0.5)
    conds = core.conditions(SPECS["unknown-input"], ds, exact=True, printed=False)
    det = [c for c in conds if c.label == "(4.43b)"][0]
    assert det.holds and "|z| >= 1" in det.description and "Schur" in det.description


# ------------------------------------------------------- published systems, sampled
def van_loan_zoh(A, B, h):
    """(Ad, Bd) = (e^{Ah}, ∫_0^h e^{As} ds B) from one exponential of [[A, B], [0, 0]] h."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A, B
    X = scipy.linalg.expm(M * h)
    return X[:n, :n], X[:n, n:]


def _pmsm_json(**extra):
    from replication.examples import ch4_design

    s = ch4_design.system()
    return s, {**{k: getattr(s, k).tolist() for k in "ABCDL"}, **extra}


@pytest.mark.parametrize("h", [0.1, 1.0, 3.0])
def test_sampled_pmsm_satisfies_chapter_4_with_the_sampled_matrices(tmp_path, h):
    """§4.4's PMSM (continuous, published in the thesis) sampled by the tool and designed: the
    observer (4.4)–(4.5) satisfies (4.17)–(4.19) with the ZOH matrices, N22 is Schur."""
    s, sysj = _pmsm_json(sample={"dt": h, "method": "zoh"})
    p = run("design", "unknown-input", "--system", write(tmp_path, sysj))
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    td = out["time_domain"]
    assert td["discrete"] is True and td["dt"] == h and "discrete time" in td["description"]
    assert td["sampling"]["method"] == "zoh" and any("zero-order hold" in x for x in td["sampling"]["report"])
    assert out["equations"][0].startswith("w[k+1] = N w[k]")
    Ad, BD = van_loan_zoh(s.A, np.hstack([s.B, s.D]), h)
    Bd, Dd = BD[:, :s.B.shape[1]], BD[:, s.B.shape[1]:]
    assert np.allclose(np.array(td["sampling"]["Ad"]), Ad, rtol=1e-12, atol=1e-14)
    obs = {k: np.array(v, dtype=float) for k, v in out["observer"].items()}
    P = s.L - obs["E"] @ s.C
    for R in (P @ Ad - obs["N"] @ P - obs["J"] @ s.C, obs["H"] - P @ Bd, P @ Dd):
        assert np.max(np.abs(R)) <= 1e-9 * max(1.0, np.max(np.abs(obs["J"])), np.max(np.abs(obs["H"])))
    rt = out["r_tilde"]
    n22 = (obs["Q"] @ obs["N"] @ obs["Q"].T)[rt:, rt:]
    assert np.max(np.abs(np.linalg.eigvals(n22))) < 1
    assert out["verification"]["schur"] is True and out["verification"]["spectral_radius_n22"] < 1
    assert "Hurwitz" not in json.dumps(out["legend"]) and "Schur" in out["legend"]["Z2"]["role"]
    # the default spectrum is the ZOH image of the continuous default
    assert np.allclose(sorted(np.abs(np.linalg.eigvals(n22))), sorted(np.exp(-np.arange(1, len(n22) + 1) * h)))


def test_sampled_and_dt_agree(tmp_path):
    """"sample" is exactly "dt" with the ZOH matrices written by hand."""
    s, sysj = _pmsm_json(sample={"dt": 0.5})
    a = json.loads(run("design", "unknown-input", "--system", write(tmp_path, sysj, "a.json")).stdout)
    ds, _ = sample_system(s, 0.5)
    b_in = {**{k: getattr(ds, k).tolist() for k in "ABCDL"}, "dt": 0.5}
    b = json.loads(run("design", "unknown-input", "--system", write(tmp_path, b_in, "b.json")).stdout)
    assert "sampling" not in b["time_domain"]
    assert np.allclose(np.array(a["observer"]["N"]), np.array(b["observer"]["N"]), rtol=1e-12, atol=1e-15)


def test_sampled_seventh_order_descriptor_has_no_observer_by_6_48(tmp_path):
    """§6.4's system (E 4 × 7) sampled: the tool brings it to (6.1) and refuses it by (6.48)'s deciding form."""
    from replication.examples import ch6_seventh_order

    s = ch6_seventh_order.system()
    sysj = {**{k: getattr(s, k).tolist() for k in ("E", "A", "B", "C", "L")}, "sample": {"dt": 0.1}}
    p = run("design", "descriptor", "--system", write(tmp_path, sysj))
    assert p.returncode == 1 and "(6.48)" in p.stderr, p.stderr
    out = json.loads(p.stdout)
    assert out["time_domain"]["discrete"] is True and out["exists"] is False


def test_text_summary_says_discrete_time(tmp_path):
    _, sysj = _pmsm_json(dt=0.5)
    p = run("design", "unknown-input", "--system", write(tmp_path, sysj), "--format", "text")
    assert p.returncode == 0
    assert "Time: discrete time, sample time dt = 0.5" in p.stdout and "w[k+1] = N w[k]" in p.stdout
    assert "exp(-dt)" in p.stdout and "Schur" in p.stdout
    c = run("conditions", "unknown-input", "--system", write(tmp_path, sysj))
    out = json.loads(c.stdout)
    assert c.returncode == 0 and out["time_domain"]["dt"] == 0.5 and "exp(-dt)" in out["default_poles"]
    assert any("|z| >= 1" in r["description"] for r in out["printed_forms"])


def test_continuous_output_has_no_time_domain_key(tmp_path):
    _, sysj = _pmsm_json()
    out = json.loads(run("design", "unknown-input", "--system", write(tmp_path, sysj)).stdout)
    assert "time_domain" not in out and "schur" not in out["verification"]
    assert "Hurwitz" in out["legend"]["Z2"]["role"]


def test_the_evaluation_refuses_a_discrete_system():
    from replication import evaluation
    from replication.examples import ch4_design

    with pytest.raises(InvalidSystem, match="continuous time"):
        evaluation.compare(sample_system(ch4_design.system(), 0.5)[0], None)


# ------------------------------------------------------------------ bad input
_PMSM = _pmsm_json()[1]
_BAD = [
    ("unknown-input", {"dt": -0.1}, "dt: the sample time must be a positive finite number"),
    ("unknown-input", {"dt": 0}, "dt: the sample time must be a positive finite number"),
    ("unknown-input", {"dt": True}, "dt: the sample time must be a positive finite number"),
    ("unknown-input", {"dt": "0.1"}, "dt: the sample time must be a positive finite number"),
    ("unknown-input", {"dt": None}, "dt: the sample time must be a positive finite number"),
    ("unknown-input", {"dt": [0.1]}, "dt: the sample time must be a positive finite number"),
    ("unknown-input", "1e400", "too large for double precision"),
    ("unknown-input", {"dt": 0.1, "initial_error_bound": 2.0}, "initial_error_bound: continuous time only"),
    ("unknown-input", {"sample": {"dt": 0.1}, "initial_error_bound": 2.0}, "initial_error_bound: continuous time only"),
    ("unknown-input", {"dt": 0.1, "sample": {"dt": 0.1}}, "not both"),
    ("unknown-input", {"sample": 0.1}, "sample: must be an object"),
    ("unknown-input", {"sample": {"method": "zoh"}}, 'sample: missing "dt"'),
    ("unknown-input", {"sample": {"dt": 0.1, "method": "tustin"}}, 'only "zoh"'),
    ("unknown-input", {"sample": {"dt": 0.1, "hold": 1}}, "sample: unknown key"),
    ("unknown-input", {"sample": {"dt": -1}}, "sample.dt: the sample time must be a positive finite number"),
    ("unknown-input", {"dt": 0.5, "poles": [1.0]}, "not strictly inside the unit disk"),
    ("unknown-input", {"dt": 0.5, "poles": [-1.0]}, "not strictly inside the unit disk"),
    ("neutral", {"dt": 0.1}, "dt: KIND neutral has no discrete-time form"),
    ("neutral", {"sample": {"dt": 0.1}}, "sample: KIND neutral has no discrete-time form"),
    ("lipschitz", {"sample": {"dt": 0.1}}, "sample: KIND lipschitz has no exact ZOH model"),
]


def _bad_system(kind, extra):
    from test_cli import UNSEEN

    if kind == "neutral":
        base = dict(UNSEEN)
    elif kind == "lipschitz":
        base = {k: _PMSM[k] for k in "ABCL"} | {"gamma": 0.1}
    else:
        base = dict(_PMSM)
    if isinstance(extra, str):  # a literal JSON number that no double holds
        return json.dumps(base)[:-1] + f', "dt": {extra}}}'
    return {**base, **extra}


#: every case for both commands, but the poles (which only design reads)
_BAD_CASES = [(c, *case) for c in ("design", "conditions") for case in _BAD
              if c == "design" or not (isinstance(case[1], dict) and "poles" in case[1])]


@pytest.mark.parametrize("command,kind,extra,needle", _BAD_CASES)
def test_bad_time_domain_input_is_one_line_and_exit_2(tmp_path, command, kind, extra, needle):
    p = run(command, kind, "--system", write(tmp_path, _bad_system(kind, extra)))
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert needle in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert p.stdout == ""  # nothing half-written


# ------------------------------------------------------------------ python-control
def test_discrete_statespace_gives_a_discrete_system_and_observer():
    control = pytest.importorskip("control")
    from replication import interop
    from replication.examples import ch4_design

    s = ch4_design.system()
    ds, _ = sample_system(s, 0.5)
    plant = control.ss(ds.A, np.hstack([ds.B, ds.D]), ds.C, np.zeros((2, 3)), dt=0.5)
    got = interop.from_statespace(plant, s.L, "unknown-input", unknown_inputs=[2])
    assert got.dt == 0.5 and np.array_equal(got.A, ds.A) and np.array_equal(got.D, ds.D)
    d = core.design(SPECS["unknown-input"], got)
    obs = d.to_statespace()
    assert obs.dt == 0.5 and np.max(np.abs(d.n22_eigenvalues)) < 1
    nl = d.to_nlsys()  # the whole observer as a discrete system: update() is xi[k+1]
    xi, y, u = np.array([0.1, -0.2]), np.array([0.3, 0.4]), np.array([1.0, -1.0])
    want = d.N @ xi + d.J @ y + d.H @ u + d.Gamma @ np.sign(d.sliding_variable(xi + d.E @ y, y))
    assert nl.dt == 0.5 and np.allclose(nl.dynamics(0, xi, np.concatenate([y, u])), want, rtol=1e-12)
    with pytest.raises(InvalidSystem, match="dt=True"):
        interop.from_statespace(control.ss(ds.A, ds.B, ds.C, 0, dt=True), s.L, "darouach")
    assert interop.from_statespace(control.ss(s.A, s.B, s.C, 0), s.L, "darouach").dt is None


def test_domain_mismatch_and_the_phase1_entry_point():
    from replication.examples import ch4_design
    from replication.observers import discrete

    ds, _ = sample_system(ch4_design.system(), 0.5)
    dd = discrete.design(SPECS["unknown-input"], ds, Domain(0.5))
    assert dd.n22.stable and dd.design.system.dt == 0.5
    with pytest.raises(InvalidSystem, match="differs"):
        discrete.design(SPECS["unknown-input"], ds, Domain(0.25))
    with pytest.raises(InvalidSystem, match="already discrete-time"):
        sample_system(ds, 0.5)


def test_the_readme_discrete_example_runs(tmp_path):
    """README's "Discrete time" example is the PMSM of §4.4 as the examples define it, and designs."""
    from pathlib import Path

    from replication.examples import ch4_design

    text = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    body = text.split("cat > pmsm.json <<'JSON'", 1)[1].split("\n", 1)[1].split("\nJSON\n", 1)[0]
    sysj = json.loads(body)
    s = ch4_design.system()
    assert all(np.array_equal(np.array(sysj[k], dtype=float), getattr(s, k)) for k in "ABCDL")
    p = run("design", "unknown-input", "--system", write(tmp_path, sysj), "--format", "text")
    assert p.returncode == 0 and "Time: discrete time, sample time dt = 0.5" in p.stdout
