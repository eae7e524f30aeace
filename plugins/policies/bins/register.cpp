// bins: RT-2/OpenVLA's per-dimension bins of the executed waypoints, on GAM's encoder and trunk.
#include <gambench/plugin.hpp>

#include "policy_core/chunk_tokenizers.hpp"

namespace {

class BinsPolicy final : public gambench::policy_core::TokenPolicy {
 public:
  BinsPolicy() : TokenPolicy(gambench::policy_core::bins_variant()) {}
};

}  // namespace

GAMBENCH_REGISTER_POLICY(BinsPolicy, "bins",
                         "tokenizer baseline: 256 uniform bins per dimension of the executed waypoints, decoded by GAM's trunk")
