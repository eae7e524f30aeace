// Calls a function no library defines: dlopen with RTLD_NOW must refuse it.
#include <gambench/plugin.hpp>

#include "stateless_policy.hpp"

extern "C" int gambench_fixture_function_nobody_defines(int);

namespace {
class UnresolvedPolicy final : public gambench::test::StatelessPolicy {
 public:
  UnresolvedPolicy() { value_ = gambench_fixture_function_nobody_defines(1); }

 private:
  int value_ = 0;
};
}  // namespace

GAMBENCH_REGISTER_POLICY(UnresolvedPolicy, "unresolved_policy", "links against a missing symbol")
