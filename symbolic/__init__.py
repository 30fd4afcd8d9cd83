"""Symbolic and exact verification of the derivations of N. Nikraz (2008), Chapters 2-6.

``run_all()`` returns one ``Step`` per derivation or theorem step, ordered by chapter and
equation. Each module holds the steps of one derivation; ``python -m symbolic`` prints them.
"""

from __future__ import annotations

from ._core import STATUSES, Step

__all__ = ["Step", "STATUSES", "run_all", "run_modules", "modules_of", "MODULES", "STEP_IDS"]

MODULES = (
    "ch2_functional_observer",
    "ch2_darouach",
    "ch3_error_dynamics",
    "ch3_theorem2",
    "ch4_error_dynamics",
    "ch4_theorems",
    "ch5_observer",
    "ch5_lmi",
    "ch6_error_dynamics",
    "ch6_theorem2",
    "ch6_corollaries",
    "appa_srm",
)

#: module -> the ids of its steps, in the order it returns them.  A caller that runs only some
#: modules (the claims of one chapter) still knows every step id, so a step
#: that mentions another chapter's step (ch3's (3.26)-(3.30) cites ch6.eq_6_26_6_29) is written
#: the same as in a full run.  tests/test_symbolic.py checks it against run_all().
STEP_IDS = {
    "ch2_functional_observer": ("ch2.error_dynamics", "ch2.functional_error", "ch2.closed_loop"),
    "ch2_darouach": ("ch2.darouach_2_32_2_35", "ch2.darouach_lemma1"),
    "ch3_error_dynamics": (
        "ch3.error_dynamics",
        "ch3.sliding_surface",
        "ch3.error_partition",
        "ch3.sliding_dynamics",
        "ch3.thm1_reaching_bound",
    ),
    "ch3_theorem2": (
        "ch3.eq_3_26_3_30",
        "ch3.eq_3_31_3_40",
        "ch3.equiv_3_24_3_41",
        "ch3.eq_3_43_3_50",
        "ch3.equiv_3_25_3_51",
        "ch3.eq_3_55_3_62",
        "ch3.example_P",
    ),
    "ch4_error_dynamics": ("ch4.error_dynamics", "ch4.sliding_dynamics"),
    "ch4_theorems": ("ch4.eq_4_24_4_44", "ch4.thm2", "ch4.thm3", "ch4.reduction_4_51", "ch4.reduction_4_52"),
    "ch5_observer": (
        "ch5.error_dynamics",
        "ch5.eq_5_31_5_37",
        "ch5.eq_5_38_5_40",
        "ch5.eq_5_41_5_42",
        "ch5.eq_5_43_5_47",
    ),
    "ch5_lmi": ("ch5.lyapunov", "ch5.lmi_5_20"),
    "ch6_error_dynamics": (
        "ch6.error_dynamics",
        "ch6.sliding_surface",
        "ch6.error_partition",
        "ch6.sliding_dynamics",
        "ch6.thm1_reaching_bound",
    ),
    "ch6_theorem2": (
        "ch6.Au",
        "ch6.eq_6_26_6_29",
        "ch6.eq_6_30_6_41",
        "ch6.eq_6_42_6_47",
        "ch6.equiv_6_23_6_48",
        "ch6.eq_6_49_6_51",
        "ch6.cond2_equiv",
        "ch6.cond2_printed",
        "ch6.eq_6_55_6_57",
        "ch6.thm2_iff",
    ),
    "ch6_corollaries": ("ch6.cor1", "ch6.cor1_printed", "ch6.cor2", "ch6.cor3"),
    "appa_srm": (
        "appa.position_error",
        "appa.velocity_error",
        "appa.velocity_error_reduced",
        "appa.convergence_pair",
        "appa.sliding_dynamics",
        "appa.error_function_sign",
    ),
}


def modules_of(chapters) -> tuple[str, ...]:
    """The modules whose steps belong to ``chapters`` (chapter ids such as "ch3"), in MODULES order."""
    wanted = set(chapters)
    return tuple(m for m in MODULES if m.split("_", 1)[0] in wanted)


def run_modules(names) -> list[Step]:
    """The steps of the modules ``names``, in the order given.

    Raises
    ------
    KeyError
        A name that is not in :data:`MODULES`.
    ModuleNotFoundError
        A module of :data:`MODULES` that cannot be imported (renamed or removed): a registered
        derivation never vanishes from the report silently.
    """
    import importlib

    unknown = [name for name in names if name not in MODULES]
    if unknown:
        raise KeyError(f"symbolic: no module {', '.join(unknown)} in MODULES ({', '.join(MODULES)})")
    out: list[Step] = []
    for name in names:
        mod = importlib.import_module(f"{__name__}.{name}")
        out.extend(mod.steps())
    return out


def run_all() -> list[Step]:
    """Every step, ordered by chapter and equation."""
    return run_modules(MODULES)
