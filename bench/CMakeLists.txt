# Google Benchmark programs; each reports ratios or per-item costs within one run.
find_package(benchmark REQUIRED)

if(TARGET gambench_policy_core)
  add_executable(bench_policy_core policy_core_bench.cpp)
  target_link_libraries(bench_policy_core PRIVATE gambench_policy_core benchmark::benchmark)
  gambench_reuse_torch_pch(bench_policy_core)
  gambench_set_warnings(bench_policy_core)
endif()

if(TARGET gambench_sim)
  add_executable(bench_sim sim_bench.cpp)
  target_link_libraries(bench_sim PRIVATE gambench_sim benchmark::benchmark)
  target_include_directories(bench_sim PRIVATE "${PROJECT_SOURCE_DIR}/tests/integration/tasks/sim")
  gambench_set_warnings(bench_sim)
endif()

if(TARGET gam AND TARGET regression)
  add_executable(bench_policy policy_bench.cpp)
  target_link_libraries(bench_policy PRIVATE gambench_host benchmark::benchmark)
  target_compile_definitions(bench_policy PRIVATE "GAMBENCH_BUILD_PLUGIN_DIR=\"${GAMBENCH_PLUGIN_OUTPUT_DIR}\"")
  add_dependencies(bench_policy gam regression stack_block)
  gambench_set_warnings(bench_policy)
endif()
