"""Beyond the thesis (§7.2, performance evaluation): :func:`replication.evaluation.compare` on
each class's example — §3.4 (neutral), the PMSM of §4.4 (unknown input), the flexible-joint
robot of the Chapter 5 example (Lipschitz; the thesis has none) and §6.4 (descriptor).

Every signal, size and perturbation below is a declared choice (the assumptions of
:mod:`replication.examples.beyond_future_work`); each example keeps the initial conditions
and inputs its chapter's own simulations use, so the runs are the chapters' runs plus the
disturbances of the evaluation.
"""

from __future__ import annotations

import numpy as np

from .. import evaluation as ev
from ..simulate import pmsm
from ..systems import UnknownInputSystem
from .beyond_sampled import operating_point
from .ch4_design import GAMMA1, POLE
from .ch4_drive import E10, EY0, LOAD

__all__ = ["CLASSES", "NOISE", "DISTURBANCE", "setups", "evaluate"]

#: the four classes: KIND → (label, example)
CLASSES = {
    "neutral": "§3.4 (neutral delay)",
    "unknown-input": "§4.4 PMSM (unknown input)",
    "lipschitz": "Ch. 5 robot, z = (x2, x3, x4), g = 0.333 (Lipschitz)",
    "descriptor": "§6.4 (descriptor)",
}
#: measurement noise (standard deviation per output): 1 % of the outputs' initial size for §3.4,
#: §6.4 and the robot (y(0) ≈ 1); 1e-3 pu on the PMSM's currents (23 mA: one step of a 12-bit
#: converter on ±50 A)
NOISE = {"neutral": 0.01, "unknown-input": 1e-3, "lipschitz": 0.01, "descriptor": 0.01}
#: noise band (rad per time unit): five times the fastest observer mode of §3.4 and §6.4
#: (≈ 1 s⁻¹), about 750 Hz for the PMSM's per-unit time
NOISE_BAND = 5.0
#: the disturbance of the classes without unknown input (§3.4, the robot): a step of 10 % of the
#: known input's amplitude on the input channel, a quarter into the run
DISTURBANCE = 0.1
#: horizons (time units) and steps; the steady window is the second half, after the SMFO's
#: reaching time (§3.4: 3.6 s with Γ1 = 0.3, so eight delays; its plant grows as 2^(t/τ)), the
#: robot 8 s, §6.4 its chapter's 10 s, the PMSM 120 pu (the load step at 30 pu, Fig. 4.2's
#: initial errors decayed by e^{−0.15·60} ≈ 1e-4 by the window).  The robot's step 0.05 s is
#: a sixth of its fastest period (the exponential integrator is exact on the linear part).
HORIZON = {"neutral": (8.0, 0.02), "unknown-input": (120.0, 0.2), "lipschitz": (8.0, 0.05), "descriptor": (10.0, 0.02)}
SEED = 2008


def _rows(fun):
    """A function of t as one of arrays of times (rows)."""
    return lambda ts: np.array([fun(t) for t in np.atleast_1d(ts)], dtype=float).reshape(np.atleast_1d(ts).size, -1)


def _step(amp: float, at: float, width: int = 1):
    return lambda ts: np.where(np.atleast_1d(ts)[:, None] >= at, amp, 0.0) * np.ones((1, width))


def _sin(w: float = 1.0):
    return lambda ts: np.sin(w * np.atleast_1d(ts))[:, None]


def _pmsm_perturb(plant: dict, delta: float) -> dict:
    """§4.4.5's test: R_s, L_d, L_q of the machine changed together by delta."""
    f = 1 + delta
    m = pmsm.linear_model(pmsm.NOMINAL.scaled(Rs=f, Ld=f, Lq=f))
    return dict(plant, A=m["A"], B=m["B"])


def setups() -> dict:
    """KIND → (system, Setup) of the four examples.

    Returns
    -------
    dict
    """
    from . import ch3_neutral, ch5_lipschitz, ch6_seventh_order

    out = {}
    T, h = HORIZON["neutral"]
    out["neutral"] = (
        ch3_neutral.system(),
        ev.Setup(
            u=_sin(),
            disturbance=_step(DISTURBANCE, T / 4),
            x0=ch3_neutral.PHI,
            e0=ch3_neutral.E0,
            t_end=T,
            h=h,
            window=T / 2,
            noise_std=NOISE["neutral"],
            noise_band=NOISE_BAND,
            seed=SEED,
            breaks=(T / 4,),
            tau=ch3_neutral.TAU,
            sliding_gain=ch3_neutral.GAMMA1,
        ),
    )
    m = pmsm.linear_model(pmsm.NOMINAL)
    x0, u0 = operating_point()
    T, h = HORIZON["unknown-input"]
    out["unknown-input"] = (
        UnknownInputSystem.from_matrices(m["A"], m["B"], m["C"], m["D"], m["L"]),
        ev.Setup(
            u=lambda ts: np.tile(u0, (np.atleast_1d(ts).size, 1)),
            disturbance=_step(LOAD, T / 4),
            x0=x0,
            e0=[EY0, E10],
            t_end=T,
            h=h,
            window=T / 2,
            noise_std=NOISE["unknown-input"],
            noise_band=NOISE_BAND,
            seed=SEED,
            breaks=(T / 4,),
            poles=[POLE],
            sliding_gain=GAMMA1,
            perturb=_pmsm_perturb,
        ),
    )
    s5 = ch5_lipschitz.robot("z234", ch5_lipschitz.GAIN_SMALL)
    T, h = HORIZON["lipschitz"]
    out["lipschitz"] = (
        s5,
        ev.Setup(
            u=_sin(),
            disturbance=_step(DISTURBANCE, T / 4),
            x0=ch5_lipschitz.X0,
            e0=-(s5.L @ ch5_lipschitz.X0),
            t_end=T,
            h=h,
            window=T / 2,
            noise_std=NOISE["lipschitz"],
            noise_band=NOISE_BAND,
            seed=SEED,
            breaks=(T / 4,),
            sliding_gain=ch5_lipschitz.GAMMA1,
        ),
    )
    T, h = HORIZON["descriptor"]
    out["descriptor"] = (
        ch6_seventh_order.system(),
        ev.Setup(
            u=_sin(0.5),
            disturbance=_rows(ch6_seventh_order.d_unknown),
            x0=[1.0, -1.0, 0.5, 0.0],
            e0=ch6_seventh_order.E0,
            t_end=T,
            h=h,
            window=T / 2,
            noise_std=NOISE["descriptor"],
            noise_band=NOISE_BAND,
            seed=SEED,
            breaks=(2.0,),
            sliding_gain=ch6_seventh_order.GAMMA1,
        ),
    )
    return out


def evaluate() -> dict:
    """KIND → Comparison for the four examples.

    Returns
    -------
    dict
    """
    return {kind: ev.compare(system, setup) for kind, (system, setup) in setups().items()}
