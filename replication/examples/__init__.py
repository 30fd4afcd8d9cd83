"""The thesis' worked examples, one module each: data → design → simulations → claims."""

__all__ = ["CHAPTERS", "DERIVED"]


#: chapter id -> module with run() -> ChapterResult
CHAPTERS = {
    "ch1": "replication.examples.ch1_trajectories",
    "ch2": "replication.examples.ch2_observers",
    "ch2_comparison": "replication.examples.ch2_comparison",
    "ch3": "replication.examples.ch3_neutral",
    "ch4": "replication.examples.ch4_pmsm",
    "ch5": "replication.examples.ch5_lipschitz",
    "ch6": "replication.examples.ch6_seventh_order",
    "ch7": "replication.examples.ch7_conclusions",
    "appb": "replication.examples.appb",
    "appc": "replication.examples.appc",
    "beyond": "replication.examples.beyond_future_work",
}

#: chapters judged by other chapters' verdicts: chapter id -> the chapters it needs.  They run
#: after those (``run(verdicts)``), in the parent process.
DERIVED = {"ch7": ("ch3", "ch4", "ch5", "ch6")}
