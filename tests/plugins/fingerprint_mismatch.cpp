// Compiled with _GLIBCXX_USE_CXX11_ABI=0 (see CMakeLists.txt): its std::string is not
// the host's, so the loader must refuse it before create().
#include <gambench/plugin.hpp>

#include "stateless_policy.hpp"

GAMBENCH_REGISTER_POLICY(gambench::test::StatelessPolicy, "old_abi_policy", "built with the pre-C++11 string ABI")
