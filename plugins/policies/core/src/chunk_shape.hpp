// Shape checks shared by SAF and ALP: chunks are (B, T, 7) with at least min_steps waypoints.
#pragma once

#include <stdexcept>
#include <string>
#include <torch/torch.h>

#include "policy_core/saf.hpp"

namespace gambench::policy_core::detail {

inline void check_chunks(const torch::Tensor& chunks, const char* what, int64_t min_steps) {
  if (chunks.dim() != 3 || chunks.size(2) != kWaypointDims || chunks.size(1) < min_steps) {
    const std::string steps = min_steps > 1 ? "T>=" + std::to_string(min_steps) : "T";
    throw std::invalid_argument(std::string(what) + ": expected chunks of shape (B, " + steps + ", 7), got " +
                                c10::str(chunks.sizes()));
  }
}

// ALP and L_vel also take (B, T, 10) chunks: position 3, rotation as 6-D 6, gripper 1,
// the continuous form the GAM models predict.
inline void check_waypoints(const torch::Tensor& chunks, const char* what, int64_t min_steps) {
  if (chunks.dim() != 3 || (chunks.size(2) != kWaypointDims && chunks.size(2) != kContinuousWaypointDims) ||
      chunks.size(1) < min_steps) {
    const std::string steps = min_steps > 1 ? "T>=" + std::to_string(min_steps) : "T";
    throw std::invalid_argument(std::string(what) + ": expected chunks of shape (B, " + steps + ", 7) or (B, " + steps +
                                ", 10), got " + c10::str(chunks.sizes()));
  }
}

}  // namespace gambench::policy_core::detail
