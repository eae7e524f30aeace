// Training throughput (samples/s) and inference latency per chunk (batch 1) of the
// `gam` and `regression` plugins, state and rgb observations, on 3 real stack_block
// demos with 96x96 (or 64x64) frames from both cameras; closed-loop evaluation episodes per second and where an
// episode's time goes. Run: bench_policy --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <string_view>

#include "../tests/support/silent_progress.hpp"
#include "config/config_loader.hpp"
#include "evaluation/rollout.hpp"

namespace {

using namespace gambench;

constexpr std::int64_t kTrainSteps = 30;
constexpr std::int64_t kBatch = 64;

struct Fixture {
  host::PluginRegistry registry;
  std::map<int, Dataset> data_by_image_size;

  Fixture() { registry.scan({GAMBENCH_BUILD_PLUGIN_DIR}); }

  // Expert demos with the scene and wrist frames at `image_size`, recorded once.
  const Dataset& data(int image_size) {
    auto found = data_by_image_size.find(image_size);
    if (found != data_by_image_size.end()) return found->second;
    auto task = host::make_task(registry, "stack_block", {"image_size=" + std::to_string(image_size), "wrist_camera=true"});
    Dataset demos;
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      Demo demo;
      host::run_expert_episode(*task, task->random_episode(seed), seed, &demo);
      demos.demos.push_back(demo);
    }
    return data_by_image_size.emplace(image_size, std::move(demos)).first->second;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

constexpr int kImageSize = 96;


// `overrides` come last, so they may also change the thread count.
std::shared_ptr<Policy> trained(const std::string& policy, const std::string& observation, double* seconds,
                                int image_size = kImageSize, const std::vector<std::string>& overrides = {}) {
  Fixture& f = fixture();
  const host::PluginRecord* record = f.registry.find(PluginKind::policy, policy);
  std::vector<std::string> settings{"observation=" + observation, "train.steps=" + std::to_string(kTrainSteps),
                                     "train.batch_size=" + std::to_string(kBatch), "train.threads=1"};
  if (record->schema.find("tokenizer.steps") != nullptr) settings.push_back("tokenizer.steps=5");
  settings.insert(settings.end(), overrides.begin(), overrides.end());
  const Config config = host::build_config(record->schema, {}, settings, "bench", policy);
  auto p = std::move(f.registry.create_policy(policy)).value();
  test::SilentProgress progress;
  const TrainSummary summary = p->train(f.data(image_size), config, progress);
  for (const auto& m : summary.metrics) {
    if (m.name == "train_seconds" && seconds != nullptr) *seconds = m.value;
  }
  return p;
}

// Stage-2 optimiser steps of kBatch samples (the tokenizer stage is excluded).
void BM_TrainSamplesPerSecond(benchmark::State& state, const std::string& policy, const std::string& observation,
                              int image_size = kImageSize, const std::vector<std::string>& overrides = {}) {
  for (auto _ : state) {
    double seconds = 0;
    trained(policy, observation, &seconds, image_size, overrides);
    state.SetIterationTime(seconds);
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kTrainSteps * kBatch), benchmark::Counter::kIsIterationInvariantRate);
}

// Stage-2 samples/s at the batch size state.range(0) on state.range(1) threads: the
// same samples in fewer, larger steps amortise libtorch's per-op cost.
void BM_TrainRateByBatch(benchmark::State& state, const std::string& policy) {
  const std::int64_t batch = state.range(0);
  const std::vector<std::string> overrides{"train.batch_size=" + std::to_string(batch),
                                           "train.threads=" + std::to_string(state.range(1))};
  for (auto _ : state) {
    double seconds = 0;
    trained(policy, "state", &seconds, kImageSize, overrides);
    state.SetIterationTime(seconds);
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(kTrainSteps * batch), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ActLatency(benchmark::State& state, const std::string& policy, const std::string& observation) {
  auto p = trained(policy, observation, nullptr);
  const Observation& observation_in = fixture().data(kImageSize).demos[0].observations[3];
  p->reset({"stack_block", observation_in.instruction, 0, 5.0, 60});
  for (auto _ : state) benchmark::DoNotOptimize(p->act(observation_in));
  state.counters["chunks_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

// Times the plugin calls of an episode by who makes them: the policy (reset, act) or
// the task (reset, step: IK, physics, contacts, rendering).
class CallTimes final : public host::PluginCallMonitor {
 public:
  void enter(const char* call) override {
    policy_call_ = std::string_view(call).rfind("policy.", 0) == 0;
    since_ = std::chrono::steady_clock::now();
  }
  void leave() override {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - since_).count();
    (policy_call_ ? policy : task) += seconds;
  }
  double policy = 0, task = 0;

 private:
  bool policy_call_ = false;
  std::chrono::steady_clock::time_point since_;
};

// Closed-loop episodes of stack_block's grid on one thread: episodes/s, and the share
// of an episode spent in the policy, in the task (physics and control) and in the host.
void BM_EvaluationEpisodes(benchmark::State& state, const std::string& policy) {
  auto p = trained(policy, "state", nullptr);
  auto task = host::make_task(fixture().registry, "stack_block", {});
  const auto specs = host::evaluation_episodes(*task, {0});
  CallTimes times;
  double total = 0;
  std::int64_t episodes = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto outcome = host::run_policy_episode(*task, *p, specs[static_cast<std::size_t>(episodes) % specs.size()],
                                                  {}, &times);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(outcome.steps);
    ++episodes;
  }
  state.counters["episodes_per_s"] = static_cast<double>(episodes) / total;
  state.counters["policy_share"] = times.policy / total;
  state.counters["task_share"] = times.task / total;
  state.counters["host_share"] = 1.0 - (times.policy + times.task) / total;
}

BENCHMARK_CAPTURE(BM_EvaluationEpisodes, gam_state, "gam")->Iterations(24)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EvaluationEpisodes, regression_state, "regression")->Iterations(24)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_state, "gam", "state")->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb, "gam", "rgb")->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
// The image encoder of the rgb pilot's candidate default, then the levers on its cost:
// the wrist camera's second CNN, smaller frames, a narrower CNN, a second frame per
// camera, two threads.
const std::vector<std::string> kKeypointEncoder{"encoder.image_pooling=keypoints", "encoder.image_norm=group"};
std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm, "gam", "rgb", kImageSize, kKeypointEncoder)
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm_wrist, "gam", "rgb", kImageSize,
                  with(kKeypointEncoder, {"encoder.wrist_camera=true"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm_wrist_64px, "gam", "rgb", 64,
                  with(kKeypointEncoder, {"encoder.wrist_camera=true"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm_wrist_64px_16channels, "gam", "rgb", 64,
                  with(kKeypointEncoder, {"encoder.wrist_camera=true", "encoder.image_channels=16"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm_wrist_64px_16channels_2frames, "gam", "rgb", 64,
                  with(kKeypointEncoder,
                       {"encoder.wrist_camera=true", "encoder.image_channels=16", "encoder.frame_history=2"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm_wrist_64px_2threads, "gam", "rgb", 64,
                  with(kKeypointEncoder, {"encoder.wrist_camera=true", "train.threads=2"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_keypoints_groupnorm_wrist_64px_16channels_2threads, "gam", "rgb",
                  64, with(kKeypointEncoder, {"encoder.wrist_camera=true", "encoder.image_channels=16", "train.threads=2"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
// Beside the recipe above (64 px, 16 channels, wrist camera, one thread): the object
// probe's cost, and two levers on the trunk's: 16 keypoints per camera (fewer image
// tokens) and no second planner pass for scheduled sampling (the paper's teacher forcing).
const std::vector<std::string> kRgbRecipe =
    with(kKeypointEncoder, {"encoder.wrist_camera=true", "encoder.image_channels=16"});
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_recipe_object_probe, "gam", "rgb", 64,
                  with(kRgbRecipe, {"loss.object_probe=1"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_recipe_16keypoints, "gam", "rgb", 64,
                  with(kRgbRecipe, {"encoder.keypoints=16"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_recipe_teacher_forced, "gam", "rgb", 64,
                  with(kRgbRecipe, {"train.planned_code_rate=0"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
// 16 keypoints per camera on the two threads a cell may use: the bound on a cell's cost.
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_recipe_16keypoints_2threads, "gam", "rgb", 64,
                  with(kRgbRecipe, {"encoder.keypoints=16", "train.threads=2"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
// The object probe with 16 keypoints per camera, on the two threads a cell may use.
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, gam_rgb_recipe_object_probe_16keypoints_2threads, "gam", "rgb", 64,
                  with(kRgbRecipe, {"loss.object_probe=1", "encoder.keypoints=16", "train.threads=2"}))
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, regression_state, "regression", "state")->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainSamplesPerSecond, regression_rgb, "regression", "rgb")->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainRateByBatch, gam_state, "gam")
    ->ArgsProduct({{64, 128, 256, 512}, {1, 2}})->ArgNames({"batch", "threads"})
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainRateByBatch, regression_state, "regression")
    ->ArgsProduct({{64, 128, 256, 512}, {1, 2}})->ArgNames({"batch", "threads"})
    ->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ActLatency, gam_state, "gam", "state")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ActLatency, gam_rgb, "gam", "rgb")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ActLatency, regression_state, "regression", "state")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ActLatency, regression_rgb, "regression", "rgb")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
