# evgrid_study: studies (docs/studies.md): the study file, the runner of `evgrid run` worker
# processes, the statistics (stats.hpp: bootstrap CIs, Wilcoxon signed-rank) and the summary and
# report of `evgrid study`.
add_library(evgrid_study STATIC study.cpp runner.cpp stats.cpp summary.cpp)
target_include_directories(evgrid_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/src)
target_compile_features(evgrid_study PUBLIC cxx_std_20)
target_link_libraries(evgrid_study PUBLIC evgrid PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
set_source_files_properties(stats.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
