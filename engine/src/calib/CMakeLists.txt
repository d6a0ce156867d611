# evgrid_calib: `evgrid calibrate` — robust Ceres fits of the PV plant model and of the day-type
# load model to measured data, with their data-quality accounting, reports and model files.
# Public headers: engine/include/evgrid/calib/*.hpp.
add_library(evgrid_calib STATIC
  data.cpp
  fit_util.cpp
  calibrate_pv.cpp
  calibrate_load.cpp
  synthetic.cpp)
target_include_directories(evgrid_calib PUBLIC ${PROJECT_SOURCE_DIR}/engine/include)
target_compile_features(evgrid_calib PUBLIC cxx_std_20)
target_link_libraries(evgrid_calib
  PUBLIC evgrid_models evgrid_io nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres tomlplusplus::tomlplusplus)
