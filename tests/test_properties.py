"""Property-based verification of every chapter's design (issue 12), on systems drawn by
``strategies.cases`` (entry by entry, so failures shrink) from the families of
``replication.campaign``: planted systems with an observer by construction, systems that
violate exactly one condition by construction, modes on or next to the imaginary axis, and
changes of state, output, input and equation bases.

Every property is checked against something the design did not compute itself: Theorem 1's
equations written out here from the returned matrices, the planted N22, and the direct
Kronecker solution of Theorem 1 (``replication.direct``, none of Σ, Ψ, A_u) with a PBH test
of its own (``campaign.independent_detectability``).  Each test records what it drew
(``hypothesis.event`` and a printed summary, visible with ``-s``) and asserts that the
interesting cases (p − r̃ ≥ 1, movable and fixed modes, requested poles, both sides of each
"iff") make up a large share, so that the strategies cannot silently degenerate.
"""
from __future__ import annotations

import collections

import numpy as np
import pytest
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from replication import campaign
from replication.conditions import Role
from replication.errors import NotCertified, NumericallyUnreliable, ObserverDoesNotExist
from replication.families import FAMILIES
from replication.observers import SPECS, core
from replication.observers.backends import FloatOps
from replication.systems import DescriptorSystem, NeutralSystem, UnknownInputSystem
from replication.tolerances import EPS, POLE_RTOL

from strategies import cases, requested_poles, same_spectrum

KINDS = campaign.KINDS
#: a backward-stable solve of X Σ = Ψ leaves residuals of (small multiple of the sizes) · eps ·
#: cond(Σ) relative to the products' norms; the systems here have at most ~10 rows and columns
#: per block, so 1e3 covers the dimension factors with a decade to spare
RESIDUAL_GROWTH = 1e3
#: the smallest share of designs with p − r̃ ≥ 1, with requested poles, with a movable mode and
#: with a fixed mode (and of complex pairs among the requests with two movable modes or more),
#: below which the strategies have degenerated (issue 12: 118 of 120 designs had p − r̃ = 0)
MIN_SHARE = dict(k_ge_1=0.7, poles=0.6, movable=0.25, fixed=0.2, complex_poles=0.25)


# ------------------------------------------------------------------ Theorem 1, written out
def theorem1_equations(s, m: dict) -> dict:
    """Theorem 1's equations of the system's chapter as label → terms (products whose sum
    must vanish), from the returned matrices ``m`` — written here from the thesis, not
    taken from ``residual_terms``."""
    if isinstance(s, NeutralSystem):  # (3.16)-(3.19) in the descriptor form (3.5)
        n, Z = s.n, np.zeros
        E, A = np.hstack([s.E, Z((n, n))]), np.hstack([s.A, Z((n, n))])
        Ad, C, L = np.hstack([s.Ad, s.F]), np.hstack([s.C, Z((s.r, n))]), np.hstack([s.L, Z((s.p, n))])
        return {"(3.16)": [(m["N"], m["P"], E), (m["J"], C), (-m["P"], A)], "(3.17)": [(m["Jd"], C), (-m["P"], Ad)],
                "(3.18)": [(m["H"],), (-m["P"], s.B)], "(3.19)": [(m["P"], E), (m["M"], C), (-L,)]}
    if isinstance(s, DescriptorSystem):  # (6.16)-(6.18)
        return {"(6.16)": [(m["N"], m["P"], s.E), (m["J"], s.C), (-m["P"], s.A)], "(6.17)": [(m["H"],), (-m["P"], s.B)],
                "(6.18)": [(m["P"], s.E), (m["M"], s.C), (-s.L,)]}
    out = {"P A - N P - J C": [(m["P"], s.A), (-m["N"], m["P"]), (-m["J"], s.C)], "H = P B": [(m["H"],), (-m["P"], s.B)],
           "P = L - E C": [(m["P"],), (-s.L,), (m["E"], s.C)]}
    if isinstance(s, UnknownInputSystem):  # (4.17)-(4.19), (4.13)
        out["P D = 0"] = [(m["P"], s.D)]
    return out  # (2.14a)-(2.14c) for Darouach's observer, Condition 3 and (5.2a) for Chapter 5


def sigma_condition(spec, s, d) -> float:
    """cond(Σ) on its numerical range: the conditioning of the linear solve of step 2."""
    Sigma = np.asarray(core.float_skeleton(spec.skeleton(s, d.Q @ s.L, FloatOps())).Sigma)
    sv = np.linalg.svd(Sigma, compute_uv=False) if Sigma.size else np.zeros(0)
    sv = sv[sv > 1e-10 * sv[0]] if sv.size and sv[0] > 0 else sv[:0]
    return float(sv[0] / sv[-1]) if sv.size else 1.0


def data_unit(s) -> float:
    """‖L‖·max(1, ‖data‖): the size the terms of every Theorem 1 equation have for data of
    this size (P ~ L, N P ~ L A, …), so that matrices that are zero up to rounding are not
    judged against their own rounding."""
    mats = [np.asarray(v, dtype=float) for v in s.floats.values()]
    return float(np.linalg.norm(s.L, 2)) * max([1.0] + [float(np.linalg.norm(M, 2)) for M in mats if M.size])


def check_theorem1(spec, s, d) -> float:
    """Every Theorem 1 residual ‖Σ terms‖ ≤ RESIDUAL_GROWTH·eps·cond(Σ)·(Σ ∏‖factor‖ + unit);
    returns the largest ‖R‖ / (eps·cond(Σ)·(Σ ∏‖factor‖ + unit)) (printed in the summaries)."""
    kappa = sigma_condition(spec, s, d)
    worst, unit = 0.0, data_unit(s)
    for label, terms in theorem1_equations(s, d.matrices).items():
        R = sum(np.linalg.multi_dot(t) if len(t) > 1 else t[0] for t in terms)
        size = sum(np.prod([np.linalg.norm(f, 2) if np.size(f) else 0.0 for f in t]) for t in terms) + unit
        res = float(np.linalg.norm(R, 2)) if np.size(R) else 0.0
        assert res <= RESIDUAL_GROWTH * EPS * kappa * size, (label, res, size, kappa)
        if size > 0:
            worst = max(worst, res / (EPS * kappa * size))
    return worst


def n22_spectrum(d) -> np.ndarray:
    """Eigenvalues of N22, recomputed from the returned N and Q (not d.n22_eigenvalues)."""
    Nb = d.Q @ d.matrices["N"] @ d.Q.T
    rt = d.r_tilde
    return np.linalg.eigvals(Nb[rt:, rt:]) if Nb.shape[0] > rt else np.zeros(0)


def defective(modes) -> bool:
    """A cluster of three or more equal modes (a Jordan block of size ≥ 3 is computed only to
    eps^(1/3) ≈ 6e-6, beyond FIXED_MODE_RTOL): see test_properties_special.py::
    test_exact_repeated_fixed_modes_are_accepted_in_a_request."""
    z = [complex(w) for w in modes]
    return any(sum(abs(a - b) <= campaign.DEFECTIVE_RTOL * max(1, abs(a)) for b in z) >= 3 for a in z)


def exact_fixed_modes(case, design_fixed) -> list[complex]:
    """The fixed modes as the planted N22 has them (integer data: e.g. −2 exactly, not
    −1.9999999999), matched to the design's values."""
    rest = [complex(z) for z in np.linalg.eigvals(case.planted_N22)]
    out = []
    for z in design_fixed:
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - z))
        w = rest.pop(j)
        out.append(complex(round(w.real, 6), round(w.imag, 6)))
    return out


def stratified(kind: str, families, prop, transform=None) -> None:
    """Run ``prop(case, data)`` on each family in turn, splitting the profile's example budget
    (hypothesis explores by mutation, so one mixed run can leave a family nearly undrawn)."""
    per = max(8, settings().max_examples // len(families))
    for fam in families:
        settings(max_examples=per)(given(case=cases(kind, (fam,), transform), data=st.data())(prop))()


def lipschitz_without_n22(case) -> bool:
    """KIND lipschitz with p − r̃ = 0 crashes (test_properties_special.py::
    test_lipschitz_without_n22_is_designed); the properties leave it to that test."""
    return FAMILIES[case.kind].lmi and case.system.p == case.r_tilde


def summary(title: str, stats: collections.Counter) -> None:
    print(f"\n[{title}] " + ", ".join(f"{k}: {v}" for k, v in sorted(stats.items(), key=str)))


def share(stats, key, total_key) -> float:
    return stats[key] / max(1, stats[total_key])


# ---------------------------------------------------------------- planted: design works
@pytest.mark.parametrize("kind", KINDS)
def test_planted_systems_get_verified_observers_at_the_requested_poles(kind):
    """Conditions hold by construction ⇒ the design satisfies every Theorem 1 equation (checked
    here, scaled by cond(Σ)), N22 is Hurwitz, its fixed modes are eigenvalues of the planted
    N22 and as many as the direct solution set says, and N22 takes any requested spectrum."""
    spec = SPECS[kind]
    stats, worst = collections.Counter(), [0.0]

    def prop(case, data):
        s = case.system
        assume(not lipschitz_without_n22(case))
        try:
            d = core.design(spec, s)
        except NotCertified as exc:  # only the LMI of Chapter 5 (sufficient) may fail for a planted system
            assert FAMILIES[kind].lmi and exc.condition.role is Role.LMI, str(exc)
            stats["LMI infeasible"] += 1
            return
        except NumericallyUnreliable:  # a Jordan block of size >= 3 fails POLE_RTOL: a known bug, xfail
            assert defective(np.linalg.eigvals(case.planted_N22)), "refused as unreliable"
            stats["defective N22 refused (known bug)"] += 1
            return
        assert d.r_tilde == case.r_tilde
        worst[0] = max(worst[0], check_theorem1(spec, s, d))
        eig = n22_spectrum(d)
        assert np.all(eig.real < 0)
        assert campaign.multiset_contains(np.linalg.eigvals(case.planted_N22), d.fixed_modes)
        ind = campaign.independent_detectability(FAMILIES[kind].direct(s, d.r_tilde), d.r_tilde)
        assert ind["exists"]
        if not FAMILIES[kind].lmi:  # the LMI strategy does not report fixed modes (d.fixed_modes is empty)
            assert ind["fixed"] == len(d.fixed_modes), (ind, d.fixed_modes)
        k = s.p - d.r_tilde
        fixed = ind["fixed"] if FAMILIES[kind].lmi else len(d.fixed_modes)
        movable = k - fixed
        stats.update(designs=1, k_ge_1=k >= 1, movable=movable >= 1, movable_ge_2=movable >= 2, fixed=fixed >= 1,
                     redundant=case.redundant, transformed=bool(case.transforms))
        stats[f"p-r~={k}"] += 1
        event(f"p - r~ = {k}, {movable} movable, {fixed} fixed")
        if FAMILIES[kind].lmi or k == 0:
            return
        if defective(d.fixed_modes):
            stats["defective fixed modes: no request"] += 1
            return
        poles = data.draw(requested_poles(exact_fixed_modes(case, d.fixed_modes), k))
        d2 = core.design(spec, s, poles=poles)
        worst[0] = max(worst[0], check_theorem1(spec, s, d2))
        assert same_spectrum(n22_spectrum(d2), poles, POLE_RTOL)
        stats.update(poles=1, complex_poles=any(z.imag for z in poles))

    stratified(kind, ("planted", "hidden-stable"), prop)
    summary(f"planted {kind}: worst residual / (eps cond(Sigma) size) = {worst[0]:.3g}", stats)
    assert stats["defective N22 refused (known bug)"] <= 0.2 * stats["designs"]
    assert share(stats, "k_ge_1", "designs") >= MIN_SHARE["k_ge_1"]
    assert share(stats, "movable", "designs") >= MIN_SHARE["movable"]
    assert share(stats, "fixed", "designs") >= MIN_SHARE["fixed"]
    if not FAMILIES[kind].lmi:
        assert share(stats, "poles", "designs") >= MIN_SHARE["poles"]
        assert share(stats, "complex_poles", "movable_ge_2") >= MIN_SHARE["complex_poles"]


# --------------------------------------------------------- a violated condition: refused
ROLE = {"hidden-input": Role.SOLVABILITY, "hidden-mode": Role.DETECTABILITY, "lmi-gamma": Role.LMI}


@pytest.mark.parametrize("kind", KINDS)
def test_a_violated_condition_is_refused_naming_it(kind):
    """A condition fails by construction ⇒ ObserverDoesNotExist (NotCertified for the Chapter 5
    LMI, which is sufficient only) naming the deciding form of that condition
    (``exc.condition.decides and not exc.condition.holds``), and the direct oracle agrees that
    no solution, or no Hurwitz N22, exists."""
    spec = SPECS[kind]
    families = ("hidden-input", "hidden-mode") + tuple(FAMILIES[kind].extra_constructions)
    stats = collections.Counter()

    def prop(case, data):
        # the LMI of Chapter 5 is sufficient only: its failure is "not certified", never "does not exist"
        with pytest.raises(NotCertified if case.family == "lmi-gamma" else ObserverDoesNotExist) as info:
            core.design(spec, case.system)
        c = info.value.condition
        assert c.decides and not c.holds and c.role is ROLE[case.family], (case.family, c.one_line())
        assert c.label == spec.deciding_labels[c.role]
        ds = FAMILIES[case.kind].direct(case.system, case.r_tilde)
        if case.family == "hidden-input":
            assert not ds.solvable
        elif case.family == "hidden-mode":
            ind = campaign.independent_detectability(ds, case.r_tilde)
            assert ds.solvable and not ind["exists"]
        stats.update(drawn=1)
        stats[case.family] += 1
        event(case.family)

    stratified(kind, families, prop)
    summary(f"violations {kind}", stats)
    assert all(stats[fam] >= 8 for fam in families)


# ------------------------------------------------------------ each "iff", as printed too
@pytest.mark.parametrize("kind", KINDS)
def test_every_iff_against_the_direct_solution(kind):
    """Theorem 2 (and 3) as printed, their equivalent forms and the deciding forms against the
    direct solution of Theorem 1: Condition 1 ⇔ solvable; given that, Condition 2 ⇔ a Hurwitz
    N22 exists (PBH on the direct solution set; for p − r̃ = 1 also ``hurwitz_n22_exists``).
    Known errata are asserted as such: the printed (6.24) only repeats (6.23), and the printed
    (6.48), with its extra row [L2 0], never holds when p − r̃ ≥ 1 (L2 ≠ 0 and L2 S2 = 0, so
    [L2 0] is not in the row space of Σ)."""
    spec = SPECS[kind]
    stats = collections.Counter()

    def prop(case, data):
        s, rt = case.system, case.r_tilde
        ds = FAMILIES[kind].direct(s, rt)
        ind = campaign.independent_detectability(ds, rt)
        conds = core.conditions(spec, s)
        by_label = {c.label: c for c in conds}
        for c in conds:
            if c.role is Role.SOLVABILITY:
                if c.label == "(6.48) as printed":  # [L2 0] is never in the row space of Sigma
                    assert c.holds == (s.p == rt), c.one_line()
                    continue
                assert c.holds == ds.solvable, c.one_line()
            elif c.role is Role.DETECTABILITY and ds.solvable and ind["reliable"] and c.reliable:
                if c.label == "(6.24)":  # as printed: the [L2 0] row removes s, it is (6.23) again
                    assert c.holds == by_label["(6.23)"].holds
                    stats["(6.24) holds, no observer"] += c.holds and not ind["exists"]
                    continue
                assert c.holds == ind["exists"], c.one_line()
                stats[f"{c.label} decided"] += 1
        deciding = [c for c in conds if c.decides and c.role is Role.DETECTABILITY]
        if ds.solvable and s.p - rt == 1 and deciding[0].reliable:
            assert ds.hurwitz_n22_exists(rt) == deciding[0].holds
            stats["k=1 direct"] += 1
        outcome = "unsolvable" if not ds.solvable else "exists" if ind["exists"] else "undetectable"
        stats.update(drawn=1)
        stats[outcome] += 1
        event(outcome)

    stratified(kind, ("planted", "hidden-stable", "hidden-input", "hidden-mode"), prop)
    summary(f"iff {kind}", stats)
    for side in ("exists", "unsolvable", "undetectable"):
        assert share(stats, side, "drawn") >= 0.15, side
    if kind == "descriptor":
        assert stats["(6.24) holds, no observer"] >= 1  # the printed Theorem 2 is refuted


# ----------------------------------------------------- on or next to the imaginary axis
@pytest.mark.parametrize("kind", KINDS)
def test_modes_on_or_near_the_axis_are_never_decided_silently(kind):
    """An unmeasured mode at 0, ±i b or within 1e-8 of the axis: no design is returned;
    the answer is NumericallyUnreliable, or an ObserverDoesNotExist whose condition is flagged
    unreliable in floating point and settled in exact arithmetic; conditions() flags the
    deciding and the printed detectability forms as unreliable."""
    spec = SPECS[kind]
    stats = collections.Counter()

    def prop(case, data):
        try:
            core.design(spec, case.system)
            raise AssertionError("a design was returned for a mode on or next to the imaginary axis")
        except NumericallyUnreliable:
            outcome = "unreliable"
        except NotCertified as exc:  # the LMI (sufficient only) fails reliably: no design, no non-existence claim
            assert FAMILIES[kind].lmi and exc.condition.role is Role.LMI and exc.condition.reliable
            outcome = "not certified (LMI)"
        except ObserverDoesNotExist as exc:
            c = exc.condition
            assert not c.reliable and c.exact_holds is False, c.one_line()
            outcome = "no observer, settled exactly"
        for c in core.conditions(spec, case.system):
            if c.role is Role.DETECTABILITY and c.label != "(6.24)":  # the printed (6.24) has no s
                assert not c.reliable, c.one_line()
        stats.update(drawn=1)
        stats[f"{case.family}: {outcome}"] += 1
        event(outcome)

    stratified(kind, ("axis", "near-axis"), prop)
    summary(f"near axis {kind}", stats)
    assert stats["drawn"] >= 10


# ------------------------------------------------------------------ changes of basis
def outcome(spec, s):
    try:
        d = core.design(spec, s)
    except ObserverDoesNotExist as exc:
        return exc.condition.role.name, None
    return "exists", d


def condition_a(conds) -> tuple:
    """(solvable, detectable): the deciding forms' exact or reliable decisions (None when
    fragile); detectability only counts when the equations are solvable."""
    d = dict(campaign.deciding_decisions(conds))
    return d["SOLVABILITY"], d["DETECTABILITY"] if d["SOLVABILITY"] else None


@pytest.mark.parametrize("kind", KINDS)
def test_changes_of_basis_preserve_existence_and_the_n22_spectrum(kind):
    """State, output, input (and equation) bases changed by integer unimodular matrices: the
    same outcome, the same r̃ and fixed modes, and the same requested spectrum achieved.  For
    Chapter 5 only Condition A is invariant: the nonlinearity's Lipschitz constant, hence the
    LMI, depends on the bases of x and y."""
    spec = SPECS[kind]
    stats = collections.Counter()

    def prop(case, data):
        assume(not lipschitz_without_n22(case))
        stats.update(drawn=1)
        stats["+".join(case.transforms) or "none"] += 1
        if FAMILIES[kind].lmi:  # the LMI is not invariant (f's Lipschitz constant changes): Condition A is
            before, after = (condition_a(core.conditions(spec, x)) for x in (case.base, case.system))
            assert before == after
            stats["exists" if after == (True, True) else "no observer"] += 1
            return
        o1, d1 = outcome(spec, case.base)
        o2, d2 = outcome(spec, case.system)
        assert o1 == o2
        stats[o1] += 1
        if d1 is None:
            return
        assert d1.r_tilde == d2.r_tilde
        assert same_spectrum(d1.fixed_modes, d2.fixed_modes, campaign.DEFECTIVE_RTOL)
        k = case.system.p - d1.r_tilde
        if k == 0 or defective(d1.fixed_modes):
            return
        poles = data.draw(requested_poles(exact_fixed_modes(case, d1.fixed_modes), k))
        for s in (case.base, case.system):
            assert same_spectrum(n22_spectrum(core.design(spec, s, poles=poles)), poles, POLE_RTOL)
        stats["poles"] += 1

    stratified(kind, ("planted", "hidden-stable", "hidden-input", "hidden-mode"), prop, transform=True)
    summary(f"bases {kind}", stats)
    assert share(stats, "exists", "drawn") >= 0.3 and stats["drawn"] - stats["exists"] >= 0.2 * stats["drawn"]
    assert stats["none"] <= 0.2 * stats["drawn"]
