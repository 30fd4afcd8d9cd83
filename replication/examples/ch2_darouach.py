"""§2.2.2–2.2.3: Darouach's functional observer on a hand-derived example and on seeded
random systems; the closed loop (2.26)–(2.31).

Darouach's own numerical example (IEEE TAC 45(5), 2000) could not be retrieved, so the
design is checked on a system whose observers are derived by hand (the assumption
``ch2.darouach_example``): x' = A x + B u with A = [−2 1 0; 1 −3 1; 0 0 −1],
B = [0; 0; 1], C = [I2 0] and z = x3 (unmeasured).  With P = L − E C = [−e1 −e2 1],
(2.14a) J C = P A − N P reads, column by column, J1 = (2 + N) e1 − e2,
J2 = −e1 + 3 e2 + N e2 and 0 = −e2 − 1 − N: for every N there is a one-parameter family
e2 = −(1 + N), e1 free — any pole can be placed, and the design must land in that family.
"""

from __future__ import annotations

import numpy as np

from .. import random_systems
from ..claims import Recomputed
from ..conditions import Role
from ..families import FAMILIES
from ..formatting import fmt_matrix, fmt_num
from ..observers import darouach
from ..systems import LinearSystem
from ._common import Assumption, campaign_line
from ._iff import TheoremConditions, theorem_record

__all__ = [
    "EXAMPLE",
    "POLE",
    "ASSUMPTIONS",
    "example_system",
    "hand_family_residual",
    "example_claims",
    "lemma_campaign",
    "lemma_claims",
    "closed_loop_claim",
]

EXAMPLE = dict(A=[[-2, 1, 0], [1, -3, 1], [0, 0, -1]], B=[[0], [0], [1]], C=[[1, 0, 0], [0, 1, 0]], L=[[0, 0, 1]])
POLE = -3.0
SEED, COUNT = 2008, 150

ASSUMPTIONS = [
    Assumption(
        "ch2.darouach_example",
        "Darouach's design is checked on x' = A x + B u, A = [-2 1 0; 1 -3 1; 0 0 -1], "
        "B = [0; 0; 1], C = [I2 0], z = x3, with N = -3 requested.",
        "The paper's numerical example could not be retrieved (searched; see the README of the suite); this "
        "third-order system has an unmeasured functional and observers that can be derived by hand (module "
        "docstring), so the design can be checked against a known answer.",
    ),
]


def example_system() -> LinearSystem:
    """The hand-derived example of the module docstring.

    Returns
    -------
    LinearSystem
    """
    return LinearSystem.from_matrices(**EXAMPLE)


def hand_family_residual(d) -> float:
    """Distance of a design from the hand-derived family: e2 = −(1 + N), J1 = (2 + N) e1 − e2,
    J2 = −e1 + (3 + N) e2 (module docstring).

    Parameters
    ----------
    d : ObserverDesign
        A design of :func:`example_system` (p = 1).

    Returns
    -------
    float
        The largest deviation from the family's three equations.
    """
    N, (e1, e2), (j1, j2) = d.N[0, 0], d.E[0], d.J[0]
    return float(max(abs(e2 + 1 + N), abs(j1 - ((2 + N) * e1 - e2)), abs(j2 - (-e1 + (3 + N) * e2))))


def example_claims() -> dict[str, Recomputed]:
    """ch2.darouach_example: the design at N = −3 lies in the hand-derived family and verifies.

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    s = example_system()
    d = darouach.design(s, poles=[POLE])
    fam = hand_family_residual(d)
    ok = bool(d.verification.ok and fam < 1e-12 and abs(d.N[0, 0] - POLE) < 1e-12)
    return {
        "ch2.darouach_example": Recomputed(
            ok,
            depends_on=("ch2.darouach_example",),
            display=f"N = {fmt_matrix(d.N)}, E = {fmt_matrix(d.E)}, J = {fmt_matrix(d.J)}, H = {fmt_matrix(d.H)}; distance "
            f"from the hand-derived family {fam:.1e}; Theorem 2 residuals "
            + ", ".join(f"{k} {v:.1e}" for k, v in d.residuals().items()),
        )
    }


def lemma_campaign(seed: int = SEED, count: int = COUNT) -> dict:
    """Lemma 1 on random systems: printed (2.36)/(2.37) vs the deciding forms (2.41),
    (2.38)-(2.39) and the direct solution of (2.14a), (2.14c)."""
    rng = np.random.default_rng(seed)
    c1, c2 = (darouach.SPEC.thesis_labels[role] for role in (Role.SOLVABILITY, Role.DETECTABILITY))
    tally = {"systems": 0, f"{c1} holds": 0, f"{c2} holds": 0}
    bad = {"solv": [], "det": [], "iff": []}
    while tally["systems"] < count:
        n = int(rng.integers(2, 5))
        r, p = int(rng.integers(1, n)), int(rng.integers(1, 3))
        s = random_systems.unknown_input_system(rng, n, 0, r, p, 0)
        if s is None:
            continue
        s = LinearSystem.from_matrices(s.A, s.B, s.C, s.L)
        tally["systems"] += 1
        named = TheoremConditions.of(darouach.SPEC, s)
        rec = theorem_record(named, FAMILIES[darouach.SPEC.kind].direct(s, 0), 0)  # no sliding part: r~ = 0
        tally[f"{c1} holds"] += named.printed(Role.SOLVABILITY).holds
        tally[f"{c2} holds"] += named.printed(Role.DETECTABILITY).holds
        if not rec["solvability"]:
            bad["solv"].append(s)
        if rec["detectability"] is False:
            bad["det"].append(s)
        if rec["iff"] is False:
            bad["iff"].append(s)
    return dict(tally=tally, bad=bad)


def _fmt(s) -> str:
    return f"A = {fmt_matrix(s.A)}, C = {fmt_matrix(s.C)}, L = {fmt_matrix(s.L)}"


def lemma_claims(camp: dict) -> dict[str, Recomputed]:
    """The three Lemma 1 claims from one campaign."""
    t, b = camp["tally"], camp["bad"]
    out = {}
    for cid, key, what in (
        ("ch2.darouach_2_36_solvable", "solv", "(2.36), (2.41) and the direct solution agree"),
        ("ch2.darouach_2_37_detectable", "det", "given (2.36), (2.37) agrees with detectability of (F, G)"),
        ("ch2.darouach_lemma1", "iff", "(2.36) and (2.37) hold exactly when a Hurwitz N exists (direct, p = 1)"),
    ):
        fails = b[key]
        out[cid] = Recomputed(
            not fails,
            display=f"{what}: {len(fails)} disagreement(s) on {t['systems']} random systems ({campaign_line(t)})",
            counterexample=_fmt(fails[0]) if fails else None,
        )
    return out


def closed_loop_claim() -> Recomputed:
    """(2.31): with u = ẑ the closed loop [x; e] has the eigenvalues of A + B L and of N.

    Returns
    -------
    Recomputed
    """
    s = example_system()
    d = darouach.design(s, poles=[POLE])
    A, B, C, L = s.A, s.B, s.C, s.L
    # states x and w: u = w + E y; w' = N w + J y + H u
    top = np.hstack([A + B @ d.E @ C, B])
    bottom = np.hstack([d.J @ C + d.H @ d.E @ C, d.N + d.H])
    cl = np.sort_complex(np.linalg.eigvals(np.vstack([top, bottom])))
    want = np.sort_complex(np.concatenate([np.linalg.eigvals(A + B @ L), np.linalg.eigvals(d.N)]))
    ok = bool(np.max(np.abs(cl - want)) < 1e-9)
    return Recomputed(
        ok,
        display=f"closed-loop eigenvalues {', '.join(fmt_num(z.real) for z in cl)}; "
        f"eig(A + BL) ∪ eig(N) = {', '.join(fmt_num(z.real) for z in want)}",
        depends_on=("ch2.darouach_example",),
        note="(2.31) holds with u = +(D w + E y) = ẑ; the printed (2.26) writes u = −(D w + E y), "
        "which does not lead to (2.27) (derivation claim ch2.proof.closed_loop).",
    )
