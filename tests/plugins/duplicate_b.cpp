// The second of two plugins with the same name: refused as a duplicate.
#include <gambench/plugin.hpp>

#include "stateless_policy.hpp"

GAMBENCH_REGISTER_POLICY(gambench::test::StatelessPolicy, "duplicate_policy", "second of two with this name")
