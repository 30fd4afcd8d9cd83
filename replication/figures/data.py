"""What a figure script reads: one dataclass per figure, the contract between a chapter's run
(which builds it into ``ChapterResult.data[<figure name>]``) and the script that draws it.

A figure reads its data with :func:`figure_data`, which refuses an entry that is missing or of
another type in one line naming the figure, instead of a ``KeyError`` on one of its string keys
deep in the drawing.  Chapter 1 is the first chapter written this way (the pattern for the
others, whose figures still read ``ChapterResult.data`` by string keys).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ErrorPortrait", "SlidingPortrait", "CONTRACTS", "figure_data"]


@dataclass(frozen=True)
class ErrorPortrait:
    """Figure 1.3: a Luenberger observer's error trajectory (§1.3.1).

    Attributes
    ----------
    t : ndarray
        Sample times (s).
    e : ndarray
        The error (samples × 2) from e(0) = (1, 1).
    ring : tuple of ndarray
        Errors (samples × 2 each) from further starts on the unit circle, drawn thin.
    """

    t: np.ndarray
    e: np.ndarray
    ring: tuple


@dataclass(frozen=True)
class SlidingPortrait:
    """Figure 1.4: a Utkin observer's error trajectory (§1.4), with forward Euler at the same step.

    Attributes
    ----------
    t : ndarray
        Sample times (s) of the implicit (Filippov) run.
    e : ndarray
        Its error (samples × 2).
    ts : float
        t_s: the onset of sustained sliding (s).
    euler_t, euler_e : ndarray
        The forward-Euler run at the same step: times and error (samples × 2).
    """

    t: np.ndarray
    e: np.ndarray
    ts: float
    euler_t: np.ndarray
    euler_e: np.ndarray


#: figure name -> the dataclass its ``ChapterResult.data`` entry must be
CONTRACTS = {"fig1_3": ErrorPortrait, "fig1_4": SlidingPortrait}


def figure_data(result, name: str):
    """``result.data[name]``, checked against the figure's contract (:data:`CONTRACTS`).

    Parameters
    ----------
    result : replication.examples._common.ChapterResult
    name : str
        The figure (a key of :data:`CONTRACTS`).

    Returns
    -------
    ErrorPortrait or SlidingPortrait

    Raises
    ------
    KeyError
        A figure without a contract.
    TypeError
        The chapter's run gave no entry for the figure, or one of another type.
    """
    want = CONTRACTS[name]
    got = result.data.get(name)
    if not isinstance(got, want):
        raise TypeError(
            f"{name}: chapter {result.chapter}'s data[{name!r}] must be a {want.__name__}, got {type(got).__name__}"
        )
    return got
