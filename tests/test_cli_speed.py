"""The CLI's start-up (issue 18, item 4): what ``design`` imports, checked in fresh processes.

sympy (exact arithmetic), cvxpy (the Lipschitz LMI), matplotlib (figures) and the whole of
scipy.signal cost most of a start-up; a floating-point design imports them only when it uses
them.  Times are measured by ``make bench`` (BENCH.md), not here.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: modules no floating-point design (of a kind other than lipschitz) imports
HEAVY = ("sympy", "cvxpy", "matplotlib", "scipy.stats", "scipy.signal.windows")


def _run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)


def _loaded(names) -> str:
    """Code printing, on the last line of stderr, which of ``names`` are in sys.modules, and
    whether scipy.signal's own ``__init__`` has run (its public names are bound)."""
    return (f"print([m for m in {tuple(names)!r} if m in sys.modules] + (['scipy.signal.__init__'] if 'scipy.signal' "
            "in sys.modules and 'place_poles' in vars(sys.modules['scipy.signal']) else []), file=sys.stderr)")


def test_importing_the_cli_imports_no_sympy_cvxpy_matplotlib_or_scipy_signal():
    p = _run("import sys; import replication.__main__, replication.design_cli, replication.observers; "
             + _loaded(HEAVY + ("scipy.signal",)))
    assert p.returncode == 0 and p.stderr.strip().splitlines()[-1] == "[]", p.stderr


@pytest.mark.parametrize("kind", ["darouach", "neutral", "unknown-input", "descriptor", "lipschitz"])
def test_a_small_design_imports_only_what_it_uses(tmp_path, kind):
    """Poles are placed by scipy.signal.place_poles, whose module is imported without the rest
    of scipy.signal (``lazy.import_deferring_package``); only the Lipschitz LMI needs cvxpy."""
    from replication import bench, campaign

    data = campaign.system_data(bench._cli_planted(kind, 8, 3).system)
    data.pop("class")
    f = tmp_path / "s.json"
    f.write_text(json.dumps(data))
    code = ("import sys; from replication.__main__ import main; import io, contextlib\n"
            "for _ in range(2):  # (the second design too: place_poles is looked up again)\n"
            "    with contextlib.redirect_stdout(io.StringIO()): "
            f"rc = main(['design', {kind!r}, '--system', {str(f)!r}])\n"
            + _loaded(HEAVY) + "; sys.exit(rc)")
    p = _run(code)
    assert p.returncode == 0, p.stderr
    expected = ["cvxpy", "scipy.stats"] if kind == "lipschitz" else []  # cvxpy imports scipy.stats itself
    assert p.stderr.strip().splitlines()[-1] == str(expected), p.stderr


def test_scipy_signal_imported_after_a_deferred_place_poles_is_the_whole_package():
    """After place_poles came from its submodule alone, ``import scipy.signal`` (anywhere) gives
    the same package as in a fresh process: the same names, the same place_poles."""
    fresh = _run("import sys, scipy.signal; print(sorted(vars(scipy.signal)), file=sys.stderr)")
    code = ("import sys, numpy as np; from replication import linalg\n"
            "linalg.place_output_injection(np.array([[0., 1], [2, 3]]), np.array([[1., 0]]), [-1, -2])\n"
            "assert 'place_poles' not in vars(sys.modules['scipy.signal'])\n"
            "import scipy.signal\n"
            "from scipy.signal import StateSpace, cont2discrete\n"
            "assert scipy.signal.place_poles is linalg._scipy_signal.place_poles is scipy.signal._ltisys.place_poles\n"
            "Ad = cont2discrete((np.array([[-1.]]), np.array([[1.]]), np.array([[1.]]), np.array([[0.]])), 0.1)[0]\n"
            "assert abs(Ad[0, 0] - np.exp(-0.1)) < 1e-15\n"
            "print(sorted(vars(scipy.signal)), file=sys.stderr)")
    deferred = _run(code)
    assert fresh.returncode == 0 and deferred.returncode == 0, deferred.stderr
    assert deferred.stderr.strip().splitlines()[-1] == fresh.stderr.strip().splitlines()[-1]

