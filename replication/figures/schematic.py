"""Shared drawing helper for the thesis' block diagrams (the schematic figures).

A :class:`Diagram` is a figure whose data coordinates are inches (origin bottom left),
so sizes and offsets read the same in every figure.  It draws blocks, summing
junctions, split points, orthogonal wires with arrow heads and labels, dashed
grouping frames and coloured areas; labels are mathtext (no LaTeX install).
A figure module writes ``Diagram.fig`` with :func:`style.save` (deterministic PDF and SVG).
"""

from __future__ import annotations

from dataclasses import dataclass

from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, FancyBboxPatch, Rectangle

from . import style

__all__ = ["Diagram", "Node", "LW", "FS", "AREAS"]

LW = 0.8  #: line width [pt] of wires and outlines: thin, black
FS = 8.5  #: label font size [pt]: legible when a 6.5 in figure is shown at page width
#: light fill and edge colour of the coloured areas (blue/red as Fig. 2.3's text asks; grey groups)
AREAS = {"blue": ("#e4edf9", "#1f4e9c"), "red": ("#fbe4e1", "#c0392b"), "grey": ("#efefef", "#777777")}
#: length [in] of the last segment's stub that carries the arrow head (the head is 0.0625 in long)
_HEAD_STUB = 0.05
_Z = {"area": 0, "frame": 1, "wire": 2, "node": 3, "text": 4}


@dataclass(frozen=True)
class Node:
    """A drawn element (block, summing junction or split point) and its anchors.

    ``n, s, e, w`` are the midpoints of its sides (for a junction: points on the circle).
    """

    x: float
    y: float
    hw: float  # half width
    hh: float  # half height

    def at(self, side: str, off: float = 0.0) -> tuple[float, float]:
        """Point on ``side`` ('n', 's', 'e', 'w') shifted by ``off`` inches along that side."""
        dx, dy = {"n": (0, 1), "s": (0, -1), "e": (1, 0), "w": (-1, 0)}[side]
        if dx:
            return (self.x + dx * self.hw, self.y + off)
        return (self.x + off, self.y + dy * self.hh)

    n = property(lambda self: self.at("n"))
    s = property(lambda self: self.at("s"))
    e = property(lambda self: self.at("e"))
    w = property(lambda self: self.at("w"))
    c = property(lambda self: (self.x, self.y))


class Diagram:
    """A block diagram ``width`` x ``height`` inches; draw with the methods, save ``fig``.

    Parameters
    ----------
    width, height : float
        Figure size in inches (also the extent of the data coordinates).
    """

    def __init__(self, width: float = 6.5, height: float = 3.0):
        self.fig, self.ax = style.figure(figsize=(width, height))
        ax = self.ax
        ax.set_position([0, 0, 1, 1])
        ax.set_xlim(0, width)
        ax.set_ylim(0, height)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.grid(False)

    # ------------------------------------------------------------------ nodes
    def block(self, x, y, text, w=0.9, h=0.42, fc="white", ec="black", fs=FS, lw=LW) -> Node:
        """A rectangular block centred at (x, y) holding ``text`` (mathtext allowed, ``\\n`` for lines)."""
        self.ax.add_patch(Rectangle((x - w / 2, y - h / 2), w, h, fc=fc, ec=ec, lw=lw, zorder=_Z["node"]))
        self.text(x, y, text, fs=fs)
        return Node(x, y, w / 2, h / 2)

    def integrator(self, x, y, w=0.36, h=0.36) -> Node:
        """An integrator block (``∫``)."""
        return self.block(x, y, r"$\int$", w=w, h=h, fs=FS + 1.5)

    def sum(self, x, y, signs: dict | None = None, r=0.09) -> Node:
        """A summing junction; ``signs`` maps an input side ('w', 'n', 's', 'e') to '+' or '-'."""
        self.ax.add_patch(Circle((x, y), r, fc="white", ec="black", lw=LW, zorder=_Z["node"]))
        for side, sg in (signs or {}).items():
            dx, dy = {"w": (-1.55, 1.45), "e": (1.55, 1.45), "n": (1.5, 1.6), "s": (1.5, -1.6)}[side]
            self.text(x + dx * r, y + dy * r, "\u2212" if sg == "-" else "+", fs=FS - 1.5)
        return Node(x, y, r, r)

    def dot(self, x, y, r=0.028) -> Node:
        """A split point (filled dot) where one signal goes to several places."""
        self.ax.add_patch(Circle((x, y), r, fc="black", ec="none", zorder=_Z["node"]))
        return Node(x, y, 0.0, 0.0)

    # ------------------------------------------------------------------ wires and text
    def wire(self, *pts, arrow=True, label=None, seg=0, pos=0.5, side=None, fs=FS, dashed=False, color="black"):
        """An orthogonal (or any) polyline through ``pts``, ending in an arrow head.

        ``label`` is written beside segment ``seg`` (default: the first) at fraction ``pos``,
        on ``side`` ('above', 'below', 'left', 'right'; default above/right).
        """
        ls = (0, (3, 2)) if dashed else "-"
        pts = [tuple(map(float, p)) for p in pts]
        line = list(pts)
        if arrow:  # the line stops where the arrow head's stub begins, so the head keeps its point
            (x0, y0), (x1, y1) = pts[-2], pts[-1]
            length = max(abs(x1 - x0), abs(y1 - y0))
            k = min(1.0, _HEAD_STUB / length) if length else 1.0
            line[-1] = (x1 - k * (x1 - x0), y1 - k * (y1 - y0))
        # every segment is one line (drawn and pixel-snapped alike in every backend); the arrow
        # head is a patch on a stub of the last segment
        xs, ys = zip(*line)
        self.ax.add_line(Line2D(xs, ys, lw=LW, color=color, ls=ls, solid_capstyle="butt", zorder=_Z["wire"]))
        if arrow:
            self.ax.add_patch(
                FancyArrowPatch(
                    line[-1],
                    pts[-1],
                    arrowstyle="-|>,head_length=0.45,head_width=0.2",
                    mutation_scale=10,
                    lw=LW,
                    color=color,
                    shrinkA=0,
                    shrinkB=0,
                    zorder=_Z["wire"],
                )
            )
        if label is not None:
            self.wire_label(pts, label, seg=seg, pos=pos, side=side, fs=fs)

    def wire_label(self, pts, label, seg=0, pos=0.5, side=None, fs=FS, gap=0.05):
        """Write ``label`` beside segment ``seg`` of the polyline ``pts``."""
        (x0, y0), (x1, y1) = pts[seg], pts[seg + 1]
        x, y = x0 + pos * (x1 - x0), y0 + pos * (y1 - y0)
        horizontal = abs(y1 - y0) <= abs(x1 - x0)
        side = side or ("above" if horizontal else "right")
        dx, dy, ha, va = {
            "above": (0, gap, "center", "bottom"),
            "below": (0, -gap, "center", "top"),
            "left": (-gap, 0, "right", "center"),
            "right": (gap, 0, "left", "center"),
        }[side]
        self.text(x + dx, y + dy, label, ha=ha, va=va, fs=fs)

    def text(self, x, y, s, ha="center", va="center", fs=FS, color="black", **kw):
        """Text (mathtext allowed) at (x, y) inches."""
        self.ax.text(x, y, s, ha=ha, va=va, fontsize=fs, color=color, zorder=_Z["text"], multialignment="center", **kw)

    # ------------------------------------------------------------------ grouping
    def frame(self, x0, y0, x1, y1, label=None, color="0.35", loc="nw", fs=FS - 0.5):
        """A dashed grouping frame with an optional ``label`` at corner ``loc`` ('nw', 'ne', 'sw', 'se')."""
        self.ax.add_patch(
            Rectangle((x0, y0), x1 - x0, y1 - y0, fc="none", ec=color, lw=LW, ls=(0, (4, 2.5)), zorder=_Z["frame"])
        )
        self._corner_label(x0, y0, x1, y1, label, loc, color, fs)

    def area(self, x0, y0, x1, y1, colour="grey", label=None, loc="nw", fs=FS - 0.5):
        """A coloured (light fill) rounded area grouping part of a diagram."""
        fc, ec = AREAS[colour]
        self.ax.add_patch(
            FancyBboxPatch(
                (x0, y0),
                x1 - x0,
                y1 - y0,
                boxstyle="round,pad=0,rounding_size=0.08",
                fc=fc,
                ec=ec,
                lw=LW,
                zorder=_Z["area"],
            )
        )
        self._corner_label(x0, y0, x1, y1, label, loc, ec, fs)

    def _corner_label(self, x0, y0, x1, y1, label, loc, color, fs, pad=0.06):
        if label is None:
            return
        x, ha = (x0 + pad, "left") if loc[1] == "w" else (x1 - pad, "right")
        y, va = (y1 - pad, "top") if loc[0] == "n" else (y0 + pad, "bottom")
        self.text(x, y, label, ha=ha, va=va, fs=fs, color=color, style="italic")
