# Task plugins link plugins/tasks/sim; policy plugins link plugins/policies/core.
add_subdirectory(tasks)
add_subdirectory(policies)
