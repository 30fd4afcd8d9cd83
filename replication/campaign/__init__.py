"""`make campaign`: the existence theorems of every chapter checked on many seeded systems.

``python -m replication.campaign`` writes ``CAMPAIGN.json`` (atomically, deterministic:
fixed seeds, no timings) with, for every "iff" and special-case claim, how many systems
were tried, how many agreed, how many could not be decided reliably, and the smallest
counterexample (exact integer data) of any disagreement.  The report renders it.

The systems come from the same generators as the property tests of
``tests/test_properties.py``: :func:`draw_case` draws every entry from a *source* — a
numpy Generator here (:class:`RngSource`), hypothesis primitives in the tests — through
the KIND's family (:data:`replication.families.FAMILIES`), so that both exercise the same
constructions (:mod:`replication.families.violations`):

* ``planted``: an observer exists by construction (p − r̃ ≥ 1 mostly; with a redundant
  measurement about half the time, which gives N22 modes that Z2 can move);
* ``hidden-stable``: the same with an extra decoupled, unmeasured, stable mode in z (a
  fixed mode of N22 by construction);
* ``hidden-input``: solvability (Theorem 2, Condition 1) fails by construction;
* ``hidden-mode``: solvability holds, detectability fails (an unstable, unmeasured mode
  in z);
* ``axis`` / ``near-axis``: the same with the mode on, or within 1e-8 of, the imaginary
  axis (the answer must be reported as unreliable or settled exactly, never guessed);
* ``lmi-gamma`` (Lipschitz only): ``hidden-stable`` with a large γ, for which the derived
  LMI fails by construction (:data:`replication.families.lipschitz.LMI_GAMMA_FACTOR`);

each possibly followed by a change of state, output, input (and equation) basis.

The independent oracle is the family's (:meth:`replication.families.Family.direct`,
:mod:`replication.direct`): Theorem 1's equations vectorised (Kronecker products), solved
by least squares, none of Σ, Ψ, A_u.  Its solution set gives
the attainable N22 = N0 − Z G directly, so "a Hurwitz N22 exists" is decided by a PBH
test written here (:func:`independent_detectability`) on the pair it yields.

The package, by concern: :mod:`.draw` (sources, a case through its KIND's family, changes of
basis, poles), :mod:`.oracles` (the independent decisions and design checks), :mod:`.evaluate`
(every claim one case tests), :mod:`.special` (§4.3 with L = I, Corollaries 1–3 of §6.3),
:mod:`.tally` (counts and counterexamples), :mod:`.runner` (tasks, merge, run, the command line).

"""

from __future__ import annotations

from ..families import CONSTRUCTIONS, FAMILIES, Case
from .draw import ENTRY, KINDS, Reject, RngSource, change_basis, draw_case, draw_poles
from .evaluate import DECIDED, EXPECTED, deciding_decisions, evaluate_case
from .oracles import (
    DEFECTIVE_RTOL,
    ORACLE_AXIS_RTOL,
    PBH_RTOL,
    independent_detectability,
    lyapunov_decreases,
    multiset_contains,
    pbh_detectable,
    thesis_form,
)
from .runner import CHUNK, COUNT, COUNT_SPECIAL, SEED, main, merge, run, run_task, tasks
from .special import draw_identity_functional, draw_unknown_input_form, evaluate_corollary, evaluate_identity_functional
from .tally import Tally, system_data

__all__ = [
    "RngSource",
    "Reject",
    "Case",
    "Tally",
    "KINDS",
    "CONSTRUCTIONS",
    "FAMILIES",
    "ENTRY",
    "SEED",
    "COUNT",
    "COUNT_SPECIAL",
    "CHUNK",
    "DECIDED",
    "EXPECTED",
    "DEFECTIVE_RTOL",
    "ORACLE_AXIS_RTOL",
    "PBH_RTOL",
    "draw_case",
    "draw_poles",
    "change_basis",
    "draw_identity_functional",
    "draw_unknown_input_form",
    "independent_detectability",
    "thesis_form",
    "pbh_detectable",
    "deciding_decisions",
    "system_data",
    "evaluate_case",
    "evaluate_identity_functional",
    "evaluate_corollary",
    "multiset_contains",
    "lyapunov_decreases",
    "tasks",
    "run_task",
    "merge",
    "run",
    "main",
]
