evgrid_add_test(evgrid_study_stats_tests
  SOURCES test_stats.cpp
  LIBS evgrid_study
  LABELS unit)
