# evgrid_models: physical models shared by devices, forecasters and `evgrid calibrate`: solar
# position, the PV plant (templated on the scalar type for Ceres), synthetic weather, the day-type load model
# (evaluation, file, forecast; its fit is in evgrid_calib).
# Public headers: engine/include/evgrid/models/*.hpp.
add_library(evgrid_models STATIC
  solar.cpp
  pv.cpp
  weather.cpp
  load_model.cpp)
target_include_directories(evgrid_models PUBLIC ${PROJECT_SOURCE_DIR}/engine/include)
target_compile_features(evgrid_models PUBLIC cxx_std_20)
target_link_libraries(evgrid_models PUBLIC evgrid_io PRIVATE tomlplusplus::tomlplusplus)
