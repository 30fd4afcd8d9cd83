"""One family of systems per KIND, beside its spec (:data:`replication.observers.SPECS`).

A :class:`~.base.Family` holds what the campaign, the benchmark and the property tests need
of a KIND besides its design: its planted builders (an observer by construction, from
given blocks and sized), its seeded draw, its constructions that break one existence
condition on purpose (:mod:`.violations`) and its independent oracle (Theorem 1's
equations vectorised, :mod:`replication.direct`).  A new KIND touches its spec, its family
and its example only.

========================  =======  ============================================
KIND                      chapter  module
========================  =======  ============================================
``darouach``              2        :mod:`replication.families.darouach` (§2.2.3)
``neutral``               3        :mod:`replication.families.neutral`
``unknown-input``         4        :mod:`replication.families.unknown_input`
``lipschitz``             5        :mod:`replication.families.lipschitz`
``descriptor``            6        :mod:`replication.families.descriptor`
========================  =======  ============================================
"""

from __future__ import annotations

from . import darouach, descriptor, lipschitz, neutral, unknown_input
from .base import Family, Registry
from .case import Case

__all__ = ["FAMILIES", "CONSTRUCTIONS", "Case", "Family", "Registry", "family_of"]

#: KIND → family, in thesis order (the order of SPECS); a missing KIND raises KeyError naming the known ones
FAMILIES: Registry = Registry(
    (f.kind, f) for f in (darouach.FAMILY, neutral.FAMILY, unknown_input.FAMILY, lipschitz.FAMILY, descriptor.FAMILY)
)

#: every construction of any KIND, the common ones first, then each KIND's own in registry order
#: (the campaign seeds each draw with the index here: the order is part of CAMPAIGN.json)
CONSTRUCTIONS: tuple = tuple(dict.fromkeys(name for f in FAMILIES.values() for name in f.constructions))


def family_of(system) -> Family:
    """The family of a system, by its validated class (each KIND's spec names its class).

    Parameters
    ----------
    system : object

    Returns
    -------
    Family

    Raises
    ------
    TypeError
        A system of no KIND's class.
    """
    for fam in FAMILIES.values():
        if type(system) is fam.spec.system_class:
            return fam
    raise TypeError(f"no family for a system of class {type(system).__name__}")
