# Action codecs of the tokenizer baselines (FAST's DCT and byte-pair encoding, BEAST's
# B-splines, per-dimension bins): plain maths on chunks, no torch, so their tests build
# in seconds. Static and position independent, like the policy core.
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(gambench_action_codecs STATIC
  src/beast_codec.cpp
  src/bins_codec.cpp
  src/bpe.cpp
  src/bspline.cpp
  src/chunk_rows.cpp
  src/dct.cpp
  src/fast_codec.cpp
  src/uniform_quantizer.cpp)
set_target_properties(gambench_action_codecs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(gambench_action_codecs PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(gambench_action_codecs PUBLIC Eigen3::Eigen)
gambench_set_warnings(gambench_action_codecs)
