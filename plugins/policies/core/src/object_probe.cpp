#include "policy_core/object_probe.hpp"

#include <gambench/config.hpp>
#include <stdexcept>
#include <string>

namespace gambench::policy_core {
namespace {

// Each token is squeezed to a few features before the flattening: the head must know
// which keypoint is which, and a full-width flattening would cost as much as the CNN.
constexpr int64_t kFeaturesPerToken = 16;
constexpr int64_t kProbeBatch = 256;

}  // namespace

ObjectProbeImpl::ObjectProbeImpl(int64_t width, int64_t token_count, int64_t object_count)
    : tokens(token_count), objects(object_count) {
  TORCH_CHECK(tokens > 0 && objects > 0, "an object probe reads at least one token and regresses at least one object");
  per_token = register_module("per_token", torch::nn::Linear(width, kFeaturesPerToken));
  hidden = register_module("hidden", torch::nn::Linear(tokens * kFeaturesPerToken, width));
  out = register_module("out", torch::nn::Linear(width, objects * kProbedObjectDims));
}

torch::Tensor ObjectProbeImpl::forward(const torch::Tensor& context) {
  TORCH_CHECK(context.dim() == 3 && context.size(1) >= tokens, "the object probe reads the first ", tokens,
              " tokens of a (B, S, width) context");
  const auto features = per_token->forward(context.narrow(1, 0, tokens)).flatten(1);
  return out->forward(torch::relu(hidden->forward(features))).view({context.size(0), objects, kProbedObjectDims});
}

torch::Tensor probed_object_targets(const ObservationEncoderImpl& encoder, const ObservationTensors& observations) {
  const auto features = observations.objects.narrow(2, 0, kProbedObjectDims);
  return (features - encoder.object_mean.narrow(0, 0, kProbedObjectDims)) /
         encoder.object_std.narrow(0, 0, kProbedObjectDims);
}

double object_probe_position_error(ObservationEncoderImpl& encoder, ObjectProbeImpl& probe,
                                   const ObservationTensors& observations) {
  if (observations.objects.size(1) != probe.objects) {
    throw std::invalid_argument("the object probe regresses " + std::to_string(probe.objects) +
                                " objects, the observations have " + std::to_string(observations.objects.size(1)));
  }
  torch::NoGradGuard no_grad;
  const auto mean = encoder.object_mean.narrow(0, 0, 3), std = encoder.object_std.narrow(0, 0, 3);
  double total = 0.0;
  for (int64_t start = 0; start < observations.size(); start += kProbeBatch) {
    const auto rows = observations.rows(torch::arange(start, std::min(start + kProbeBatch, observations.size())));
    const auto positions = probe.forward(encoder.forward(rows)).narrow(2, 0, 3) * std + mean;
    total += (positions - rows.objects.narrow(2, 0, 3)).norm(2, 2).sum().item<double>();
  }
  return total / static_cast<double>(observations.size() * probe.objects);
}

ObjectSupervision::ObjectSupervision(double weight, const ObservationEncoderImpl& encoder, int64_t width,
                                     int64_t objects)
    : weight_(weight) {
  if (!enabled()) return;
  if (objects == 0) {
    throw ConfigError("loss.object_probe", "loss.object_probe regresses the objects' states the demos record, and "
                                           "these demos record no objects; leave loss.object_probe at 0");
  }
  probe_ = ObjectProbe(width, encoder.observation_tokens(), objects);
}

std::vector<torch::Tensor> ObjectSupervision::with_probe_parameters(std::vector<torch::Tensor> model_parameters) const {
  if (enabled()) {
    for (auto& parameter : probe_->parameters()) model_parameters.push_back(std::move(parameter));
  }
  return model_parameters;
}

torch::Tensor ObjectSupervision::loss(const ObservationEncoderImpl& encoder, const torch::Tensor& context,
                                      const ObservationTensors& batch) {
  if (!enabled()) return torch::zeros({});
  const auto mse = torch::mse_loss(probe_->forward(context), probed_object_targets(encoder, batch));
  last_mse_ = mse.detach();
  return weight_ * mse;
}

void ObjectSupervision::append_metrics(std::vector<NamedValue>& metrics, ObservationEncoderImpl& encoder,
                                       const ObservationTensors* held_out) {
  if (!enabled()) return;
  metrics.push_back({"object_probe_mse", last_mse_.defined() ? last_mse_.item<double>() : 0.0});
  if (held_out != nullptr && held_out->size() > 0) {
    metrics.push_back({"heldout_object_position_error", object_probe_position_error(encoder, *probe_, *held_out)});
  }
}

}  // namespace gambench::policy_core
