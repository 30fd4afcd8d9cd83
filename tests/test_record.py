"""``ObserverDesign``'s thesis names are explicit properties: visible to ``dir()`` and the docs,
the same objects as ``matrices``/``blocks``/``extras`` hold, and an AttributeError for a name the
design's kind does not have."""
import numpy as np
import pytest

from replication.examples import ch6_seventh_order as ch6
from replication.observers import darouach, descriptor, lipschitz, neutral, unknown_input
from replication.observers.record import THESIS_NAMES, ObserverDesign
from replication.systems import LinearSystem, LipschitzSystem, NeutralSystem, UnknownInputSystem

from test_verify import NEUTRAL, ROBOT, UI


def _designs():
    chain = LinearSystem.from_matrices([[0, 1, 0], [0, 0, 1], [-1, -2, -3]], [[0], [0], [1]], [[1, 0, 0]],
                                       [[0, 1, 0], [0, 0, 1]])
    return [neutral.design(NeutralSystem.from_matrices(**NEUTRAL), poles=[-2.5]),
            unknown_input.design(UnknownInputSystem.from_matrices(**UI), sliding_gain=1e-4),
            lipschitz.design(LipschitzSystem.from_matrices(**ROBOT, gamma=0.5)),
            darouach.design(chain),
            descriptor.design(ch6.system(), sliding_gain=0.3)]


@pytest.fixture(scope="module")
def designs():
    return _designs()


def test_every_stored_matrix_is_a_documented_property(designs):
    """Every key of every kind's stores has its property (a new name must be added to THESIS_NAMES)."""
    assert {d.kind for d in designs} == {"neutral", "unknown-input", "lipschitz", "darouach", "descriptor"}
    for name in THESIS_NAMES:
        prop = getattr(ObserverDesign, name)
        assert isinstance(prop, property) and prop.__doc__ and name in dir(ObserverDesign), name
    for d in designs:
        stored = {**d.extras, **d.blocks, **d.matrices}  # the lookup order: matrices first
        assert set(stored) <= set(THESIS_NAMES), (d.kind, set(stored) - set(THESIS_NAMES))
        for name, M in stored.items():
            assert getattr(d, name) is M, (d.kind, name)
            assert name in dir(d)


def test_a_name_the_kind_has_not_is_an_attribute_error(designs):
    by_kind = {d.kind: d for d in designs}
    with pytest.raises(AttributeError, match="of kind 'unknown-input' has no matrix 'Jd'"):
        by_kind["unknown-input"].Jd
    assert not hasattr(by_kind["neutral"], "E") and hasattr(by_kind["neutral"], "Jd")
    assert hasattr(by_kind["descriptor"], "Au") and not hasattr(by_kind["neutral"], "Au")
    with pytest.raises(AttributeError):
        by_kind["neutral"].no_such_matrix


def test_the_properties_follow_replaced_matrices(designs):
    d = designs[0]
    P = np.ones_like(d.P)
    assert d.with_matrices(P=P).P is P and d.P is not P
