"""``replication`` exports its public API (issue 19): the errors, the validated systems, the designs by
kind, the design core and its result, each the very object of the module that defines it; all but the
errors are loaded on first use, so ``import replication`` (the command line's first import) loads no
numerical library."""
import importlib
import subprocess
import sys

import pytest

import replication

SOURCES = {
    "replication.errors": ["ReplicationError", "InvalidSystem", "ObserverDoesNotExist", "NumericallyUnreliable",
                           "NotCertified"],
    "replication.systems": ["LinearSystem", "NeutralSystem", "UnknownInputSystem", "LipschitzSystem",
                            "DescriptorSystem"],
    "replication.observers": ["SPECS"],
    "replication.observers.core": ["design", "exact_design", "verify"],
    "replication.observers.record": ["ObserverDesign"],
}
KINDS = {"darouach": "darouach", "neutral": "neutral", "unknown-input": "unknown_input", "lipschitz": "lipschitz",
         "descriptor": "descriptor"}


@pytest.mark.parametrize("module,name", [(m, n) for m, names in SOURCES.items() for n in names])
def test_each_exported_name_is_the_object_of_its_module(module, name):
    assert name in replication.__all__
    assert getattr(replication, name) is getattr(importlib.import_module(module), name)


def test_every_kind_of_specs_is_exported_as_its_chapter_module():
    assert set(replication.SPECS) == set(KINDS)
    for kind, attr in KINDS.items():
        mod = getattr(replication, attr)
        assert attr in replication.__all__ and mod.SPEC is replication.SPECS[kind]
        assert callable(mod.design) and callable(mod.conditions)


def test_all_is_exactly_the_documented_api():
    expected = {n for names in SOURCES.values() for n in names} | set(KINDS.values())
    assert set(replication.__all__) == expected
    assert set(replication.__all__) <= set(dir(replication))


def test_unknown_names_are_attribute_errors_and_subpackages_resolve():
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        replication.no_such_name  # noqa: B018
    assert replication.linalg is importlib.import_module("replication.linalg")


def test_import_replication_loads_no_numerical_library():
    code = ("import sys, replication; heavy = ['numpy', 'scipy', 'sympy', 'cvxpy', 'matplotlib']; "
            "print(','.join(m for m in heavy if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "", f"import replication loaded {out}"
