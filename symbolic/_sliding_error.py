"""Error dynamics of the sliding mode functional observers (Chs. 3-6), as matrix-word identities.

Chapters 3 and 6 use ``eps = xi - P E x`` and ``e = zhat - z``; Chapters 4 and 5 use
``e = z - zhat = P x - w`` with ``P = L - E C``. The functions return zero tests of
(derived right-hand side) - (printed right-hand side), with the substitutions as named rules.
"""

from __future__ import annotations

import sympy as sp
from sympy import MatrixSymbol, ZeroMatrix

from ._core import Rule, bmul, grid_zero_test, shape_errors, zero_test

p, r, n, Nx, m, rt, q = sp.symbols("p r n Nx m rt q", positive=True, integer=True)

# Chapters 3 and 6 (descriptor form E xdot = A x + Ad x(t - tau) + B u)
N = MatrixSymbol("N", p, p)
J = MatrixSymbol("J", p, r)
Jd = MatrixSymbol("Jd", p, r)
H = MatrixSymbol("H", p, m)
P = MatrixSymbol("P", p, n)
E = MatrixSymbol("E", n, Nx)
A = MatrixSymbol("A", n, Nx)
Ad = MatrixSymbol("Ad", n, Nx)
B = MatrixSymbol("B", n, m)
C = MatrixSymbol("C", r, Nx)
L = MatrixSymbol("L", p, Nx)
M = MatrixSymbol("M", p, r)
K = MatrixSymbol("K", rt, p)
G = MatrixSymbol("G", rt, r)
L1 = MatrixSymbol("L1", rt, Nx)
Gam = MatrixSymbol("Gamma", p, rt)
sig = MatrixSymbol("sgn(Ke)", rt, 1)
x = MatrixSymbol("x", Nx, 1)
xd = MatrixSymbol("x(t-tau)", Nx, 1)
xdot = MatrixSymbol("xdot", Nx, 1)
u = MatrixSymbol("u", m, 1)
xi = MatrixSymbol("xi", p, 1)
eps = MatrixSymbol("eps", p, 1)
e = MatrixSymbol("e", p, 1)
zhat = MatrixSymbol("zhat", p, 1)
y = MatrixSymbol("y", r, 1)


def descriptor_eps_dot(delay: bool):
    """(3.7)/(6.7): eps_dot = xi_dot - P E xdot with (3.2a)/(6.3a) and (3.5a)/(6.2a)."""
    xi_dot = N * xi + J * C * x + H * u + Gam * sig + (Jd * C * xd if delay else ZeroMatrix(p, 1))
    rules = [
        Rule.of(
            "(3.5a)/(6.2a): E xdot = A x + Ad x(t-tau) + B u" if delay else "(6.2a): E xdot = A x + B u",
            E * xdot,
            A * x + B * u + (Ad * xd if delay else ZeroMatrix(n, 1)),
        ),
        Rule.of("(3.6a)/(6.6a): xi = eps + P E x", xi, eps + P * E * x),
    ]
    printed = N * eps + (N * P * E + J * C - P * A) * x + (H - P * B) * u + Gam * sig
    if delay:
        printed = printed + (Jd * C - P * Ad) * xd
    return zero_test(xi_dot - P * E * xdot - printed, rules)


def descriptor_e():
    """(3.8)/(6.8): e = zhat - z = eps + (P E + M C - L) x, with zhat = xi + M y, y = C x."""
    rules = [Rule.of("(3.6a)/(6.6a): xi = eps + P E x", xi, eps + P * E * x)]
    return zero_test((xi + M * C * x - L * x) - (eps + (P * E + M * C - L) * x), rules)


def sliding_surface(printed_sign: int, e_is_zhat_minus_z: bool):
    """K e with K = [I 0] (so K L = L1) and L1 = G C, y = C x; compare with printed_sign*(G y - K zhat)."""
    z = L * x
    Ke = K * (zhat - z) if e_is_zhat_minus_z else K * (z - zhat)
    rules = [Rule.of("K L = L1 (K = [I 0])", K * L, L1), Rule.of("L1 = G C", L1, G * C), Rule.of("y = C x", C * x, y)]
    return zero_test(Ke - printed_sign * (G * y - K * zhat), rules)


def sign_typo_residual():
    """(3.14a)/(6.14) print N P E - J C - P A where (3.7)/(6.7) have N P E + J C - P A."""
    return zero_test((N * P * E - J * C - P * A) - (N * P * E + J * C - P * A))


def sliding_partition(delay: bool, gamma_sign: int = 1):
    """(3.21)/(6.20): under (3.16)-(3.19) eps = e and e_dot = N e + Gamma sgn(e_y); row blocks with
    Gamma = [Gamma1; 0] give e_y' = N11 e_y + N12 e_1 + Gamma1 sgn, e_1' = N21 e_y + N22 e_1."""
    rules = [
        Rule.of("(3.16)/(6.16): N P E = P A - J C", N * P * E, P * A - J * C),
        Rule.of("(3.18)/(6.17): H = P B", H, P * B),
        Rule.of("(3.19)/(6.18) with (3.8): eps = e", eps, e),
    ]
    if delay:
        rules.insert(1, Rule.of("(3.17): Jd C = P Ad", Jd * C, P * Ad))
    eps_dot = N * eps + (N * P * E + J * C - P * A) * x + (H - P * B) * u + gamma_sign * Gam * sig
    if delay:
        eps_dot = eps_dot + (Jd * C - P * Ad) * xd
    first = zero_test(eps_dot - (N * e + gamma_sign * Gam * sig), rules)
    # partitioned form, block by block
    N11, N12 = MatrixSymbol("N11", rt, rt), MatrixSymbol("N12", rt, p - rt)
    N21, N22 = MatrixSymbol("N21", p - rt, rt), MatrixSymbol("N22", p - rt, p - rt)
    ey, e1 = MatrixSymbol("e_y", rt, 1), MatrixSymbol("e_1", p - rt, 1)
    G1 = MatrixSymbol("Gamma1", rt, rt)
    sg = MatrixSymbol("sgn(e_y)", rt, 1)
    got = bmul([[N11, N12], [N21, N22]], [[ey], [e1]])
    got = [[got[0][0] + gamma_sign * G1 * sg], [got[1][0]]]
    want = [[N11 * ey + N12 * e1 + gamma_sign * G1 * sg], [N21 * ey + N22 * e1]]
    second = grid_zero_test([[got[0][0] - want[0][0]], [got[1][0] - want[1][0]]])
    return first, second


def reaching_time_identity():
    """d/dt ||e_y|| = e_y^T e_y' / ||e_y||, so e_y^T e_y' < -eta ||e_y|| gives ||e_y(t)|| <= ||e_y(0)|| - eta t
    and the reaching time t_s <= ||e_y(0)|| / eta (checked for a 3-vector of functions of t)."""
    t = sp.Symbol("t", real=True)
    ev = [sp.Function(f"e{i}", real=True)(t) for i in range(3)]
    V = sp.sqrt(sum(v**2 for v in ev))
    lhs = sp.diff(V, t)
    rhs = sum(v * sp.diff(v, t) for v in ev) / V
    return sp.simplify(lhs - rhs) == 0


def printed_bound_shape_errors():
    """Theorem 1 (3.x)/(6.x) print ||G y(0) - M zhat(0)|| with M in R^{p x r}: not conformable."""
    return shape_errors(G * y - M * zhat), shape_errors(K * zhat - G * y)


# Chapters 4 and 5 (e = z - zhat = P x - w, P = L - E C)
E45 = MatrixSymbol("E", p, r)
A45 = MatrixSymbol("A", n, n)
B45 = MatrixSymbol("B", n, m)
C45 = MatrixSymbol("C", r, n)
L45 = MatrixSymbol("L", p, n)
P45 = MatrixSymbol("P", p, n)
D45 = MatrixSymbol("D", n, q)
x45 = MatrixSymbol("x", n, 1)
v45 = MatrixSymbol("v", q, 1)
w45 = MatrixSymbol("w", p, 1)
f45 = MatrixSymbol("f(y,z)", n, 1)
fh45 = MatrixSymbol("f(y,zhat)", n, 1)
sgy = MatrixSymbol("sgn(e_y)", rt, 1)


def unknown_input_e_dot(nonlinear: bool):
    """(4.13) and (5.9): e_dot = z_dot - zhat_dot with w = P x - e (P = L - E C)."""
    xdot_ = A45 * x45 + B45 * u + (f45 if nonlinear else D45 * v45)
    wdot = N * w45 + J * C45 * x45 + Gam * sgy + ((P45 * fh45 + P45 * B45 * u) if nonlinear else H * u)
    rules = [Rule.of("(4.6)/(5.12) with P = L - E C: w = P x - e", w45, P45 * x45 - e)]
    e_dot = P45 * xdot_ - wdot  # z - zhat = (L - E C) x - w, differentiated
    printed = N * e + (P45 * A45 - N * P45 - J * C45) * x45 - Gam * sgy
    printed = printed + (P45 * (f45 - fh45) if nonlinear else (P45 * B45 - H) * u + P45 * D45 * v45)
    return zero_test(e_dot - printed, rules)
