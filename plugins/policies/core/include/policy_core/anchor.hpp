// The SAF frame anchored on the observed end-effector pose. For canonical shapes whose
// waypoint 0 is the observed pose (SampleOptions::start_at_observed_pose), the frame
// that maps canonical waypoint 0 onto that pose is U = R_ee R_c0^T and
// mu = p_ee - sigma U p_c0, with sigma as predicted. The regressed U is a discontinuous
// function of the chunk (principal axes swap where eigenvalues cross), so regression
// averages its branches; the frame implied by the executor's own shape belongs to the
// branch that shape was drawn from.
#pragma once

#include <torch/torch.h>

#include "policy_core/saf.hpp"

namespace gambench::policy_core {

// canonical: (B, T, 7), sigma: (B), pose: (B, 6) position and rotation vector; float64.
// upright: U is the rotation about world z nearest to R_ee R_c0^T (SafAxes::upright),
// and mu still puts canonical waypoint 0's position on the observed one.
SafFrame anchored_frame(const torch::Tensor& canonical, const torch::Tensor& sigma, const torch::Tensor& pose,
                        bool upright = false);

// The predicted frame with only mu replaced, mu = p_ee - sigma U p_c0: U and sigma as
// predicted, canonical waypoint 0 on the observed position. Its rotation is not pinned.
SafFrame position_anchored_frame(const torch::Tensor& canonical, const SafFrame& predicted, const torch::Tensor& pose);

}  // namespace gambench::policy_core
