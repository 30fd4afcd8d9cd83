"""``python -m symbolic [--json PATH]``: run every step, print ``[status] id labels: title``.

Exits 1 iff a step the modules assert to hold (as printed or after its stated correction)
did not hold; errata (status 'fails' on a step not asserted) do not change the exit code.
"""
from __future__ import annotations

import argparse
import json
import sys

from . import run_all


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m symbolic", description=__doc__)
    ap.add_argument("--json", metavar="PATH", help="also write the steps as JSON to PATH")
    args = ap.parse_args(argv)
    steps = run_all()
    for st in steps:
        print(f"[{st.status}] {st.id} {st.labels}: {st.title}")
    bad = [st for st in steps if st.failed_assertion]
    counts = {}
    for st in steps:
        counts[st.status] = counts.get(st.status, 0) + 1
    print(f"{len(steps)} steps: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    for st in bad:
        print(f"ASSERTED STEP DID NOT HOLD: {st.id}: {st.detail}", file=sys.stderr)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump([st.as_dict() for st in steps], fh, sort_keys=True, indent=1)
            fh.write("\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
