# libevgrid: the engine (scenario loading, plugin host, run loop, recorder, metrics) with the io
# and grid components linked in. Shared, so that plugins and the evgrid binary use one copy.
add_library(evgrid SHARED
  params.cpp
  plugin_host.cpp
  scenario.cpp
  copper_plate.cpp
  recorder.cpp
  simulation.cpp
  actuation.cpp
  metrics.cpp
  run_files.cpp
  pv_params.cpp
  report.cpp)
add_library(evgrid::evgrid ALIAS evgrid)
add_library(evgrid::sdk ALIAS evgrid)
target_include_directories(evgrid
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(evgrid
  PUBLIC evgrid_io evgrid_models
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
set_target_properties(evgrid PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS evgrid LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/evgrid DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
target_sources(evgrid PRIVATE ac_grid.cpp)
target_link_libraries(evgrid PRIVATE evgrid_grid)
