// GAM without SAF and ALP: raw chunks, time-indexed flow target.
#include <gambench/plugin.hpp>

#include "policy_core/gam_policy.hpp"

namespace {

class GamPlainPolicy final : public gambench::policy_core::GamPolicy {
 public:
  GamPlainPolicy() : GamPolicy({"gam_plain", /*saf=*/false, /*alp=*/false}) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(GamPlainPolicy, "gam_plain", "GAM without SAF and ALP: raw chunks, time-indexed flow target")
