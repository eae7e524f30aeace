# Task plugins link plugins/tasks/sim; policy plugins link plugins/policies/core.
add_subdirectory(tasks)
if(GAMBENCH_BUILD_POLICIES)
  add_subdirectory(policies)
endif()
