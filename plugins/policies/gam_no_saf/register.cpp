// GAM without SAF: tokenizer and executor on raw chunks, ALP on.
#include <gambench/plugin.hpp>

#include "policy_core/gam_policy.hpp"

namespace {

class GamWithoutSafPolicy final : public gambench::policy_core::GamPolicy {
 public:
  GamWithoutSafPolicy() : GamPolicy({"gam_no_saf", /*saf=*/false, /*alp=*/true}) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(GamWithoutSafPolicy, "gam_no_saf", "GAM without SAF: tokenizer and executor on raw chunks, ALP on")
