# Controller plugin edf: one of the EV-scheduling baselines built from plugins/controllers/common/ev_schedulers.cpp (README.md).
evgrid_add_plugin(edf KIND controller SOURCES ${PROJECT_SOURCE_DIR}/plugins/controllers/common/ev_schedulers.cpp DEFINITIONS EVGRID_EV_POLICY=1)
