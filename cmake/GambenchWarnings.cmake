# gambench_set_warnings(<target>): the project's warning flags on one target.
function(gambench_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  # GCC 12 reports std::string concatenation as overlapping memcpy at -O3 (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(GAMBENCH_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# gambench_reuse_torch_pch(<target>): reuse the policy core's precompiled <torch/torch.h>.
# The core is position independent (it links into plugins), and GCC refuses a PCH
# built with -fPIC in a -fPIE executable, so torch executables compile with -fPIC.
function(gambench_reuse_torch_pch target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
    target_compile_options(${target} PRIVATE -fPIC)
  endif()
  target_precompile_headers(${target} REUSE_FROM gambench_policy_core)
endfunction()
