"""The campaign's constructions: a planted system, or one with an existence condition
broken on purpose (the "families" of ``CAMPAIGN.json``).

* ``planted``: an observer exists by construction (:meth:`.base.Family.draw_planted`);
* ``hidden-stable``: the same with an extra decoupled, unmeasured, stable mode in z (a
  fixed mode of N22 by construction);
* ``hidden-input``: solvability (Theorem 2, Condition 1) fails by construction;
* ``hidden-mode``: solvability holds, detectability fails (an unstable, unmeasured mode in z);
* ``axis`` / ``near-axis``: the same with the mode on, or within 1e-8 of, the imaginary
  axis (the answer must be reported as unreliable or settled exactly, never guessed).

A KIND adds its own in :attr:`.base.Family.extra_constructions` (Chapter 5's ``lmi-gamma``).
Each construction is a function ``(src, family, name) -> Case``.
"""

from __future__ import annotations

import numpy as np

from .. import planted
from .blocks import blockdiag, draw_axis_block, draw_unstable_block
from .case import Case

__all__ = ["NEAR_AXIS_MODES", "COMMON", "planted_case", "hidden_stable", "hidden_input", "hidden_mode"]

#: the near-axis modes: within 1e-8 of the imaginary axis (the issue's "within 1e-8"),
#: well inside NEAR_AXIS_RTOL = 1e-7, so a floating-point decision must not be trusted
NEAR_AXIS_MODES = (-5e-9, 5e-9, -1e-9, 1e-9)


def planted_case(src, family, name: str) -> Case:
    """``planted``: the family's planted draw itself.

    Parameters
    ----------
    src : source
    family : Family
    name : str

    Returns
    -------
    Case
    """
    return family.draw_planted(src)


def hidden_stable(src, family, name: str, base: Case | None = None) -> Case:
    """``hidden-stable``: a decoupled, unmeasured mode −1, −2 or −3 added to z (a fixed mode of N22).

    Parameters
    ----------
    src : source
    family : Family
    name : str
    base : Case, optional
        The planted case to extend (default: drawn).

    Returns
    -------
    Case
    """
    base = family.draw_planted(src) if base is None else base
    blk = np.array([[-float(src.integer(1, 3))]])
    return Case(
        base.kind,
        name,
        planted.with_hidden_mode(base.system, blk),
        base.r_tilde,
        base.expect,
        blockdiag(base.planted_N22, blk),
        base.redundant,
        (),
        None,
        {**base.extra, "mode_block": blk},
    )


def hidden_input(src, family, name: str) -> Case:
    """``hidden-input``: z gains a state driven by a free, unmeasured signal (solvability fails).

    Parameters
    ----------
    src : source
    family : Family
    name : str

    Returns
    -------
    Case
    """
    base = family.draw_planted(src)
    return Case(
        base.kind,
        name,
        planted.with_hidden_input(base.system),
        base.r_tilde,
        "solvability",
        None,
        base.redundant,
        (),
        None,
        base.extra,
    )


def _unstable(src):
    return draw_unstable_block(src), "detectability"


def _axis(src):
    return draw_axis_block(src), "unreliable"


def _near_axis(src):
    return np.array([[NEAR_AXIS_MODES[src.integer(0, len(NEAR_AXIS_MODES) - 1)]]]), "unreliable"


#: the block of each hidden-mode construction and what it guarantees
_MODE_BLOCKS = {"hidden-mode": _unstable, "axis": _axis, "near-axis": _near_axis}


def hidden_mode(src, family, name: str) -> Case:
    """``hidden-mode`` / ``axis`` / ``near-axis``: a decoupled, unmeasured mode in z that is
    unstable, on the imaginary axis, or within 1e-8 of it.

    Parameters
    ----------
    src : source
    family : Family
    name : str
        One of "hidden-mode", "axis", "near-axis".

    Returns
    -------
    Case
    """
    base = family.draw_planted(src)
    blk, expect = _MODE_BLOCKS[name](src)
    N22 = None if base.planted_N22 is None else blockdiag(base.planted_N22, blk)
    return Case(
        base.kind,
        name,
        planted.with_hidden_mode(base.system, blk),
        base.r_tilde,
        expect,
        N22,
        base.redundant,
        (),
        None,
        {**base.extra, "mode_block": blk},
    )


#: the constructions every KIND draws, in the order of the campaign's seeds
COMMON = {
    "planted": planted_case,
    "hidden-stable": hidden_stable,
    "hidden-input": hidden_input,
    "hidden-mode": hidden_mode,
    "axis": hidden_mode,
    "near-axis": hidden_mode,
}
