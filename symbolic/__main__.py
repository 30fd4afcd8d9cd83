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
        write_json(args.json, [st.as_dict() for st in steps])
    return 1 if bad else 0


def write_json(path, data) -> None:
    """Write ``data`` as JSON to ``path`` atomically: into a temporary file in the same
    directory, then renamed into place, so an interrupted run leaves the old file or the new
    one, never half of one (symbolic imports nothing from ``replication``)."""
    import os
    import tempfile

    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=".tmp", dir=os.path.dirname(path) or ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh, sort_keys=True, indent=1)
            fh.write("\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


if __name__ == "__main__":
    sys.exit(main())
