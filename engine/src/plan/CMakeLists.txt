# evgrid_plan: the day-ahead dispatch plan: the forecast ensemble (forecast-scenario runs, their
# on-disk cache) and the robust BESS offset profile (an LP solved with COIN-OR Clp), used by
# `evgrid plan` and the robust_plan planner. Public headers: engine/include/evgrid/plan/*.hpp.
add_library(evgrid_plan STATIC offset.cpp ensemble.cpp)
target_include_directories(evgrid_plan PUBLIC ${PROJECT_SOURCE_DIR}/engine/include)
target_compile_features(evgrid_plan PUBLIC cxx_std_20)
target_link_libraries(evgrid_plan PUBLIC evgrid PRIVATE PkgConfig::EVGRID_CLP)
set_target_properties(evgrid_plan PROPERTIES POSITION_INDEPENDENT_CODE ON)
