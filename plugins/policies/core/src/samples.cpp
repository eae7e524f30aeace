#include "policy_core/samples.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <cstring>
#include "policy_core/speed_jitter.hpp"
#include <stdexcept>

#include <gambench/content_hash.hpp>

#include "policy_core/rotation.hpp"
#include "policy_core/saf.hpp"

namespace gambench::policy_core {

std::vector<int64_t> instruction_tokens(const std::string& instruction) {
  std::vector<int64_t> tokens;
  std::string word;
  auto flush = [&] {
    if (word.empty() || static_cast<int64_t>(tokens.size()) == kInstructionTokens) return;
    tokens.push_back(1 + static_cast<int64_t>(fnv1a(word) % static_cast<std::uint64_t>(kInstructionVocabulary - 1)));
    word.clear();
  };
  for (unsigned char c : instruction) {
    if (std::isalnum(c)) {
      word.push_back(static_cast<char>(std::tolower(c)));
    } else {
      flush();
    }
  }
  flush();
  tokens.resize(kInstructionTokens, 0);
  return tokens;
}

ObservationTensors ObservationTensors::rows(const torch::Tensor& index) const {
  ObservationTensors out{proprio.index_select(0, index), objects.index_select(0, index),
                         instruction.index_select(0, index), {}, {}, {}, {}};
  if (images.defined()) out.images = images.index_select(0, index);
  if (wrist_images.defined()) out.wrist_images = wrist_images.index_select(0, index);
  if (previous_images.defined()) out.previous_images = previous_images.index_select(0, index);
  if (previous_wrist_images.defined()) out.previous_wrist_images = previous_wrist_images.index_select(0, index);
  return out;
}

namespace {

torch::Tensor shifted(const torch::Tensor& images, const torch::Tensor& offsets) {
  const int64_t n = images.size(0), height = images.size(1), width = images.size(2);
  const auto accessor = offsets.accessor<int64_t, 2>();
  const auto rows = torch::arange(height, torch::kLong), columns = torch::arange(width, torch::kLong);
  std::vector<torch::Tensor> frames;
  frames.reserve(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    // Reading row y + dy (clamped) moves the picture up by dy: clamping repeats the border.
    frames.push_back(images[i]
                         .index_select(0, (rows + accessor[i][0]).clamp(0, height - 1))
                         .index_select(1, (columns + accessor[i][1]).clamp(0, width - 1)));
  }
  return torch::stack(frames);
}

// One camera's frames, and its previous frames where there are any, moved by the same
// offsets: one (dy, dx) per sample.
void shift_camera(torch::Tensor& images, torch::Tensor& previous, int64_t max_shift, at::Generator& generator) {
  const auto offsets = torch::randint(-max_shift, max_shift + 1, {images.size(0), 2}, generator, torch::kLong);
  images = shifted(images, offsets);
  if (previous.defined()) previous = shifted(previous, offsets);
}

// The frames of one camera as (N, H, W, 3) uint8.
torch::Tensor frames_of(const std::vector<const Observation*>& observations, Image Observation::*camera,
                        const std::string& what) {
  const Image& first = observations.front()->*camera;
  if (first.empty()) throw std::invalid_argument(what + " requested but the observation has no such frame");
  const auto n = static_cast<int64_t>(observations.size());
  auto frames = torch::empty({n, first.height, first.width, 3}, torch::kUInt8);
  for (int64_t i = 0; i < n; ++i) {
    const Image& image = observations[static_cast<std::size_t>(i)]->*camera;
    if (image.width != first.width || image.height != first.height || image.empty()) {
      throw std::invalid_argument(what + " " + std::to_string(i) + " is " + std::to_string(image.width) + "x" +
                                  std::to_string(image.height) + ", expected " + std::to_string(first.width) + "x" +
                                  std::to_string(first.height));
    }
    std::memcpy(frames[i].data_ptr<std::uint8_t>(), image.rgb.data(), image.rgb.size());
  }
  return frames;
}

}  // namespace

ObservationTensors with_shifted_frames(const ObservationTensors& observations, int64_t max_shift,
                                       at::Generator& generator) {
  if (max_shift == 0 || !observations.images.defined()) return observations;
  ObservationTensors out = observations;
  shift_camera(out.images, out.previous_images, max_shift, generator);
  if (out.wrist_images.defined()) shift_camera(out.wrist_images, out.previous_wrist_images, max_shift, generator);
  return out;
}

ObservationTensors observation_tensors(const std::vector<const Observation*>& observations, bool with_images,
                                       bool with_wrist_images) {
  if (observations.empty()) throw std::invalid_argument("no observations");
  const auto n = static_cast<int64_t>(observations.size());
  const auto objects = static_cast<int64_t>(observations.front()->objects.size());
  std::vector<double> positions, rotations;  // end effector, then every object
  std::vector<float> gripper;
  std::vector<int64_t> words;
  for (const Observation* o : observations) {
    if (static_cast<int64_t>(o->objects.size()) != objects) {
      throw std::invalid_argument("observations report " + std::to_string(o->objects.size()) + " and " +
                                  std::to_string(objects) + " objects; a policy needs a fixed object count");
    }
    const auto push = [&](const Pose& pose) {
      positions.insert(positions.end(), pose.position.begin(), pose.position.end());
      rotations.insert(rotations.end(), pose.rotation.begin(), pose.rotation.end());
    };
    push(o->proprio.end_effector);
    for (const auto& object : o->objects) push(object.pose);
    gripper.push_back(static_cast<float>(o->proprio.gripper));
    const auto tokens = instruction_tokens(o->instruction);
    words.insert(words.end(), tokens.begin(), tokens.end());
  }
  const int64_t poses = 1 + objects;
  const auto position = torch::tensor(positions, torch::kFloat64).view({n, poses, 3});
  const auto matrix = rotvec_to_matrix(torch::tensor(rotations, torch::kFloat64).view({n, poses, 3}));
  ObservationTensors out;
  out.proprio = torch::cat({position.select(1, 0), matrix_to_sixd(matrix.select(1, 0)),
                            torch::tensor(gripper, torch::kFloat64).view({n, 1})},
                           1)
                    .to(torch::kFloat32);
  // Objects: position and yaw (the heading of the object's x axis in the table plane).
  const auto object_matrix = matrix.narrow(1, 1, objects);
  const auto yaw = torch::atan2(object_matrix.select(-1, 0).select(-1, 1), object_matrix.select(-1, 0).select(-1, 0));
  const auto object_position = position.narrow(1, 1, objects);
  const auto offset = object_position - position.narrow(1, 0, 1);
  const auto heading = heading_yaw(matrix.select(1, 0)).unsqueeze(-1);  // (n, 1), as SAF's heading axes
  const auto c = torch::cos(heading), s = torch::sin(heading);
  const auto dx = offset.select(-1, 0), dy = offset.select(-1, 1);
  const auto relative_yaw = yaw - heading;
  out.objects = torch::cat({object_position, torch::cos(yaw).unsqueeze(-1), torch::sin(yaw).unsqueeze(-1), offset,
                            (c * dx + s * dy).unsqueeze(-1), (c * dy - s * dx).unsqueeze(-1),
                            offset.narrow(-1, 2, 1), torch::cos(relative_yaw).unsqueeze(-1),
                            torch::sin(relative_yaw).unsqueeze(-1)},
                           -1)
                    .to(torch::kFloat32);
  out.instruction = torch::tensor(words, torch::kInt64).view({n, kInstructionTokens});
  if (with_images) out.images = frames_of(observations, &Observation::rgb, "rgb frame");
  if (with_wrist_images) out.wrist_images = frames_of(observations, &Observation::wrist_rgb, "wrist camera frame");
  return out;
}

namespace {

// A pose moved by `offset` and turned by `yaw` about the vertical through its position.
struct PoseShift {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double yaw = 0;

  PoseShift scaled(double w) const { return {w * offset, w * yaw}; }
  void apply(Vec3& position, Vec3& rotation) const {
    // Every plain sample's waypoints pass through here: no rotation round trip for them.
    if (yaw == 0 && offset.isZero()) return;
    for (int k = 0; k < 3; ++k) position[static_cast<std::size_t>(k)] += offset[k];
    const Eigen::Vector3d r(rotation[0], rotation[1], rotation[2]);
    const Eigen::Matrix3d matrix =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        (r.norm() > 0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity());
    const Eigen::AngleAxisd turned(matrix);
    const Eigen::Vector3d v = turned.angle() * turned.axis();
    rotation = {v.x(), v.y(), v.z()};
  }
};

}  // namespace

SampleSet build_samples(const Dataset& data, const SampleOptions& options, std::mt19937_64& rng) {
  if (options.perturbed_copies < 0 || options.perturb_position < 0 || options.perturb_yaw < 0) {
    throw std::invalid_argument("perturbed copies and their ranges must not be negative");
  }
  if (options.previous_frame_offset < 0) throw std::invalid_argument("the previous frame's offset must not be negative");
  std::vector<const Observation*> observations, previous;  // previous: whose frames precede each sample's
  std::deque<Observation> perturbed;  // stable addresses for `observations`
  std::vector<float> values;
  const auto push_waypoint = [&](Vec3 position, Vec3 rotation, double gripper, const PoseShift& shift) {
    shift.apply(position, rotation);
    for (double v : position) values.push_back(static_cast<float>(v));
    for (double v : rotation) values.push_back(static_cast<float>(v));
    values.push_back(static_cast<float>(gripper));
  };
  std::uniform_real_distribution<double> beta(-options.jitter_delta, options.jitter_delta);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto back = static_cast<std::size_t>(options.previous_frame_offset);
  const auto push_sample = [&](const Demo& demo, std::size_t t, const Observation& observation, const PoseShift& shift) {
    observations.push_back(&observation);
    previous.push_back(&demo.observations[t >= back ? t - back : 0]);
    if (options.start_at_observed_pose) {
      const Pose& ee = observation.proprio.end_effector;
      push_waypoint(ee.position, ee.rotation, observation.proprio.gripper, {});
    }
    const double alpha = options.jitter_delta > 0 ? std::exp(beta(rng)) : 1.0;
    int step = 1;
    for (const auto& a : resample_chunk(demo.actions, t, static_cast<std::size_t>(options.horizon), alpha)) {
      const double blend = std::max(0.0, 1.0 - static_cast<double>(step++) / kPerturbationBlendSteps);
      push_waypoint(a.position, a.rotation, a.gripper, shift.scaled(blend));
    }
  };
  for (const auto& demo : data.demos) {
    if (demo.actions.size() != demo.observations.size() || demo.actions.empty()) {
      throw std::invalid_argument("demo of task '" + demo.task + "' has " + std::to_string(demo.observations.size()) +
                                  " observations for " + std::to_string(demo.actions.size()) + " actions");
    }
    for (std::size_t t = 0; t < demo.actions.size(); ++t) {
      push_sample(demo, t, demo.observations[t], {});
      if (demo.observations[t].proprio.gripper <= 0.5) continue;  // holding: the object would have to move too
      for (int copy = 0; copy < options.perturbed_copies; ++copy) {
        PoseShift shift;
        // One draw per statement: the order of a constructor's arguments is unspecified.
        for (int k = 0; k < 3; ++k) shift.offset[k] = options.perturb_position * unit(rng);
        shift.yaw = options.perturb_yaw * unit(rng);
        Observation& moved = perturbed.emplace_back(demo.observations[t]);
        shift.apply(moved.proprio.end_effector.position, moved.proprio.end_effector.rotation);
        push_sample(demo, t, moved, shift);
      }
    }
  }
  if (observations.empty()) throw std::invalid_argument("the dataset has no demonstration steps");
  SampleSet out;
  try {
    out.observations = observation_tensors(observations, options.with_images, options.with_wrist_images);
    if (back > 0 && options.with_images) {
      out.observations.previous_images = frames_of(previous, &Observation::rgb, "rgb frame");
      if (options.with_wrist_images) {
        out.observations.previous_wrist_images = frames_of(previous, &Observation::wrist_rgb, "wrist camera frame");
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("demonstrations: ") + e.what());
  }
  const int64_t length = options.horizon + (options.start_at_observed_pose ? 1 : 0);
  out.chunks = torch::tensor(values, torch::kFloat32).view({static_cast<int64_t>(observations.size()), length, 7});
  return out;
}

Normalizer Normalizer::fit(const torch::Tensor& data, int64_t keep_last_dims, double std_floor) {
  std::vector<int64_t> reduce;
  for (int64_t d = 0; d < data.dim() - keep_last_dims; ++d) reduce.push_back(d);
  Normalizer n;
  n.mean = data.mean(reduce);
  n.std = data.numel() / std::max<int64_t>(n.mean.numel(), 1) > 1 ? data.std(reduce).clamp_min(std_floor)
                                                                  : torch::full_like(n.mean, 1.0);
  return n;
}

void Normalizer::write(torch::serialize::OutputArchive& archive, const std::string& name) const {
  archive.write(name + ".mean", mean);
  archive.write(name + ".std", std);
}

void Normalizer::read(torch::serialize::InputArchive& archive, const std::string& name) {
  archive.read(name + ".mean", mean);
  archive.read(name + ".std", std);
}

}  // namespace gambench::policy_core
