// beast: BEAST's tokens (B-spline control points in bins) on GAM's encoder and trunk.
#include <gambench/plugin.hpp>

#include "policy_core/chunk_tokenizers.hpp"

namespace {

class BeastPolicy final : public gambench::policy_core::TokenPolicy {
 public:
  BeastPolicy() : TokenPolicy(gambench::policy_core::beast_variant()) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(BeastPolicy, "beast",
                         "tokenizer baseline: BEAST (B-spline control points in bins), decoded by GAM's trunk")
