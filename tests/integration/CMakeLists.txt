add_executable(host_integration_tests
  host/plugin_loading_test.cpp
  host/experiment_file_test.cpp
  host/pipeline_plan_test.cpp
  host/robustness_test.cpp
  host/cli_test.cpp
  host/analyze_command_test.cpp
  host/workflows_test.cpp)
target_link_libraries(host_integration_tests PRIVATE gambench_host GTest::gmock GTest::gtest_main)
target_compile_definitions(host_integration_tests PRIVATE
  "GAMBENCH_TEST_FIXTURE_PLUGIN_DIR=\"${GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}\""
  "GAMBENCH_TEST_BROKEN_PLUGIN_DIR=\"${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}\""
  "GAMBENCH_EXECUTABLE=\"$<TARGET_FILE:gambench>\"")
add_dependencies(host_integration_tests gambench fixture_policy fixture_task fixture_task_b tabletop
  broken_missing_manifest broken_wrong_abi_version broken_wrong_struct_size broken_fingerprint_mismatch
  broken_throwing_create broken_duplicate_a broken_duplicate_b broken_unresolved_symbol)
gambench_set_warnings(host_integration_tests)
# Discovery runs each test binary at build time; a torch-linked one on a loaded 2-core
# machine took longer than the default 5 s to list its tests and failed the build.
gtest_discover_tests(host_integration_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS integration)

# The SDK installed to a scratch prefix, the example plugin built against it with
# find_package(gambench), and loaded by the installed host.
add_test(NAME out_of_tree_example_plugin
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_example.sh"
          "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}/examples/nearest_neighbour_policy" "${CMAKE_BUILD_TYPE}")
set_tests_properties(out_of_tree_example_plugin PROPERTIES LABELS integration TIMEOUT 600)
add_test(NAME installed_tasks_find_their_assets
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/installed_assets.sh" "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
set_tests_properties(installed_tasks_find_their_assets PROPERTIES LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)

# Sanitizer instrumentation records each module's source path, which no prefix map
# rewrites; those builds key no committed cells.
if(NOT GAMBENCH_SANITIZE AND NOT GAMBENCH_BUILD_FUZZERS)
  add_test(NAME plugins_embed_no_checkout_path
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/plugins_embed_no_path.sh" "${GAMBENCH_PLUGIN_OUTPUT_DIR}"
            "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
  set_tests_properties(plugins_embed_no_checkout_path PROPERTIES LABELS integration TIMEOUT 60)
endif()

add_test(NAME eval_on_a_full_disk_names_the_cause_and_resumes
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh" "$<TARGET_FILE:gambench>" "${GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}")
set_tests_properties(eval_on_a_full_disk_names_the_cause_and_resumes PROPERTIES LABELS integration TIMEOUT 300
                     SKIP_RETURN_CODE 77)

if(TARGET gambench-saf)
  add_dependencies(host_integration_tests gambench-saf)
  target_compile_definitions(host_integration_tests PRIVATE GAMBENCH_TEST_HAVE_SAF_TOOL=1)
else()
  target_compile_definitions(host_integration_tests PRIVATE GAMBENCH_TEST_HAVE_SAF_TOOL=0)
endif()

add_executable(sim_integration_tests tasks/sim/arm_control_test.cpp tasks/sim/renderer_test.cpp tasks/sim/world_test.cpp)
target_link_libraries(sim_integration_tests PRIVATE gambench_sim GTest::gmock GTest::gtest_main)
gambench_set_warnings(sim_integration_tests)
gtest_discover_tests(sim_integration_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS integration)

add_executable(tabletop_integration_tests tasks/tabletop/goal_rules_test.cpp tasks/tabletop/task_file_test.cpp
               tasks/tabletop/drawer_test.cpp)
target_link_libraries(tabletop_integration_tests PRIVATE gambench_tabletop GTest::gmock GTest::gtest_main)
gambench_set_warnings(tabletop_integration_tests)
gtest_discover_tests(tabletop_integration_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS integration)

# One test per shipped task file, found at discovery time.
add_executable(every_task_tests tasks/tabletop/every_task_test.cpp tasks/tabletop/mode_tasks_test.cpp)
target_link_libraries(every_task_tests PRIVATE gambench_tabletop GTest::gmock GTest::gtest_main)
target_compile_definitions(every_task_tests PRIVATE GAMBENCH_SOURCE_TASK_DIR="${PROJECT_SOURCE_DIR}/plugins/tasks")
gambench_set_warnings(every_task_tests)
gtest_discover_tests(every_task_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS integration)

add_executable(task_plugin_tests tasks/task_plugins_test.cpp)
target_link_libraries(task_plugin_tests PRIVATE gambench_host GTest::gmock GTest::gtest_main)
target_compile_definitions(task_plugin_tests PRIVATE "GAMBENCH_BUILD_PLUGIN_DIR=\"${GAMBENCH_PLUGIN_OUTPUT_DIR}\"")
add_dependencies(task_plugin_tests tabletop)
gambench_set_warnings(task_plugin_tests)
gtest_discover_tests(task_plugin_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS integration)

# The tests below train and evaluate the real policies (libtorch); a build without
# them (the sanitize preset) runs the rest.
if(GAMBENCH_BUILD_POLICIES)
  add_test(NAME ablation_smoke_pipeline
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/pipeline_smoke.sh" "$<TARGET_FILE:gambench>"
            "${PROJECT_SOURCE_DIR}/experiments/ablation.toml")
  # COST: ctest starts the longest tests first, so two jobs do not end on them alone.
  set_tests_properties(ablation_smoke_pipeline PROPERTIES LABELS integration TIMEOUT 1800 COST 300)

  # Every experiment file of experiments/ parses against the real plugins, at full and
  # smoke scale.
  file(GLOB experiment_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/experiments/*.toml")
  foreach(experiment_file IN LISTS experiment_files)
    get_filename_component(experiment_name "${experiment_file}" NAME_WE)
    add_test(NAME experiment_file_${experiment_name}
      COMMAND bash -c "\"$1\" check \"$2\" >/dev/null && \"$1\" check --smoke \"$2\" >/dev/null"
              _ "$<TARGET_FILE:gambench>" "${experiment_file}")
    set_tests_properties(experiment_file_${experiment_name} PROPERTIES LABELS integration)
  endforeach()

  # The smoke ablation through a private single-node Slurm the script starts and stops.
  add_test(NAME slurm_executor_matches_local
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_pipeline.sh" "$<TARGET_FILE:gambench>"
            "${PROJECT_SOURCE_DIR}/experiments/ablation.toml")
  set_tests_properties(slurm_executor_matches_local PROPERTIES LABELS integration TIMEOUT 1800 COST 600)

  # A task written as a file only, through check, expert, collect, train and eval.
  add_test(NAME task_file_runs_through_the_cli
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/task_file_cli.sh" "$<TARGET_FILE:gambench>")
  set_tests_properties(task_file_runs_through_the_cli PROPERTIES LABELS integration TIMEOUT 900 COST 60)
endif()

if(TARGET regression)
  add_executable(policy_plugin_tests policies/regression_policy_test.cpp policies/gam_policy_test.cpp
                                     policies/token_policy_test.cpp)
  target_link_libraries(policy_plugin_tests PRIVATE gambench_host GTest::gmock GTest::gtest_main)
  target_compile_definitions(policy_plugin_tests PRIVATE "GAMBENCH_BUILD_PLUGIN_DIR=\"${GAMBENCH_PLUGIN_OUTPUT_DIR}\"")
  find_package(nlohmann_json REQUIRED)
  target_link_libraries(policy_plugin_tests PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(policy_plugin_tests regression gam gam_no_saf gam_no_alp gam_plain fast beast bins tabletop)
  gambench_set_warnings(policy_plugin_tests)
  gtest_discover_tests(policy_plugin_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS integration)
endif()
