# evgrid_add_plugin(NAME KIND <device|forecaster|controller|planner|estimator>
#                   SOURCES a.cpp ... [LIBS target ...] [DEFINITIONS X=1 ...] [OUTPUT_DIR dir])
#
# Builds one plugin as a shared library (a CMake MODULE) named evgrid_<kind>_<name>.so, linked to
# evgrid::sdk, with hidden symbols (its sources compiled with hidden visibility, the static
# libraries it links not exported): only the C entry point that EVGRID_PLUGIN() defines is
# exported, so two plugins never clash. NAME is a snake_case identifier.
#
# One definition serves two builds:
#   - evgrid's own build (this file included by the top-level CMakeLists.txt): the plugin is built
#     into <build>/lib/evgrid/plugins, where <build>/bin/evgrid finds it without any environment
#     variable, and installed into <prefix>/lib/evgrid/plugins, with the run path $ORIGIN/../..
#     (the folder of libevgrid.so);
#   - a plugin project outside the tree (this file installed beside evgridConfig.cmake and
#     included by find_package(evgrid)): the plugin is built into ${CMAKE_BINARY_DIR}/plugins (a
#     folder to hand to `evgrid run --plugin-path`) and installed into
#     ${CMAKE_INSTALL_LIBDIR}/evgrid/plugins of that project's prefix, with the run path
#     $ORIGIN/../.. and the folder of the libevgrid.so it was built against.
# The including project may set, before calling it:
#   EVGRID_PLUGIN_OUTPUT_DIR     build folder of the plugins   (default ${CMAKE_BINARY_DIR}/plugins)
#   EVGRID_PLUGIN_INSTALL_DIR    install folder, relative to the prefix
#                                (default ${CMAKE_INSTALL_LIBDIR}/evgrid/plugins)
#   EVGRID_PLUGIN_INSTALL_RPATH  run path of the installed plugin (default $ORIGIN/../..)
# OUTPUT_DIR builds the plugin into another folder and does not install it (test-only plugins).
include_guard(GLOBAL)
include(GNUInstallDirs)

function(evgrid_add_plugin name)
  cmake_parse_arguments(P "" "KIND;OUTPUT_DIR" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  set(kinds device forecaster controller planner estimator)
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "evgrid_add_plugin(${name}): the name must be a snake_case identifier "
                        "(a lower-case letter, then lower-case letters, digits and '_')")
  endif()
  if(NOT P_KIND IN_LIST kinds)
    message(FATAL_ERROR "evgrid_add_plugin(${name}): KIND must be one of ${kinds}, got '${P_KIND}'")
  endif()
  if(NOT P_SOURCES)
    message(FATAL_ERROR "evgrid_add_plugin(${name}): SOURCES is empty")
  endif()
  if(P_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "evgrid_add_plugin(${name}): unexpected arguments '${P_UNPARSED_ARGUMENTS}'; "
                        "expected KIND, SOURCES, LIBS, DEFINITIONS or OUTPUT_DIR")
  endif()
  if(NOT TARGET evgrid::sdk)
    message(FATAL_ERROR "evgrid_add_plugin(${name}): no target evgrid::sdk; call find_package(evgrid) first")
  endif()

  set(outdir "${CMAKE_BINARY_DIR}/plugins")
  if(DEFINED EVGRID_PLUGIN_OUTPUT_DIR)
    set(outdir "${EVGRID_PLUGIN_OUTPUT_DIR}")
  endif()
  if(P_OUTPUT_DIR)
    set(outdir "${P_OUTPUT_DIR}")
  endif()
  set(installdir "${CMAKE_INSTALL_LIBDIR}/evgrid/plugins")
  if(DEFINED EVGRID_PLUGIN_INSTALL_DIR)
    set(installdir "${EVGRID_PLUGIN_INSTALL_DIR}")
  endif()
  set(rpath "$ORIGIN/../..")
  if(DEFINED EVGRID_PLUGIN_INSTALL_RPATH)
    set(rpath "${EVGRID_PLUGIN_INSTALL_RPATH}")
  endif()

  set(target evgrid_${P_KIND}_${name})
  add_library(${target} MODULE ${P_SOURCES})
  target_link_libraries(${target} PRIVATE evgrid::sdk ${P_LIBS})
  target_compile_definitions(${target} PRIVATE ${P_DEFINITIONS})
  # Symbols of the static libraries linked into the plugin (LIBS) are not exported either.
  target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL")
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    SUFFIX ".so"
    OUTPUT_NAME ${target}
    LIBRARY_OUTPUT_DIRECTORY "${outdir}"
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "${rpath}")
  if(NOT P_OUTPUT_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION "${installdir}")
    set_property(GLOBAL APPEND PROPERTY EVGRID_PLUGIN_TARGETS ${target})
  endif()
endfunction()
