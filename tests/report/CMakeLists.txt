# The report package (python/gambench_report): its unit tests, and its pages rendered
# in a real browser. Debian's interpreter first: it is the one with python3-matplotlib.
find_program(GAMBENCH_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GAMBENCH_TEST_PYTHON)
  find_program(GAMBENCH_TEST_PYTHON python3 REQUIRED)
endif()

add_test(NAME report_package_unit_tests
  COMMAND "${GAMBENCH_TEST_PYTHON}" -m unittest discover -s "${CMAKE_CURRENT_SOURCE_DIR}" -p "test_*.py")
set_tests_properties(report_package_unit_tests PROPERTIES LABELS unit
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/python/gambench_report:${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")

add_test(NAME report_pages_in_chromium
  COMMAND "${GAMBENCH_TEST_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/report_in_browser.py" "$<TARGET_FILE:gambench>")
set_tests_properties(report_pages_in_chromium PROPERTIES LABELS integration TIMEOUT 600
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
