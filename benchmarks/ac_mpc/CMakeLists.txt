# ac_mpc: one control step (rt_mpc's LP as the start, then the exact AC problem with Ipopt) on
# the ELL grid and on the European LV feeder, through a dispatch period (shrinking horizon,
# warm-started from the previous step as in a run).
evgrid_add_benchmark(bench_ac_mpc SOURCES bench_ac_mpc.cpp LIBS evgrid_ac_mpc_core evgrid_grid)
target_include_directories(bench_ac_mpc PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/ac_mpc)
