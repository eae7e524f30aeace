gambench_add_plugin(gam SOURCES register.cpp LINK gambench_policy_core)
gambench_reuse_torch_pch(gam)
