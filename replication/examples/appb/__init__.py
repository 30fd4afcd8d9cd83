"""Appendix B: similarity transformations, the controllable and observable decompositions
and minimal realisations ((B.1)-(B.14), §B.1).

Every statement is checked independently of the appendix' own argument:

* the substitution of (B.4) into (B.1)-(B.2), compared with (B.5)-(B.6) and with the two
  "similar realisations" symbol by symbol (sympy, n = 2 with symbolic entries), and on
  exact integer instances;
* the decompositions (B.7)-(B.14) on ``N_SYSTEMS`` seeded integer systems
  (``numpy.random.default_rng(SEED)``) with up to three inputs and outputs: general ones,
  and uncontrollable, unobservable, both, or with an unobservable mode shared by the
  observable part, built by construction and hidden by unimodular changes of basis.
  Everything is exact (sympy ``DomainMatrix`` over QQ; every rank by
  :func:`replication.linalg.exact_rank`; the realisation algorithms in :mod:`replication.realisation`);
* transfer functions are compared exactly through their Markov parameters C A^k B: two
  strictly proper transfer functions of orders n1 and n2 are equal iff their first
  n1 + n2 Markov parameters are (their difference has a realisation of order n1 + n2,
  Cayley-Hamilton);
* "minimal" is read off the transfer function alone (assumption ``appb.minimal``): the
  degree of the reduced SISO transfer function (sympy gcd) and the rank of the block
  Hankel matrix of the Markov parameters (Ho-Kalman), never from the rank tests the
  appendix' statements are about.

The package by concern: :mod:`.draws` (the seeded systems), :mod:`.printed` (the appendix'
constructions as printed), :mod:`.facts` (what is computed per system), :mod:`.substitution`
(§B.1.1 symbolically), :mod:`.decompositions` (§B.1.2-B.1.3), :mod:`.minimality`
(§B.1 and the introduction), :mod:`.report`, :mod:`.assumptions`.
"""

from __future__ import annotations

import numpy as np

from .._common import ChapterResult
from .assumptions import ASSUMPTIONS
from .decompositions import decomposition_claims
from .draws import SEED, Drawn, draw_systems
from .facts import Facts, analyse
from .minimality import minimality_claims
from .report import TITLE, distribution, findings
from .substitution import symbolic_claims

__all__ = [
    "run",
    "ASSUMPTIONS",
    "Drawn",
    "draw_systems",
    "Facts",
    "analyse",
    "symbolic_claims",
    "decomposition_claims",
    "minimality_claims",
    "distribution",
    "findings",
]


def run() -> ChapterResult:
    """Appendix B: every statement recomputed (symbolic steps, the seeded draws, the observer example).

    Returns
    -------
    ChapterResult
    """
    facts = [analyse(s, np.random.default_rng([SEED, 1, i])) for i, s in enumerate(draw_systems())]
    rc = {**minimality_claims(facts), **symbolic_claims(), **decomposition_claims(facts)}
    return ChapterResult(
        "appb", TITLE, rc, ASSUMPTIONS, [], findings(facts), data=dict(distribution=distribution(facts), facts=facts)
    )
