"""The assumptions of Appendix B's checks."""

from __future__ import annotations

from .._common import Assumption
from .draws import ENTRY, N_SYSTEMS, SEED, ZERO_P_A, ZERO_P_BC

__all__ = ["ASSUMPTIONS"]

ASSUMPTIONS = [
    Assumption(
        "appb.random_systems",
        f"The statements about all systems are checked on {N_SYSTEMS} integer systems (B.1)-(B.2) drawn with "
        f"numpy.random.default_rng({SEED}): n = 1..5, m, p = 1..3 inputs and outputs, entries in "
        f"-{ENTRY}..{ENTRY} (zero with probability {ZERO_P_A} in A, {ZERO_P_BC} in B and C); general ones and "
        "ones built to be uncontrollable, unobservable, both, or with an unobservable mode equal to an "
        "observable one, hidden by unimodular changes of basis.",
        "The appendix states its results for all (A, B, C). Integer data make every decision exact; the "
        "constructed families make each hypothesis (rank < n) occur often, with every rank from 0 to n - 1.",
    ),
    Assumption(
        "appb.minimal",
        "'Minimal' means: no realisation of lower state dimension has the same transfer function. Its order is "
        "computed from the transfer function alone (degree of the reduced SISO transfer function; rank of the "
        "block Hankel matrix of the Markov parameters, Ho-Kalman).",
        "The appendix defines minimality by its characterisation ('that is the system must be controllable and "
        "observable'), which would make §B.1's first statement circular; the standard definition is used.",
    ),
    Assumption(
        "appb.feedthrough",
        "The similar realisations {A, B, C, D} of §B.1.1 are read with y = Cx + Du; (B.1)-(B.2) have D = 0.",
        "(B.2) has no D, but (B.6) and both similar realisations carry one.",
    ),
]
