"""Every numerical tolerance of the package, named, with the reason for its value.

Nothing else in ``replication`` writes a bare threshold: a decision that compares a
computed number with a limit imports the limit from here, so a reader can see in one
place what "zero", "equal" and "on the imaginary axis" mean and why.
"""

from __future__ import annotations

import numpy as np

#: machine epsilon of IEEE double precision
EPS = float(np.finfo(float).eps)
#: the smallest positive normal double: guards divisions by a norm that may be 0
TINY = float(np.finfo(float).tiny)

# ------------------------------------------------------------------ input domain
#: Nonzero numbers of a system file (entries, poles, gains, γ) must have a magnitude in this
#: range: the algorithms form products of pairs of data matrices, which stay normal doubles
#: (no overflow, no subnormals) only below √(max double) ≈ 1e154 and above √(min normal)
#: ≈ 1e-154; rank decisions and residuals are meaningless outside it.  Rescale the system.
DATA_RANGE = (1e-150, 1e150)

# ------------------------------------------------------------------ rank decisions
#: Default relative rank tolerance: a singular value σ counts when σ > RANK_RTOL·σ_max.
#: The matrices decided here are products of the data with pseudo-inverses and
#: projectors (Σ, Ψ, I − L⁺L, …), whose exact zeros come out as rounding of order
#: 1e-14 relative; the NumPy/MATLAB threshold max(m, n)·eps (≈ 1e-14) misjudged such
#: noise once in a Chapter 6 campaign, while genuine singular values of the thesis data
#: and of the test systems are ≥ 1e-4 relative.  Four decades either side.
RANK_RTOL = 1e-10
#: The range of rank tolerances a user may ask for (``tol``).  Below 1e-12 the threshold
#: reaches the rounding noise of the projected matrices (1e-14 relative, see above) and
#: decisions become arbitrary; above 1e-2 genuine structure is thrown away and the
#: designs no longer satisfy Theorem 1 to working accuracy.
USER_RTOL_RANGE = (1e-12, 1e-2)
#: A rank decision is *reliable* when the threshold may be multiplied or divided by this
#: factor without changing it (two decades of clearance on both sides).
RELIABLE_MARGIN = 100.0
#: Safety factor on the cut-off handed to ``numpy.linalg.pinv`` so that a singular value
#: exactly at the threshold is treated as :func:`replication.linalg.rank_decision` does
#: (numpy keeps σ > cutoff, the rank decision keeps σ > tol; the factor only absorbs the
#: rounding in recomputing tol/σ_max).
PINV_CUTOFF_FACTOR = 1 + 1e-12

# ----------------------------------------------------------------- eigenvalues
#: An eigenvalue λ counts as Re λ ≥ 0 when Re λ ≥ −EIG_RTOL·max(1, ‖F‖): eigenvalues of
#: defective matrices are only accurate to about eps^(1/k), so a mode on the imaginary
#: axis must never be missed because rounding moved it slightly left.
EIG_RTOL = 1e-9
#: A decision point (eigenvalue or pencil zero) with |Re λ| ≤ NEAR_AXIS_RTOL·max(1, scale)
#: is too close to the imaginary axis for a floating-point decision to be trusted: the
#: condition is reported as ill-conditioned instead of counted as a decision.
NEAR_AXIS_RTOL = 1e-7
#: At a computed candidate λ a pencil loses rank when σ_ρ(λX − Y)/σ_1 ≤ PENCIL_RTOL.
#: Looser than RANK_RTOL because λ itself carries rounding of order eps·cond, which
#: enters σ_ρ linearly.
PENCIL_RTOL = 1e-8

#: Discrete time (``replication.domain``): an eigenvalue or pencil zero counts as |z| ≥ 1
#: when |z| ≥ 1 − EIG_RTOL·max(1, scale), and one with ||z| − 1| ≤ NEAR_UNIT_CIRCLE_RTOL·max(1,
#: scale) is too close to the unit circle to decide — the same reasons and values as for the
#: imaginary axis (EIG_RTOL, NEAR_AXIS_RTOL): the computed modulus carries the eigenvalue's
#: rounding, of order eps·‖F‖ (eps^(1/k) for a Jordan block), wherever the boundary lies.
NEAR_UNIT_CIRCLE_RTOL = NEAR_AXIS_RTOL
#: ZOH sampling (``replication.domain.sample_zoh``): two distinct eigenvalues λ ≠ μ of A whose
#: images e^{λ h}, e^{μ h} agree to this (relative to max(1, |e^{λ h}|)) are *pathological*
#: sampling — observability or detectability may be lost by sampling alone (Kalman, Ho &
#: Narendra); the separation of distinct eigenvalues of the thesis data is ≥ 1e-3.
SAMPLING_ALIAS_RTOL = 1e-9

#: A fragile floating-point decision is settled in exact rational arithmetic when Σ and Ψ
#: together have at most this many entries (exact SVD-free rank computations over Q stay
#: below about a second there); larger systems are reported as unreliable instead.
EXACT_ESCALATION_ENTRIES = 4000

# ------------------------------------------------------------- pole placement
#: A requested pole and an achieved eigenvalue agree when |a − r| ≤ POLE_RTOL·|r|
#: (relative to the pole itself, so that −8.93 is not accepted as −9.63 because another
#: requested pole is −1e15).  place_poles reaches ~1e-12 on well-conditioned requests.
POLE_RTOL = 1e-6
#: ``scipy.signal.place_poles`` (method YT) iterates up to 30 times to make the closed loop's
#: eigenvectors well conditioned; the poles are placed before it iterates.  With more than
#: PLACE_POLES_SMALL poles one YT iteration costs seconds (63 poles: 38 s for 30, 2 s for one;
#: KNV0, for real poles: 0.04 s for one), so there it iterates PLACE_POLES_LARGE_MAXITER times
#: (``linalg._place_poles_options``); smaller requests (every thesis example) keep scipy's
#: defaults.  The design's verification checks the placed poles either way.
PLACE_POLES_SMALL = 16
PLACE_POLES_LARGE_MAXITER = 1
#: Requested complex poles come in conjugate pairs to within CONJ_RTOL·max(1, |z|).
CONJ_RTOL = 1e-9
#: A requested pole matches a fixed (immovable) mode of F22 to within
#: FIXED_MODE_RTOL·max(1, ‖F22‖): fixed modes are eigenvalues of a computed matrix and
#: carry its rounding, and users type them with a few digits.
FIXED_MODE_RTOL = 1e-6

# ------------------------------------------------------------------- LMIs
#: The Chapter 5 LMI is feasible when the solver's margin t (M ≼ −tI, R ≽ tI, R ≼ I)
#: exceeds this: Clarabel's interior-point tolerances are ~1e-8, so a smaller t is not
#: distinguishable from 0 (infeasible or marginal).
LMI_MARGIN = 1e-6
#: An LMI decision is reliable when its margin (feasible: t; infeasible: the scale-free depth
#: of :func:`replication.observers.lipschitz.infeasibility_depth`) exceeds LMI_MARGIN by this
#: factor: one decade of clearance from the threshold either way.
LMI_RELIABLE_FACTOR = 10.0
#: The re-check by eigenvalues accepts max eig(M) < −LMI_RECHECK_RTOL·max(1, ‖M‖) and
#: min eig(R) > LMI_RECHECK_RTOL: a certificate must be strict in floating point itself.
LMI_RECHECK_RTOL = 1e-9

# ------------------------------------------------------------ self-verification
#: A design is returned only if every Theorem 1 residual ‖R‖ is at most
#: VERIFY_RTOL times the size of the terms it is made of (‖N‖‖P‖‖E‖ + ‖J‖‖C‖ + ‖P‖‖A‖
#: for N P E + J C − P A, …).  Backward-stable computations reach 1e-14 on the thesis
#: data and the random systems; 1e-8 leaves six decades for conditioning.
VERIFY_RTOL = 1e-8
#: ... and at most VERIFY_FORWARD_RTOL times the size of the equation's *data* (its unit, e.g.
#: ‖L‖ for P E + M C − L): the estimate carries the residual times the state, so a design whose
#: gains (a pole at −1e15: ‖J‖ ~ 1e30) turn rounding into residuals the size of the data is
#: refused as unreliable.  The thesis examples and well-posed random designs reach 1e-12.
VERIFY_FORWARD_RTOL = 1e-6

#: The reaching region's growth W(1, 1) = |N11| + |N12| b̄ (+ γ|P_p| …) is taken as zero (every
#: initial error reaches the surface) when it is below REACHING_ZERO_RTOL·max(1, ‖N‖): the blocks
#: are then exact zeros computed with rounding (§3.4: N11 = N12 = 0 exactly, ~1e-15 in floating
#: point), and a radius of 1e14 would only restate that rounding.  The rank tolerance's level.
REACHING_ZERO_RTOL = 1e-10

#: The independent oracle of replication.direct (Kronecker-vectorised least squares)
#: calls its equations solvable, and an attainable N22 entry nonzero, at this level
#: relative to the norm of the stacked system; its integer test data give residuals
#: of 1e-14 or of order 1.
DIRECT_RTOL = 1e-9

# --------------------------------------------------------------- claims
#: A Theorem 1 residual below this counts as satisfied when a claim is decided (the
#: designs reach ~1e-14; a printed value that violates a constraint leaves O(1e-4) or
#: more because printed digits are few).
CLAIM_RESIDUAL_TOL = 1e-9
#: Slack on "within half a unit of the last printed digit": only absorbs the binary
#: rounding of the printed decimal itself.
PRINTED_SLACK = 1e-12
#: Two recomputed values are "the same" (free-choice and A_u invariance checks) to this
#: absolute accuracy, relative to the data's scale.
SAME_VALUE_TOL = 1e-9

# ------------------------------------------------------------- simulation
#: |s| ≤ ON_SURFACE_RTOL·scale counts as s = 0 in the sliding-mode integrator (rounding of
#: the exact propagation is ~1e-16 relative).
ON_SURFACE_RTOL = 1e-13
#: A trajectory that starts with |s| ≤ START_ON_SURFACE_RTOL·scale starts on the surface
#: (one decade below ON_SURFACE_RTOL: an initial state is data, not the result of a step).
START_ON_SURFACE_RTOL = 1e-14
#: A selection σ of Sgn(s) with |σ| < 1 − SIGN_INTERIOR is interior (equivalent control);
#: also the slack on |σ| ≤ 1 and on the sign pattern in the one-step inclusion.
SIGN_INTERIOR = 1e-12
#: Absolute accuracy of the arrival time on a surface located inside a step (brentq xtol):
#: reaching times of the thesis examples are O(1) s, so this is rounding level.
ARRIVAL_XTOL = 1e-15
#: ceil((t_end − t0)/h − GRID_ROUNDING) steps: a horizon that is a multiple of h up to
#: rounding does not get an extra sliver step.
GRID_ROUNDING = 1e-9
#: After reaching, |e_y| ≤ SLIDING_ZERO counts as "stays on the surface" in the claims.
SLIDING_ZERO = 1e-12
#: Time comparisons (grid points, step ends) are made to TIME_RTOL·max(1, |t|).
TIME_RTOL = 1e-12
#: Tolerances of the DOP853 steps inside the method-of-steps neutral integrator: the
#: stored Chebyshev interpolants are then accurate to ~1e-12, far below what the figures
#: and the error comparison (~1e-11) can resolve.
DDE_RTOL, DDE_ATOL = 1e-12, 1e-13
#: Tolerances of reference ODE solutions of smooth plant dynamics (solve_ivp DOP853):
#: the same reasoning as for the neutral integrator.
ODE_RTOL, ODE_ATOL = 1e-12, 1e-13
#: The absolute tolerance (with ODE_RTOL) of a reference solution that other computations are
#: measured against rather than shown: the plant that drives Chapter 2's observer run
#: (``examples.ch2_baselines``, compared to SIM_AGREE) and the Radau reference of the integrator
#: benchmark (``simulate.bench_pmsm``); a decade below ODE_ATOL so the reference's own error stays
#: below the errors compared with it.
REFERENCE_ATOL = 1e-14
#: A reaching time t_s satisfies Theorem 1's bound when t_s ≤ bound·(1 + BOUND_SLACK):
#: both are computed in floating point from the same trajectory (rounding ~1e-15 s).
BOUND_SLACK = 1e-9
#: ‖e_1(t)‖ ≤ ‖e_1(t_s)‖ exp(α (t − t_s))·(1 + ENVELOPE_RTOL) + ENVELOPE_ATOL counts as
#: decaying at least at the rate α of N22 (the integrator is exact to ~1e-14 relative).
ENVELOPE_RTOL, ENVELOPE_ATOL = 1e-6, 1e-14
#: Newton iterations on characteristic equations stop at this step size.
ROOT_TOL = 1e-13

# ---------------------------------------------- Appendix B's behaviour checks
#: x(t1) reaches the target, and x(0) is recovered from output samples, to this accuracy relative
#: to max(‖x0‖, ‖xf‖).  the steering runs (solve_ivp) use at ODE_RTOL = 1e-12 and the steering Gramian's condition
#: number is at most GRAMIAN_COND_MAX (checked), which amplifies the integration error to at most
#: ~1e-8; 1e-6 leaves two decades, while a state that cannot be reached is missed by O(1).
STEER_RTOL = 1e-6
#: above this condition number of W(t1) the steering check would not be decided by STEER_RTOL
GRAMIAN_COND_MAX = 1e4
#: y(t) = C e^{At} x0 of a unit x0 ∈ ker O(C, A) vanishes to rounding: relative to ‖C‖ max_t ‖e^{At}‖
#: (the output of a generic unit state) expm is accurate to ~1e-15; 1e-9 leaves six decades.
SILENT_RTOL = 1e-9

# ------------------------------------------ reading the thesis' qualitative words
# Fixed before any run of the examples they judge, never adjusted to a measurement.
#: "approximately X" (a rise time, an overshoot, a time of onset): the measurement lies
#: within 25 % of X.  A value printed to one significant figure (100 ms, 10 %) may carry up
#: to ±50 % rounding, one read off a plot about ±10 %; a quarter lies between.
APPROXIMATELY_RTOL = 0.25
#: "negligible", "no significant change", "do not make an impact" on a speed loop: at most
#: 1 % of the speed reference (the accuracy usually quoted for sensorless speed estimates).
NEGLIGIBLE_FRACTION = 0.01
#: "in the neighbourhood of X": within half a decade of X on a log scale (a factor √10).
NEIGHBOURHOOD_FACTOR = 10.0**0.5
#: "at least a decade apart": a ratio of at least 10 (compared exactly, in rationals).
DECADE = 10

# -------------------------------------------- performance evaluation (issue 21)
# Fixed before any run of ``replication.evaluation``, never adjusted to a measurement.
#: Settling time: the first time after which ‖ẑ − z‖ stays below this fraction of ‖e(0)‖
#: (the 2 % criterion of control textbooks).
SETTLING_FRACTION = 0.02
#: A run has diverged when ‖ẑ − z‖ at its end exceeds this multiple of both ‖e(0)‖ and its own
#: largest value over the first half of the run (three decades of growth: a stable but badly
#: conditioned observer may peak far above ‖e(0)‖, or amplify noise, and stay bounded; its
#: peak is reported on its own).
PERF_DIVERGED = 1e3
#: Two observers' errors are "comparable" when the larger is at most this multiple of the
#: smaller; beyond it one is better (the 50 % of ``ch2_comparison``'s "roughly the same").
PERF_COMPARABLE_RATIO = 1.5

# ------------------------------------------------------ the worked examples' own checks
#: Chapter 1 (``examples.ch1_trajectories``), "the norm decays": ||e(t)|| <= κ(V) exp(α t) ||e(0)||
#: (α = max Re eig F, κ the condition number of F's eigenvector matrix) must hold at every sample up
#: to this rounding slack.
ENVELOPE_SLACK = 1e-9
#: Chapters 1 and 2 (``examples.ch1_trajectories``, ``examples.ch2_baselines``): the implicit scheme
#: holds σ constant over each step, so the computed sliding motion differs from (2.74) by O(h^p);
#: halving h must shrink the deviation by 2^MIN_ORDER at least (a first-order scheme gives 2,
#: second-order 4; 1.5 separates a convergent O(h^2) error from one that does not vanish), unless it
#: is already at rounding level ROUNDING_FLOOR.
MIN_ORDER, ROUNDING_FLOOR = 1.5, 1e-12
#: Chapter 2 (``examples.ch2_baselines``): the discrete equivalent control M σ_k is the average of
#: A21 x̄1 + A22 ȳ over the step, so it differs from the end value A21 x̄1(t_k) by at most
#: (h/2) max|d/dt A21 x̄1| to first order; the check allows twice that (second-order terms and the
#: first step after t_s).
VEQ_SLACK = 2.0
#: Chapter 2 (``examples.ch2_baselines``): the explicit plant/observer run is compared with the error
#: equation to this accuracy (dense output of solve_ivp at ODE_RTOL is the limiting error).
SIM_AGREE = 1e-7
#: Chapter 4 (``examples.ch4_design``): the scale of an error in an entry printed as an exact integer
#: (0, 1): the printed-model fit must hit it to rounding.
FIT_STRUCTURAL = 1e-6
#: Chapter 4 (``examples.ch4_design``): singular values of the fit's Jacobian below this fraction of
#: the largest count as a flat direction.
FIT_RANK_RTOL = 1e-8
#: Chapter 4 (``examples.ch4_drive``): the saw-tooth band of a sampled relay is proportional to the
#: step: halving h halves it to within this fraction (it is one switching cycle of the discrete map,
#: not an exact constant).
SAWTOOTH_SCALING_RTOL = 0.05
#: Beyond the thesis (``examples.beyond_sampled``): relative accuracy of the bisection for the step at
#: which the naive speed error stops being negligible.
BISECT_REL = 1e-3
#: ``simulate.discrete_sliding.ell1_gain`` sums ‖N22^j N21‖ until ‖N22^J‖∞ ≤ this, then bounds the
#: tail geometrically (Σ_{j ≥ J} ≤ S_J ‖N22^J‖ / (1 − ‖N22^J‖)): a factor 2 of slack at most, J stays
#: small.
ELL1_TAIL_FACTOR = 0.5

# -------------------------------------------------------------- display
#: Values below this in magnitude are printed as 0 (they are rounding of exact zeros).
DISPLAY_ZERO = 1e-12
#: A complex number with |Im| ≤ DISPLAY_REAL·max(1, |z|) is printed as real.
DISPLAY_REAL = 1e-9

__all__ = sorted(k for k in dir() if k.isupper())
