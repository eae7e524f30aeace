find_package(GTest REQUIRED)
# The test presets point TMPDIR here: two test runs of different checkouts on one
# machine (a CI clone beside a working tree) would otherwise share /tmp scratch names.
file(MAKE_DIRECTORY "${PROJECT_SOURCE_DIR}/build/test-tmp")
include(GoogleTest)
add_subdirectory(plugins)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(report)
