"""`make bench` helpers: one section of BENCH.md regenerated alone keeps the others."""
from __future__ import annotations

from replication.bench import SECTIONS, replace_section

DOC = ("# Benchmarks\n\nintro\n\n## A\n\nrow a\n\n## The design through the command line\n\n"
       "old 1\nold 2\n\n## C\n\nrow c\n")


def test_a_section_is_replaced_up_to_the_next_heading_and_the_others_are_kept():
    heading = SECTIONS["cli"][0]
    out = replace_section(DOC, heading, heading + "\n\nnew\n")
    assert "old 1" not in out and "new" in out
    assert out.index("## A") < out.index("new") < out.index("## C")
    assert "row a" in out and out.endswith("## C\n\nrow c\n")


def test_a_missing_section_is_appended():
    out = replace_section("# Benchmarks\n\n## A\n\nrow a\n", "## New", "## New\n\nx\n")
    assert out == "# Benchmarks\n\n## A\n\nrow a\n\n## New\n\nx\n"
