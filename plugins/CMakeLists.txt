# Task plugins link plugins/tasks/sim; policy plugins link plugins/policies/core.
add_subdirectory(policies)
