"""§B.1 and the introduction on the draws: minimality and its characterisation, separation,
input/output behaviour, a minimal realisation from any, the observer example and the gloss of
Definitions B 2.1-2.3."""

from __future__ import annotations

import numpy as np
import scipy.linalg
import sympy as sp

from ... import linalg
from ...claims import Recomputed
from ...formatting import fmt_num
from ...observers import luenberger
from ...realisation import gramian, obsv, reconstruction_error, steer_miss
from ...tolerances import GRAMIAN_COND_MAX, SILENT_RTOL, STEER_RTOL
from .draws import ON_DRAWS, SEED, TRIVIAL, Drawn
from .facts import Facts, drawn_witness_of, ranks_text, smallest
from .substitution import substitution_b4, transfer_function

__all__ = ["minimality_claims", "silent_output", "T1_STEER"]

#: the systems of the behaviour checks of the introduction's gloss (Definitions B 2.1-2.3)
GLOSS_SYSTEMS, GLOSS_N_MAX, T1_STEER = 4, 3, 1.0
_MIN = ("appb.random_systems", "appb.minimal")


def _is_minimal(f: Facts) -> bool:
    """Minimal in the sense of assumption ``appb.minimal``: order of the transfer function = n."""
    return f.order == f.drawn.dims[0]


def _co(f: Facts) -> bool:
    n = f.drawn.dims[0]
    return f.rc == n and f.ro == n


def _minimal_iff_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: minimal iff controllable and observable."""
    agree = [f for f in facts if _is_minimal(f) == _co(f)]
    siso = [f for f in facts if f.siso_degree is not None]
    siso_ok = all(f.siso_degree == f.order for f in siso)
    n_min = sum(_is_minimal(f) for f in facts)
    return Recomputed(
        len(agree) == len(facts) and siso_ok,
        depends_on=_MIN,
        display=f"{len(agree)} of {len(facts)} draws: minimal (order of the transfer function = n; "
        f"{n_min} minimal, {len(facts) - n_min} not) exactly when rank C(A, B) = rank O(C, A) = n; "
        f"the order by the Hankel rank equals the degree of the reduced transfer function for "
        f"{'all' if siso_ok else 'not all'} {len(siso)} SISO draws",
    )


def _minimality_invariant_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: similarity transformations keep controllability and observability (and so minimality)."""
    mins = [f for f in facts if _is_minimal(f)]
    kept = [f for f in facts if f.similar[0]]
    return Recomputed(
        len(kept) == len(facts) and bool(mins),
        depends_on=_MIN,
        display=f"after a random nonsingular integer T (rational T^-1), rank C and rank O are unchanged "
        f"for {len(kept)} of {len(facts)} draws, {len(mins)} of them minimal (which stay "
        "controllable and observable)",
    )


def _not_all_minimal_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: "not all the systems are minimal"."""
    non = [f for f in facts if not _is_minimal(f)]
    ex = smallest(non)
    return Recomputed(
        bool(non),
        depends_on=_MIN,
        display=f"{len(non)} of {len(facts)} draws are not minimal; the smallest: "
        f"{ex.drawn.describe()} ({ranks_text(ex)}, transfer-function order {ex.order})"
        if ex
        else f"all {len(facts)} draws are minimal",
    )


def _separation_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: the uncontrollable / unobservable states are separated by similarity transformations."""
    non = [f for f in facts if not _co(f)]
    ok = [f for f in non if (f.ctrb is None or f.ctrb.form) and (f.obsv is None or f.obsv.form)]
    return Recomputed(
        len(ok) == len(non) > 0,
        depends_on=ON_DRAWS,
        display=f"for {len(ok)} of {len(non)} non-minimal draws a T separates the uncontrollable states "
        "(B.9) and a T separates the unobservable ones (B.13 with A lower block-triangular)",
    )


def _io_claim(facts: list[Facts]) -> Recomputed:
    """§B.1.1: similar realisations differ but have the same input/output behaviour."""
    same = [f for f in facts if f.similar[1]]
    differ = [f for f in facts if f.similar[2]]
    got = substitution_b4(feedthrough=True)
    A, B, C, D, T = got["system"]
    sym = sp.cancel(transfer_function(got["A"], got["B"], got["C"]) - transfer_function(A, B, C)) == 0
    return Recomputed(
        len(same) == len(facts) and bool(differ) and sym,
        depends_on=ON_DRAWS,
        display=f"after a random similarity the transfer function is unchanged (Markov parameters, exact) "
        f"for {len(same)} of {len(facts)} draws while A changed in {len(differ)}; symbolically "
        f"(n = 2) C T1 (sI - T1^-1 A T1)^-1 T1^-1 B {'=' if sym else '!='} C (sI - A)^-1 B",
    )


def _minimal_from_any_claim(facts: list[Facts]) -> Recomputed:
    """§B.1.3: a minimal realisation can be produced from any realisation."""
    ok = [f for f in facts if f.minimal[0] == f.order and f.minimal[1] and f.minimal[2]]
    reduced = sum(f.minimal[0] < f.drawn.dims[0] for f in facts)
    return Recomputed(
        len(ok) == len(facts),
        depends_on=_MIN,
        display=f"the controllable part (B.9) of each draw, then the observable part (B.13) of that, is "
        f"controllable and observable, of the order of the transfer function, with the same "
        f"transfer function, for {len(ok)} of {len(facts)} draws ({reduced} of them reduced)",
        note="With the corrected constructions of (B.10) and (B.14) (claims appb.B10_multi_input, appb.B14_structure).",
    )


def _observer_claim(facts: list[Facts]) -> Recomputed:
    """Introduction: "to construct an observer we require that the system be minimal"."""
    cands = [TRIVIAL] + [f.drawn for f in facts if f.ro == f.drawn.dims[0] and f.rc < f.drawn.dims[0]]
    built = []
    for d in cands:
        obs = luenberger.design(d.A.astype(float), d.C.astype(float), B=d.B.astype(float))
        built.append(bool(np.all(np.real(obs.achieved_poles) < 0)))
    obs0 = luenberger.design(TRIVIAL.A.astype(float), TRIVIAL.C.astype(float), B=TRIVIAL.B.astype(float), poles=[-1.0])
    text = (
        f"{TRIVIAL.describe()}: not controllable, so not minimal (its transfer function is 0), yet the Luenberger "
        f"observer x_hat' = A x_hat + B u + K (y - C x_hat) with K = {fmt_num(obs0.K[0, 0])} has error dynamics "
        f"A - K C = {fmt_num(obs0.F[0, 0])} (replication.observers.luenberger.design); observers were built for "
        f"{sum(built[1:])} of {len(cands) - 1} drawn systems that are observable but not controllable"
    )
    minimal = linalg.exact_rank(sp.Matrix(TRIVIAL.B.tolist())) == TRIVIAL.dims[0]
    return Recomputed(
        False,
        counterexample=text,
        depends_on=_MIN,
        witness=drawn_witness_of(TRIVIAL),
        checked_by=(
            f"exact rank of the controllability matrix [B] of A = [1], B = [0] (sympy): "
            f"{'full' if minimal else 'zero'}, so the system is not minimal",
            f"the Luenberger design (scipy.signal.place_poles) and the eigenvalue of A - K C = "
            f"{fmt_num(obs0.F[0, 0])} (numpy): an observer with Hurwitz error dynamics",
        ),
        display=f"an observer with Hurwitz error dynamics exists for {sum(built)} of {len(cands)} "
        "non-minimal (observable, uncontrollable) systems",
        note="Observability (detectability, for an asymptotic observer) is what an observer needs; "
        "controllability is not.",
    )


def silent_output(d: Drawn, t1: float = T1_STEER) -> float:
    """Definition B 2.3: max |y(t)| at samples for a unit x(0) ∈ ker O(C, A) (an unobservable state),
    relative to ‖C‖ max_t ‖e^{At}‖.

    Parameters
    ----------
    d : Drawn
        An unobservable system.
    t1 : float, optional
        The horizon.

    Returns
    -------
    float
    """
    R = d.realisation()
    x0 = np.array(obsv(R.A, R.C).to_Matrix().nullspace()[0], dtype=float).ravel()
    x0 /= np.linalg.norm(x0)
    A, C = d.A.astype(float), d.C.astype(float)
    flows = [scipy.linalg.expm(A * t) for t in np.linspace(0.0, t1, 8)]
    scale = max(np.linalg.norm(C, 2), 1.0) * max(np.linalg.norm(E, 2) for E in flows)
    return max(float(np.max(np.abs(C @ E @ x0))) for E in flows) / scale


def _gloss_claim(facts: list[Facts]) -> Recomputed:
    """The introduction's reading of controllability and observability, on a few draws."""
    rng = np.random.default_rng([SEED, 2])
    small = [f for f in facts if 2 <= f.drawn.dims[0] <= GLOSS_N_MAX]
    ctl = [f.drawn for f in small if f.rc == f.drawn.dims[0]][:GLOSS_SYSTEMS]
    obs = [f.drawn for f in small if f.ro == f.drawn.dims[0]][:GLOSS_SYSTEMS]
    unobs = [f.drawn for f in small if f.ro < f.drawn.dims[0]][:GLOSS_SYSTEMS]
    miss = []
    for d in ctl:  # x(0) -> 0 (Definition B 2.2) and 0 -> x (Definition B 2.1)
        x, z = rng.standard_normal(d.dims[0]), np.zeros(d.dims[0])
        miss += [
            steer_miss(d.A.astype(float), d.B.astype(float), x, z, T1_STEER),
            steer_miss(d.A.astype(float), d.B.astype(float), z, x, T1_STEER),
        ]
    cond = max(np.linalg.cond(gramian(d.A.astype(float), d.B.astype(float), T1_STEER)) for d in ctl)
    rec = [
        reconstruction_error(d.A.astype(float), d.C.astype(float), rng.standard_normal(d.dims[0]), T1_STEER)
        for d in obs
    ]
    silent = [silent_output(d) for d in unobs]
    ok = cond <= GRAMIAN_COND_MAX and max(miss) <= STEER_RTOL and max(rec) <= STEER_RTOL and max(silent) <= SILENT_RTOL
    return Recomputed(
        ok,
        depends_on=ON_DRAWS,
        display=f"{len(ctl)} controllable draws: an input (controllability Gramian, cond <= {cond:.1e}) "
        f"steers a random x(0) to 0 and 0 to a random x in 1 s, miss <= {max(miss):.1e} "
        f"(solve_ivp); {len(obs)} observable draws: x(0) recovered from {2}n output samples to "
        f"{max(rec):.1e}; {len(unobs)} unobservable draws: x(0) in ker O gives max |y| = "
        f"{max(silent):.1e} relative (Definition B 2.3)",
    )


def minimality_claims(facts: list[Facts]) -> dict[str, Recomputed]:
    """The introduction and §B.1: observers, the gloss, minimality, separation, input/output behaviour.

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    dict[str, Recomputed]
    """
    return {
        "appb.observer_requires_minimality": _observer_claim(facts),
        "appb.gloss": _gloss_claim(facts),
        "appb.minimal_iff_co": _minimal_iff_claim(facts),
        "appb.minimality_invariant": _minimality_invariant_claim(facts),
        "appb.not_all_minimal": _not_all_minimal_claim(facts),
        "appb.separation": _separation_claim(facts),
        "appb.io_behaviour": _io_claim(facts),
        "appb.minimal_from_any": _minimal_from_any_claim(facts),
    }
