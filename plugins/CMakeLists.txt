# Task plugins link plugins/tasks/sim; policy plugins link plugins/policies/core.
