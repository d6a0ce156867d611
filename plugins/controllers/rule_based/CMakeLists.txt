evgrid_add_plugin(rule_based KIND controller SOURCES ${PROJECT_SOURCE_DIR}/plugins/controllers/common/rule_based.cpp)
