// The tokenizer baselines as TokenPolicy variants: FAST (DCT + byte-pair encoding),
// BEAST (B-spline control points in bins) and RT-2/OpenVLA's per-dimension bins, each
// with its config keys (fast.*, beast.*, bins.*).
#pragma once

#include "policy_core/token_policy.hpp"

namespace gambench::policy_core {

TokenPolicyVariant fast_variant();
TokenPolicyVariant beast_variant();
TokenPolicyVariant bins_variant();

}  // namespace gambench::policy_core
