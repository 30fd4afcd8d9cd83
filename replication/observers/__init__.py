"""Observer designs, one module per system class, on one design core.

The design core (:mod:`.core`) holds the algorithm shared by Chapters 2–6; each chapter
module holds only its :class:`~.spec.Spec` and thin ``design``/``conditions`` functions
for users.  :data:`SPECS` maps each CLI KIND to its spec; the CLI's list of kinds comes
from it.

========================  =======  ============================================
KIND                      chapter  module
========================  =======  ============================================
``darouach``              2        :mod:`replication.observers.darouach` (§2.2.3)
``neutral``               3        :mod:`replication.observers.neutral`
``unknown-input``         4        :mod:`replication.observers.unknown_input`
``lipschitz``             5        :mod:`replication.observers.lipschitz`
``descriptor``            6        :mod:`replication.observers.descriptor`
========================  =======  ============================================
"""

from __future__ import annotations

from . import darouach, descriptor, lipschitz, neutral, unknown_input
from .core import conditions, design, exact_design
from .record import ObserverDesign, Verification
from .spec import Skeleton, Spec
from .stabilisation import GivenZ2, PolePlacement, Stabilisation

__all__ = [
    "SPECS",
    "design",
    "conditions",
    "exact_design",
    "ObserverDesign",
    "Verification",
    "Spec",
    "Skeleton",
    "Stabilisation",
    "PolePlacement",
    "GivenZ2",
]

#: KIND → spec, in thesis order
SPECS: dict[str, Spec] = {
    s.kind: s for s in (darouach.SPEC, neutral.SPEC, unknown_input.SPEC, lipschitz.SPEC, descriptor.SPEC)
}
