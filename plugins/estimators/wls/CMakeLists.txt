# Estimator plugin wls (and, from the same core, kalman: plugins/estimators/kalman). The estimator
# itself is a small static library that both plugins and the unit tests (tests/unit/wls) link.
add_library(evgrid_wls_core STATIC wls_core.cpp)
target_include_directories(evgrid_wls_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/include)
target_link_libraries(evgrid_wls_core PUBLIC Eigen3::Eigen)
set_target_properties(evgrid_wls_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

evgrid_add_plugin(wls KIND estimator SOURCES wls.cpp LIBS evgrid_wls_core)
