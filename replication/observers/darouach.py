"""§2.2.3: Darouach's functional observer (M. Darouach, IEEE TAC 45(5), 2000) on the design core.

System (2.8)–(2.10): x' = A x + B u, y = C x, z = L x.  Observer (2.44)–(2.45):

    w' = N w + J y + H u,   ẑ = w + E y,

which estimates L x iff Theorem 2 of §2.2.2 holds with D = I: (2.14a) J C = P A − N P,
(2.14b) H = P B, (2.14c) L = P + E C, and N is a stability matrix.  It is the Chapter 4
design without unknown input (D = 0) and without sliding part (r̃ = 0: the whole N plays
the role of N22), so this spec only changes what differs:

* Lemma 1 (2.36)/(2.37) are the printed conditions (Theorem 2 and 3 of Chapter 4 with
  L2 = L);
* F and G of (2.38)–(2.39) are the core's F22 and G2; N = F − Z G (2.40);
* [E K] = L Ā Σ⁺ + Z (I − ΣΣ⁺) with Σ = [C Ā; C̄] (2.41), J = K + N E (2.42),
  H = (L − E C) B (2.43).  The printed (2.41) defines Ā = A − (I − L⁺L) and
  C̄ = C − (I − L⁺L); as in (2.35) they are A(I − L⁺L) and C(I − L⁺L) (the symbolic step
  ch2.darouach_2_32_2_35 records the correction).
"""

from __future__ import annotations

import numpy as np

from ..conditions import Condition, Role
from ..systems import LinearSystem
from . import core
from .record import Residual, unit
from .unknown_input import UnknownInputSpec

__all__ = ["SPEC", "DarouachSpec", "design", "conditions", "exact_design"]


class DarouachSpec(UnknownInputSpec):
    """§2.2.3 on the design core (module docstring)."""

    kind = "darouach"
    chapter = "ch2"
    title = "functional observer of Darouach (2.44)-(2.45)"
    system_class = LinearSystem
    sliding = False
    thesis_labels = {Role.SOLVABILITY: "(2.36)", Role.DETECTABILITY: "(2.37)"}
    deciding_labels = {Role.SOLVABILITY: "(2.41)", Role.DETECTABILITY: "(2.38)-(2.39)"}
    n22_label = "N = F - Z G (2.40)"
    observer_names = ("N", "J", "H", "E", "P", "K")
    input_channels = (("y", "J"), ("u", "H"))
    input_forms = ((("A", "B", "C", "L"), "from_matrices"),)
    error_sign = +1  # e_z = z^ - L x (2.23); there is no sliding part, so only the definition shown depends on it
    error_definition = "e = z^ - z, z = L x   (2.23)"
    observer_equations = ("w' = N w + J y + H u   (2.44)", "z^ = w + E y   (2.45)")
    surface_equation = ""  # no sliding part (r~ = 0): not the Chapter 4 surface this spec inherits
    error_dynamics = "e' = N e with N Hurwitz (no sliding part: r~ = 0)   (2.20), (2.25)"
    legend_entries = {
        "N": ("observer state matrix (p x p), Hurwitz", "(2.44); N = F - Z G (2.40)"),
        "J": ("gain on the output y", "(2.44); J = K + N E (2.42)"),
        "H": ("gain on the known input u", "(2.44); H = (L - E C) B (2.43)"),
        "E": ("feedthrough of y into the estimate (an observer matrix)", "(2.45) z^ = w + E y"),
        "P": ("P = L - E C: w -> P x", "(2.14a)-(2.14c) with D = I"),
        "K": ("K = J - N E, an unknown of (2.41) (no sliding surface in this chapter)", "(2.34), (2.41)"),
    }

    def disturbance(self, s, ops):
        """No unknown input: D = 0 (n × 0)."""
        return ops.zeros(s.n, 0)

    def residual_terms(self, s, m):
        """Theorem 2 of §2.2.2 with D = I: (2.14a)–(2.14c)."""
        N, J, H, E, P = (m[k] for k in ("N", "J", "H", "E", "P"))
        u = unit(s.L, np.hstack([s.A, s.B]))
        return {
            "(2.14a)": Residual(((J, s.C), (-P, s.A), (N, P)), u),
            "(2.14b)": Residual(((H,), (-P, s.B)), u),
            "(2.14c)": Residual(((s.L,), (-P,), (-E, s.C)), unit(s.L)),
        }

    def printed_conditions(self, s, part, *, exact, rtol):
        """Lemma 1: (2.36) and (2.37) as printed (L in place of L2: there is no sliding part)."""
        return super().printed_conditions(s, part, exact=exact, rtol=rtol)


SPEC = DarouachSpec()


def design(system: LinearSystem, *, poles=None, Z2=None, tol=None, exact: bool = False):
    """Darouach's design algorithm of §2.2.3 ((2.38)–(2.43)) on the design core.

    Parameters
    ----------
    system : LinearSystem
    poles : sequence of complex, optional
        All p eigenvalues of N = F − Z G (2.40) (fixed modes included).
    Z2 : array_like, optional
        The Z of (2.40)–(2.41) given directly (p × 2r); checked, not trusted.
    tol : float, optional
    exact : bool

    Returns
    -------
    ObserverDesign
        With N, J, H, E, P, K and F (= F22), G (= G2) among the blocks.

    Raises
    ------
    ObserverDoesNotExist
        (2.41) (the solvable form of (2.36)) or (2.38)–(2.39) (detectability of (F, G),
        the content of (2.37)) fails.
    InvalidSystem, NumericallyUnreliable
    """
    return core.design(SPEC, system, poles=poles, Z2=Z2, tol=tol, exact=exact)


def conditions(system: LinearSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Lemma 1 (2.36), (2.37) as printed, and the deciding forms (2.41), (2.38)-(2.39).

    Parameters
    ----------
    system : LinearSystem
    exact : bool
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    return core.conditions(SPEC, system, exact=exact, rtol=rtol)


def exact_design(system: LinearSystem, Z2=None) -> dict:
    """The algorithm over the rationals (Z = 0 unless given; needs G = 0 then).

    Parameters
    ----------
    system : LinearSystem
    Z2 : matrix, optional

    Returns
    -------
    dict
    """
    return core.exact_design(SPEC, system, None, Z2)
