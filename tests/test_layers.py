"""The import rules of ARCHITECTURE.md ("Folders and what may import what"), checked on the source: every
``import`` and ``from … import`` of the two packages, at module level or inside a function, read with
``ast`` (nothing is imported), is mapped to the area of the importing module and of the imported one,
and must be an arrow the table below allows.  A circle or an arrow back up (the design core reading an
example, a figure recomputing what an example computed) fails with the modules that make it."""
import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]

#: the leaf modules of replication/ that every area may use: data, numbers, errors, validation
BASE = {"tolerances", "errors", "lazy", "formatting", "linalg", "systems", "domain", "conditions", "direct",
        "planted", "random_systems", "inputs", "outputs", "interop", "realisation"}
#: area -> the other areas it may import (itself always)
ALLOWED = {
    "symbolic": set(),
    "base": set(),
    "simulate": {"base"},
    "observers": {"base", "simulate"},
    "families": {"base", "simulate", "observers"},
    "evaluation": {"base", "simulate", "observers"},
    "claims": {"base", "symbolic"},
    "examples": {"base", "simulate", "observers", "families", "evaluation", "claims", "symbolic"},
    "figures": {"base"},
    "app": {"base", "simulate", "observers", "families", "evaluation", "claims", "examples", "figures", "symbolic"},
}
#: module -> why it may import upwards for now (each a benchmark that times a chapter's data where the
#: code it times lives; its place is beside replication/bench.py).  An entry whose module is gone fails.
KNOWN_UPWARD = {
    "replication.observers.lipschitz_bench": "times Chapter 5's LMI on the robot of examples/ch5_lipschitz",
    "replication.simulate.bench_pmsm": "times the integrators on the drive of examples/ch4_drive",
}


def area(module: str) -> str:
    """The area of a dotted module name: a folder of replication/, ``base``, ``symbolic`` or ``app`` (the
    command line, the pipeline, the report, the campaign and the benchmarks)."""
    parts = module.split(".")
    if parts[0] == "symbolic":
        return "symbolic"
    if len(parts) == 1:
        return "app"  # the package __init__: its exports are loaded lazily, from anywhere
    if module == "replication.figures.data":
        return "base"  # the per-figure dataclasses: the contract examples fill and figures read (numpy only)
    if parts[1] in ("simulate", "observers", "families", "claims", "examples", "figures"):
        return parts[1]
    if parts[1] == "evaluation":
        return "evaluation"  # §7.2's comparison of observers under simulation: a library above both
    return "base" if parts[1] in BASE else "app"


def source_modules() -> dict[str, pathlib.Path]:
    out = {}
    for pkg in ("replication", "symbolic"):
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


MODULES = source_modules()


def imported_modules(module: str, path: pathlib.Path) -> set[str]:
    """The modules of the two packages that ``module`` imports (``from . import x`` names module x)."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            subs = [f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in MODULES]
            found |= set(subs) if subs and len(subs) == len(node.names) else {target, *subs}
    return {m for m in found if m.split(".")[0] in ("replication", "symbolic")}


def forbidden(module: str, targets) -> list[str]:
    """The imports of ``module`` (dotted names ``targets``) that the table does not allow."""
    bad = []
    src = area(module)
    for target in sorted(targets):
        dst = area(target)
        if target == "replication" and src != "app":
            bad.append(f"{module} -> replication (import the module that defines the name)")
        elif dst != src and dst not in ALLOWED[src] and module not in KNOWN_UPWARD:
            bad.append(f"{module} ({src}) -> {target} ({dst})")
    return bad


def violations() -> list[str]:
    return [v for module, path in MODULES.items() for v in forbidden(module, imported_modules(module, path))]


def test_every_import_is_an_allowed_arrow():
    assert not violations(), "\n".join(violations())


def test_the_areas_cover_the_packages():
    assert {area(m) for m in MODULES} <= set(ALLOWED)
    assert area("replication.observers.core") == "observers" and area("replication.linalg") == "base"
    assert area("replication.examples.appb.draws") == "examples" and area("replication.pipeline") == "app"
    assert area("replication.figures.data") == "base" and area("replication.figures.fig1_3") == "figures"


@pytest.mark.parametrize("module", sorted(KNOWN_UPWARD))
def test_each_known_upward_import_still_exists(module):
    assert module in MODULES, f"{module} is gone: delete its KNOWN_UPWARD entry"
    ups = [t for t in imported_modules(module, MODULES[module])
           if area(t) != area(module) and area(t) not in ALLOWED[area(module)]]
    assert ups, f"{module} no longer imports upwards: delete its KNOWN_UPWARD entry"


def test_the_rules_have_no_circle():
    # the table itself is a partial order: no area may reach itself through others
    def reach(a, seen=()):
        for b in ALLOWED[a]:
            if b in seen:
                continue
            yield b
            yield from reach(b, (*seen, b))
    assert all(a not in set(reach(a)) for a in ALLOWED)


def test_arrows_back_up_are_found():
    assert forbidden("replication.observers.core", ["replication.examples.ch4_pmsm", "replication.linalg"]) == [
        "replication.observers.core (observers) -> replication.examples.ch4_pmsm (examples)"]
    assert forbidden("replication.figures.fig4_3", ["replication.simulate.pmsm"])
    assert forbidden("symbolic.ch3_theorem2", ["replication.linalg"])
    assert forbidden("replication.linalg", ["replication"])
    assert not forbidden("replication.examples.ch4_pmsm", ["replication.observers.core", "replication.claims"])
