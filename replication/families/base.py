"""What a KIND contributes beside its spec: its :class:`Family` of systems.

A family says how to build systems of its KIND that have an observer by construction
(the *planted* builders: from given blocks, and sized from a numpy Generator for the
benchmark), how the campaign draws them from a seed (:meth:`Family.draw_planted`), which
*constructions* make one existence condition fail on purpose (:mod:`.violations`), and
which independent oracle solves its Theorem 1 equations (:meth:`Family.direct`, by
Kronecker vectorisation in :mod:`replication.direct`).  Everything the campaign, the
benchmark and the property tests do per KIND goes through it; none of them reads the
KIND string.
"""

from __future__ import annotations

import numpy as np

from ..conditions import Role
from ..errors import InvalidSystem
from .blocks import draw_hurwitz, functional_gain, output_matrix
from .case import Case
from .violations import COMMON

__all__ = ["Family", "Registry"]


class Family:
    """Base class of a KIND's family (module docstring).

    Class attributes
    ----------------
    kind : str
        The KIND (a key of :data:`replication.observers.SPECS`).
    implicit : bool
        The system is in an implicit form E x' = … ((3.1), (6.2)): its equations can be
        multiplied by an invertible S (a change of equation basis).
    state_sizes : tuple of int
        The range of n the campaign draws.
    extra_constructions : dict
        Constructions of this KIND beyond the common ones (name → function(src, base, name)).
    """

    kind = ""
    implicit = False
    state_sizes = (2, 5)
    extra_constructions: dict = {}

    # ------------------------------------------------------------------ derived
    @property
    def spec(self):
        """The KIND's :class:`~replication.observers.spec.Spec`."""
        from ..observers import SPECS

        return SPECS[self.kind]

    @property
    def lmi(self) -> bool:
        """The design also needs an LMI (Role.LMI, Chapter 5's Condition C): a planted system may
        be refused by it ("any"), the design's fixed modes are not reported, and the LMI is not
        invariant under changes of basis (the Lipschitz constant changes with them)."""
        return Role.LMI in self.spec.thesis_labels

    @property
    def constructions(self) -> dict:
        """Name → construction (:mod:`.violations`) of every family this KIND draws."""
        return {**COMMON, **self.extra_constructions}

    # -------------------------------------------------------------- to override
    def planted_blocks(self, src, d: dict, redundant: bool, N22, B, C, Mg, gamma):
        """The KIND's own blocks drawn after the common ones, assembled by its planted
        builder (a :class:`~replication.planted.Planted`)."""
        raise NotImplementedError

    def sized(self, rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int):
        """A planted system of size n on standard normal blocks (the benchmark's)."""
        raise NotImplementedError

    def direct(self, system, r_tilde: int):
        """Theorem 1's equations of the KIND vectorised and solved (:mod:`replication.direct`)."""
        raise NotImplementedError

    # ------------------------------------------------------------------ defaults
    def sizes(self, src) -> tuple[int, int]:
        """(n, N): equations and states (N = n unless the KIND's E is rectangular)."""
        n = src.integer(*self.state_sizes)
        return n, n

    def shape(self, src) -> dict:
        """Sizes; with probability about 1/6 each a degenerate shape: p − r̃ = 0, r̃ = 0 or a
        square invertible L (p = number of columns of L).  k = p − r̃ is drawn before r so
        that k ≥ 2 (room for complex pairs and for movable and fixed modes together) is common.

        Parameters
        ----------
        src : source

        Returns
        -------
        dict
            shape, n, N, r, k, rt, m, q.
        """
        shape = ("general", "general", "general", "k0", "rt0", "squareL")[src.integer(0, 5)]
        n, N = self.sizes(src)
        cols = N
        k = src.integer(1, min(n, cols - 1))  # k <= n (P2 has k rows), r + k <= columns (rank [C; L])
        r = src.integer(1, cols - k)
        rt = src.integer(0, r)
        if shape == "squareL" and cols - r <= n:
            k, rt = cols - r, r
        elif shape == "k0":
            k = 0
        elif shape == "rt0":
            rt = 0
        if not self.spec.sliding:  # no sliding part: the whole L is L2 (r~ = 0), p <= n
            k, rt = (n if shape == "squareL" else src.integer(1, n)), 0
        return dict(shape=shape, n=n, N=N, r=r, k=k, rt=rt, m=src.integer(1, 2), q=src.integer(0, 2))

    def draw_planted(self, src, gamma: float | None = None) -> Case:
        """A system of the KIND with an observer by construction.

        Parameters
        ----------
        src : source
        gamma : float, optional
            Lipschitz constant (a KIND with one; default drawn).

        Returns
        -------
        Case

        Raises
        ------
        Reject
            Through ``src.reject()`` when a rank condition of the construction fails.
        """
        d = self.shape(src)
        n, N, r, k, rt, m = d["n"], d["N"], d["r"], d["k"], d["rt"], d["m"]
        red = d["k"] < d["n"] and src.integer(0, 1) == 1  # a redundant measurement about half the time
        N22 = draw_hurwitz(src, k)
        B = src.matrix(n, m)
        C = output_matrix(src, r, N)
        Mg = functional_gain(src, rt, k, r)
        try:
            pl = self.planted_blocks(src, d, red, N22, B, C, Mg, gamma)
        except (ValueError, InvalidSystem):
            src.reject()
        expect = "any" if self.lmi else "exists"
        return Case(
            self.kind, "planted", pl.system, pl.r_tilde, expect, pl.N22, red, (), pl.system, dict(shape=d["shape"])
        )

    def draw(self, src, construction: str) -> Case:
        """A system of the KIND from one of its :attr:`constructions` (before any change of basis).

        Parameters
        ----------
        src : source
        construction : str

        Returns
        -------
        Case

        Raises
        ------
        ValueError
            A construction this KIND does not have.
        Reject
            Through ``src.reject()``.
        """
        build = self.constructions.get(construction)
        if build is None:
            raise ValueError(
                f"KIND {self.kind} has no construction {construction!r} (known: {', '.join(self.constructions)})"
            )
        return build(src, self, construction)


class Registry(dict):
    """KIND → :class:`Family`, in thesis order; a missing KIND is an error naming the known ones."""

    def __missing__(self, kind):
        raise KeyError(f"no family for KIND {kind!r} (known: {', '.join(self)})")
