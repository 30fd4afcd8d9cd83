"""The family registry (``replication.families``): one family per KIND of ``SPECS``, failing
loudly on a missing KIND; each family's planted builders give systems of its KIND that have
an observer, which its oracle confirms; each construction draws what it names."""
from __future__ import annotations

import numpy as np
import pytest

from replication import campaign
from replication.families import CONSTRUCTIONS, FAMILIES, family_of
from replication.observers import SPECS, core


def test_the_registry_has_one_family_per_kind_of_specs_in_thesis_order():
    assert list(FAMILIES) == list(SPECS)
    for kind, fam in FAMILIES.items():
        assert fam.kind == kind and fam.spec is SPECS[kind]


def test_a_missing_kind_fails_loudly_naming_the_known_ones():
    with pytest.raises(KeyError, match="no family for KIND 'sliding'.*darouach, neutral"):
        FAMILIES["sliding"]
    with pytest.raises(TypeError, match="no family for a system of class"):
        family_of(object())
    with pytest.raises(ValueError, match="KIND neutral has no construction 'lmi-gamma'"):
        FAMILIES["neutral"].draw(campaign.RngSource(np.random.default_rng(0)), "lmi-gamma")


def test_the_constructions_keep_the_order_the_campaign_seeds_depend_on():
    # the campaign seeds each draw with the construction's index here (CAMPAIGN.json depends on it)
    assert CONSTRUCTIONS == ("planted", "hidden-stable", "hidden-input", "hidden-mode", "axis", "near-axis",
                             "lmi-gamma")
    assert [k for k, f in FAMILIES.items() if f.extra_constructions] == ["lipschitz"]


@pytest.mark.parametrize("kind", list(FAMILIES))
def test_the_sized_builder_gives_a_system_with_a_verified_observer(kind):
    fam = FAMILIES[kind]
    pl = fam.sized(np.random.default_rng([7, len(kind)]), 8, 4, 3, 1)
    assert type(pl.system) is fam.spec.system_class and family_of(pl.system) is fam
    assert np.all(np.linalg.eigvals(pl.N22).real < 0)
    d = core.design(fam.spec, pl.system)
    assert d.verification.ok and d.r_tilde == pl.r_tilde
    ds = fam.direct(pl.system, pl.r_tilde)
    ind = campaign.independent_detectability(ds, pl.r_tilde)
    assert ds.solvable and ind["exists"]


@pytest.mark.parametrize("kind", list(FAMILIES))
def test_every_construction_draws_a_case_of_its_kind_and_name(kind):
    fam = FAMILIES[kind]
    rng = np.random.default_rng([11, len(kind)])
    for name in fam.constructions:
        for _ in range(50):
            try:
                case = fam.draw(campaign.RngSource(rng), name)
                break
            except campaign.Reject:
                continue
        assert case.kind == kind and case.family == name
        assert family_of(case.system) is fam
        want = {"hidden-input": "solvability", "hidden-mode": "detectability", "axis": "unreliable",
                "near-axis": "unreliable", "lmi-gamma": "lmi"}.get(name, "any" if fam.lmi else "exists")
        assert case.expect == want
