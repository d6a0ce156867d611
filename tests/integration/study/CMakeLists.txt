# `evgrid study` (docs/studies.md): local runs (resume, interrupt, determinism, failures, bad
# study files), the report in headless Chromium, and the Slurm path on a real single-node
# cluster on localhost started by scripts/slurm-local.sh (fixture: the test fails with the
# reason when the cluster cannot start).
add_test(NAME evgrid_study_local
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_test.sh $<TARGET_FILE:evgrid_cli> ${CMAKE_CURRENT_BINARY_DIR}/local-work
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evgrid_study_local PROPERTIES LABELS "integration;study" PROCESSORS 2 TIMEOUT 600
  ENVIRONMENT "EVGRID_TEST_PLUGIN_DIR=${EVGRID_TEST_PLUGIN_DIR}")

add_test(NAME evgrid_study_report_browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:evgrid_cli> ${CMAKE_CURRENT_BINARY_DIR}/report-work
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evgrid_study_report_browser PROPERTIES LABELS "integration;study;browser" TIMEOUT 300)

set(_slurm_state ${CMAKE_CURRENT_BINARY_DIR}/slurm-local)
add_test(NAME evgrid_slurm_cluster_start
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh restart ${_slurm_state})
set_tests_properties(evgrid_slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS "integration;slurm" TIMEOUT 180)
add_test(NAME evgrid_slurm_cluster_stop
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh stop ${_slurm_state})
set_tests_properties(evgrid_slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS "integration;slurm" TIMEOUT 120)
add_test(NAME evgrid_study_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:evgrid_cli> ${CMAKE_CURRENT_BINARY_DIR}/slurm-work
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(evgrid_study_slurm PROPERTIES FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster
  ENVIRONMENT "SLURM_CONF=${_slurm_state}/slurm.conf" LABELS "integration;study;slurm" PROCESSORS 2 TIMEOUT 900)
