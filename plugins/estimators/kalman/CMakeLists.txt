# Estimator plugin kalman: the wls estimator with its discrete Kalman filter on (one source,
# plugins/estimators/wls/wls.cpp; the core library is built there).
evgrid_add_plugin(kalman KIND estimator SOURCES ${PROJECT_SOURCE_DIR}/plugins/estimators/wls/wls.cpp
  LIBS evgrid_wls_core DEFINITIONS EVGRID_KALMAN=1)
