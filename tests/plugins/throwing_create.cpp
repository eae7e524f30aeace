// A plugin whose constructor throws: the loader reports the plugin's own message.
#include <stdexcept>

#include <gambench/plugin.hpp>

#include "stateless_policy.hpp"

namespace {
class ThrowingPolicy final : public gambench::test::StatelessPolicy {
 public:
  ThrowingPolicy() { throw std::runtime_error("cannot open weights file 'missing.pt'"); }
};
}  // namespace

GAMBENCH_REGISTER_POLICY(ThrowingPolicy, "throwing_policy", "throws in its constructor")
