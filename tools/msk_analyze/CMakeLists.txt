# msk-analyze: a trial through the pipeline, losslessly, into a results folder. The library
# (msk_analysis) turns a recording of the pipeline's outputs into the tables, series, plots and
# summary; the main runs the pipeline under msk-launch (or its nodes in its own process) and
# records it.
add_library(msk_analysis src/trial_tables.cpp src/table_files.cpp src/recording_analysis.cpp src/plots.cpp)
add_library(msk::analysis ALIAS msk_analysis)
target_include_directories(msk_analysis PUBLIC include PRIVATE src)
target_link_libraries(msk_analysis PUBLIC msk::io PRIVATE msk::recorder msk::wire_cdr msk::fibres msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-analyze main.cpp run_summary.cpp analysis_deployment.cpp pipeline_run.cpp in_process_run.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(msk-analyze PRIVATE msk_analysis msk::recorder msk::cli msk_launch_node msk_deploy_proto msk::model_bus msk::process msk::motion_source msk::wire_cdr
  msk::io msk_fusion_flags msk_fusion_node msk_wrapping_node msk_fibres_node msk_recorder_node msk_scaling_node msk_model_sources
  nlohmann_json::nlohmann_json msk_warnings)
msk_program(msk-analyze)
target_compile_definitions(msk-analyze PRIVATE MSK_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
