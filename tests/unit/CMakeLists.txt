add_executable(host_unit_tests
  host/config_loader_test.cpp
  host/result_tables_test.cpp
  host/statistics_test.cpp
  host/mode_tables_test.cpp
  host/failure_tables_test.cpp
  host/suggest_test.cpp
  host/fingerprint_test.cpp
  host/png_file_test.cpp
  host/gzip_file_test.cpp
  host/demo_file_test.cpp
  host/demo_selection_test.cpp
  host/temporal_ensemble_test.cpp
  host/progress_line_test.cpp
  host/report_test.cpp
  host/representation_table_test.cpp
  host/results_summary_test.cpp
  host/row_comparison_test.cpp
  host/open_loop_test.cpp
  host/action_trace_test.cpp
  host/job_progress_test.cpp
  host/scale_overrides_test.cpp
  host/run_metadata_test.cpp
  host/slurm_executor_test.cpp
  host/content_hash_test.cpp
  host/subprocess_test.cpp)
target_link_libraries(host_unit_tests PRIVATE gambench_host GTest::gmock GTest::gtest_main)
gambench_set_warnings(host_unit_tests)
# Discovery runs each test binary at build time; a torch-linked one on a loaded 2-core
# machine took longer than the default 5 s to list its tests and failed the build.
gtest_discover_tests(host_unit_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

# The tokenizer baselines' codecs: no torch, so they build and run in seconds.
if(TARGET gambench_action_codecs)
  add_executable(action_codec_unit_tests
    policies/core/codecs/bpe_test.cpp
    policies/core/codecs/bspline_test.cpp
    policies/core/codecs/chunk_codecs_test.cpp
    policies/core/codecs/dct_test.cpp
    policies/core/codecs/fast_codec_test.cpp
    policies/core/codecs/uniform_quantizer_test.cpp)
  target_link_libraries(action_codec_unit_tests PRIVATE gambench_action_codecs gambench::sdk GTest::gmock GTest::gtest_main)
  gambench_set_warnings(action_codec_unit_tests)
  gtest_discover_tests(action_codec_unit_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
endif()

# Without the policies (GAMBENCH_BUILD_POLICIES=OFF) there is no policy core to test.
if(TARGET gambench_policy_core)
  add_executable(policy_core_unit_tests
    policies/core/rotation_test.cpp
    policies/core/speed_jitter_test.cpp
    policies/core/saf_test.cpp
    policies/core/alp_test.cpp
    policies/core/anchor_test.cpp
    policies/core/chunk_frame_test.cpp
    policies/core/episode_observations_test.cpp
    policies/core/gam_models_test.cpp
    policies/core/small_attention_test.cpp
    policies/core/held_out_test.cpp
    policies/core/image_encoder_test.cpp
    policies/core/object_probe_test.cpp
    policies/core/training_test.cpp
    policies/core/token_policy_test.cpp)
  find_package(Eigen3 REQUIRED NO_MODULE)  # the token policy's header speaks Eigen
  target_link_libraries(policy_core_unit_tests PRIVATE gambench_policy_core Eigen3::Eigen GTest::gmock GTest::gtest_main)
  gambench_reuse_torch_pch(policy_core_unit_tests)
  gambench_set_warnings(policy_core_unit_tests)
  gtest_discover_tests(policy_core_unit_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
endif()

add_executable(sim_unit_tests
  tasks/sim/data_folder_test.cpp
  tasks/sim/urdf_loading_test.cpp
  tasks/sim/kinematics_test.cpp
  tasks/sim/wrist_camera_test.cpp)
target_link_libraries(sim_unit_tests PRIVATE gambench_sim GTest::gmock GTest::gtest_main)
gambench_set_warnings(sim_unit_tests)
gtest_discover_tests(sim_unit_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

add_executable(tabletop_unit_tests tasks/tabletop/equivalent_yaw_test.cpp tasks/tabletop/mode_labels_test.cpp)
target_link_libraries(tabletop_unit_tests PRIVATE gambench_tabletop GTest::gmock GTest::gtest_main)
gambench_set_warnings(tabletop_unit_tests)
gtest_discover_tests(tabletop_unit_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
