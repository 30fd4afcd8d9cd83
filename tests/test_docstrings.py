"""The public API is documented (numpydoc), as python-control enforces for its own
(``control/tests/docstrings_test.py``): the test walks the packages ``replication`` and ``symbolic``
itself (every module whose dotted name has no part starting with ``_``), and every public module
declares ``__all__``; every public function or class of an ``__all__`` has a docstring; every
public function documents each of its parameters under "Parameters", has "Returns" when it
returns something and "Raises" when it raises on purpose; the chapter modules' design and
conditions functions cite the thesis equations they implement.

``UNDOCUMENTED`` lists what the walk found missing when it replaced the hand-written list of 34
modules (issue 19), in modules other engineers were changing at the time.  Each entry is an
expected failure (strict: documenting one fails the test until its entry is deleted), so the list
only shrinks and nothing new joins it."""
import importlib
import inspect
import pkgutil
import re

import pytest

import replication
import symbolic
from replication.observers import SPECS

PACKAGES = (replication, symbolic)


def public_modules() -> list[str]:
    """Every module of the two packages whose dotted name has no ``_private`` part (nor ``__main__``)."""
    names = []
    for pkg in PACKAGES:
        names.append(pkg.__name__)
        for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
            if not any(part.startswith("_") for part in m.name.split(".")):
                names.append(m.name)
    return sorted(names)


MODULES = public_modules()
CHAPTER_MODULES = sorted({type(s).__module__ for s in SPECS.values()})
EQUATION = re.compile(r"\(\d\.\d+[a-e]?\)|§\d")


def public_members():
    """(canonical name, object) of every function and class in a public module's ``__all__``, each once
    (an object exported by several modules is checked under the module that defines it)."""
    seen = {}
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                seen.setdefault(f"{obj.__module__}.{obj.__qualname__}", obj)
    return sorted(seen.items())


def documented_parameters(doc: str) -> str:
    m = re.search(r"Parameters\n\s*-+\n(.*?)(\n\s*(Returns|Yields|Raises|Attributes|Notes|Examples)\n\s*-+|\Z)",
                  doc, re.S)
    return m.group(1) if m else ""


def own_params(func):
    sig = inspect.signature(func)
    return [p for p in sig.parameters.values()
            if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def documentation_gaps(qualname: str, obj) -> list[str]:
    """What the numpydoc rules above find missing in the docstring of ``obj`` (empty: none)."""
    doc = inspect.getdoc(obj) or ""
    if not doc.strip():
        return [f"{qualname}: no docstring"]
    if not inspect.isfunction(obj):
        return []
    gaps = []
    params = own_params(obj)
    if params:
        section = documented_parameters(doc)
        missing = [p.name for p in params if not re.search(rf"(^|\n|, ){re.escape(p.name)}\b", section)]
        if not section:
            gaps.append(f"{qualname}: no 'Parameters' section")
        elif missing:
            gaps.append(f"{qualname}: parameters not documented: {missing}")
    ret = inspect.signature(obj).return_annotation
    if ret not in (inspect.Signature.empty, None, "None") and not re.search(r"(Returns|Yields)\n\s*-+", doc):
        gaps.append(f"{qualname}: no 'Returns' section")
    if re.search(r"^\s+raise [A-Z]", inspect.getsource(obj), re.M) and not re.search(r"Raises\n\s*-+", doc):
        gaps.append(f"{qualname}: raises but has no 'Raises' section")
    return gaps


#: canonical names (module.qualname) whose docstrings the walk found incomplete (see the module docstring)
UNDOCUMENTED: frozenset[str] = frozenset({
    "replication.bench.claims_timing", "replication.bench.cli_design_scaling", "replication.bench.design_scaling",
    "replication.bench.main", "replication.bench.replicate_timing", "replication.campaign_report.campaign_section",
    "replication.campaign_report.load_campaign", "replication.claims.derivations.agreements",
    "replication.direct.descriptor_direct", "replication.direct.linear_direct", "replication.direct.neutral_direct",
    "replication.direct.unknown_input_direct", "replication.direct.unknown_input_equations",
    "replication.examples.ch2_darouach.lemma_campaign", "replication.examples.ch2_darouach.lemma_claims",
    "replication.examples.ch3_neutral.design_claims", "replication.examples.ch3_neutral.findings",
    "replication.examples.ch3_neutral.neutral_chain_root", "replication.examples.ch3_neutral.plant_simulation",
    "replication.examples.ch3_neutral.rho_of", "replication.examples.ch3_neutral.run",
    "replication.examples.ch3_neutral.system", "replication.examples.ch3_neutral.theorem_campaign",
    "replication.examples.ch3_neutral.theorem_claims", "replication.examples.ch3_neutral.thesis_design",
    "replication.examples.ch3_neutral.u", "replication.examples.ch4_theorems.model_claims",
    "replication.examples.ch4_theorems.special_case_claims", "replication.examples.ch4_theorems.theorem_campaign",
    "replication.examples.ch4_theorems.theorem_claims", "replication.examples.ch5_lipschitz.condition3_residual",
    "replication.examples.ch5_lipschitz.without_switching", "replication.examples.ch6_seventh_order.corollary_campaign",
    "replication.examples.ch6_seventh_order.corollary_claims", "replication.examples.ch6_seventh_order.d_unknown",
    "replication.examples.ch6_seventh_order.design_claims", "replication.examples.ch6_seventh_order.findings",
    "replication.examples.ch6_seventh_order.fmt_system", "replication.examples.ch6_seventh_order.plant_simulation",
    "replication.examples.ch6_seventh_order.run", "replication.examples.ch6_seventh_order.standing_counterexample",
    "replication.examples.ch6_seventh_order.system", "replication.examples.ch6_seventh_order.theorem_campaign",
    "replication.examples.ch6_seventh_order.theorem_claims", "replication.examples.ch6_seventh_order.thesis_design",
    "replication.examples.ch6_seventh_order.u", "replication.figures.error_trajectories.plot_error_trajectories",
    "replication.figures.error_trajectories.plot_full_simulation", "replication.figures.fig1_1.make",
    "replication.figures.fig1_2.make", "replication.figures.fig1_5.make", "replication.figures.fig1_6.make",
    "replication.figures.fig2_1.make", "replication.figures.fig2_2.make", "replication.figures.fig2_3.make",
    "replication.figures.fig2_4.make", "replication.figures.fig2_5.make", "replication.figures.fig2_9.make",
    "replication.figures.fig4_1.make", "replication.figures.figC_1.draw_loop", "replication.figures.figC_1.make",
    "replication.figures.figC_3.make", "replication.figures.index.status_of", "replication.figures.make",
    "replication.figures.pmsm_plots.fig4_2", "replication.figures.pmsm_plots.fig4_3",
    "replication.figures.pmsm_plots.fig4_4", "replication.figures.pmsm_plots.fig4_5",
    "replication.figures.pmsm_plots.fig4_6", "replication.figures.pmsm_plots.fig4_7",
    "replication.figures.pmsm_plots.fig4_8", "replication.figures.style.add_collected",
    "replication.figures.style.pdf_path", "replication.figures.style.save", "replication.figures.style.svg_path",
    "replication.figures.style.take_collected", "replication.random_systems.descriptor",
    "replication.random_systems.full_row_rank", "replication.random_systems.functional",
    "replication.random_systems.neutral", "replication.random_systems.unknown_input",
    "replication.random_systems.unknown_input_system", "replication.simulate.sliding.hold_off_surfaces",
    "replication.simulate.sliding.simulate_sliding", "replication.simulate.sliding.solve_sign_inclusion",
    "symbolic.appa_srm.convergence_pair", "symbolic.appa_srm.error_function_sign", "symbolic.appa_srm.position_error",
    "symbolic.appa_srm.sliding_dynamics", "symbolic.appa_srm.steps", "symbolic.appa_srm.velocity_error",
    "symbolic.appa_srm.velocity_error_reduced", "symbolic.ch2_darouach.family", "symbolic.ch2_darouach.steps",
    "symbolic.ch2_functional_observer.steps", "symbolic.ch3_error_dynamics.steps", "symbolic.ch3_theorem2.family",
    "symbolic.ch3_theorem2.random_family", "symbolic.ch3_theorem2.steps", "symbolic.ch3_theorem2.tilde_cond1",
    "symbolic.ch4_error_dynamics.steps", "symbolic.ch4_theorems.family", "symbolic.ch4_theorems.random_family",
    "symbolic.ch4_theorems.steps", "symbolic.ch5_lmi.steps", "symbolic.ch5_observer.pi_family",
    "symbolic.ch5_observer.steps", "symbolic.ch6_corollaries.special_case_1",
    "symbolic.ch6_corollaries.special_case_1_literal", "symbolic.ch6_corollaries.special_case_2",
    "symbolic.ch6_corollaries.steps", "symbolic.ch6_error_dynamics.steps", "symbolic.ch6_theorem2.family",
    "symbolic.ch6_theorem2.printed_6_48_lhs", "symbolic.ch6_theorem2.printed_cond2_lhs",
    "symbolic.ch6_theorem2.random_family", "symbolic.ch6_theorem2.steps", "symbolic.modules_of", "symbolic.run_all",
    "symbolic.run_modules",
})

MEMBERS = public_members()


def test_the_module_walk_finds_every_public_module():
    assert {"replication", "replication.observers.neutral", "replication.observers.descriptor",
            "replication.figures.fig1_1", "replication.examples.ch4_pmsm", "symbolic.ch3_theorem2"} <= set(MODULES)
    assert not [m for m in MODULES if "._" in m], "private modules are not public API"
    assert len(MODULES) > 120 and len(MEMBERS) > 300


def test_the_undocumented_list_names_only_public_members():
    assert UNDOCUMENTED <= {q for q, _ in MEMBERS}, sorted(UNDOCUMENTED - {q for q, _ in MEMBERS})


@pytest.mark.parametrize("modname", MODULES)
def test_public_module_declares_all_and_every_name_exists(modname):
    mod = importlib.import_module(modname)
    names = getattr(mod, "__all__", None)
    assert names is not None, f"{modname} has no __all__"
    assert isinstance(names, (list, tuple)) and all(isinstance(n, str) for n in names), f"{modname}.__all__"
    assert len(set(names)) == len(names), f"{modname}.__all__ repeats {[n for n in names if names.count(n) > 1]}"
    missing = [n for n in names if not hasattr(mod, n)]
    assert not missing, f"{modname}.__all__ names what the module does not have: {missing}"


@pytest.mark.parametrize("qualname,obj", [
    pytest.param(q, o, marks=pytest.mark.xfail(strict=True, reason="issue 19: found undocumented by the module walk"))
    if q in UNDOCUMENTED else (q, o) for q, o in MEMBERS], ids=[q for q, _ in MEMBERS])
def test_public_name_is_documented(qualname, obj):
    gaps = documentation_gaps(qualname, obj)
    assert not gaps, "; ".join(gaps)


@pytest.mark.parametrize("modname", CHAPTER_MODULES)
def test_chapter_design_and_conditions_cite_their_equations(modname):
    mod = importlib.import_module(modname)
    for name in ("design", "conditions"):
        doc = inspect.getdoc(getattr(mod, name))
        assert EQUATION.search(doc), f"{modname}.{name}: cites no thesis equation or section"
        assert "Raises" in doc or name == "conditions", f"{modname}.{name}: no 'Raises' section"


if __name__ == "__main__":
    # `python tests/test_docstrings.py`: the current gaps, as the UNDOCUMENTED literal (for a module that
    # moved: its entries move with it; a new gap is documented, not listed)
    names = sorted(q for q, o in MEMBERS if documentation_gaps(q, o))
    lines, line = [], "   "
    for q in names:
        if len(line) + len(q) + 4 > 120:
            lines.append(line)
            line = "   "
        line += f' "{q}",'
    print("UNDOCUMENTED: frozenset[str] = frozenset({\n" + "\n".join([*lines, line]) + "\n})")
