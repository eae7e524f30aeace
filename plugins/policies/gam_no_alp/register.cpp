// GAM without ALP: SAF on, flow target time-indexed.
#include <gambench/plugin.hpp>

#include "policy_core/gam_policy.hpp"

namespace {

class GamWithoutAlpPolicy final : public gambench::policy_core::GamPolicy {
 public:
  GamWithoutAlpPolicy() : GamPolicy({"gam_no_alp", /*saf=*/true, /*alp=*/false}) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(GamWithoutAlpPolicy, "gam_no_alp", "GAM without ALP: SAF on, flow target time-indexed")
