# Controller plugin ac_mpc: rt_mpc's problem with the exact AC power-flow equations (Ipopt). The
# network reduction, the QCQP solver and the controller are a static library that the plugin,
# the unit tests (tests/unit/ac_mpc) and the benchmark (benchmarks/ac_mpc) link.
add_library(evgrid_ac_mpc_core STATIC ac_network.cpp qcqp.cpp ac_mpc_controller.cpp)
target_include_directories(evgrid_ac_mpc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evgrid_ac_mpc_core
  PUBLIC evgrid_rt_mpc_core
  PRIVATE PkgConfig::EVGRID_IPOPT Eigen3::Eigen)
set_target_properties(evgrid_ac_mpc_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

evgrid_add_plugin(ac_mpc KIND controller SOURCES ac_mpc.cpp
  LIBS evgrid_ac_mpc_core evgrid_rt_mpc_core PkgConfig::EVGRID_IPOPT PkgConfig::EVGRID_CLP Eigen3::Eigen)
