# The shared libtorch library of the policy plugins: rotations, SAF, ALP, losses, the
# observation encoder and trunk, the tokenizer, planner and executor, and GamPolicy.
# Static (and position independent) so each policy plugin carries its own copy and
# needs no runtime search path.
find_package(Torch REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)

add_library(gambench_policy_core STATIC
  src/alp.cpp
  src/anchor.cpp
  src/checkpoint.cpp
  src/chunk_frame.cpp
  src/chunk_tokenizers.cpp
  src/episode_observations.cpp
  src/executor.cpp
  src/gam_policy.cpp
  src/gam_training.cpp
  src/held_out.cpp
  src/image_encoder.cpp
  src/object_probe.cpp
  src/observation_encoder.cpp
  src/planner.cpp
  src/rotation.cpp
  src/saf.cpp
  src/samples.cpp
  src/small_attention.cpp
  src/token_decoder.cpp
  src/token_policy.cpp
  src/tokenizer.cpp
  src/training.cpp)
target_include_directories(gambench_policy_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(gambench_policy_core PUBLIC gambench::sdk ${TORCH_LIBRARIES}
                                           PRIVATE Eigen3::Eigen gambench_action_codecs nlohmann_json::nlohmann_json)
# <torch/torch.h> costs ~20 s per file; compile it once for this target.
target_precompile_headers(gambench_policy_core PRIVATE <torch/torch.h>)
gambench_set_warnings(gambench_policy_core)

# gambench-saf: SAF of a user's own trajectory. The host's `gambench saf` runs it, so
# the host itself never links libtorch.
add_executable(gambench-saf tools/saf_tool.cpp tools/chunk_csv.cpp)
target_link_libraries(gambench-saf PRIVATE gambench_policy_core)
gambench_reuse_torch_pch(gambench-saf)
gambench_set_warnings(gambench-saf)
set_target_properties(gambench-saf PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
install(TARGETS gambench-saf RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
