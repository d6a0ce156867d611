evgrid_add_test(evgrid_study_stats_tests
  SOURCES test_stats.cpp
  LIBS evgrid_study
  LABELS unit)
evgrid_add_test(evgrid_study_tests
  SOURCES test_study.cpp
  LIBS evgrid_study
  LABELS unit)
