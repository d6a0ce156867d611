# Unit tests of the wls / kalman state estimator core (plugins/estimators/wls), on a hand-made
# feeder and on the ELL grid's admittance model from the load flow.
evgrid_add_test(evgrid_wls_tests SOURCES test_wls.cpp LIBS evgrid_wls_core evgrid_grid LABELS unit)
