"""Shared figure style: headless (Agg), mathtext (no LaTeX), deterministic PDF and SVG.

Every figure is written twice: a PDF for print (``figures/pdf/<name>.pdf``) and an SVG
that REPORT.md shows inline (``figures/svg/<name>.svg``).  Both carry no creation date
or producer version, the SVG ids come from a fixed hash salt, and both are written
atomically, so two runs give byte-identical files and an interrupted run leaves the
previous ones intact.
"""

from __future__ import annotations

import logging
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
# fontTools warns about the zero timestamps of subset fonts (which make the PDFs reproducible)
logging.getLogger("fontTools").setLevel(logging.ERROR)
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import mathtext  # noqa: E402

from ..outputs import atomic_path  # noqa: E402


def _share_mathtext_parses() -> None:
    """Parse each mathtext string once per process instead of once per renderer.

    matplotlib caches parses with ``functools.lru_cache`` on the method ``_parse_cached``, whose
    key includes the parser instance, and every PDF or SVG renderer makes its own parser: the
    ~570 distinct (string, dpi, font) of the figures were parsed 1,831 times, about a fifth of the
    figure stage.  The parse depends on the parser only through its output type, so the shared
    cache keys on that instead; the figures are byte-identical (the same parse, reused).
    """
    original = mathtext.MathTextParser._parse_cached
    if getattr(original, "shared_by_replication", False):
        return
    parse = getattr(original, "__wrapped__", original)
    cache: dict = {}

    def _parse_cached(self, s, dpi, prop, antialiased, load_glyph_flags):
        key = (self._output_type, s, dpi, prop, antialiased, load_glyph_flags)
        if key not in cache:
            cache[key] = parse(self, s, dpi, prop, antialiased, load_glyph_flags)
        return cache[key]

    _parse_cached.shared_by_replication = True
    mathtext.MathTextParser._parse_cached = _parse_cached


_share_mathtext_parses()

RC = {
    "font.family": "DejaVu Sans",
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.3,
    "figure.dpi": 100,
    "savefig.bbox": "standard",
    "pdf.fonttype": 42,
    "svg.fonttype": "path",
    "svg.hashsalt": "nikraz-2008-replication",
    "path.simplify": True,
    "legend.fontsize": 8,
    "axes.prop_cycle": matplotlib.cycler(color=["#1f4e9c", "#c0392b", "#2e8b57", "#7d3c98"]),
}
#: eight colours told apart in print and by the common colour-vision deficiencies (the first four are
#: the default cycle); where curves overlap, a line style from LINESTYLES goes with each colour
COLORS = ("#1f4e9c", "#c0392b", "#2e8b57", "#7d3c98", "#d68910", "#17a2b8", "#5d6d7e", "#e84393")
LINESTYLES = ("-", "--", "-.", ":")
#: size of a note written into a plot [pt]: as large as the tick labels' 9 pt less one
NOTE_FS = 8
#: the review PDF's page: A4 landscape [in], its margin, and the caption's font size [pt]
PAGE_IN, PAGE_MARGIN_IN, CAPTION_FS = (11.69, 8.27), 0.4, 8
#: no creation date, no producer version: two runs give byte-identical files
PDF_METADATA = {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None}
SVG_METADATA = {"Date": None, "Creator": None, "Format": None, "Type": None}

__all__ = [
    "figure",
    "empty_figure",
    "save",
    "pdf_path",
    "svg_path",
    "collect_for_review",
    "take_collected",
    "add_collected",
    "write_review",
    "legend_outside",
    "tight_layout",
    "tight_layout_legend_below",
    "COLORS",
    "LINESTYLES",
    "NOTE_FS",
    "PAGE_IN",
]

#: while a review is being collected: figure name → the (still open) matplotlib figure
_REVIEW: dict | None = None


def pdf_path(out_root, name: str) -> Path:
    """Where figure ``name`` is written for print: ``<out_root>/figures/pdf/<name>.pdf``."""
    return Path(out_root) / "figures" / "pdf" / f"{name}.pdf"


def svg_path(out_root, name: str) -> Path:
    """Where figure ``name`` is written for the report: ``<out_root>/figures/svg/<name>.svg``."""
    return Path(out_root) / "figures" / "svg" / f"{name}.svg"


def figure(*args, **kw):
    """``plt.subplots`` with the suite's style applied."""
    plt.rcParams.update(RC)
    return plt.subplots(*args, **kw)


def empty_figure(**kw):
    """``plt.figure`` (no axes yet: for a gridspec of one's own) with the suite's style applied."""
    plt.rcParams.update(RC)
    return plt.figure(**kw)


def legend_outside(ax, **kw):
    """A legend beside the plot, outside the data: right of ``ax``, top aligned.  ``tight_layout``
    makes room for it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    **kw
        Passed to ``ax.legend`` (handles, labels, ncol, title, ...).

    Returns
    -------
    matplotlib.legend.Legend
    """
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)


def tight_layout(fig, **kw) -> None:
    """``fig.tight_layout`` twice: the first pass resizes the axes, which can change their ticks
    (a label such as −0.05 appears), so the margins it chose may no longer fit them; the second
    pass lays out the ticks as drawn.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    **kw
        Passed to ``fig.tight_layout`` (e.g. ``rect``).
    """
    fig.tight_layout(**kw)
    fig.tight_layout(**kw)


def tight_layout_legend_below(fig, handles, ncol: int, **kw):
    """One legend for the whole figure, centred below the plots (outside every axes), and
    ``tight_layout`` on the space above it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    handles : list of artists
        The entries (their labels are the legend's text).
    ncol : int
    **kw
        Passed to ``fig.legend``.

    Returns
    -------
    matplotlib.legend.Legend
    """
    leg = fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.0), ncol=ncol, **kw)
    height = leg.get_window_extent(fig.canvas.get_renderer()).height / fig.bbox.height
    tight_layout(fig, rect=(0.0, height + 0.01, 1.0, 1.0))
    return leg


def save(fig, out_root, name: str) -> None:
    """Write ``fig`` as ``figures/pdf/<name>.pdf`` and ``figures/svg/<name>.svg`` under ``out_root``
    (and keep it for the review PDF when one is being collected).

    Raises
    ------
    ValueError
        The figure is not readable (:func:`replication.figures.legibility.check`): nothing is written.
    """
    from .legibility import check

    check(fig, name)
    with plt.rc_context(RC):
        with atomic_path(pdf_path(out_root, name)) as tmp:
            fig.savefig(tmp, format="pdf", metadata=PDF_METADATA)
        with atomic_path(svg_path(out_root, name)) as tmp:
            fig.savefig(tmp, format="svg", metadata=SVG_METADATA)
    if _REVIEW is not None:
        _REVIEW[name] = fig
    else:
        plt.close(fig)


def collect_for_review() -> None:
    """Start keeping every saved figure for :func:`write_review`."""
    global _REVIEW
    _REVIEW = {}


def take_collected() -> dict:
    """The figures collected so far (name → figure), ending the collection."""
    global _REVIEW
    figs, _REVIEW = _REVIEW or {}, None
    return figs


def add_collected(name: str, fig) -> None:
    """Keep ``fig`` (drawn elsewhere, e.g. in a worker process) for :func:`write_review`."""
    global _REVIEW
    if _REVIEW is None:
        _REVIEW = {}
    _REVIEW[name] = fig


def write_review(path, pages) -> int:
    """Write one multi-page PDF: for each (name, caption) of ``pages`` the collected figure at its
    own size, centred at the top of an A4 landscape page (:data:`PAGE_IN`) with its caption
    underneath, in the given order; deterministic like the others.

    Parameters
    ----------
    path : str or os.PathLike
    pages : list of (str, str)
        Figure names in the order wanted, and their captions.

    Returns
    -------
    int
        The number of pages written.

    Raises
    ------
    ValueError
        A figure and its caption do not fit on the page.
    """
    from matplotlib.backends.backend_pdf import PdfPages

    global _REVIEW
    figs, _REVIEW = _REVIEW or {}, None
    n = 0
    with plt.rc_context(RC), atomic_path(path) as tmp:
        with PdfPages(tmp, metadata=PDF_METADATA) as pdf:
            for name, caption in pages:
                fig = figs.pop(name, None)
                if fig is None:
                    continue
                _onto_page(fig, name, caption)
                pdf.savefig(fig)
                n += 1
    for fig in figs.values():
        plt.close(fig)
    for fig in list(map(plt.figure, plt.get_fignums())):
        plt.close(fig)
    return n


def _onto_page(fig, name: str, caption: str) -> None:
    """Make ``fig`` an A4 landscape page: the drawing as it was (same size in inches, so every
    font keeps its size) at the top centre, the caption wrapped below it."""
    import textwrap

    W, H = PAGE_IN
    m = PAGE_MARGIN_IN
    w, h = fig.get_size_inches()
    chars = int((W - 2 * m) * 72 / (0.62 * CAPTION_FS))  # DejaVu Sans: at most about 0.62 em per character
    lines = textwrap.wrap(caption, width=chars)
    cap_h = (len(lines) + 0.5) * CAPTION_FS * 1.25 / 72
    if w > W - 2 * m or h + cap_h > H - 2 * m:
        raise ValueError(
            f"figure {name} ({w:g} x {h:g} in) and its caption ({len(lines)} lines) do not fit an "
            f"A4 landscape page ({W} x {H} in, margin {m} in)"
        )
    ox, oy = (W - w) / 2, H - m - h
    for ax in fig.axes:  # the same drawing, in page coordinates
        b = ax.get_position()
        ax.set_position([(ox + b.x0 * w) / W, (oy + b.y0 * h) / H, b.width * w / W, b.height * h / H])
    for t in fig.texts:  # texts placed in figure coordinates move with the drawing
        x, y = t.get_position()
        t.set_position(((ox + x * w) / W, (oy + y * h) / H))
    for leg in fig.legends:  # and so do figure legends (anchored to the drawing, not the page)
        leg.set_bbox_to_anchor((ox / W, oy / H, w / W, h / H), transform=fig.transFigure)
    fig.set_size_inches(W, H)
    fig.text(m / W, (oy - 0.15) / H, "\n".join(lines), ha="left", va="top", fontsize=CAPTION_FS, wrap=False)
