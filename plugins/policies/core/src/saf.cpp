#include "policy_core/saf.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "chunk_shape.hpp"

#include "policy_core/rotation.hpp"

namespace gambench::policy_core {
namespace {

using torch::indexing::Ellipsis;
using torch::indexing::Slice;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Everything about one chunk the frame rules may use.
struct ChunkGeometry {
  std::vector<Vec3> centred;  // positions minus centroid
  Vec3 displacement;          // last position minus first
  Mat3 first_orientation;
  double sigma = 0;           // RMS distance to the centroid, unfloored
};

// See heading_yaw: the rule both the heading axes and the observation features use.
constexpr double kHeadingMinimum = 0.3;
Vec3 heading_axis(const Mat3& orientation) {
  for (int c = 0; c < 3; ++c) {
    const Vec3 horizontal(orientation(0, c), orientation(1, c), 0.0);
    if (horizontal.norm() > kHeadingMinimum) return horizontal.normalized();
  }
  // Unreachable for a rotation (its rows x and y are unit vectors, so some column has
  // a horizontal part of norm >= sqrt(2/3)).
  throw std::invalid_argument("heading of a matrix that is not a rotation");
}

// +1 or -1 for axis e, from the chunk's own shape (see saf_frame's comment), in order:
// third moment along e, displacement along e, first off-centre point along e, sense of
// rotation of the motion about e (a plane's normal), first orientation's axes along e.
double axis_sign(const ChunkGeometry& g, const Vec3& e) {
  auto sign = [](double v) { return v > 0 ? 1.0 : -1.0; };
  double third = 0;
  for (const auto& x : g.centred) third += std::pow(x.dot(e), 3);
  third /= static_cast<double>(g.centred.size());
  if (std::abs(third) > 1e-6 * std::pow(g.sigma, 3)) return sign(third);
  const double along = g.displacement.dot(e);
  if (std::abs(along) > 1e-6 * g.sigma) return sign(along);
  for (const auto& x : g.centred) {
    if (std::abs(x.dot(e)) > 1e-6 * g.sigma) return sign(x.dot(e));
  }
  Vec3 angular = Vec3::Zero();
  for (std::size_t t = 1; t < g.centred.size(); ++t) angular += g.centred[t - 1].cross(g.centred[t]);
  if (std::abs(angular.dot(e)) > 1e-6 * g.sigma * g.sigma) return sign(angular.dot(e));
  for (int c = 0; c < 3; ++c) {
    const double component = g.first_orientation.col(c).dot(e);
    if (std::abs(component) > 0.3) return sign(component);
  }
  return 1.0;  // unreachable: some column of an orthonormal basis has |e . col| >= 1/sqrt(3)
}

// A unit vector orthogonal to every vector in `taken` from the chunk's own candidates.
Vec3 complete_axis(const ChunkGeometry& g, const std::vector<Vec3>& taken) {
  auto project = [&](Vec3 v) {
    for (const auto& t : taken) v -= v.dot(t) * t;
    return v;
  };
  std::vector<std::pair<Vec3, double>> candidates;  // vector, minimum norm after projection
  candidates.emplace_back(g.displacement, 1e-6 * g.sigma);
  if (!g.centred.empty()) candidates.emplace_back(g.centred.front(), 1e-6 * g.sigma);
  for (int c = 0; c < 3; ++c) candidates.emplace_back(g.first_orientation.col(c), 0.3);
  for (const auto& [vector, minimum] : candidates) {
    const Vec3 projected = project(vector);
    if (projected.norm() > std::max(minimum, 1e-12)) return projected.normalized();
  }
  // Unreachable for a proper first orientation: an orthonormal basis always has a
  // column with norm >= sqrt(1/3) > 0.3 after projecting out at most two directions.
  throw std::logic_error("saf: no completion axis found");
}

// u1 along the displacement, u2 the first orientation's approach axis orthogonal to it;
// nullopt where the displacement is too short to give a direction.
std::optional<Mat3> motion_basis(const ChunkGeometry& g, const SafOptions& options) {
  const double length = g.displacement.norm();
  if (g.sigma <= 1e-12 || length <= options.min_displacement * g.sigma) return std::nullopt;
  const Vec3 u1 = g.displacement / length;
  Vec3 u2 = g.first_orientation.col(2) - g.first_orientation.col(2).dot(u1) * u1;
  // Approach axis nearly along the motion: its x axis is then nearly orthogonal to u1.
  if (u2.norm() < 0.3) u2 = g.first_orientation.col(0) - g.first_orientation.col(0).dot(u1) * u1;
  u2.normalize();
  Mat3 basis;
  basis.col(0) = u1;
  basis.col(1) = u2;
  basis.col(2) = u1.cross(u2);
  return basis;
}

// u3 = world z, u1 horizontal (see saf_frame's comment); for heading axes u1 comes from
// the first orientation alone.
Mat3 upright_basis(const ChunkGeometry& g, const Mat3& scatter, const SafOptions& options) {
  const Vec3 up = Vec3::UnitZ();
  auto horizontal = [&](const Vec3& v) { return Vec3(v.x(), v.y(), 0.0); };
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter.topLeftCorner<2, 2>());
  const Eigen::Vector2d values = solver.eigenvalues();  // ascending
  const double largest = std::max(values(1), 0.0);
  Vec3 u1 = Vec3::Zero();
  const bool spread = largest > static_cast<double>(g.centred.size()) * 1e-24 &&
                      values(1) - values(0) > options.eigen_gap * largest;
  if (spread && options.axes == SafAxes::upright) {
    const Vec3 axis(solver.eigenvectors()(0, 1), solver.eigenvectors()(1, 1), 0.0);
    u1 = axis_sign(g, axis.normalized()) * axis.normalized();
  } else {
    std::vector<std::pair<Vec3, double>> candidates;
    if (options.axes == SafAxes::upright) {
      candidates.emplace_back(horizontal(g.displacement), 1e-6 * g.sigma);
      if (!g.centred.empty()) candidates.emplace_back(horizontal(g.centred.front()), 1e-6 * g.sigma);
    }
    for (const auto& [vector, minimum] : candidates) {
      if (vector.norm() > std::max(minimum, 1e-12)) {
        u1 = vector.normalized();
        break;
      }
    }
    if (u1.isZero()) u1 = heading_axis(g.first_orientation);
  }
  Mat3 basis;
  basis.col(0) = u1;
  basis.col(1) = up.cross(u1);
  basis.col(2) = up;
  return basis;
}

Mat3 frame_basis(const ChunkGeometry& g, const Mat3& scatter, const SafOptions& options) {
  if (keeps_upright(options.axes)) return upright_basis(g, scatter, options);
  if (options.axes == SafAxes::motion) {
    if (const auto basis = motion_basis(g, options)) return *basis;
  }
  Eigen::SelfAdjointEigenSolver<Mat3> solver(scatter);
  const Vec3 values = solver.eigenvalues().reverse();           // descending
  const Mat3 vectors = solver.eigenvectors().rowwise().reverse();
  const double largest = std::max(values(0), 0.0);
  const double t = g.centred.size();
  // Stationary: no direction of motion at all; the frame is the first orientation.
  if (largest <= t * 1e-24 || g.sigma <= 1e-12) return g.first_orientation;

  const bool distinct12 = values(0) - values(1) > options.eigen_gap * largest;
  const bool distinct23 = values(1) - values(2) > options.eigen_gap * largest;
  Vec3 u1, u2;
  if (distinct12 && distinct23) {  // generic
    u1 = axis_sign(g, vectors.col(0)) * vectors.col(0);
    u2 = axis_sign(g, vectors.col(1)) * vectors.col(1);
  } else if (distinct12) {  // straight or tube-like: u2, u3 free around u1
    u1 = axis_sign(g, vectors.col(0)) * vectors.col(0);
    u2 = complete_axis(g, {u1});
  } else if (distinct23) {  // planar and isotropic in its plane: u1, u2 free around the normal
    const Vec3 normal = axis_sign(g, vectors.col(2)) * vectors.col(2);
    u1 = complete_axis(g, {normal});
    u2 = normal.cross(u1);
  } else {  // isotropic in 3-D
    u1 = complete_axis(g, {});
    u2 = complete_axis(g, {u1});
  }
  Mat3 basis;
  basis.col(0) = u1;
  basis.col(1) = u2;
  basis.col(2) = u1.cross(u2);
  return basis;
}

}  // namespace

SafAxes saf_axes_named(const std::string& name) {
  if (name == "principal") return SafAxes::principal;
  if (name == "motion") return SafAxes::motion;
  if (name == "upright") return SafAxes::upright;
  if (name == "heading") return SafAxes::heading;
  throw std::invalid_argument("unknown SAF axes '" + name + "' (principal, motion, upright or heading)");
}

SafFrame saf_frame(const torch::Tensor& chunks, const SafOptions& options) {
  detail::check_chunks(chunks, "saf_frame", 1);
  const auto data = chunks.detach().to(torch::kCPU, torch::kFloat64).contiguous();
  const int64_t batch = data.size(0), steps = data.size(1);
  const auto orientations = rotvec_to_matrix(data.index({Slice(), 0, Slice(3, 6)})).contiguous();
  const auto a = data.accessor<double, 3>();
  const auto r = orientations.accessor<double, 3>();

  auto mu = torch::empty({batch, 3}, torch::kFloat64);
  auto basis = torch::empty({batch, 3, 3}, torch::kFloat64);
  auto sigma = torch::empty({batch}, torch::kFloat64);
  auto mu_a = mu.accessor<double, 2>();
  auto basis_a = basis.accessor<double, 3>();
  auto sigma_a = sigma.accessor<double, 1>();

  for (int64_t b = 0; b < batch; ++b) {
    Vec3 centroid = Vec3::Zero();
    for (int64_t t = 0; t < steps; ++t) centroid += Vec3(a[b][t][0], a[b][t][1], a[b][t][2]);
    centroid /= static_cast<double>(steps);

    ChunkGeometry g;
    Mat3 scatter = Mat3::Zero();
    double squared = 0;
    for (int64_t t = 0; t < steps; ++t) {
      const Vec3 x = Vec3(a[b][t][0], a[b][t][1], a[b][t][2]) - centroid;
      g.centred.push_back(x);
      scatter += x * x.transpose();
      squared += x.squaredNorm();
    }
    g.displacement = Vec3(a[b][steps - 1][0] - a[b][0][0], a[b][steps - 1][1] - a[b][0][1],
                          a[b][steps - 1][2] - a[b][0][2]);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) g.first_orientation(i, j) = r[b][i][j];
    }
    g.sigma = std::sqrt(squared / static_cast<double>(steps));

    const Mat3 u = frame_basis(g, scatter, options);
    for (int i = 0; i < 3; ++i) {
      mu_a[b][i] = centroid(i);
      for (int j = 0; j < 3; ++j) basis_a[b][i][j] = u(i, j);
    }
    sigma_a[b] = std::max(g.sigma, options.sigma_floor);
  }
  const auto options_out = chunks.options();
  return {mu.to(options_out), basis.to(options_out), sigma.to(options_out)};
}

torch::Tensor canonicalize(const torch::Tensor& chunks, const SafFrame& frame) {
  detail::check_chunks(chunks, "canonicalize", 1);
  const auto positions = chunks.index({Ellipsis, Slice(0, 3)});
  const auto rotations = rotvec_to_matrix(chunks.index({Ellipsis, Slice(3, 6)}));
  const auto ut = frame.basis.transpose(1, 2);  // (B, 3, 3)
  // Row vectors: (p - mu) U / sigma equals U^T (p - mu) / sigma per waypoint.
  const auto canonical_positions =
      (positions - frame.mu.unsqueeze(1)).matmul(frame.basis) / frame.sigma.view({-1, 1, 1});
  const auto canonical_rotations = matrix_to_rotvec(ut.unsqueeze(1).matmul(rotations));
  return torch::cat({canonical_positions, canonical_rotations, chunks.index({Ellipsis, Slice(6, 7)})}, -1);
}

torch::Tensor decanonicalize(const torch::Tensor& canonical, const SafFrame& frame) {
  detail::check_chunks(canonical, "decanonicalize", 1);
  const auto positions = canonical.index({Ellipsis, Slice(0, 3)});
  const auto rotations = rotvec_to_matrix(canonical.index({Ellipsis, Slice(3, 6)}));
  const auto world_positions =
      (positions * frame.sigma.view({-1, 1, 1})).matmul(frame.basis.transpose(1, 2)) + frame.mu.unsqueeze(1);
  const auto world_rotations = matrix_to_rotvec(frame.basis.unsqueeze(1).matmul(rotations));
  return torch::cat({world_positions, world_rotations, canonical.index({Ellipsis, Slice(6, 7)})}, -1);
}

torch::Tensor to_continuous_waypoints(const torch::Tensor& chunks) {
  return torch::cat({chunks.index({Ellipsis, Slice(0, 3)}), matrix_to_sixd(rotvec_to_matrix(chunks.index({Ellipsis, Slice(3, 6)}))),
                     chunks.index({Ellipsis, Slice(6, 7)})},
                    -1);
}

torch::Tensor from_continuous_waypoints(const torch::Tensor& chunks) {
  return torch::cat({chunks.index({Ellipsis, Slice(0, 3)}), matrix_to_rotvec(sixd_to_matrix(chunks.index({Ellipsis, Slice(3, 9)}))),
                     chunks.index({Ellipsis, Slice(9, 10)})},
                    -1);
}

SafResult saf(const torch::Tensor& chunks, const SafOptions& options) {
  SafFrame frame = saf_frame(chunks, options);
  auto canonical = canonicalize(chunks, frame);
  return {std::move(frame), std::move(canonical)};
}

torch::Tensor frame_to_zpose(const SafFrame& frame) {
  return torch::cat({frame.mu, matrix_to_sixd(frame.basis), frame.sigma.unsqueeze(-1)}, -1);
}

SafFrame zpose_to_frame(const torch::Tensor& zpose, double sigma_floor) {
  if (zpose.dim() != 2 || zpose.size(1) != 10) {
    throw std::invalid_argument("zpose_to_frame: expected (B, 10), got " + c10::str(zpose.sizes()));
  }
  return {zpose.index({Slice(), Slice(0, 3)}), sixd_to_matrix(zpose.index({Slice(), Slice(3, 9)})),
          zpose.index({Slice(), 9}).clamp_min(sigma_floor)};
}

torch::Tensor heading_yaw(const torch::Tensor& matrix) {
  if (matrix.dim() < 2 || matrix.size(-1) != 3 || matrix.size(-2) != 3) {
    throw std::invalid_argument("heading_yaw takes (..., 3, 3) rotation matrices");
  }
  const auto flat = matrix.reshape({-1, 3, 3}).to(torch::kFloat64).contiguous();
  auto yaw = torch::empty({flat.size(0)}, torch::kFloat64);
  const auto m = flat.accessor<double, 3>();
  auto out = yaw.accessor<double, 1>();
  for (int64_t i = 0; i < flat.size(0); ++i) {
    Mat3 r;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r(a, b) = m[i][a][b];
    }
    const Vec3 axis = heading_axis(r);
    out[i] = std::atan2(axis.y(), axis.x());
  }
  auto shape = matrix.sizes().vec();
  shape.resize(shape.size() - 2);
  return yaw.reshape(shape).to(matrix.scalar_type());
}

torch::Tensor nearest_upright_basis(const torch::Tensor& basis) {
  if (basis.dim() != 3 || basis.size(1) != 3 || basis.size(2) != 3) {
    throw std::invalid_argument("nearest_upright_basis: expected (B, 3, 3), got " + c10::str(basis.sizes()));
  }
  // trace(Rz(theta)^T M) = cos(theta) (M00 + M11) + sin(theta) (M10 - M01) + M22.
  const auto theta = torch::atan2(basis.select(1, 1).select(1, 0) - basis.select(1, 0).select(1, 1),
                                  basis.select(1, 0).select(1, 0) + basis.select(1, 1).select(1, 1));
  const auto c = torch::cos(theta), s = torch::sin(theta), zero = torch::zeros_like(theta), one = torch::ones_like(theta);
  return torch::stack({torch::stack({c, -s, zero}, 1), torch::stack({s, c, zero}, 1), torch::stack({zero, zero, one}, 1)},
                      1);
}

}  // namespace gambench::policy_core
