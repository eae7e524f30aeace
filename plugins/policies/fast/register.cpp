// fast: FAST's tokens (DCT, rounding, byte-pair encoding) on GAM's encoder and trunk.
#include <gambench/plugin.hpp>

#include "policy_core/chunk_tokenizers.hpp"

namespace {

class FastPolicy final : public gambench::policy_core::TokenPolicy {
 public:
  FastPolicy() : TokenPolicy(gambench::policy_core::fast_variant()) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(FastPolicy, "fast",
                         "tokenizer baseline: FAST (DCT + byte-pair encoding), decoded by GAM's trunk")
