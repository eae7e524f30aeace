// Privileged supervision for policies from frames: a small head reads the proprio and
// image tokens of the observation encoder and regresses where each object is (its
// position and yaw in the robot base frame), from the simulator's object states that
// every demo records. It trains only with the policy and is not saved: at inference
// the policy sees frames, never object states. The loss makes the CNN's keypoints
// follow the objects, which the action losses alone, on 200 demos, were seen not to
// do; the held-out error says how well the frames localise the objects on new scenes.
#pragma once

#include <gambench/types.hpp>
#include <torch/torch.h>
#include <vector>

#include "policy_core/observation_encoder.hpp"
#include "policy_core/samples.hpp"

namespace gambench::policy_core {

// The features the probe regresses: position (3) and yaw as cos/sin (2), the first of
// an object's state features. The scene camera sees them directly; the offsets to the
// gripper that follow are left out because recovery samples move the observed gripper
// without moving it in the frames.
inline constexpr int64_t kProbedObjectDims = 5;

struct ObjectProbeImpl : torch::nn::Module {
  // `tokens`: the leading tokens of the encoder's context it reads
  // (ObservationEncoderImpl::observation_tokens()); `objects`: objects per observation.
  ObjectProbeImpl(int64_t width, int64_t tokens, int64_t objects);
  // context (B, S >= tokens, width) -> (B, objects, kProbedObjectDims), normalised as
  // the encoder normalises object features.
  torch::Tensor forward(const torch::Tensor& context);

  int64_t tokens, objects;
  torch::nn::Linear per_token{nullptr}, hidden{nullptr}, out{nullptr};
};
TORCH_MODULE(ObjectProbe);

// The probed features of `observations`' objects under `encoder`'s fitted object
// normalisation: the probe's regression target, (B, objects, kProbedObjectDims).
torch::Tensor probed_object_targets(const ObservationEncoderImpl& encoder, const ObservationTensors& observations);

// Mean distance in metres between the probe's object positions and the recorded ones,
// over every object of `observations` (encoded in batches, without gradients).
double object_probe_position_error(ObservationEncoderImpl& encoder, ObjectProbeImpl& probe,
                                   const ObservationTensors& observations);

// The probe as a training loop uses it (loss.object_probe): off at weight 0, where it
// builds nothing and draws none of torch's randomness, so a policy trains exactly as
// without it.
class ObjectSupervision {
 public:
  // Throws ConfigError on loss.object_probe when on and `objects` is 0.
  ObjectSupervision(double weight, const ObservationEncoderImpl& encoder, int64_t width, int64_t objects);
  bool enabled() const { return weight_ > 0.0; }
  // `model_parameters` followed by the probe's (none when off): the list the optimiser,
  // and with it the weight average, trains.
  std::vector<torch::Tensor> with_probe_parameters(std::vector<torch::Tensor> model_parameters) const;
  // weight * the probe's MSE on this batch: `context` is the encoder's output for
  // `batch`. A zero scalar when off.
  torch::Tensor loss(const ObservationEncoderImpl& encoder, const torch::Tensor& context,
                     const ObservationTensors& batch);
  // object_probe_mse (the last batch's, unweighted) and, where there are held-out
  // observations, heldout_object_position_error (m); nothing when off.
  void append_metrics(std::vector<NamedValue>& metrics, ObservationEncoderImpl& encoder,
                      const ObservationTensors* held_out);

 private:
  double weight_;
  ObjectProbe probe_{nullptr};
  torch::Tensor last_mse_;  // detached: read once, for the metrics, not every step
};

}  // namespace gambench::policy_core
