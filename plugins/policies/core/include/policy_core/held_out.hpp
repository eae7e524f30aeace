// A held-out split of the demonstrations, and what a trained policy does on it: the
// measure that separates a policy that generalises from one that memorises its
// training frames.
#pragma once

#include <gambench/dataset.hpp>
#include <gambench/policy.hpp>

namespace gambench::policy_core {

struct DemoSplit {
  Dataset train;     // keeps the full dataset's key
  Dataset held_out;
};

// The demos marked held_out against the rest, each in file order. The held-out demos
// are extra ones (collect --held-out), so the training set is the same whether or not
// a file has them. Throws std::invalid_argument when every demo is held out.
DemoSplit split_held_out(const Dataset& data);

// The policy run open loop on each held-out demo (absolute actions only): act() at the
// demo's observation wherever a chunk starts, its executed actions compared with the
// demo's own.
struct HeldOutActionError {
  double position_m = 0.0;           // mean distance of the executed targets
  double rotation_rad = 0.0;         // mean angle between the executed orientations
  double gripper_agreement = 0.0;    // share of actions whose gripper sign matches
  std::size_t actions = 0;
};
HeldOutActionError held_out_action_error(Policy& policy, const Dataset& held_out);

// heldout_{demos, position_error, rotation_error, gripper_agreement}; nothing where
// nothing was held out.
void append_held_out_metrics(std::vector<NamedValue>& metrics, Policy& policy, const Dataset& held_out);

}  // namespace gambench::policy_core
