"""What every worked example returns: recomputed claims, assumptions, figures, findings."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..claims import Recomputed


@dataclass(frozen=True)
class Assumption:
    id: str
    text: str
    why: str
    claims: tuple[str, ...] = ()  # claim ids whose recomputed value depends on it


@dataclass(frozen=True)
class FigureSpec:
    name: str  # file stem in figures/pdf/
    caption: str
    claims: tuple[str, ...]
    assumptions: tuple[str, ...]


@dataclass
class ChapterResult:
    chapter: str
    title: str
    recomputed: dict[str, Recomputed]
    assumptions: list[Assumption]
    figures: list[FigureSpec]
    findings: list[str] = field(default_factory=list)  # "beyond the thesis" paragraphs (markdown)
    data: dict = field(default_factory=dict)  # simulation results the figure scripts plot


def maxabs(M) -> float:
    M = np.asarray(M, dtype=float)
    return float(np.max(np.abs(M))) if M.size else 0.0


def matrix_claim(value, exact=None, **kw) -> Recomputed:
    return Recomputed(value=np.atleast_2d(np.asarray(value, dtype=float)), exact=exact, **kw)


def campaign_line(tally: dict) -> str:
    return ", ".join(f"{k}: {v}" for k, v in sorted(tally.items()))
