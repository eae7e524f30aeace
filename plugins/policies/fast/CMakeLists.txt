gambench_add_plugin(fast SOURCES register.cpp LINK gambench_policy_core Eigen3::Eigen)
gambench_reuse_torch_pch(fast)
