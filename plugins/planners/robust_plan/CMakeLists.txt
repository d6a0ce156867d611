evgrid_add_plugin(robust_plan KIND planner SOURCES robust_plan.cpp LIBS evgrid_plan)
