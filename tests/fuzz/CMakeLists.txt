# libFuzzer targets for the readers of input from outside: experiment files, task
# files, demo files and gambench-saf's trajectory CSV. Built by the `sanitize` preset
# (clang, ASan + UBSan); scripts/fuzz runs each for a bounded time over its seed
# corpus (corpus/<target>/) and replays every input in regressions/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GAMBENCH_BUILD_FUZZERS needs clang's libFuzzer: configure with the sanitize preset")
endif()

set(GAMBENCH_FUZZER_DIR "${CMAKE_BINARY_DIR}/fuzzers")

function(gambench_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${GAMBENCH_FUZZER_DIR}")
endfunction()

gambench_fuzzer(experiment_file_fuzzer)
target_link_libraries(experiment_file_fuzzer PRIVATE gambench_host)
target_compile_definitions(experiment_file_fuzzer PRIVATE
  "GAMBENCH_FUZZ_FIXTURE_PLUGIN_DIR=\"${GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}\"")
add_dependencies(experiment_file_fuzzer fixture_policy fixture_task fixture_task_b)

gambench_fuzzer(task_file_fuzzer)
target_link_libraries(task_file_fuzzer PRIVATE gambench_tabletop)
target_compile_definitions(task_file_fuzzer PRIVATE "GAMBENCH_FUZZ_TASK_DIR=\"${PROJECT_SOURCE_DIR}/plugins/tasks\"")

gambench_fuzzer(demo_file_fuzzer)
target_link_libraries(demo_file_fuzzer PRIVATE gambench_host)

set(chunk_csv_dir "${PROJECT_SOURCE_DIR}/plugins/policies/core/tools")
gambench_fuzzer(chunk_csv_fuzzer "${chunk_csv_dir}/chunk_csv.cpp")
target_include_directories(chunk_csv_fuzzer PRIVATE "${chunk_csv_dir}")
target_link_libraries(chunk_csv_fuzzer PRIVATE gambench::sdk)

# The demo fuzzer's seed file, written at fuzz time (binary data is not kept in git).
add_executable(demo_seed_writer demo_seed_writer.cpp)
target_link_libraries(demo_seed_writer PRIVATE gambench_host)
set_target_properties(demo_seed_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${GAMBENCH_FUZZER_DIR}")
