"""What a chapter contributes to the design core: its :class:`Spec`.

Chapters 3, 4, 5 and 6 and Darouach's design of §2.2.3 are one algorithm on differently
built matrices.  Each reduces its Theorem 1 equations to

    X Σ = Ψ            (the constraints: (3.38)/(3.39), (4.29c)/(4.38c), (5.38), (6.34)/(6.35), (2.41))
    N = Λ − X Φ        (the observer matrix: (3.29), (4.29a,b)/(4.38a,b), (5.33)–(5.36), (6.28), (2.34))

where X collects the unknown gains column-block-wise.  A chapter's spec says

* how to build Σ, Ψ, Λ, Φ from its system (:meth:`Spec.skeleton`);
* the names and widths of the column blocks of X (:meth:`Spec.unknowns`);
* how the observer matrices are assembled from N and the blocks of X, with the chapter's
  own sign conventions (:meth:`Spec.assemble`);
* its Theorem 1 residuals as label → terms (:meth:`Spec.residual_terms`);
* its existence conditions in their printed forms (:meth:`Spec.printed_conditions`), each
  with its role; the core evaluates the deciding forms itself;
* its stabilisation strategy for Z2 (:meth:`Spec.strategy`: pole placement by default,
  an LMI in Chapter 5);
* its conventions: the sign of the error e (ẑ − z in Chapters 3 and 6, z − ẑ in
  Chapters 2, 4 and 5) and of a stabilising sliding gain Γ1.

Everything else — partition of L, the general solution, F and G, pole placement,
assembly of N, the mapping back from Q z to z, the self-verification and the refusals —
is the core's (:mod:`replication.observers.core`) and exists once.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..conditions import Role
from .stabilisation import PolePlacement

__all__ = ["Skeleton", "Spec", "COMMON_LEGEND", "difference_equations"]


@dataclass(frozen=True)
class Skeleton:
    """Σ, Ψ, Λ, Φ of a chapter, in floating point or exact arithmetic.

    Attributes
    ----------
    Sigma : (k, m) matrix
    Psi : (p, m) matrix
    Lam : (p, p) matrix
    Phi : (k, p) matrix
    extras : dict
        Anything the spec needs later (A_u, D, the map from X to P, ...).
    """

    Sigma: object
    Psi: object
    Lam: object
    Phi: object
    extras: dict = field(default_factory=dict)


class Spec:
    """Base class of a chapter's spec (see the module docstring).

    Class attributes
    ----------------
    kind : str
        The CLI KIND.
    chapter : str
        Chapter id ("ch3", ...).
    system_class : type
        The validated system class of :mod:`replication.systems`.
    error_sign : int
        +1 when e = ẑ − z (Ch. 3, 6), −1 when e = z − ẑ (Ch. 2, 4, 5).
    gamma_sign : int
        Γ1 = gamma_sign · sliding_gain · I is the stabilising choice: −1 in Ch. 3, 6
        ((3.21a): ė_y = … + Γ1 sgn e_y), +1 in Ch. 4, 5 ((4.21a): ė_y = … − Γ1 sgn e_y).
    sliding : bool
        False for an observer without sliding part (§2.2.3): r̃ = 0.
    thesis_labels : dict[Role, str]
        The thesis' printed condition for each role (named in refusals).
    deciding_labels : dict[Role, str]
        The label the core gives to the form it evaluates for each role.
    n22_label : str
        How messages name N22 = F22 − Z2 G2 in this chapter.
    observer_names : tuple of str
        The observer matrices under the chapter's names, in output order.
    feedthrough : str
        The name of the matrix with ẑ = ξ + (feedthrough) y (M in Ch. 3, 6; E in Ch. 2, 4, 5).
    input_channels : tuple of (str, str)
        (input name, matrix name) of the observer's linear part, in order.
    input_forms : tuple of (tuple of str, str)
        The system file's forms: (the matrices' keys, the ``system_class`` factory that
        takes them); the first form whose first key is present is used.
    scalar_keys : tuple of str
        Required numbers of the system file passed to the factory (γ of Chapter 5).
    surface_name : str or None
        The thesis' own name of the sliding-surface selector [I 0] when the chapter has
        no other matrix of that name ("K" in Ch. 3 and 6; in Ch. 4 and 5 K is J − N E).
    error_definition : str
        e as the chapter defines it, with its equation number.
    observer_equations : tuple of str
        The observer as printed, written with the keys of the design's ``observer``
        (the state equation with its switching term, the estimate ẑ), with equation numbers.
    surface_equation : str
        The sliding variable e_y computed from what the observer knows, and the surface.
    error_dynamics : str
        The error equation in the partitioned coordinates, with the sign of Γ1.
    reaching_label : str
        Theorem 1's reaching condition e_yᵀ e_y' < −η |e_y| in this chapter ("(3.20)", …).
    legend_entries : dict[str, tuple[str, str]]
        The chapter's own observer matrices: key → (role, the equation it enters).
    no_discrete_form : str
        Empty when the chapter's algebra carries over to discrete time (a system with
        ``dt``: the same Theorem 1, N22 Schur; ARCHITECTURE.md); otherwise why it does not
        (the refusal's message).
    """

    kind = ""
    chapter = ""
    title = ""
    system_class = None
    error_sign = +1
    gamma_sign = -1
    sliding = True
    thesis_labels: dict = {}
    deciding_labels: dict = {}
    n22_label = "N22 = F22 - Z2 G2"
    observer_names: tuple = ()
    feedthrough = "M"
    input_channels: tuple = ()
    surface_name: str | None = None
    exposed_extras: tuple = ()
    input_forms: tuple = ()
    scalar_keys: tuple = ()
    error_definition = ""
    observer_equations: tuple = ()
    surface_equation = ""
    error_dynamics = ""
    reaching_label = ""
    legend_entries: dict = {}
    no_discrete_form = ""

    # -------------------------------------------------------------- to override
    def unknowns(self, system) -> list[tuple[str, int]]:
        """(name, width) of the column blocks of X, left to right."""
        raise NotImplementedError

    def skeleton(self, system, L, ops, **options) -> Skeleton:
        """Σ, Ψ, Λ, Φ for the functional ``L`` (already partitioned, L = [L1; L2])."""
        raise NotImplementedError

    def assemble(self, system, N, X: dict, ops, sk: Skeleton, L) -> dict:
        """The chapter's observer matrices (other than N) from N and the blocks of X,
        in the coordinates of ``L`` (the core maps them back)."""
        raise NotImplementedError

    def residual_terms(self, system, m: dict) -> dict:
        """Theorem 1's equations as label → :class:`~.record.Residual` (terms whose sum
        must vanish, each a tuple of factors, and the equation's unit)."""
        raise NotImplementedError

    def printed_conditions(self, system, part, *, exact: bool, rtol) -> list:
        """Theorem 2 (and 3) in the printed forms, each a Condition with its role and form."""
        raise NotImplementedError

    # ------------------------------------------------------------ defaults
    def sigma_scale(self, system, sk: Skeleton) -> float | None:
        """The size of the data Σ is built from, for its rank tolerance (None: σ_1(Σ) itself).

        Needed where Σ carries a projector that can vanish (Ch. 2, 4, 5: Σ is the data
        times I − L⁺L, which is zero for a square invertible L)."""
        return None

    def sigma_blocks(self, system) -> tuple[tuple[str, float], ...]:
        """(name, norm) of the data blocks Σ is built from whose units the user chooses
        (time, unknown-input units), for the scale check of ``core`` (default: none)."""
        return ()

    def strategy(self, system, *, poles=None, **options):
        """The chapter's stabilisation strategy for Z2 (default: pole placement)."""
        return PolePlacement(poles)

    def strategy_conditions(self, system, *, rtol=None) -> list:
        """Conditions the stabilisation strategy adds (Ch. 5: the LMI of Condition C); none for
        pole placement, whose condition is the detectability already decided."""
        return []

    def stabilisation_extras(self, system, sk: Skeleton, factor, part, **options) -> dict:
        """Chapter data the strategy needs besides F22 and G2 (default: none)."""
        return {}

    def design_options(self) -> tuple[str, ...]:
        """Keyword options of this chapter's design beyond the common ones."""
        return ()

    def label(self, role: Role) -> str:
        return self.thesis_labels.get(role, role.name.lower())

    def equations(self) -> list[str]:
        """The observer's equations (state with switching term, estimate), the error's
        definition, the surface and the error dynamics, with the thesis' equation numbers.

        Returns
        -------
        list of str
        """
        out = list(self.observer_equations) + [self.error_definition]
        return out + [x for x in (self.surface_equation, self.error_dynamics) if x]

    def discrete_equations(self) -> list[str]:
        """:meth:`equations` as difference equations (a system with ``dt``: v' becomes v[k+1],
        every other signal is taken at step k, Hurwitz becomes Schur).

        Returns
        -------
        list of str
        """
        return difference_equations(self.equations())

    def legend(self, keys) -> dict:
        """Key → {"role", "equation"} for every key of a design's ``observer`` (:data:`COMMON_LEGEND`
        for the keys every chapter shares, :attr:`legend_entries` for the chapter's own).

        Parameters
        ----------
        keys : iterable of str

        Returns
        -------
        dict
        """
        entries = {**COMMON_LEGEND, **self.legend_entries}
        return {k: {"role": entries[k][0], "equation": entries[k][1]} for k in keys if k in entries}


_BLOCKS = "an intermediate block of the design algorithm, in the partitioned coordinates Q z"
#: the legend of the keys every chapter's ``observer`` has (the chapter adds its own matrices)
COMMON_LEGEND = {
    "Gamma": (
        "switching gain (p x r~): the term Gamma sgn(e_y) of the observer; Gamma = Q^T [Gamma1; 0]",
        "step 10/11 of the Design Algorithm",
    ),
    "K_surface": (
        "sliding-surface selector (r~ x p): the sliding variables are e_y = K_surface e; K_surface L = G C",
        "(3.11), (4.11), (5.7), (6.11), mapped to z",
    ),
    "G": ("L1 = G C: e_y is computed from y and z^ (see the surface equation)", "(3.10), (4.10), (5.6), (6.10)"),
    "Q": (
        "the partition map [e_y; e_1] = Q e: an orthogonal change of functional (Q = I when L has the thesis' form, "
        "first r~ rows in the row space of C); the blocks F11 ... Z2 refer to Q z. Not orthogonal when the notes say "
        "the design was made on normalised data",
        "step 1 (partition of L)",
    ),
    "F11": (_BLOCKS, "N11 = F11 - Z1 G1"),
    "F12": (_BLOCKS, "N12 = F12 - Z1 G2"),
    "F21": (_BLOCKS, "N21 = F21 - Z2 G1"),
    "F22": (_BLOCKS, "N22 = F22 - Z2 G2"),
    "G1": (_BLOCKS + ": G1 = (I - Sigma Sigma^+) Phi_1", "N11 = F11 - Z1 G1, N21 = F21 - Z2 G1"),
    "G2": (
        _BLOCKS + ": G2 = (I - Sigma Sigma^+) Phi_2; N22 can be made Hurwitz iff (F22, G2) is detectable",
        "N22 = F22 - Z2 G2",
    ),
    "Z1": (
        "free parameter of the first r~ rows of the general solution (zero unless given)",
        "X1 = Psi1 Sigma^+ + Z1 (I - Sigma Sigma^+)",
    ),
    "Z2": (
        "free parameter of the last p - r~ rows: chosen to make N22 Hurwitz (pole placement, or the LMI in Ch. 5)",
        "X2 = Psi2 Sigma^+ + Z2 (I - Sigma Sigma^+)",
    ),
}


#: the signals of the chapters' equations (longest first, so that e_y is not read as e)
_SIGNALS = ("e_y", "e_1", "omega", "xi", "z^", "f~", "w", "y", "u", "e", "z", "x")
_SIGNAL_RE = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(re.escape(v) for v in _SIGNALS) + r")(?![A-Za-z0-9_^~\[])('?)")


def difference_equations(lines) -> list[str]:
    """The continuous-time equations of a chapter read in discrete time: each signal v' is
    v[k+1], every other signal v is v[k], "Hurwitz" is "Schur" (the algebra of Theorem 1 is
    the same with the shift for the derivative; ARCHITECTURE.md).

    Parameters
    ----------
    lines : iterable of str

    Returns
    -------
    list of str
    """

    def shift(m):
        return f"{m.group(1)}[k+1]" if m.group(2) else f"{m.group(1)}[k]"

    return [_SIGNAL_RE.sub(shift, line).replace("Hurwitz", "Schur") for line in lines]
