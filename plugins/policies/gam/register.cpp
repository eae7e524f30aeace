// GAM: SAF canonical shapes and ALP-aligned flow (the full method).
#include <gambench/plugin.hpp>

#include "policy_core/gam_policy.hpp"

namespace {

class GamFullPolicy final : public gambench::policy_core::GamPolicy {
 public:
  GamFullPolicy() : GamPolicy({"gam", /*saf=*/true, /*alp=*/true}) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(GamFullPolicy, "gam", "GAM: SAF canonical shapes and ALP-aligned flow (the full method)")
