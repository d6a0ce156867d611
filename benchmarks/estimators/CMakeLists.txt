evgrid_add_benchmark(evgrid_estimator_benchmarks
  SOURCES bench_wls.cpp
  LIBS evgrid_wls_core evgrid_grid)
