// The first of two plugins with the same name: this one loads (its path sorts first).
#include <gambench/plugin.hpp>

#include "stateless_policy.hpp"

GAMBENCH_REGISTER_POLICY(gambench::test::StatelessPolicy, "duplicate_policy", "first of two with this name")
