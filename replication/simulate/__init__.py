"""Simulation of plants and observers: the implicit set-valued sliding integrator (:mod:`.sliding`) and its
nonlinear loops (:mod:`.nonlinear_sliding`), the method of steps for neutral delays (:mod:`.neutral_dde`),
the §4.4.5 drive (:mod:`.pmsm`), discrete-time sliding (:mod:`.discrete_sliding`), sampled-data observers
(:mod:`.sampled_data`) and the integrators' benchmarks (:mod:`.bench`, :mod:`.bench_pmsm`).  The modules are
imported by name; the package itself exports nothing."""

__all__: list[str] = []
