# The installed layout of evgrid (`cmake --install <build> --prefix P`, docs/sdk.md) and its mirror
# in the build tree. Included by the top-level CMakeLists.txt after every target exists.
#
#   P/bin/evgrid                       run path $ORIGIN/../lib (CMAKE_INSTALL_RPATH, top level)
#   P/lib/libevgrid.so*
#   P/lib/evgrid/plugins/*.so          run path $ORIGIN/../.. (evgrid_add_plugin)
#   P/include/evgrid/...               the public headers of what libevgrid.so holds
#   P/lib/cmake/evgrid/                evgridConfig.cmake, evgridConfigVersion.cmake,
#                                      evgridTargets*.cmake, EvgridPlugin.cmake
#   P/share/evgrid/{grids,traces,scenarios,studies}
#
# The evgrid command finds its plugins in <dir of the binary>/../lib/evgrid/plugins and its data
# in <dir of the binary>/../share/evgrid; <build>/bin/evgrid finds the same folders in the build
# tree (<build>/lib/evgrid/plugins, where the plugins are built, and <build>/share/evgrid, links
# to the source folders made here).
include(CMakePackageConfigHelpers)

set(EVGRID_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/evgrid")
set(EVGRID_INSTALL_PLUGINDIR "${CMAKE_INSTALL_LIBDIR}/evgrid/plugins")
set(EVGRID_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/evgrid")
set(EVGRID_DATA_FOLDERS grids traces scenarios studies)

# The plugin API version, from the header that defines it.
file(STRINGS "${PROJECT_SOURCE_DIR}/engine/include/evgrid/plugin.h" _api_line
     REGEX "^#define EVGRID_PLUGIN_API_VERSION [0-9]+")
if(NOT _api_line MATCHES "^#define EVGRID_PLUGIN_API_VERSION ([0-9]+)")
  message(FATAL_ERROR "evgrid: no '#define EVGRID_PLUGIN_API_VERSION <number>' in engine/include/evgrid/plugin.h")
endif()
set(EVGRID_PLUGIN_API_VERSION "${CMAKE_MATCH_1}")

# --- Programs, libevgrid and its headers -------------------------------------------------------
# bin/evgrid and the plugins are installed where they are defined (engine/src/cli, evgrid_add_plugin).
# libevgrid needs no library of its own folder: no run path.
set_target_properties(evgrid PROPERTIES INSTALL_RPATH "")
install(TARGETS evgrid EXPORT evgridTargets LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
# The public headers of what is inside libevgrid.so: the SDK (plugin.h, sdk.hpp, types.hpp,
# params.hpp, ...), engine/, io/ and models/. The headers of the components that are static
# libraries of evgrid's own build only (calib, grid, msg, plan, traffic: their functions are not
# all in libevgrid.so, msg needs headers generated at build time, grid needs Eigen) are not
# installed. tests/integration/sdk_test.sh compiles every installed header on its own.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/engine/include/evgrid"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
  REGEX "/evgrid/(calib|grid|msg|plan|traffic)$" EXCLUDE)

# --- The package: imported targets, version, evgrid_add_plugin --------------------------------
install(EXPORT evgridTargets NAMESPACE evgrid:: DESTINATION "${EVGRID_INSTALL_CMAKEDIR}")
configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/evgridConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/cmake/evgridConfig.cmake"
  INSTALL_DESTINATION "${EVGRID_INSTALL_CMAKEDIR}"
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_LIBDIR EVGRID_INSTALL_PLUGINDIR EVGRID_INSTALL_DATADIR)
# 0.x: a minor release may change the SDK, so 0.1.x satisfies find_package(evgrid 0.1) but not
# 0.2 (SameMajorVersion would accept any 0.y). Whether a plugin loads is decided by the plugin API
# version (EVGRID_PLUGIN_API_VERSION), checked by the host when it loads the library.
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/cmake/evgridConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/cmake/evgridConfig.cmake"
  "${PROJECT_BINARY_DIR}/cmake/evgridConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/EvgridPlugin.cmake"
  DESTINATION "${EVGRID_INSTALL_CMAKEDIR}")

# --- Data: grids, traces, scenarios, studies ----------------------------------------------------------
# Installed whole (about 16 MB): the shipped scenarios refer to ../grids and ../traces, and a
# scenario elsewhere finds them through the data search path (docs/scenarios.md).
foreach(_d ${EVGRID_DATA_FOLDERS})
  # (never a cache of generated inputs: SUMO sessions, forecast ensembles)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${_d}" DESTINATION "${EVGRID_INSTALL_DATADIR}"
          PATTERN ".evgrid-cache" EXCLUDE)
endforeach()

# The build tree's data folder: links to the source folders, made at configure time.
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/${EVGRID_INSTALL_DATADIR}")
foreach(_d ${EVGRID_DATA_FOLDERS})
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${_d}" "${PROJECT_BINARY_DIR}/${EVGRID_INSTALL_DATADIR}/${_d}"
       SYMBOLIC)
endforeach()
