"""Command line interface (stable contract; the README's "Designing an observer" and each
command's --help describe it):

    python -m replication replicate [--only ch3,ch6] [--stage all|figures|report] [--out DIR] [--jobs N]
    python -m replication design KIND --system FILE.json [--exact] [--format json|text] [--printed-forms]
    python -m replication conditions KIND --system FILE.json [--exact] [--format json|text]
    python -m replication claims [--chapter chN] [--format table|json] [--no-cache]

Exit status: 0 success / designed; 1 the observer does not exist (JSON still printed);
2 invalid input (one line on stderr naming the problem); 3 internal error (a bug: please
report it); 4 numerically unreliable (no trustworthy answer in floating point; JSON still
printed); 5 not certified (Chapter 5: the necessary conditions hold, the sufficient LMI
fails; JSON still printed).  No traceback reaches the user.

This module only parses and dispatches: ``design``/``conditions`` to :mod:`replication.design_cli`,
``replicate``/``claims`` to :mod:`replication.pipeline`.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist


# ------------------------------------------------------------ design, conditions
def cmd_design(args) -> int:
    from .design_cli import design_outcome, load_system

    spec, system, opts = load_system(args.kind, args.system, exact=args.exact)
    return _emit(
        design_outcome(args.kind, spec, system, opts, exact=args.exact, printed_forms=args.printed_forms), args.format
    )


def cmd_conditions(args) -> int:
    from .design_cli import conditions_outcome, load_system

    spec, system, opts = load_system(args.kind, args.system, exact=args.exact)
    return _emit(conditions_outcome(args.kind, spec, system, opts, exact=args.exact), args.format)


def _emit(out, fmt: str) -> int:
    """Print the outcome (stdout) and its one line (stderr); return its exit status."""
    from .design_cli import render

    sys.stdout.write(render(out, fmt) + ("\n" if fmt == "json" else ""))
    if out.message:
        print(out.message, file=sys.stderr)
    return out.status


def _one_line(exc) -> str:
    return " ".join(str(exc).split())


# ----------------------------------------------------------------- replicate
def cmd_replicate(args) -> int:
    from .pipeline import replicate

    replicate(args.only, args.stage, Path(args.out).resolve() if args.out else None, args.jobs)
    return 0


def cmd_claims(args) -> int:
    from .pipeline import claims

    rows = claims(args.chapter, use_cache=not args.no_cache)
    if args.format == "json":
        print(json.dumps(rows, indent=1, ensure_ascii=False, allow_nan=False))
    else:
        print_claims_table(rows)
    return 0


def print_claims_table(rows) -> None:
    """``claims --format table``: one line a claim, its note and its readings indented below."""
    w = max(len(r["id"]) for r in rows) if rows else 10
    for r in rows:
        kind = r["erratum_kind"] or r["differs_kind"]
        print(
            f"{r['id']:<{w}}  {r['verdict'] + (f' ({kind})' if kind else ''):<13}  printed {r['printed']}  "
            f"recomputed {r['recomputed']}"
            + (f"\n{'':<{w}}  note: {r['note']}" if r["note"] else "")
            + "".join(f"\n{'':<{w}}  under {o['reading']}: {o['verdict']}" for o in r["readings"])
        )


# ------------------------------------------------------------------ parser
def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), as the contract requires."""

    def error(self, message):
        print(f"invalid input: {' '.join(message.split())} (see python -m replication --help)", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    from .design_cli import help_epilog

    p = _Parser(
        prog="python -m replication",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Replication suite and observer design tool for N. Nikraz (2008), Sliding Mode Functional "
        "Observers.\nEach command has its own --help (design --help lists the kinds, the keys of "
        "a system file and the exit statuses).",
    )
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser, metavar="COMMAND")
    r = sub.add_parser("replicate", help="recompute every chapter, figures and REPORT.md")
    r.add_argument("--only", help="comma-separated chapters, e.g. ch3,ch6")
    r.add_argument(
        "--stage",
        choices=("all", "figures", "report"),
        default="all",
        help="all (default): chapters, figures and REPORT.md; figures: figures only; report: REPORT.md "
        "without drawing figures",
    )
    r.add_argument("--out", help="directory to write REPORT.md and figures/ into (default: the current directory)")
    r.add_argument(
        "--jobs",
        type=_positive_int,
        help="worker processes (default: the number of cores, at most 4); the output does not depend on it",
    )
    for name, what in (
        ("design", "design an observer for your own system (a JSON file)"),
        ("conditions", "evaluate every existence condition for your own system (a JSON file)"),
    ):
        d = sub.add_parser(
            name,
            help=what,
            description=what[0].upper() + what[1:] + ".",
            epilog=help_epilog(name),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        d.add_argument(
            "kind",
            metavar="KIND",
            help="the system class: darouach, neutral, unknown-input, lipschitz or descriptor (below)",
        )
        d.add_argument(
            "--system",
            required=True,
            metavar="FILE.json",
            help="JSON object with the matrices under the thesis' letters (keys below)",
        )
        d.add_argument(
            "--exact",
            action="store_true",
            help="read the numbers exactly as typed and decide every "
            "condition in exact rational arithmetic too; the exact decision decides",
        )
        d.add_argument(
            "--format",
            choices=("json", "text"),
            default="json",
            help="json (default): the machine format, every key; text: a summary of about 60 lines",
        )
        if name == "design":
            d.add_argument(
                "--printed-forms",
                action="store_true",
                help="also evaluate the thesis' printed and equivalent condition forms (printed_forms)",
            )
    c = sub.add_parser("claims", help="list the claims with computed verdicts")
    c.add_argument("--chapter", help="comma-separated chapters, e.g. ch4 (default: all)")
    c.add_argument(
        "--format",
        choices=("table", "json"),
        default="table",
        help="table (default): one line a claim; json: every field",
    )
    c.add_argument(
        "--no-cache",
        action="store_true",
        help="recompute even if the claims cache holds rows for this package and environment (the "
        "cache is keyed on a hash of the package files and installed versions, so it is never "
        "stale; replicate and claims write it)",
    )
    return p


def main(argv=None) -> int:
    import warnings

    # the contract is one line on stderr: numerical warnings are not shown (every result
    # is checked for finiteness and verified before it is reported)
    warnings.simplefilter("ignore")
    parser = build_parser()
    args = parser.parse_args(argv)
    handlers = {"replicate": cmd_replicate, "design": cmd_design, "conditions": cmd_conditions, "claims": cmd_claims}
    try:
        return handlers[args.cmd](args)
    except InvalidSystem as exc:
        print(f"invalid input: {_one_line(exc)}", file=sys.stderr)
        return 2
    except NotCertified as exc:  # raised outside design (should not happen) — still no traceback
        print(_one_line(exc), file=sys.stderr)
        return 5
    except ObserverDoesNotExist as exc:  # raised outside design (should not happen) — still no traceback
        print(f"observer does not exist: {_one_line(exc)}", file=sys.stderr)
        return 1
    except NumericallyUnreliable as exc:
        print(f"numerically unreliable: {_one_line(exc)}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): not an error of ours
        return 0
    except Exception as exc:  # noqa: BLE001 — the contract: never a traceback to the user
        print(f"internal error (please report): {type(exc).__name__}: {_one_line(exc)}", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
