"""The python-control bridge, and python-control as an independent oracle for the
Luenberger baseline: pole placement (achieved poles, not gains), observability rank, and
the simulated observed plant against ``control.forced_response``."""
import builtins
import collections

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

control = pytest.importorskip("control")

from replication import InvalidSystem, interop  # noqa: E402
from replication.examples.ch2_baselines import random_plant  # noqa: E402
from replication.observers import luenberger  # noqa: E402

from strategies import same_spectrum, stable_poles  # noqa: E402

DRAWN = collections.Counter()


def teardown_module(module):
    print(f"\n[test_interop] drawn systems (n, p, observable): {dict(sorted(DRAWN.items()))}")


def test_round_trip_keeps_the_matrices():
    A = np.array([[0.0, 1.0], [-2.0, -3.0]])
    B, C, D = np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]), np.array([[0.5]])
    sys_ = interop.to_statespace(A, B, C, D)
    assert isinstance(sys_, control.StateSpace) and sys_.dt == 0
    for got, want in zip(interop.state_space_matrices(sys_), (A, B, C, D)):
        assert got.dtype == float and np.array_equal(got, want)
    # D defaults to zero; the returned arrays are copies
    A2, _, _, D2 = interop.state_space_matrices(interop.to_statespace(A, B, C))
    A2[0, 0] = 99.0
    assert np.array_equal(D2, np.zeros((1, 1))) and sys_.A[0, 0] == 0.0


def test_bad_input_is_refused_clearly():
    with pytest.raises(TypeError, match="StateSpace"):
        interop.state_space_matrices(control.tf([1], [1, 1]))
    with pytest.raises(InvalidSystem, match="continuous-time"):
        interop.state_space_matrices(control.ss([[0.5]], [[1]], [[1]], [[0]], dt=0.1))
    for dt in (-0.1, 0.0, True, float("inf")):  # discrete time needs a sample time h > 0 (issue 21)
        with pytest.raises(InvalidSystem, match="dt"):
            interop.to_statespace([[0.0]], [[1.0]], [[1.0]], dt=dt)
    assert interop.to_statespace([[0.0]], [[1.0]], [[1.0]], dt=0.1).dt == 0.1
    with pytest.raises(InvalidSystem, match="NaN"):
        interop.to_statespace([[np.nan]], [[1.0]], [[1.0]])
    with pytest.raises(InvalidSystem, match="D must be"):
        interop.to_statespace([[0.0]], [[1.0]], [[1.0]], [[1.0, 2.0]])


def test_missing_control_names_the_extra(monkeypatch):
    real_import = builtins.__import__

    def no_control(name, *args, **kw):
        if name == "control" or name.startswith("control."):
            raise ImportError("No module named 'control'")
        return real_import(name, *args, **kw)

    monkeypatch.setattr(builtins, "__import__", no_control)
    with pytest.raises(ImportError, match=r"'control' extra"):
        interop.to_statespace([[0.0]], [[1.0]], [[1.0]])
    with pytest.raises(ImportError, match=r"'control' extra"):
        interop.state_space_matrices(object())


@st.composite
def plants(draw):
    n = draw(st.integers(2, 4))
    p = draw(st.integers(1, n - 1))
    seed = draw(st.integers(0, 2**32 - 1))
    A, B, C = random_plant(np.random.default_rng(seed), n, p, zero_p=0.3)
    return A, B, C


@settings(max_examples=25)
@given(plants(), st.data())
def test_pole_placement_agrees_with_control_place(plant, data):
    """Same requested spectrum, placed by us and by control.place on the dual pair: both
    achieve it (the gains may differ for p > 1, so they are not compared)."""
    A, B, C = plant
    n, p = A.shape[0], C.shape[0]
    observable = np.linalg.matrix_rank(control.obsv(A, C)) == n
    DRAWN[(n, p, bool(observable))] += 1
    if not observable:
        return
    poles = data.draw(stable_poles(n))
    if p > 1 and len({round(z.real, 9) for z in poles}) < n:
        return  # place() (YT) needs distinct poles when p > 1; never the case here, kept for safety
    ours = luenberger.design(A, C, B=B, poles=poles)
    K_ctrl = control.place(A.T, C.T, poles).T
    assert same_spectrum(np.linalg.eigvals(A - ours.K @ C), poles, 1e-6)
    assert same_spectrum(np.linalg.eigvals(A - K_ctrl @ C), poles, 1e-6)
    assert same_spectrum(ours.achieved_poles, np.linalg.eigvals(A - K_ctrl @ C), 1e-6)


@settings(max_examples=40)
@given(st.integers(0, 2**32 - 1), st.integers(2, 5), st.data())
def test_observability_rank_agrees_with_control_obsv(seed, n, data):
    p = data.draw(st.integers(1, n))
    A, _, C = random_plant(np.random.default_rng(seed), n, p, zero_p=0.6)
    ours = luenberger.observability(A, C)
    theirs = np.linalg.matrix_rank(control.obsv(A, C))
    DRAWN[(n, p, bool(theirs == n))] += 1
    assert ours.rank == theirs
    cond = luenberger.conditions(A, C)[0]
    assert cond.label == "(2.7)" and cond.holds == (theirs == n)


def _observed_plant_in_control(obs):
    """Plant and observer as two python-control systems, interconnected by signal names
    (independent of our stacked matrices)."""
    plant = interop.to_statespace(obs.A, obs.B, obs.C, inputs=["u"], outputs=["y"], name="plant")
    Ao, Bo, Co, Do = obs.observer_matrices()
    n = obs.A.shape[0]
    observer = interop.to_statespace(Ao, Bo, Co, Do, inputs=["u_obs", "y_obs"], outputs=[f"xh{i}" for i in range(n)],
                                     name="observer")
    # one external input drives both plant.u and observer.u_obs; plant.y feeds observer.y_obs
    return control.interconnect([plant, observer], connections=[["observer.y_obs", "plant.y"]],
                                inplist=[["plant.u", "observer.u_obs"]], inputs=["u"],
                                outlist=[f"observer.xh{i}" for i in range(n)], outputs=[f"xh{i}" for i in range(n)])


def test_observed_plant_matches_control_forced_response():
    """x and x̂ of a Luenberger-observed plant, ours (exact first-order hold) against
    control.forced_response of the interconnection: the same trajectory to ~1e-10."""
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -1.5]])
    B, C = np.array([[0.0], [0.5], [1.0]]), np.array([[1.0, 0.0, 0.0]])
    obs = luenberger.design(A, C, B=B, poles=[-2.0, complex(-1.5, 1.0), complex(-1.5, -1.0)])
    t = np.linspace(0.0, 8.0, 801)
    u = np.sin(1.3 * t) + 0.5 * np.sign(np.sin(0.7 * t))  # sampled; linear between samples for both
    x0, xh0 = np.array([1.0, -0.5, 0.25]), np.zeros(3)
    ours = luenberger.simulate(obs, x0, xh0, t, u[:, None])
    sys_ = _observed_plant_in_control(obs)
    resp = control.forced_response(sys_, t, u, np.concatenate([x0, xh0]), return_states=True)
    states = np.asarray(resp.states).T
    assert np.max(np.abs(states[:, :3] - ours.x)) < 1e-8
    assert np.max(np.abs(states[:, 3:] - ours.xhat)) < 1e-8
    assert np.max(np.abs(np.asarray(resp.outputs).T - ours.xhat)) < 1e-8
    assert np.linalg.norm(ours.e[-1]) < 1e-3 * np.linalg.norm(ours.e[0])  # and the observer converges
