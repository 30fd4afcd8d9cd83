"""Writing output files so that an interrupted run never leaves a half-written one.

Every file the suite produces (REPORT.md, figures, BENCH.md, JSON logs) is written to a
temporary file in the same directory and then renamed into place with ``os.replace``,
which is atomic on POSIX file systems: a reader (or the next run) sees either the
previous file or the new one, whole.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "write_text", "write_bytes"]


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path next to ``path``; on success rename it to ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The final location.  Its directory is created if missing.

    Yields
    ------
    pathlib.Path
        Where to write.  If the block raises (or the process dies), the final file is
        untouched and the temporary one is removed (or left as ``.<name>.*.tmp``,
        never under the final name).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text(path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
    text : str
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_bytes(path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
    data : bytes
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
