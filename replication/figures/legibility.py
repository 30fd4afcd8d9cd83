"""What makes a figure readable, checked on the drawn figure (text bounding boxes from the renderer).

A figure passes when

* every text lies inside the figure, and no two texts overlap (titles, axis and tick labels,
  legends, annotations, figure texts; a legend's frame counts as one box);
* every axis that shows tick labels has a label, and when the ticks are numbers the label gives
  a unit in brackets (``t [s]``, ``e_y [pu]``; ``[-]`` for a dimensionless quantity);
* every text written inside an axes (annotations, notes) lies inside its frame, clear of the
  spines;
* no legend covers a plotted curve (legends sit outside the data).

:func:`problems` lists what fails; :func:`check` raises, naming the figure.  ``style.save`` calls
:func:`check` on every figure it writes, so ``make replicate`` and every test that draws a figure
refuse an unreadable one.
"""

from __future__ import annotations

import itertools
import re

from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.text import Text

__all__ = ["problems", "check", "OVERLAP_PX", "FRAME_CLEARANCE_PX", "FIGURE_CLEARANCE_PX"]

#: two boxes may share this many pixels (at 100 dpi) before they overlap: antialiased glyph
#: boxes of neighbouring labels meet at their edges without covering each other
OVERLAP_PX = 1.0
#: a text inside an axes keeps this far from the spines (at 100 dpi), so it never touches the frame
FRAME_CLEARANCE_PX = 2.0
#: the unit of an axis label: "[...]" at its end, or before a closing remark in parentheses
_UNIT = re.compile(r"\[[^\]]+\](\s*\([^)]*\))?\s*$")
#: every text keeps this far from the figure's edge (at 100 dpi): glyphs are hinted wider at low
#: resolution, and a title that ends exactly at the edge is cut at 70 dpi
FIGURE_CLEARANCE_PX = 3.0
_DPI = 100
#: what remains of a number's tick label once this is removed is empty: digits, signs, exponents, mathtext
_NOT_NUMBER = re.compile(r"[0-9.,+\-\u2212e×$^{}\\ ]|mathdefault|times")


def _shown(t: Text) -> bool:
    return t.get_visible() and bool(t.get_text().strip())


def _tick_labels(axis, ax_box, horizontal: bool) -> list[Text]:
    """The tick labels the axis draws: visible, non-empty, with their tick inside the view."""
    out = []
    for t in axis.get_ticklabels(which="both"):
        if not _shown(t):
            continue
        bb = t.get_window_extent()
        mid = (bb.x0 + bb.x1) / 2 if horizontal else (bb.y0 + bb.y1) / 2
        lo, hi = (ax_box.x0, ax_box.x1) if horizontal else (ax_box.y0, ax_box.y1)
        if lo - 1 <= mid <= hi + 1:
            out.append(t)
    return out


def _drawn_ticks(fig, renderer) -> dict:
    """id(axis) → the tick labels it draws, for every axis of a visible axes with its axis on."""
    out = {}
    for ax in fig.axes:
        if ax.get_visible() and ax.axison:
            box = ax.get_window_extent(renderer)
            out[id(ax.xaxis)] = _tick_labels(ax.xaxis, box, True)
            out[id(ax.yaxis)] = _tick_labels(ax.yaxis, box, False)
    return out


def _boxes(fig, renderer, ticks) -> list[tuple[str, object, object]]:
    """(label, bounding box, owner) of every text drawn, legends as one box each."""
    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        texts = [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]  # noqa: SLF001
        texts += ticks.get(id(ax.xaxis), []) + ticks.get(id(ax.yaxis), [])
        texts += list(ax.texts)
        out += [(t.get_text(), _text_box(t, renderer), ax) for t in texts if _shown(t)]
    out += [(t.get_text(), _text_box(t, renderer), fig) for t in fig.texts if _shown(t)]
    for leg in _legends(fig):
        out.append(
            (f"legend [{', '.join(t.get_text() for t in leg.get_texts())}]", leg.get_window_extent(renderer), leg)
        )
    return out


def _text_box(t: Text, renderer):
    """The box of the text itself (an annotation's arrow is not text)."""
    return Text.get_window_extent(t, renderer)


def _legends(fig) -> list[Legend]:
    legs = [ax.get_legend() for ax in fig.axes] + list(fig.legends)
    return [g for g in legs if g is not None and g.get_visible()]


def _numeric(ticks) -> bool:
    """Are these tick labels numbers (then the axis needs a unit), not categories?"""
    return any(re.search(r"[0-9]", t.get_text()) and not _NOT_NUMBER.sub("", t.get_text()) for t in ticks)


def _overlap(a, b) -> bool:
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > OVERLAP_PX) and (min(a.y1, b.y1) - max(a.y0, b.y0) > OVERLAP_PX)


def _outside_figure(fig, boxes) -> list[str]:
    page, c = fig.bbox, FIGURE_CLEARANCE_PX
    return [
        f"text {a!r} leaves the figure (or touches its edge)"
        for a, bb, _ in boxes
        if bb.x0 < page.x0 + c or bb.x1 > page.x1 - c or bb.y0 < page.y0 + c or bb.y1 > page.y1 - c
    ]


def _overlapping_texts(boxes) -> list[str]:
    return [
        f"text {a!r} overlaps {b!r}" for (a, ba, _), (b, bb, _) in itertools.combinations(boxes, 2) if _overlap(ba, bb)
    ]


def _axis_labels(fig, ticks) -> list[str]:
    out = []
    for i, ax in enumerate(fig.axes):
        if not (ax.get_visible() and ax.axison):
            continue
        name = ax.get_title() or f"axes {i}"
        for axis, which in ((ax.xaxis, "x"), (ax.yaxis, "y")):
            drawn = ticks[id(axis)]
            if not drawn:
                continue  # no tick labels (an inner axis of shared axes): no label needed
            label = axis.label.get_text().strip() if axis.label.get_visible() else ""
            if not label:
                out.append(f"{name}: the {which} axis has no label")
            elif _numeric(drawn) and not _UNIT.search(label):
                out.append(f"{name}: the {which} axis label {label!r} gives no unit in brackets")
    return out


def _inside_frames(fig, renderer) -> list[str]:
    out = []
    for ax in fig.axes:
        if not (ax.get_visible() and ax.axison):
            continue
        frame = ax.get_window_extent(renderer)
        c = FRAME_CLEARANCE_PX
        for t in ax.texts:
            if not _shown(t):
                continue
            bb = _text_box(t, renderer)
            if bb.x0 < frame.x0 + c or bb.x1 > frame.x1 - c or bb.y0 < frame.y0 + c or bb.y1 > frame.y1 - c:
                out.append(f"{ax.get_title() or 'an axes'}: note {t.get_text()!r} is not inside the frame")
    return out


def _legends_over_data(fig, renderer) -> list[str]:
    out = []
    lines = [(ax, ln) for ax in fig.axes for ln in ax.get_lines() if ln.get_visible() and len(ln.get_xdata())]
    for leg in _legends(fig):
        bb = leg.get_window_extent(renderer)
        hit = [ln.get_label() for ax, ln in lines if _crosses(ln, bb, ax)]
        if hit:
            out.append(f"legend [{', '.join(t.get_text() for t in leg.get_texts())}] covers the curve(s) {hit}")
    return out


def _crosses(line: Line2D, bb, ax) -> bool:
    """Does the drawn part of ``line`` (clipped to its axes) pass through the box ``bb``?"""
    clip = ax.get_window_extent()
    x0, y0, x1, y1 = max(bb.x0, clip.x0), max(bb.y0, clip.y0), min(bb.x1, clip.x1), min(bb.y1, clip.y1)
    if x0 >= x1 or y0 >= y1:
        return False
    from matplotlib.transforms import Bbox

    path = line.get_transform().transform_path(line.get_path())
    return bool(path.intersects_bbox(Bbox([[x0, y0], [x1, y1]]), filled=False))


def problems(fig) -> list[str]:
    """Everything that makes ``fig`` hard to read (empty when it passes); see the module docstring.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure as it will be saved (laid out).

    Returns
    -------
    list of str
    """
    old = fig.get_dpi()
    fig.set_dpi(_DPI)
    try:
        fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        ticks = _drawn_ticks(fig, renderer)
        boxes = _boxes(fig, renderer, ticks)
        out = _outside_figure(fig, boxes) + _overlapping_texts(boxes) + _axis_labels(fig, ticks)
        out += _inside_frames(fig, renderer) + _legends_over_data(fig, renderer)
    finally:
        fig.set_dpi(old)
    return out


def check(fig, name: str) -> None:
    """Refuse an unreadable figure.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    name : str
        The figure's file stem, for the message.

    Raises
    ------
    ValueError
        Naming the figure and what makes it unreadable.
    """
    found = problems(fig)
    if found:
        raise ValueError(f"figure {name} is not readable: " + "; ".join(found))
