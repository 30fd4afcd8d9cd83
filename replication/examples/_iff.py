"""The chapters' "iff" campaigns, keyed on the spec's named conditions, not on their labels.

Every chapter's Theorem 2 (Lemma 1 in §2.2.3) has the same shape: a printed solvability
condition and a printed detectability condition, each with the form the design algorithm
decides (:attr:`~replication.observers.spec.Spec.thesis_labels`,
:attr:`~replication.observers.spec.Spec.deciding_labels`), and possibly further printed,
equivalent or corrected forms.  :class:`TheoremConditions` looks them up by
:class:`~replication.conditions.Role` and :class:`~replication.conditions.Form`, and
:func:`theorem_record` makes the three comparisons every chapter's campaign makes against
the KIND's direct oracle (:meth:`replication.families.Family.direct`).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..conditions import Condition, Form, Role
from ..observers import core

__all__ = ["TheoremConditions", "theorem_record"]


@dataclass(frozen=True)
class TheoremConditions:
    """A spec's existence conditions on one system, by role and form.

    Attributes
    ----------
    spec : Spec
    conditions : tuple of Condition
    """

    spec: object
    conditions: tuple

    @classmethod
    def of(cls, spec, system, **options) -> TheoremConditions:
        """:func:`replication.observers.core.conditions` of ``system``, keyed.

        Parameters
        ----------
        spec : Spec
        system : object
        **options
            Passed on (``exact``, ``rtol``).

        Returns
        -------
        TheoremConditions
        """
        return cls(spec, tuple(core.conditions(spec, system, **options)))

    def _labelled(self, label: str) -> Condition:
        found = [c for c in self.conditions if c.label == label]
        if len(found) != 1:
            raise KeyError(f"{self.spec.kind}: {len(found)} conditions named {label}")
        return found[0]

    def printed(self, role: Role) -> Condition:
        """The theorem's condition of ``role`` as printed ((3.24), (4.45), ...)."""
        return self._labelled(self.spec.thesis_labels[role])

    def deciding(self, role: Role) -> Condition:
        """The form of ``role`` the design decides ((3.41), (4.41), ...)."""
        return self._labelled(self.spec.deciding_labels[role])

    def other(self, role: Role, form: Form) -> Condition:
        """The one condition of ``role`` in ``form`` that is not the theorem's printed one (a
        printed step of the proof, an equivalent form, a corrected form).

        Raises
        ------
        KeyError
            None or more than one (the lookup would be ambiguous).
        """
        theorem = self.spec.thesis_labels[role]
        found = [c for c in self.conditions if c.role is role and c.form is form and c.label != theorem]
        if len(found) != 1:
            raise KeyError(
                f"{self.spec.kind}: {len(found)} {form.name.lower()} {role.name.lower()} conditions "
                "besides the theorem's"
            )
        return found[0]


def theorem_record(named: TheoremConditions, direct_solution, r_tilde: int) -> dict:
    """The comparisons of a chapter's Theorem 2 campaign on one system.

    Parameters
    ----------
    named : TheoremConditions
    direct_solution : replication.direct.DirectSolution
        The KIND's oracle on the same system.
    r_tilde : int

    Returns
    -------
    dict
        ``solvability`` — the printed and the deciding solvability forms and the oracle agree;
        ``detectability`` — given printed solvability, the printed and deciding detectability
        forms agree (None without it); ``iff`` — both printed conditions hold exactly when a
        Hurwitz N22 exists (None where the oracle does not decide it: p − r̃ ≠ 1).
    """
    S, D = Role.SOLVABILITY, Role.DETECTABILITY
    solvable = named.printed(S).holds
    hurwitz = direct_solution.hurwitz_n22_exists(r_tilde)
    return dict(
        solvability=solvable == named.deciding(S).holds and solvable == direct_solution.solvable,
        detectability=(named.printed(D).holds == named.deciding(D).holds) if solvable else None,
        iff=None if hurwitz is None else (solvable and named.printed(D).holds) == hurwitz,
    )
