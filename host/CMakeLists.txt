find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)

# The SDK: header-only, the only headers a plugin includes.
add_library(gambench_sdk INTERFACE)
add_library(gambench::sdk ALIAS gambench_sdk)
target_include_directories(gambench_sdk INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${GAMBENCH_GENERATED_INCLUDE_DIR}>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_compile_features(gambench_sdk INTERFACE cxx_std_20)
target_link_libraries(gambench_sdk INTERFACE Boost::headers)
set_target_properties(gambench_sdk PROPERTIES EXPORT_NAME sdk)

# The commit, regenerated at every build (results record it).
set(GIT_INFO_CPP "${CMAKE_CURRENT_BINARY_DIR}/generated/git_info.cpp")
add_custom_target(gambench_git_info
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/src/files/git_info.cpp.in -DOUTPUT=${GIT_INFO_CPP}
          -P "${PROJECT_SOURCE_DIR}/cmake/git_info.cmake"
  BYPRODUCTS "${GIT_INFO_CPP}"
  COMMENT "Recording git commit")

# The host core: everything but main(), linked by the executable and the tests.
# Never links Bullet or libtorch.
add_library(gambench_host STATIC
  # plugin_loading/: finding, checking and loading plugins
  src/plugin_loading/plugin_registry.cpp
  # config/: configs and experiment files
  src/config/config_loader.cpp
  src/config/experiment.cpp
  src/config/output_paths.cpp
  src/config/row_data.cpp
  src/config/row_evaluation.cpp
  src/config/row_differences.cpp
  src/config/scale_overrides.cpp
  src/config/shift_name.cpp
  src/config/task_file_check.cpp
  # files/: files the host reads and writes
  src/files/demo_file.cpp
  src/files/file_lock.cpp
  src/files/gzip_file.cpp
  src/files/hdf5_write.cpp
  src/files/png_file.cpp
  src/files/run_metadata.cpp
  # process/: child processes, time limits, progress
  src/process/progress_channel.cpp
  src/process/progress_line.cpp
  src/process/saf_tool_runner.cpp
  src/process/subprocess.cpp
  # evaluation/: training, rollouts, evaluation, demos
  src/evaluation/action_trace.cpp
  src/evaluation/chunk_records.cpp
  src/evaluation/demo_collection.cpp
  src/evaluation/episode_journal.cpp
  src/evaluation/episode_record.cpp
  src/evaluation/episode_watch.cpp
  src/evaluation/evaluation.cpp
  src/evaluation/expert_check.cpp
  src/evaluation/journalled_evaluation.cpp
  src/evaluation/open_loop.cpp
  src/evaluation/rollout.cpp
  src/evaluation/temporal_ensemble.cpp
  src/evaluation/training_run.cpp
  # pipeline/: experiments: plans, cells, executors
  src/pipeline/experiment_run.cpp
  src/pipeline/experiment_status.cpp
  src/pipeline/job_pool.cpp
  src/pipeline/object_counts.cpp
  src/pipeline/pipeline.cpp
  src/pipeline/pipeline_executor.cpp
  src/pipeline/representation_run.cpp
  src/pipeline/slurm_executor.cpp
  # report/: tables, statistics, reports
  src/report/report.cpp
  src/report/report_pages.cpp
  src/report/failure_tables.cpp
  src/report/mode_tables.cpp
  src/report/recorded_episodes.cpp
  src/report/result_tables.cpp
  src/report/results_summary.cpp
  src/report/row_comparison.cpp
  src/report/statistics.cpp
  "${GIT_INFO_CPP}")
add_dependencies(gambench_host gambench_git_info)
target_include_directories(gambench_host PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(gambench_host PUBLIC gambench::sdk Boost::filesystem tomlplusplus::tomlplusplus
                                           nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} ${HDF5_CXX_LIBRARIES} PNG::PNG
                                           ZLIB::ZLIB)
target_include_directories(gambench_host SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(gambench_host PUBLIC "GAMBENCH_PLUGIN_BUILD_TYPE=\"$<CONFIG>\"")
gambench_set_warnings(gambench_host)
# The build tree's figures package; an installed gambench finds its own copy in share/.
set_source_files_properties(src/report/report_pages.cpp PROPERTIES COMPILE_DEFINITIONS
  "GAMBENCH_REPORT_PACKAGE_SOURCE=\"${PROJECT_SOURCE_DIR}/python/gambench_report\"")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/python/gambench_report" DESTINATION "${CMAKE_INSTALL_DATADIR}/gambench"
        PATTERN "__pycache__" EXCLUDE)

add_executable(gambench
  src/cli/main.cpp
  src/cli/analyze_command.cpp
  src/cli/check_command.cpp
  src/cli/collect_command.cpp
  src/cli/compare_command.cpp
  src/cli/eval_command.cpp
  src/cli/expert_command.cpp
  src/cli/render_command.cpp
  src/cli/run_command.cpp
  src/cli/plugins_command.cpp
  src/cli/saf_command.cpp
  src/cli/text_columns.cpp
  src/cli/train_command.cpp)
target_link_libraries(gambench PRIVATE gambench_host CLI11::CLI11)
gambench_set_warnings(gambench)
# Beside the plugins/ folder, so the host finds the build's plugins without configuration.
set_target_properties(gambench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
