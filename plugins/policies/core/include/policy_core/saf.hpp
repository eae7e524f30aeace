// Schema-Affine Factorization (paper §3.3.2): a chunk of T waypoints
// (position 3, rotation vector 3, gripper 1) factors into a frame (mu, U, sigma) and a
// canonical shape that is invariant to rotating, translating and scaling the chunk.
#pragma once

#include <string>

#include <torch/torch.h>

namespace gambench::policy_core {

inline constexpr int64_t kWaypointDims = 7;  // position 3, rotation vector 3, gripper 1
// The same waypoint with its rotation as the continuous 6-D representation: rotation
// vectors jump at angle pi, and canonical rotations U^T o R reach any angle.
inline constexpr int64_t kContinuousWaypointDims = 10;

// (..., 7) <-> (..., 10); the inverse maps any 6-D vector to a proper rotation.
torch::Tensor to_continuous_waypoints(const torch::Tensor& chunks);
torch::Tensor from_continuous_waypoints(const torch::Tensor& chunks);

// How the basis U is chosen. principal: the paper's, principal axes of the positions.
// motion: u1 along the chunk's displacement (last minus first position), u2 the first
// orientation's approach (z) axis made orthogonal to u1. The principal axes swap where
// eigenvalues cross, so a regressed U averages branches; the displacement direction
// varies smoothly with the scene wherever the chunk goes somewhere.
// upright: u3 is the table normal (world +z), u1 the principal axis of the positions'
// horizontal spread, u2 = u3 x u1. It gives up invariance to tilting the chunk, on
// purpose: gravity is not a nuisance in a tabletop task, and with a free basis a
// vertical descent or a level carry is only as vertical or level as the drawn shape and
// the regressed U together make it. The canonical shape stays invariant to rotations
// about the vertical, translation and scale.
// heading: upright, with u1 the horizontal heading of the chunk's first orientation
// (its x axis, else y, else z, projected on the table plane): the frame then follows the
// gripper's yaw, which decoding knows from the observed pose.
enum class SafAxes { principal, motion, upright, heading };

// "principal", "motion", "upright" or "heading" (the config's and the CLI's spelling).
SafAxes saf_axes_named(const std::string& name);
// Whether U stays a rotation about world z (upright and heading).
inline bool keeps_upright(SafAxes axes) { return axes == SafAxes::upright || axes == SafAxes::heading; }

struct SafOptions {
  // Floor of sigma (metres): a stationary chunk (the gripper closing) would divide by 0.
  double sigma_floor = 1e-3;
  // Two eigenvalues closer than this fraction of the largest count as equal: the
  // eigenvectors are then not unique and the completion rules below decide the frame.
  double eigen_gap = 1e-6;
  SafAxes axes = SafAxes::principal;
  // motion axes: a displacement shorter than this fraction of the chunk's RMS spread
  // (a stationary or out-and-back chunk) has no direction; the principal rules decide.
  double min_displacement = 0.1;
};

struct SafFrame {
  torch::Tensor mu;     // (B, 3) centroid of the positions
  torch::Tensor basis;  // (B, 3, 3) U, columns are the principal axes, det +1
  torch::Tensor sigma;  // (B) RMS distance to mu, floored
};

struct SafResult {
  SafFrame frame;
  torch::Tensor canonical;  // (B, T, 7): U^T (p - mu) / sigma, U^T o R, gripper unchanged
};

// The frame of each chunk, computed in double precision. The basis is unique:
//  - axes ordered by descending eigenvalue of the positions' scatter matrix;
//  - each axis' sign from the chunk itself: the sign of the third moment of the
//    positions along it, else of the chunk's displacement, else of its first
//    off-centre point; the third axis is u1 x u2 so det U = +1;
//  - where eigenvalues coincide (straight, planar-isotropic or stationary chunks) the
//    free axes are completed from, in order, the chunk's displacement, its first
//    point and the axes of its first orientation, projected onto the free subspace.
// With SafAxes::motion, u1 and u2 come from the displacement and the first orientation
// instead (its x axis where the approach axis is within ~17 degrees of u1). With
// SafAxes::upright, u1 is horizontal: the principal axis of the horizontal spread with
// the sign rules above; where that spread is isotropic (a vertical or stationary
// chunk), the horizontal part of the displacement, of the first point, or of the first
// orientation's axes.
// None of these rules look at the world axes, so the canonical shape stays invariant.
SafFrame saf_frame(const torch::Tensor& chunks, const SafOptions& options = {});  // (B, T, 7)

// Canonical shape of chunks in a given frame, and its inverse; both differentiable.
torch::Tensor canonicalize(const torch::Tensor& chunks, const SafFrame& frame);
torch::Tensor decanonicalize(const torch::Tensor& canonical, const SafFrame& frame);

SafResult saf(const torch::Tensor& chunks, const SafOptions& options = {});

// z_pose (B, 10) = mu (3), U as continuous 6-D (6), sigma (1); and back (U by
// Gram-Schmidt, sigma floored), so a predicted z_pose always gives a valid frame.
torch::Tensor frame_to_zpose(const SafFrame& frame);
SafFrame zpose_to_frame(const torch::Tensor& zpose, double sigma_floor = SafOptions{}.sigma_floor);

// The yaw of each orientation's heading (..., 3, 3) -> (...): the direction in the
// table plane of its x axis, else y, else z (the first whose horizontal part has norm
// above 0.3; one always has). SAF's heading axes take u1 from it, and the observation
// features use it, so both see the same gripper frame: a gripper pointing down has a
// vertical x axis, whose own yaw would be noise.
torch::Tensor heading_yaw(const torch::Tensor& matrix);

// The rotation about world z nearest to each basis (B, 3, 3) in the Frobenius norm:
// decoding with upright axes keeps a predicted or anchored U upright.
torch::Tensor nearest_upright_basis(const torch::Tensor& basis);

}  // namespace gambench::policy_core
