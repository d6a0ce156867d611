# Component libraries (static, position independent), linked into the shared libevgrid.
add_subdirectory(src/io)
add_subdirectory(src/traffic)
add_subdirectory(src/models)
add_subdirectory(src/calib)
add_subdirectory(src/grid)
add_subdirectory(src/plan)

add_subdirectory(src/core)
add_subdirectory(src/msg)
add_subdirectory(src/study)
add_subdirectory(src/cli)
