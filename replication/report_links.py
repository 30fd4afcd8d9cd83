"""Links between the report's pages: written page-independently, resolved per page, checked.

The section builders of :mod:`replication.report` write a link to an anchor as ``(@#anchor)``
and a link to a file of the output tree as ``(@path)`` (``path`` relative to the directory of
REPORT.md), without knowing which page they end up on.  :func:`resolve_links` turns them into
relative links once every page exists (an anchor is looked up on the page that defines it), and
:func:`check_references` refuses pages with a link that does not resolve or an id nothing defines.
"""

from __future__ import annotations

import posixpath
import re

__all__ = ["anchors_of", "resolve_links", "dangling_links", "check_references", "MENTION"]

_ANCHOR = re.compile(r'<a id="([^"]+)"></a>')
_MARKED = re.compile(r"\]\(@([^)#]*)(#[^)]*)?\)")
_LINK = re.compile(r"\]\(([^)\s]+)\)")
#: a mention of an id in prose: chapter prefix, a dot, an identifier (dots allowed inside)
MENTION = re.compile(r"\b((?:ch\d|app[a-c]|ch2_comparison|beyond)\.[A-Za-z0-9_.]*[A-Za-z0-9_])")


def anchors_of(text: str) -> set[str]:
    """The anchors a page defines (``<a id="..."></a>``).

    Parameters
    ----------
    text : str
        A Markdown page.

    Returns
    -------
    set of str
    """
    return set(_ANCHOR.findall(text))


def _relative(page: str, target: str) -> str:
    return posixpath.relpath(target, posixpath.dirname(page) or ".")


def resolve_links(pages: dict[str, str]) -> dict[str, str]:
    """Every marked link made relative to its page.

    Parameters
    ----------
    pages : dict[str, str]
        Page path (relative to the output directory, e.g. ``report/ch3.md``) → text with marked links.

    Returns
    -------
    dict[str, str]

    Raises
    ------
    ValueError
        An anchor defined on two pages, or a marked link to an anchor no page defines.
    """
    home: dict[str, str] = {}
    twice = set()
    for path, text in pages.items():
        for a in anchors_of(text):
            if a in home:
                twice.add(a)
            home[a] = path
    if twice:
        raise ValueError(f"report pages define the same anchors twice: {sorted(twice)[:10]}")
    missing = set()

    def fix(page, m):
        target, frag = m.group(1), m.group(2) or ""
        if not target:  # an anchor: on the page that defines it
            target = home.get(frag[1:])
            if target is None:
                missing.add(frag[1:])
                return m.group(0)
        rel = (posixpath.basename(page) if not frag else "") if target == page else _relative(page, target)
        return f"]({rel}{frag})"

    out = {path: _MARKED.sub(lambda m, p=path: fix(p, m), text) for path, text in pages.items()}
    if missing:
        raise ValueError(f"report pages link to anchors no page defines: {sorted(missing)[:10]}")
    return out


def dangling_links(pages: dict[str, str]) -> list[str]:
    """The links of ``pages`` that do not resolve ("page: link"): to a Markdown page that is not
    among them, or to an anchor its page does not define.  Links to other files (figures,
    BENCH.md) and to web addresses are not checked here.

    Parameters
    ----------
    pages : dict[str, str]
        Page path (relative to the output directory) → text, links resolved.

    Returns
    -------
    list of str
    """
    anchors = {path: anchors_of(text) for path, text in pages.items()}
    out = set()
    for path, text in pages.items():
        for link in _LINK.findall(text):
            target, _, frag = link.partition("#")
            if "://" in target or (target and not target.endswith(".md")) or target == "BENCH.md":
                continue
            dest = posixpath.normpath(posixpath.join(posixpath.dirname(path), target)) if target else path
            if dest not in pages or (frag and frag not in anchors[dest]):
                out.add(f"{path}: {link}")
    return sorted(out)


def check_references(pages: dict[str, str] | str, known: set[str]) -> None:
    """Refuse pages with a link that does not resolve (:func:`dangling_links`) or a mention of
    an id nothing defines (a renamed claim, a typo in a note): every reference must resolve.

    Parameters
    ----------
    pages : dict[str, str] or str
        Page path → text (a single text is the page ``REPORT.md``).
    known : set of str
        Every id a page may mention.

    Raises
    ------
    ValueError
        Naming the dangling links and unknown ids.
    """
    if isinstance(pages, str):
        pages = {"REPORT.md": pages}
    dangling = dangling_links(pages)
    # ids in prose, not the page names of links
    unknown = sorted({m for text in pages.values() for m in MENTION.findall(_LINK.sub("]", text))} - known)
    if dangling or unknown:
        raise ValueError(
            f"the report has unresolved references: links to missing anchors {dangling[:10]}, "
            f"unknown ids {unknown[:10]}"
        )
