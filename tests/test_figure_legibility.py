"""Figures a reader can read: the legibility rules (``figures.legibility``) catch what they are
meant to, ``style.save`` refuses a figure that breaks them, every schematic passes, and the review
PDF has one page size.  The data figures are checked where their chapter's tests draw them (every
``style.save`` runs the check): test_ch4, test_ch5, test_appc, test_baselines, test_ch2_comparison,
test_claims (Figs. 3.1, 6.1 and the full plants)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from replication import figures
from replication.figures import legibility, style


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _plain(**kw):
    """A clean one-axes figure: labelled axes with units, a curve, the legend beside it."""
    fig, ax = style.figure(1, 1, figsize=(5, 3))
    ax.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50) ** 2, label="x^2")
    ax.set(xlabel="t [s]", ylabel="x [m]", title="a clean figure")
    style.legend_outside(ax)
    fig.tight_layout()
    return fig, ax


def test_a_clean_figure_passes():
    fig, _ = _plain()
    assert legibility.problems(fig) == []


def test_overlapping_texts_are_found():
    fig, ax = _plain()
    ax.text(0.5, 0.5, "first note", transform=ax.transAxes)
    ax.text(0.52, 0.51, "second note", transform=ax.transAxes)
    found = legibility.problems(fig)
    assert any("'first note' overlaps 'second note'" in p for p in found), found


def test_a_missing_axis_label_and_a_missing_unit_are_found():
    fig, ax = _plain()
    ax.set_ylabel("")
    ax.set_xlabel("time")
    found = " ".join(legibility.problems(fig))
    assert "the y axis has no label" in found and "'time' gives no unit" in found


def test_categories_need_a_label_but_no_unit():
    fig, ax = style.figure(1, 1, figsize=(5, 3))
    ax.plot([1, 2, 3], [0, 1, 2], "o")
    ax.set_yticks([0, 1, 2], ["+ + +", "+ + \u2212", "\u2212 \u2212 \u2212"])
    ax.set(xlabel="onset [ms]", ylabel="signs")
    fig.tight_layout()
    assert legibility.problems(fig) == []


def test_inner_axes_of_shared_axes_need_no_label():
    fig, ax = style.figure(2, 1, figsize=(5, 4), sharex=True)
    for a in ax:
        a.plot([0, 1], [0, 1])
        a.set_ylabel("y [m]")
    ax[1].set_xlabel("t [s]")
    fig.tight_layout()
    assert legibility.problems(fig) == []


def test_a_note_on_the_frame_is_found():
    fig, ax = _plain()
    ax.annotate("on the edge", (0.0, 0.5), xycoords="axes fraction", ha="center")
    found = legibility.problems(fig)
    assert any("'on the edge' is not inside the frame" in p for p in found), found


def test_a_legend_over_a_curve_is_found():
    fig, ax = style.figure(1, 1, figsize=(5, 3))
    ax.plot([0, 1], [0.5, 0.5], label="flat")
    ax.set(xlabel="t [s]", ylabel="x [m]")
    ax.legend(loc="center")
    fig.tight_layout()
    found = legibility.problems(fig)
    assert any("covers the curve(s) ['flat']" in p for p in found), found


def test_save_refuses_an_unreadable_figure_and_writes_nothing(tmp_path):
    fig, ax = _plain()
    ax.set_xlabel("")
    with pytest.raises(ValueError, match="figure bad is not readable: .*x axis has no label"):
        style.save(fig, tmp_path, "bad")
    assert not style.pdf_path(tmp_path, "bad").exists() and not style.svg_path(tmp_path, "bad").exists()


@pytest.mark.parametrize("name", figures.SCHEMATICS)
def test_every_schematic_is_readable(name, monkeypatch):
    seen = []
    monkeypatch.setattr(style, "save", lambda fig, out_root, nm: seen.append(fig))
    figures.make(name, None, "unused")
    assert legibility.problems(seen[0]) == []


def _page_sizes(path) -> list[tuple[float, float]]:
    """The MediaBox [pt] of every page of a PDF written by matplotlib."""
    import re

    text = path.read_bytes().decode("latin-1")
    return [(float(w), float(h)) for w, h in re.findall(r"/MediaBox \[ ?0 0 ([0-9.]+) ([0-9.]+) ?\]", text)]


def test_review_pages_are_all_a4_landscape(tmp_path):
    """Figures of different sizes (a schematic, a wide plot, a tall one) become pages of one size."""
    style.collect_for_review()
    figures.make("fig1_1", None, tmp_path)
    for name, size in (("wide", (10.5, 3.2)), ("tall", (7.2, 6.6))):
        fig, _ = _plain()
        fig.set_size_inches(*size)
        style.save(fig, tmp_path, name)
    pages = [("fig1_1", "Figure 1.1. " + "A caption long enough to wrap. " * 12), ("wide", "Wide."), ("tall", "Tall.")]
    assert style.write_review(tmp_path / "review.pdf", pages) == 3
    sizes = _page_sizes(tmp_path / "review.pdf")
    a4 = tuple(round(72 * x, 2) for x in style.PAGE_IN)
    assert len(sizes) == 3 and all(tuple(round(x, 2) for x in s) == a4 for s in sizes), sizes


def test_a_figure_too_large_for_the_page_is_refused(tmp_path):
    style.collect_for_review()
    fig, _ = _plain()
    fig.set_size_inches(12, 3)
    style.save(fig, tmp_path, "too_wide")
    with pytest.raises(ValueError, match="too_wide .* do not fit an A4 landscape page"):
        style.write_review(tmp_path / "review.pdf", [("too_wide", "x")])
