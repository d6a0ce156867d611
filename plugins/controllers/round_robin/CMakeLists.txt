# Controller plugin round_robin: one of the EV-scheduling baselines built from plugins/controllers/common/ev_schedulers.cpp (README.md).
evgrid_add_plugin(round_robin KIND controller SOURCES ${PROJECT_SOURCE_DIR}/plugins/controllers/common/ev_schedulers.cpp DEFINITIONS EVGRID_EV_POLICY=3)
