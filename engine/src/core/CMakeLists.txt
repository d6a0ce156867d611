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
  paper_counterfactual.cpp
  pv_params.cpp
  report.cpp
  generated_traces.cpp)
add_library(evgrid::evgrid ALIAS evgrid)
add_library(evgrid::sdk ALIAS evgrid)
target_include_directories(evgrid
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Every object of evgrid_io and evgrid_models is inside libevgrid.so (not only those the engine
# uses), so that a plugin built against the installed SDK finds every function of their public
# headers there. The installed evgrid::evgrid (cmake/EvgridInstall.cmake) does not name them
# (BUILD_INTERFACE); in the build tree, targets linking evgrid still get them as before.
target_sources(evgrid PRIVATE $<TARGET_OBJECTS:evgrid_io> $<TARGET_OBJECTS:evgrid_models>)
target_link_libraries(evgrid
  PUBLIC $<BUILD_INTERFACE:evgrid_io> $<BUILD_INTERFACE:evgrid_models>
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_features(evgrid PUBLIC cxx_std_20)
set_target_properties(evgrid PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_sources(evgrid PRIVATE ac_grid.cpp)
target_link_libraries(evgrid PRIVATE evgrid_grid)
