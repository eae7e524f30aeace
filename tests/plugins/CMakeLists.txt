# Plugins for the host's tests, built outside the build's plugin folder:
#   plugins-fixture/  working plugins (a policy and a small kinematic task)
#   plugins-broken/   one file per way a plugin can be refused, each at its own stage
set(GAMBENCH_TEST_FIXTURE_PLUGIN_DIR "${CMAKE_BINARY_DIR}/tests/plugins-fixture" CACHE INTERNAL "")
set(GAMBENCH_TEST_BROKEN_PLUGIN_DIR "${CMAKE_BINARY_DIR}/tests/plugins-broken" CACHE INTERNAL "")

function(gambench_test_plugin name dir)
  gambench_add_plugin(${name} SOURCES ${ARGN} OUTPUT_DIRECTORY "${dir}" NO_INSTALL)
endfunction()

gambench_test_plugin(fixture_policy "${GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}" fixture_policy.cpp)
gambench_test_plugin(fixture_task "${GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}" fixture_task.cpp)
gambench_test_plugin(fixture_task_b "${GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}" fixture_task.cpp)
target_compile_definitions(fixture_task_b PRIVATE FIXTURE_TASK_NAME="fixture_task_b")

gambench_test_plugin(broken_missing_manifest "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" missing_manifest.cpp)
gambench_test_plugin(broken_wrong_abi_version "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" wrong_abi_version.cpp)
gambench_test_plugin(broken_wrong_struct_size "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" wrong_struct_size.cpp)
gambench_test_plugin(broken_fingerprint_mismatch "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" fingerprint_mismatch.cpp)
# The old libstdc++ string ABI: a real reason two binaries cannot share std::string.
target_compile_definitions(broken_fingerprint_mismatch PRIVATE _GLIBCXX_USE_CXX11_ABI=0)
gambench_test_plugin(broken_throwing_create "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" throwing_create.cpp)
gambench_test_plugin(broken_duplicate_a "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" duplicate_a.cpp)
gambench_test_plugin(broken_duplicate_b "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" duplicate_b.cpp)
gambench_test_plugin(broken_unresolved_symbol "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}" unresolved_symbol.cpp)
# A file with a plugin's name that is not a shared library at all.
configure_file(not_a_library.txt "${GAMBENCH_TEST_BROKEN_PLUGIN_DIR}/gambench_plugin_not_a_library.so" COPYONLY)
