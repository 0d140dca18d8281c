# bench/: benchmark executables (Release figures; see docs/benchmarks.md). Each prints its figures and ratios.
