"""The public API is documented (numpydoc), as python-control enforces for its own
(``control/tests/docstrings_test.py``): every public name has a docstring; every public
function documents each of its parameters under "Parameters", has "Returns" when it
returns something and "Raises" when it raises on purpose; the chapter modules' design and
conditions functions cite the thesis equations they implement."""
import importlib
import inspect
import re

import pytest

from replication.observers import SPECS

MODULES = ["replication", "replication.systems", "replication.errors", "replication.linalg", "replication.conditions",
           "replication.formatting", "replication.inputs", "replication.outputs", "replication.claims_cache", "replication.planted",
           "replication.tolerances", "replication.observers", "replication.observers.core",
           "replication.observers.spec", "replication.observers.record", "replication.observers.stabilisation",
           "replication.observers.partition", "replication.observers.backends", "replication.observers.luenberger",
           "replication.observers.reduced_order", "replication.observers.utkin", "replication.interop",
           "replication.design_cli", "replication.lazy", "replication.observers.normalisation",
           "replication.observers.reaching", "replication.observers.redundancy",
           "replication.domain", "replication.observers.lipschitz_discrete", "replication.observers.discrete",
           "replication.simulate.discrete_sliding", "replication.simulate.sampled_data", "replication.evaluation",
           "replication.observers.uio"]
CHAPTER_MODULES = sorted({type(s).__module__ for s in SPECS.values()})
EQUATION = re.compile(r"\(\d\.\d+[a-e]?\)|§\d")


def public_members():
    for modname in MODULES + CHAPTER_MODULES:
        mod = importlib.import_module(modname)
        names = getattr(mod, "__all__", None)
        assert names is not None, f"{modname} has no __all__"
        for name in names:
            obj = getattr(mod, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                yield f"{modname}.{name}", obj


def documented_parameters(doc: str) -> str:
    m = re.search(r"Parameters\n\s*-+\n(.*?)(\n\s*(Returns|Yields|Raises|Attributes|Notes|Examples)\n\s*-+|\Z)", doc, re.S)
    return m.group(1) if m else ""


def own_params(func):
    sig = inspect.signature(func)
    return [p for p in sig.parameters.values()
            if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


MEMBERS = list(public_members())


def test_the_api_walk_finds_the_chapter_modules():
    assert {"replication.observers.neutral", "replication.observers.descriptor"} <= set(CHAPTER_MODULES)
    assert len(MEMBERS) > 40


@pytest.mark.parametrize("qualname,obj", MEMBERS, ids=[m[0] for m in MEMBERS])
def test_public_name_is_documented(qualname, obj):
    doc = inspect.getdoc(obj) or ""
    assert doc.strip(), f"{qualname}: no docstring"
    if not inspect.isfunction(obj):
        return
    params = own_params(obj)
    if params:
        section = documented_parameters(doc)
        assert section, f"{qualname}: no 'Parameters' section"
        missing = [p.name for p in params if not re.search(rf"(^|\n|, ){re.escape(p.name)}\b", section)]
        assert not missing, f"{qualname}: parameters not documented: {missing}"
    ret = inspect.signature(obj).return_annotation
    if ret not in (inspect.Signature.empty, None, "None"):
        assert re.search(r"(Returns|Yields)\n\s*-+", doc), f"{qualname}: no 'Returns' section"
    src = inspect.getsource(obj)
    if re.search(r"^\s+raise [A-Z]", src, re.M):
        assert re.search(r"Raises\n\s*-+", doc), f"{qualname}: raises but has no 'Raises' section"


@pytest.mark.parametrize("modname", CHAPTER_MODULES)
def test_chapter_design_and_conditions_cite_their_equations(modname):
    mod = importlib.import_module(modname)
    for name in ("design", "conditions"):
        doc = inspect.getdoc(getattr(mod, name))
        assert EQUATION.search(doc), f"{modname}.{name}: cites no thesis equation or section"
        assert "Raises" in doc or name == "conditions", f"{modname}.{name}: no 'Raises' section"
