"""The ``design`` and ``conditions`` commands: a user's system file in, the answer out.

* :func:`load_system` reads FILE.json for a KIND (strict, one-line errors naming the key,
  an unknown key named first, with a suggestion for a case typo);
* :func:`design_outcome` and :func:`conditions_outcome` compute the answer and its exit
  status (0 designed, 1 no observer, 4 numerically unreliable, 5 not certified);
* :func:`render` writes it as JSON (the machine format: every key, matrices one row a line)
  or as a text summary of at most about 60 lines for small systems (``--format text``).

Floating point is used unless ``--exact``; the printed, equivalent and corrected condition
forms are evaluated only by ``conditions`` or ``design --printed-forms`` (the design needs
only the deciding forms, and the printed pencils dominate the cost at large n).
"""

from __future__ import annotations

import dataclasses
import difflib
import json
from dataclasses import dataclass, field

import numpy as np

from .conditions import Role
from .errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist
from .formatting import fmt_complex, fmt_num, to_json, unicode_math

__all__ = [
    "COMMON_OPTIONS",
    "OPTION_HELP",
    "EXIT_STATUS",
    "Outcome",
    "help_epilog",
    "load_system",
    "design_outcome",
    "conditions_outcome",
    "render",
    "to_plain",
    "dumps",
    "existence",
]

#: option keys every KIND accepts in the system file (besides its matrices and scalars)
COMMON_OPTIONS = ("poles", "Z1", "Z2", "tol", "sliding_gain", "Gamma1", "initial_error_bound")
#: the time-domain keys: "dt" (the system is discrete-time), "sample" (sample a continuous one)
TIME_KEYS = ("dt", "sample")
#: options that have a meaning in continuous time only, and why (refused together with a time key)
CONTINUOUS_ONLY = {
    "initial_error_bound": "the reaching region of Theorem 1's reaching condition is a continuous-time "
    "statement; a discrete-time switching law has a quasi-sliding band instead "
    "(replication.simulate.discrete_sliding)"
}
#: what each option means and its default (for --help and the README)
OPTION_HELP = {
    "poles": "the wanted spectrum of N22, all p - r~ eigenvalues including the fixed modes; a complex pair as "
    "[re, im]. Default: the fixed modes are kept and the movable ones placed at -1, -2, ...",
    "Z1": "r~ x k free parameter of the first rows (k = rows of Sigma). Default: 0",
    "Z2": "(p - r~) x k: fixes N22 = F22 - Z2 G2 instead of placing poles (checked, not trusted). Default: placed",
    "tol": "relative rank tolerance in [1e-12, 1e-2]. Default: 1e-10",
    "sliding_gain": "g > 0: the stabilising Gamma1 = -g I (Ch. 3, 6) or +g I (Ch. 4, 5). Default: 1",
    "Gamma1": "a full r~ x r~ sliding gain instead of sliding_gain (checked to be stabilising)",
    "initial_error_bound": "rho > 0: also report the smallest sliding gain that guarantees reaching the surface from "
    "every initial error |e(0)| <= rho (continuous time only)",
    "dt": "h > 0: the matrices are those of the discrete-time system x[k+1] = A x[k] + ... with sample time h "
    "(python-control's dt > 0): N22 Schur, poles inside the unit disk, default exp(-dt), exp(-2 dt), ... "
    "Not for KIND neutral. Default: continuous time",
    "sample": '{"dt": h, "method": "zoh"}: sample the continuous system with a zero-order hold first '
    "(scipy.signal.cont2discrete; the output reports it) and design in discrete time. darouach, "
    "unknown-input, descriptor",
}
#: exit status → meaning (the README's table, --help)
EXIT_STATUS = {
    0: "designed (and verified); for `conditions`: the conditions were evaluated, whatever they say",
    1: "no observer exists: a deciding condition fails (reliably, or in exact arithmetic)",
    2: "invalid input: one line on stderr naming the key and the problem",
    3: "internal error (a bug: please report it)",
    4: "numerically unreliable: no trustworthy answer in floating point (try --exact, or rescale)",
    5: "not certified: the necessary conditions hold, a sufficient one (the Lipschitz LMI) fails",
}


#: where each KIND's system is stated (for --help)
_WHERE = {
    "darouach": "§2.2.3",
    "neutral": "Ch. 3 (3.1)",
    "unknown-input": "Ch. 4 (4.1)",
    "lipschitz": "Ch. 5 (5.1)",
    "descriptor": "Ch. 6 (6.2)/(6.1)",
}
#: the scalar keys' meaning (for --help)
_SCALARS = {"gamma": "the Lipschitz constant of Condition B (5.19)"}


def help_epilog(command: str) -> str:
    """The kinds with their required keys, the options with their defaults and the exit
    statuses, for ``design --help`` and ``conditions --help``.

    Parameters
    ----------
    command : {"design", "conditions"}

    Returns
    -------
    str
    """
    from .observers import SPECS

    lines = ["KIND and the required keys of FILE.json (matrices as lists of rows):"]
    for kind, spec in SPECS.items():
        forms = " or ".join(", ".join(keys + tuple(spec.scalar_keys)) for keys, _ in spec.input_forms)
        lines.append(f"  {kind:<14} {_WHERE.get(kind, ''):<18} {forms}")
    lines += [f"  ({k}: {v}; no other kind takes it)" for k, v in _SCALARS.items()]
    lines.append("optional keys (every KIND):")
    lines += [f"  {k:<20} {v}" for k, v in OPTION_HELP.items()]
    lines.append("exit status:")
    for code, what in EXIT_STATUS.items():
        if command == "conditions" and code in (1, 5):
            continue
        lines.append(f"  {code}  {what}")
    if command == "conditions":
        lines.append(
            "  (conditions exits 0 whenever the conditions were evaluated: read observer_exists, certified "
            "and all_hold)"
        )
    return "\n".join(lines)


# ----------------------------------------------------------------- reading
def _spec(kind: str):
    from .observers import SPECS

    if kind not in SPECS:
        close = difflib.get_close_matches(kind, list(SPECS), n=1)
        hint = f" (did you mean {close[0]}?)" if close else ""
        raise InvalidSystem(f"unknown KIND {kind!r}{hint}; available: {', '.join(SPECS)}")
    return SPECS[kind]


def _suggest(key: str, allowed) -> str:
    """' (did you mean "C"?)' for a case typo or a near miss, else ''."""
    by_case = [a for a in allowed if a.lower() == str(key).lower()]
    close = by_case or difflib.get_close_matches(str(key), list(allowed), n=1, cutoff=0.75)
    return f" (did you mean {json.dumps(close[0])}?)" if close else ""


def load_system(kind: str, path: str, exact: bool = False):
    """Read FILE.json for KIND: (spec, system, design options).

    Every problem is :class:`InvalidSystem` with a one-line message naming the key; an
    unknown key is named even when a required key is missing, with a suggestion for a case
    typo ("c" → "C").

    Parameters
    ----------
    kind : str
    path : str
    exact : bool
        Keep the numbers exactly as typed (``--exact``); otherwise they are read as doubles.

    Returns
    -------
    (Spec, system, dict)

    Raises
    ------
    InvalidSystem
    """
    from . import inputs, linalg
    from .observers import redundancy

    spec = _spec(kind)
    data = inputs.read_json_object(path, exact=exact)
    keys, factory = _input_form(spec, data)
    allowed = set(keys) | set(COMMON_OPTIONS) | set(spec.scalar_keys) | set(TIME_KEYS)
    needed = tuple(keys) + tuple(spec.scalar_keys)
    missing = [k for k in needed if k not in data]
    unknown = sorted(set(data) - allowed)
    if "gamma" in unknown and "gamma" not in spec.scalar_keys:
        raise InvalidSystem(
            "gamma: only KIND lipschitz takes gamma (its Lipschitz constant); the sliding gain is "
            "sliding_gain or a full Gamma1"
        )
    if unknown:
        k = unknown[0]
        more = f" (and {len(unknown) - 1} more)" if len(unknown) > 1 else ""
        tail = f"; missing {', '.join(missing)}" if missing else ""
        raise InvalidSystem(
            f"unknown key {inputs.show_key(k, 30)}{_suggest(k, allowed)}{more}{tail}; KIND {kind} "
            f"takes {', '.join(needed)} (options: see design --help)"
        )
    if missing:
        raise InvalidSystem(f"missing {', '.join(missing)} (KIND {kind} needs {', '.join(needed)})")
    floats, exacts = {}, {}
    for k in keys:
        m = inputs.matrix(data[k], k, exact=exact)
        floats[k], exacts[k] = (m[0], m[1]) if exact else (m, None)
    for k in spec.scalar_keys:
        floats[k] = exacts[k] = inputs.number(data[k], k, positive=True)
    dt, sample = _time_domain(spec, data, inputs)
    opts = _options(data, inputs, linalg)
    prepared = redundancy.prepare(spec, factory, floats, exacts if exact else None)
    prepared, sampling = _in_time_domain(spec, prepared, dt, sample)
    opts["prepared"] = prepared
    if sampling is not None:
        opts["sampling"] = sampling
    return spec, prepared.system, opts


def _time_domain(spec, data, inputs):
    """(dt, sample dt) of the system file, each None when absent; every misuse one line."""
    from .domain import check_dt

    given = [k for k in TIME_KEYS if k in data]
    if not given:
        return None, None
    if len(given) == 2:
        raise InvalidSystem(
            "dt and sample: give dt (the matrices are already discrete-time) or sample (a continuous "
            "system to be sampled), not both"
        )
    key = given[0]
    if spec.no_discrete_form:
        raise InvalidSystem(f"{key}: KIND {spec.kind} has no discrete-time form: {spec.no_discrete_form}")
    clash = [k for k in CONTINUOUS_ONLY if k in data]
    if clash:
        raise InvalidSystem(
            f"{clash[0]}: continuous time only, but {key} makes the system discrete-time: {CONTINUOUS_ONLY[clash[0]]}"
        )
    value, where = data[key], key
    if key == "sample":
        if not isinstance(value, dict):
            raise InvalidSystem('sample: must be an object {"dt": h, "method": "zoh"}')
        extra = sorted(set(value) - {"dt", "method"})
        if extra:
            raise InvalidSystem(f'sample: unknown key {inputs.show_key(extra[0], 30)}; sample takes "dt" and "method"')
        if "dt" not in value:
            raise InvalidSystem('sample: missing "dt" (the sample time h > 0)')
        if value.get("method", "zoh") != "zoh":
            raise InvalidSystem(
                f'sample.method: only "zoh" (zero-order hold) is supported, got '
                f"{inputs.show_key(value.get('method'), 30)}"
            )
        if spec.kind == "lipschitz":
            raise InvalidSystem(
                "sample: KIND lipschitz has no exact ZOH model (e^{Ah} x + int e^{A(h-s)} f(x(s)) ds is "
                "not a function of x[k]); give the discrete-time system with dt"
            )
        value, where = value["dt"], "sample.dt"
    try:
        h = check_dt(
            value if value is None or isinstance(value, (bool, str, list, dict)) else inputs.number(value, where)
        )
    except InvalidSystem as exc:
        msg = str(exc)
        raise InvalidSystem(where + msg[msg.index(":") :] if msg.startswith("dt:") else msg) from None
    return (h, None) if key == "dt" else (None, h)


def _in_time_domain(spec, prepared, dt, sample):
    """The prepared system read with ``dt``, or sampled with a ZOH (and the sampling record)."""
    from .domain import sample_system

    if dt is None and sample is None:
        return prepared, None
    if dt is not None:
        user = None if prepared.user_system is None else prepared.user_system.in_discrete_time(dt)
        return dataclasses.replace(prepared, system=prepared.system.in_discrete_time(dt), user_system=user), None
    sampled, zs = sample_system(prepared.system, sample)
    user = prepared.user_system
    if user is not None:
        if spec.kind == "descriptor":  # sampling changes the coordinates of (6.1): the compression would not carry
            raise InvalidSystem(
                "sample: KIND descriptor with redundant outputs or unknown inputs cannot be sampled here; "
                "sample it yourself (replication.domain.sample_system) and give the result with dt"
            )
        same = {k: getattr(sampled, k) for k in ("A", "B", "D") if hasattr(sampled, k)}
        user = dataclasses.replace(user, **same, dt=sampled.dt)
    return dataclasses.replace(prepared, system=sampled, user_system=user), zs


def _input_form(spec, data):
    for keys, factory in spec.input_forms:
        if keys[0] in data:
            return keys, factory
    return spec.input_forms[0]


def _options(data, inputs, linalg) -> dict:
    """The options of the system file; a key given as null is invalid, not absent."""
    opts = {}
    for k in COMMON_OPTIONS:
        if k in data and data[k] is None:
            raise InvalidSystem(f"{k}: null is not a valid value (leave the key out for the default)")
    if "poles" in data:
        opts["poles"] = linalg.parse_poles(inputs.number_list(data["poles"], "poles"))
    for k in ("Z1", "Z2", "Gamma1"):
        if k in data:
            opts[k] = inputs.matrix(data[k], k)
    if "tol" in data:
        opts["tol"] = inputs.number(data["tol"], "tol")
    for k in ("sliding_gain", "initial_error_bound"):
        if k in data:
            opts[k] = inputs.number(data[k], k, positive=True)
    return opts


# ----------------------------------------------------------------- outcomes
@dataclass
class Outcome:
    """What a command prints: its exit status, the result object and the one stderr line.

    Attributes
    ----------
    status : int
        The exit status (:data:`EXIT_STATUS`).
    result : dict
        The JSON object (its keys in reading order).
    message : str or None
        One line for stderr (None on success).
    command : str
        "design" or "conditions".
    spec : Spec
    """

    status: int
    result: dict
    message: str | None
    command: str
    spec: object = field(repr=False, default=None)


def existence(conds) -> tuple:
    """(observer_exists, certified) from the deciding conditions' verdicts.

    A deciding condition that fails (exactly, or reliably in floating point) proves that no
    observer exists; one too close to call leaves the answer open (None).  When the linear
    conditions hold, a sufficient-only condition (the Lipschitz LMI) decides whether the
    observer is *certified*; its failure leaves existence open, never "does not exist".

    Parameters
    ----------
    conds : list of Condition
        Deciding forms (and the LMI).

    Returns
    -------
    (bool or None, bool or None)
    """
    linear = [c.verdict for c in conds if c.role is not Role.LMI]
    sufficient = [c.verdict for c in conds if c.role is Role.LMI]
    if False in linear:
        return False, False
    if None in linear:
        return None, None
    if False in sufficient:
        return None, False
    if None in sufficient:
        return None, None
    return True, True


def _condition_rows(conds) -> list:
    return [{**c.as_dict(), "verdict": c.verdict} for c in conds]


def _kind_fields(kind, spec, system=None, sampling=None) -> dict:
    dt = getattr(system, "dt", None)
    if dt is None:
        return {
            "kind": kind,
            "title": spec.title,
            "error_definition": spec.error_definition,
            "equations": spec.equations(),
        }
    eqs = spec.discrete_equations()
    return {
        "kind": kind,
        "title": spec.title,
        "time_domain": _time_domain_fields(system, sampling),
        "error_definition": eqs[len(spec.observer_equations)],
        "equations": eqs,
    }


def _time_domain_fields(system, sampling) -> dict:
    """What the output says about time: discrete, its dt, and the ZOH sampling when the tool sampled."""
    out = {
        "discrete": True,
        "dt": system.dt,
        "description": system.domain.describe(),
        "equations": "difference equations: v[k+1] is the next sample of v, every other signal is at step k",
    }
    if sampling is not None:
        out["sampling"] = {
            "method": sampling.method,
            "dt": sampling.dt,
            "report": sampling.report(),
            "continuous_eigenvalues": list(sampling.eigenvalues),
            "mapped_eigenvalues": list(sampling.mapped),
            "map_error": sampling.map_error,
            "pathological": [list(p) for p in sampling.aliased],
            "Ad": sampling.Ad,
            "Bd": sampling.Bd,
            "sampled_system": dict(system.floats),
        }
    return out


def _deciding(spec, system, exact, rtol):
    from .observers import core

    return core.conditions(spec, system, exact=exact, rtol=rtol, printed=False)


def _printed_forms(spec, system, exact, rtol):
    from .observers import core

    return [c for c in core.conditions(spec, system, exact=exact, rtol=rtol) if not c.decides]


def design_outcome(kind: str, spec, system, opts: dict, *, exact: bool = False, printed_forms: bool = False) -> Outcome:
    """Design the observer and build the answer (exit 0, 1, 4 or 5).

    Parameters
    ----------
    kind : str
    spec : Spec
    system : object
    opts : dict
        From :func:`load_system`.
    exact : bool
    printed_forms : bool
        Also evaluate the thesis' printed forms (``printed_forms`` in the JSON).

    Returns
    -------
    Outcome
    """
    from .observers import core, reaching

    opts = dict(opts)
    bound = opts.pop("initial_error_bound", None)
    prepared = opts.pop("prepared", None)
    sampling = opts.pop("sampling", None)
    rtol = core.check_rtol(opts.get("tol"))
    head = _kind_fields(kind, spec, system, sampling)
    printed = _condition_rows(_printed_forms(spec, system, exact, rtol)) if printed_forms else None
    notes = {"notes": list(prepared.notes) if prepared is not None else []}
    try:
        d = core.design(spec, system, exact=exact, **opts)
    except ObserverDoesNotExist as exc:
        conds = _deciding(spec, system, exact, rtol)
        res = {
            **head,
            "exists": False,
            "certified": False,
            "message": _one_line(exc),
            "failing_condition": exc.condition.label,
            "thesis_condition": spec.label(exc.condition.role),
            "detail": exc.condition.detail,
            "conditions": _condition_rows(conds),
            "printed_forms": printed,
            "observer": None,
            "residuals": None,
            "n22_eigenvalues": None,
            **notes,
        }
        return Outcome(1, res, f"observer does not exist: {_one_line(exc)}", "design", spec)
    except NotCertified as exc:
        conds = [c for c in _deciding(spec, system, exact, rtol) if c.role is not Role.LMI] + [exc.condition]
        res = {
            **head,
            "exists": None,
            "certified": False,
            "message": _one_line(exc),
            "failing_condition": exc.condition.label,
            "thesis_condition": spec.label(exc.condition.role),
            "detail": exc.condition.detail,
            "conditions": _condition_rows(conds),
            "printed_forms": printed,
            "observer": None,
            "residuals": None,
            "n22_eigenvalues": None,
            **notes,
        }
        return Outcome(5, res, _one_line(exc), "design", spec)
    except NumericallyUnreliable as exc:
        res = {
            **head,
            "exists": None,
            "certified": None,
            "unreliable": True,
            "message": _one_line(exc),
            "failing_condition": exc.condition.label if exc.condition else None,
            "detail": exc.condition.detail if exc.condition else None,
            "checks": exc.checks,
            "conditions": None,
            "printed_forms": printed,
            "observer": None,
            **notes,
        }
        return Outcome(4, res, f"numerically unreliable: {_one_line(exc)}", "design", spec)
    if prepared is not None and prepared.user_system is not None:
        try:  # the observer reads the user's y: verified again with the user's own C
            d = core.verify(prepared.design_back(d, kind))
        except NumericallyUnreliable as exc:
            res = {
                **head,
                "exists": None,
                "certified": None,
                "unreliable": True,
                "message": _one_line(exc),
                "checks": exc.checks,
                "conditions": None,
                "printed_forms": printed,
                "observer": None,
            }
            return Outcome(4, res, f"numerically unreliable: {_one_line(exc)}", "design", spec)
    reach = reaching.reaching_region(d, initial_error_bound=bound)
    if system.dt is not None:
        d = dataclasses.replace(d, notes=tuple(d.notes) + (DISCRETE_NOTE,))
    res = {**head, **_design_fields(d, spec, opts, reach)}
    res["printed_forms"] = printed
    return Outcome(0, res, None, "design", spec)


#: the note of every discrete-time design (the switching term has no continuous reaching region there)
DISCRETE_NOTE = (
    "discrete time: N22 is Schur and Theorem 1's equations hold with the shift for the derivative; the "
    "switching term Gamma sgn(e_y) sampled gives a quasi-sliding band, not a sliding surface, and the "
    "continuous reaching region is not reported (a discrete reaching law with its proved band: "
    "replication.simulate.discrete_sliding)"
)


def _design_fields(d, spec, opts, reach) -> dict:
    st, v = d.stabilisation, d.verification
    conds = list(d.conditions) + ([st.condition] if st.condition is not None else [])
    certified = True if st.condition is not None or spec.kind != "lipschitz" else None
    obs = d.observer_matrices()
    p = d.matrices["N"].shape[0]
    placed = "poles" not in opts and st.method != "given Z2" and st.requested
    message = (
        "an observer exists: designed and verified"
        if certified
        else "an observer (5.2) was designed with the given Z2; the LMI of Condition C was not checked"
    )
    return {
        "exists": True,
        "certified": certified,
        "message": message,
        "observer": obs,
        "legend": _legend(spec, obs, d.system),
        "residuals": d.residuals(),
        "relative_residuals": d.relative_residuals(),
        "r_tilde": d.r_tilde,
        "n22_size": p - d.r_tilde,
        "n22_eigenvalues": [complex(z) for z in d.n22_eigenvalues],
        "requested_poles": list(st.requested) if "poles" in opts else None,
        "default_poles": list(st.requested) if placed else None,
        "fixed_modes": list(st.fixed_modes),
        "reaching": reach.as_dict() if reach is not None else None,
        "warnings": list(reach.warnings) if reach is not None else [],
        "notes": list(d.notes),
        "stabilisation": {
            "method": st.method,
            "solver_status": st.solver_status,
            "margin": st.margin,
            "certificate": st.certificate,
        },
        "verification": _verification_fields(v),
        "conditions": _condition_rows(conds),
    }


def _legend(spec, obs, system) -> dict:
    """The legend of the returned matrices; in discrete time N22 (and Darouach's N) is Schur."""
    legend = spec.legend(obs)
    if getattr(system, "dt", None) is None:
        return legend
    return {k: {f: t.replace("Hurwitz", "Schur") for f, t in v.items()} for k, v in legend.items()}


def _verification_fields(v) -> dict:
    out = {
        "ok": v.ok,
        "residual_threshold": v.residual_threshold,
        "max_real_n22": v.max_real_n22,
        "hurwitz_threshold": v.hurwitz_threshold,
        "pole_errors": list(v.pole_errors),
    }
    if v.schur is None:
        return out
    # discrete time: N22 Schur with margin replaces the Hurwitz check (max Re is shown, not checked)
    del out["hurwitz_threshold"]
    return {
        **out,
        "schur": v.schur.stable,
        "spectral_radius_n22": 1.0 - v.schur.margin,
        "schur_threshold": 1.0 - v.schur.threshold,
    }


def conditions_outcome(kind: str, spec, system, opts: dict, *, exact: bool = False) -> Outcome:
    """Every condition of the chapter: the deciding ones (``conditions``, ``all_hold``,
    ``observer_exists``) apart from the thesis' printed forms (``printed_forms``, each with
    its verdict).  Exit 0 whenever they could be evaluated, 4 when not.

    Parameters
    ----------
    kind : str
    spec : Spec
    system : object
    opts : dict
    exact : bool

    Returns
    -------
    Outcome
    """
    from .observers import core
    from .observers.partition import partition_L
    from .observers.stabilisation import DEFAULT_POLES_RULE, DEFAULT_POLES_RULE_DISCRETE

    rtol = core.check_rtol(opts.get("tol"))
    head = _kind_fields(kind, spec, system, opts.get("sampling"))
    try:
        conds = core.conditions(spec, system, exact=exact, rtol=rtol)
    except NumericallyUnreliable as exc:
        res = {
            **head,
            "observer_exists": None,
            "certified": None,
            "unreliable": True,
            "message": _one_line(exc),
            "failing_condition": exc.condition.label if exc.condition else None,
            "checks": exc.checks,
            "conditions": None,
            "printed_forms": None,
        }
        return Outcome(4, res, f"numerically unreliable: {_one_line(exc)}", "conditions", spec)
    deciding = [c for c in conds if c.decides]
    exists, certified = existence(deciding)
    part = partition_L(system.L, system.C, rtol, spec.sliding)
    k = system.L.shape[0] - part.r_tilde
    message = {
        True: "an observer exists",
        False: "no observer exists",
        None: "not certified (the LMI, sufficient only, fails)"
        if certified is False
        else "undecided: a deciding condition is too close to call (try --exact)",
    }[exists]
    res = {
        **head,
        "observer_exists": exists,
        "certified": certified,
        "reliable": all(c.verdict is not None for c in deciding),
        "all_hold": all(c.verdict is True for c in deciding),
        "message": message,
        "r_tilde": part.r_tilde,
        "n22_size": k,
        "poles_needed": f"{k} (the whole spectrum of N22, fixed modes included)" if k else "none (N22 is empty)",
        "default_poles": DEFAULT_POLES_RULE if system.dt is None else DEFAULT_POLES_RULE_DISCRETE,
        "conditions": _condition_rows(deciding),
        "printed_forms": _condition_rows([c for c in conds if not c.decides]),
        "notes": list(opts["prepared"].notes) if opts.get("prepared") is not None else [],
    }
    return Outcome(0, res, None, "conditions", spec)


def _one_line(exc) -> str:
    return " ".join(str(exc).split())


# ----------------------------------------------------------------- output
def to_plain(x):
    """:func:`replication.formatting.to_json` without per-number overhead for arrays: real
    arrays go through ``tolist()`` (non-finite entries become None), complex ones as
    [re, im] pairs.

    Parameters
    ----------
    x : object

    Returns
    -------
    object
        Built from dict, list, str, int, float, bool and None only.
    """
    if isinstance(x, np.ndarray):
        a = np.asarray(x)
        if np.iscomplexobj(a):
            a = np.stack([a.real, a.imag], axis=-1).reshape(-1, 2)
        a = a.astype(float, copy=False)
        if a.ndim == 0:
            return to_json(float(a))
        if np.all(np.isfinite(a)):
            return a.tolist()
        return to_json(a)
    if isinstance(x, dict):
        return {str(k): to_plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_plain(v) for v in x]
    return to_json(x)


_NUMBER_TYPES = {float, int, type(None)}


def _is_row(v) -> bool:
    return isinstance(v, list) and set(map(type, v)) <= _NUMBER_TYPES  # (bool is not int here: type(True) is bool)


#: a record of scalars is written on one line when it fits in this many characters
DUMPS_LINE = 200


def dumps(obj, indent: int = 0) -> str:
    """JSON text of a plain object: one key a line, a vector on one line, a matrix one row a
    line (the C encoder writes each row: no per-number overhead in Python).

    Parameters
    ----------
    obj : object
        From :func:`to_plain`.
    indent : int, optional

    Returns
    -------
    str
    """
    pad, inner = " " * indent, " " * (indent + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        if all(not isinstance(v, (dict, list)) for v in obj.values()):  # a small record: one line if it fits
            line = json.dumps(obj, allow_nan=False, ensure_ascii=False)
            if len(line) <= DUMPS_LINE:
                return line
        items = [f"{inner}{json.dumps(k)}: {dumps(v, indent + 1)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, list):
        if not obj or _is_row(obj):
            return json.dumps(obj, allow_nan=False)
        if all(_is_row(r) for r in obj):
            return "[\n" + ",\n".join(inner + json.dumps(r, allow_nan=False) for r in obj) + "\n" + pad + "]"
        return "[\n" + ",\n".join(inner + dumps(v, indent + 1) for v in obj) + "\n" + pad + "]"
    return json.dumps(obj, allow_nan=False, ensure_ascii=False)


def render(out: Outcome, fmt: str = "json") -> str:
    """The outcome as JSON or as the text summary.

    Parameters
    ----------
    out : Outcome
    fmt : {"json", "text"}

    Returns
    -------
    str
    """
    if fmt == "json":
        return dumps(to_plain(out.result))
    return _text(out)


# ------------------------------------------------------------- text summary
#: matrices wider or taller than this are not spelled out in the text summary
TEXT_MAX_DIM = 8


def _fmt_matrix(M, rtol: float) -> str:
    """Rows of a matrix with 4 significant digits; entries below rtol·max|M| shown as 0."""
    M = np.atleast_2d(np.asarray(M, dtype=float))
    if M.size == 0:
        return f"[] ({M.shape[0]}x{M.shape[1]})"
    if max(M.shape) > TEXT_MAX_DIM:
        return f"{M.shape[0]}x{M.shape[1]} (see --format json)"
    scale = float(np.max(np.abs(M)))
    Mz = np.where(np.abs(M) <= rtol * scale, 0.0, M)
    return "[" + "; ".join(" ".join(fmt_num(x, 4) for x in r) for r in Mz) + "]"


def _modes(zs) -> str:
    return "{" + ", ".join(fmt_complex(complex(*z) if isinstance(z, (list, tuple)) else z, 4) for z in zs) + "}"


def _cond_line(c: dict) -> str:
    v = {True: "holds", False: "fails", None: "undecided"}[c["verdict"]]
    m = c["margin"]
    how = "" if c.get("exact_holds") is None else " (exact)"
    margin = "" if m is None else f", margin {fmt_num(m, 3)}"
    return f"  {c['label']} {v}{how}{margin}: {c['description']}"


def _text(out: Outcome) -> str:
    r, spec = out.result, out.spec
    from .tolerances import RANK_RTOL

    lines = [f"{out.command} {r['kind']}: {r['title']}"]
    td = r.get("time_domain")
    if td:
        lines.append(f"Time: {td['description']}; {td['equations']}.")
        lines += [f"Sampling: {x}" for x in (td.get("sampling") or {}).get("report", [])]
    if out.command == "conditions":
        lines.append(f"Answer: {r['message']}.")
        if r.get("n22_size") is not None:
            k = r["n22_size"]
            lines.append(
                f"r~ = {r['r_tilde']} sliding variable(s); N22 is {k}x{k}: give {k} pole{'s' if k != 1 else ''} "
                "(or none for the default)."
            )
        rows = r.get("conditions") or []
        lines += ["Deciding conditions (all_hold: " + ("yes" if r.get("all_hold") else "no") + "):"]
        lines += [_cond_line(c) for c in rows]
        printed = r.get("printed_forms") or []
        if printed:
            lines.append("The thesis' printed, equivalent and corrected forms (not deciding):")
            lines += [_cond_line(c) for c in printed]
        return unicode_math("\n".join(lines)) + "\n"
    lines.append(f"Answer: {r['message']}.")
    lines.append("Observer and error (the thesis' equations):")
    lines += [f"  {e}" for e in r["equations"]]
    obs = r.get("observer")
    if obs:
        rtol = RANK_RTOL
        lines.append("Matrices (4 significant digits; entries below 1e-10 of the largest shown as 0):")
        for k in tuple(spec.observer_names) + ("Gamma", "K_surface", "G"):
            if k in obs:
                lines.append(f"  {k} = {_fmt_matrix(obs[k], rtol)}")
        if not np.allclose(np.asarray(obs["Q"], dtype=float), np.eye(len(obs["Q"]))):
            lines.append(f"  Q = {_fmt_matrix(obs['Q'], rtol)}   (blocks and [e_y; e_1] refer to Q z)")
        k = r["n22_size"]
        movable = "exp(-dt), exp(-2 dt), ..." if td else "-1, -2, ..."
        asked = "requested" if r["requested_poles"] is not None else f"default (fixed modes kept, movable at {movable})"
        lines.append(
            f"N22 ({k}x{k}): eigenvalues {_modes(r['n22_eigenvalues'])}, {asked}; fixed modes "
            f"{_modes(r['fixed_modes'])}"
        )
        reach = r.get("reaching")
        if reach:
            lines += [f"Reaching: {x}" for x in reach["summary"]]
        for w in r.get("warnings") or []:
            lines.append(f"Warning: {w}")
        for n in r.get("notes") or []:
            lines.append(f"Note: {n}")
        worst = max(r["relative_residuals"].values(), default=0.0)
        lines.append(
            f"Verified: Theorem 1 residuals <= {fmt_num(worst, 2)} relative (threshold "
            f"{fmt_num(r['verification']['residual_threshold'], 2)})."
        )
    elif r.get("detail"):
        lines.append(f"Evidence: {r['detail']}")
    rows = r.get("conditions") or []
    if rows:
        lines.append("Deciding conditions:")
        lines += [_cond_line(c) for c in rows]
    return unicode_math("\n".join(lines)) + "\n"
