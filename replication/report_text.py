"""Text shaping for the report pages: whole sentences for table cells, wrapped prose.

A table cell never ends cut short: it holds the whole text, or the whole sentences of it that
fit (and a link to the full text in the evidence), or only that link.  A prose line longer than
:data:`MAX_LINE` is wrapped (Markdown joins the lines of a paragraph again, so the page reads
the same); tables cannot be wrapped, so their cells are given budgets instead.
"""

from __future__ import annotations

import re
import textwrap

__all__ = ["MAX_LINE", "WRAP_WIDTH", "whole_sentences", "wrap_prose", "sentence_end_ok"]

#: the longest line a page may have outside ``<details>`` (a reader's editor, a diff)
MAX_LINE = 400
#: the width long prose lines are wrapped at
WRAP_WIDTH = 120
#: words that end with a full stop without ending a sentence
_ABBREVIATIONS = frozenset(
    {
        "e.g",
        "i.e",
        "cf",
        "fig",
        "figs",
        "eq",
        "eqs",
        "vs",
        "resp",
        "approx",
        "ch",
        "sec",
        "pp",
        "al",
        "ref",
        "refs",
        "thm",
        "cor",
    }
)
#: a full stop, question or exclamation mark, its closing quotes/brackets, then a space
_END = re.compile(r"[.!?][)\]”’\"']*(?=\s)")
_OPEN, _CLOSE = "([{", ")]}"


def _balanced(s: str) -> bool:
    depth = 0
    for ch in s:
        if ch in _OPEN:
            depth += 1
        elif ch in _CLOSE:
            depth -= 1
    return depth == 0 and s.count("`") % 2 == 0 and s.count("**") % 2 == 0


def sentence_end_ok(text: str, end: int) -> bool:
    """Whether ``text[:end]`` ends a sentence: a terminator not after an abbreviation, followed
    by the start of a sentence, with every bracket, code span and bold mark closed.

    Parameters
    ----------
    text : str
        The paragraph.
    end : int
        The candidate end of a sentence (an index into ``text``).

    Returns
    -------
    bool
    """
    head = text[:end].rstrip(")]”’\"'")
    if not head or head[-1] not in ".!?":
        return False
    word = re.search(r"([A-Za-z.]+)\.$", head)
    if head[-1] == "." and word and word.group(1).lower() in _ABBREVIATIONS:
        return False
    rest = text[end:].lstrip()
    if rest and not (rest[0].isupper() or rest[0].isdigit() or rest[0] in "([*`“\"'§"):
        return False
    return _balanced(text[:end])


def whole_sentences(text: str, limit: int) -> str | None:
    """The whole text when it fits in ``limit`` characters, else its longest run of leading whole
    sentences that fits, else None (the caller then links to the full text instead).

    Parameters
    ----------
    text : str
    limit : int

    Returns
    -------
    str or None
    """
    text = text.strip()
    if len(text) <= limit:
        return text
    best = None
    for m in _END.finditer(text):
        if m.end() > limit:
            break
        if sentence_end_ok(text, m.end()):
            best = text[: m.end()]
    return best


#: a line that, at the start of a continuation, would open a list, heading, quote, table or HTML block
_RISKY_START = re.compile(r"^(?:[-+*#>|=<~`]|\d+[.)](?:\s|$))")


def wrap_prose(page: str) -> str:
    """Wrap every prose line longer than :data:`MAX_LINE` at :data:`WRAP_WIDTH` (list items keep
    their indentation); tables, headings and the inside of ``<details>`` are left as they are.

    Parameters
    ----------
    page : str
        A whole Markdown page.

    Returns
    -------
    str
        The page with its prose wrapped.
    """
    out, depth = [], 0
    for line in page.split("\n"):
        opens = line.count("<details>")
        if depth or opens or len(line) <= MAX_LINE or line.lstrip().startswith(("|", "#")):
            out.append(line)
        else:
            out += _wrap_line(line)
        depth += opens - line.count("</details>")
    return "\n".join(out)


def _wrap_line(line: str) -> list[str]:
    lead = " " * (len(line) - len(line.lstrip()))
    item = re.match(r"\s*(?:[-*+]|\d+[.)])\s+", line)
    indent = " " * item.end() if item else lead
    lines = textwrap.wrap(
        line.strip(),
        WRAP_WIDTH,
        initial_indent=lead,
        subsequent_indent=indent,
        break_long_words=False,
        break_on_hyphens=False,
    )
    merged = lines[:1]
    for ln in lines[1:]:  # never let a continuation line open a block of its own
        if _RISKY_START.match(ln.strip()):
            merged[-1] += " " + ln.strip()
        else:
            merged.append(ln)
    return merged
