"""The chapters' "iff" campaigns look conditions up by role and form (``examples/_iff.py``):
each lookup finds the spec's named condition, an ambiguous one is refused, and the record of
the three comparisons agrees with the conditions and the oracle it was given."""
from __future__ import annotations

import pytest

from replication.conditions import Form, Role
from replication.examples import ch3_neutral, ch6_seventh_order
from replication.examples._iff import TheoremConditions, theorem_record
from replication.families import FAMILIES
from replication.observers import SPECS
from replication.observers.partition import partition_L


@pytest.mark.parametrize("kind,system", [("neutral", ch3_neutral.system), ("descriptor", ch6_seventh_order.system)])
def test_lookups_find_the_specs_named_conditions_and_the_record_follows_them(kind, system):
    spec, s = SPECS[kind], system()
    named = TheoremConditions.of(spec, s)
    for role in (Role.SOLVABILITY, Role.DETECTABILITY):
        assert named.printed(role).label == spec.thesis_labels[role] and named.printed(role).form is Form.PRINTED
        assert named.deciding(role).label == spec.deciding_labels[role] and named.deciding(role).decides
    rt = partition_L(s.L, s.C).r_tilde
    ds = FAMILIES[kind].direct(s, rt)
    rec = theorem_record(named, ds, rt)
    solvable = named.printed(Role.SOLVABILITY).holds
    assert rec["solvability"] == (solvable == named.deciding(Role.SOLVABILITY).holds == ds.solvable)
    assert (rec["detectability"] is None) == (not solvable)


def test_other_forms_are_found_only_when_unambiguous():
    named = TheoremConditions.of(SPECS["descriptor"], ch6_seventh_order.system())
    assert named.other(Role.SOLVABILITY, Form.PRINTED).label == "(6.48) as printed"
    assert named.other(Role.DETECTABILITY, Form.CORRECTED).label == "(6.24) corrected"
    with pytest.raises(KeyError, match="0 equivalent solvability conditions"):
        named.other(Role.SOLVABILITY, Form.EQUIVALENT)
    with pytest.raises(KeyError, match="2 conditions named"):
        TheoremConditions(named.spec, named.conditions + (named.deciding(Role.SOLVABILITY),)).deciding(Role.SOLVABILITY)
