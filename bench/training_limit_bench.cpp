// How close training comes to this machine's limit, in one run: the single-precision
// matrix-multiply rate (one thread) at the shapes a default `gam` step multiplies and
// at a large square, then a training step of `gam` and `regression` (state, batch 64,
// one thread) with its samples/s, the FLOPs libtorch's profiler counts in a step, and
// the achieved rate as a fraction of the square multiply's. For `gam` it also prints where a step's
// time goes, from the stage times the policy reports (seconds_<stage>).
// Run: bench_training_limit --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <chrono>
#include <iostream>
#include <map>

#include "../tests/support/silent_progress.hpp"
#include "config/config_loader.hpp"
#include "evaluation/rollout.hpp"

namespace {

using namespace gambench;

constexpr std::int64_t kTrainSteps = 40;
constexpr std::int64_t kBatch = 64;

// GFLOP/s of (m x k) @ (k x n) on one thread.
double sgemm_rate(std::int64_t m, std::int64_t k, std::int64_t n, double seconds_to_spend = 0.3) {
  torch::set_num_threads(1);
  const auto a = torch::randn({m, k}), b = torch::randn({k, n});
  auto c = torch::mm(a, b);
  std::int64_t repeats = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < seconds_to_spend) {
    c = torch::mm(a, b);
    ++repeats;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  benchmark::DoNotOptimize(c.data_ptr());
  return 2.0 * static_cast<double>(m * k * n * repeats) / elapsed / 1e9;
}

// The products of a default gam step (width 64, 31 waypoint rows of 64 samples in the
// executor, K = 1024 code logits), and a large square one.
void BM_Sgemm(benchmark::State& state) {
  const auto m = state.range(0), k = state.range(1), n = state.range(2);
  double rate = 0;
  for (auto _ : state) rate = sgemm_rate(m, k, n);
  state.counters["gflop_per_s"] = rate;
}
BENCHMARK(BM_Sgemm)
    ->ArgNames({"m", "k", "n"})
    ->Args({1984, 64, 192})   // executor attention in-projection
    ->Args({1984, 64, 128})   // executor MLP up
    ->Args({1984, 128, 64})   // executor MLP down
    ->Args({1984, 64, 64})    // executor attention out-projection
    ->Args({64, 64, 1024})    // planner code head
    ->Args({1024, 1024, 1024})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

struct Fixture {
  host::PluginRegistry registry;
  Dataset data;
  Fixture() {
    registry.scan({GAMBENCH_BUILD_PLUGIN_DIR});
    auto task = host::make_task(registry, "stack_block", {});
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      Demo demo;
      host::run_expert_episode(*task, task->random_episode(seed), seed, &demo);
      data.demos.push_back(demo);
    }
  }
};


double metric(const TrainSummary& summary, const std::string& name) {
  for (const auto& m : summary.metrics) {
    if (m.name == name) return m.value;
  }
  return 0;
}

// FLOPs of every op libtorch's profiler knows a formula for (mm, addmm, bmm, conv,
// mul, add), over all threads.
double counted_flops(const torch::autograd::profiler::thread_event_lists& events) {
  double flops = 0;
  for (const auto& thread : events) {
    for (const auto& event : thread) flops += static_cast<double>(const_cast<torch::autograd::profiler::LegacyEvent&>(event).flops());
  }
  return flops;
}

Config training_config(const host::PluginRecord& record, const std::string& policy, std::int64_t steps) {
  std::vector<std::string> overrides{"observation=state", "train.steps=" + std::to_string(steps),
                                     "train.batch_size=" + std::to_string(kBatch), "train.threads=1"};
  if (record.schema.find("tokenizer.steps") != nullptr) overrides.push_back("tokenizer.steps=5");
  return host::build_config(record.schema, {}, overrides, "bench", policy);
}

// FLOPs libtorch's profiler counts in one train() call of `steps` steps.
double training_flops(Fixture& fixture, const std::string& policy, std::int64_t steps) {
  using namespace torch::autograd::profiler;
  const Config config = training_config(*fixture.registry.find(PluginKind::policy, policy), policy, steps);
  auto trained = std::move(fixture.registry.create_policy(policy)).value();
  test::SilentProgress progress;
  enableProfilerLegacy(ProfilerConfig(ProfilerState::CPU, /*report_input_shapes=*/true, false, false,
                                      /*with_flops=*/true));
  trained->train(fixture.data, config, progress);
  return counted_flops(disableProfilerLegacy());
}

void BM_TrainingStep(benchmark::State& state, const std::string& policy) {
  static Fixture fixture;
  const Config config = training_config(*fixture.registry.find(PluginKind::policy, policy), policy, kTrainSteps);
  const double square = sgemm_rate(1024, 1024, 1024);
  // The profiler slows every op several times over: FLOPs come from profiled runs,
  // times from a run without it. Two step counts cancel what train() does besides steps.
  const double flops_per_step =
      (training_flops(fixture, policy, kTrainSteps) - training_flops(fixture, policy, kTrainSteps / 2)) /
      static_cast<double>(kTrainSteps - kTrainSteps / 2);
  for (auto _ : state) {
    auto trained = std::move(fixture.registry.create_policy(policy)).value();
    test::SilentProgress progress;
    const TrainSummary summary = trained->train(fixture.data, config, progress);
    const double stage_two = metric(summary, "train_seconds");
    state.SetIterationTime(stage_two);
    const double achieved = flops_per_step * static_cast<double>(kTrainSteps) / stage_two / 1e9;
    state.counters["samples_per_s"] = static_cast<double>(kTrainSteps * kBatch) / stage_two;
    state.counters["gflop_per_step"] = flops_per_step / 1e9;
    state.counters["achieved_gflop_per_s"] = achieved;
    state.counters["fraction_of_square_sgemm"] = achieved / square;
    double staged = 0;
    for (const auto& m : summary.metrics) {
      if (m.name.rfind("seconds_", 0) == 0 && m.name != "seconds_tokenizer") staged += m.value;
    }
    for (const auto& m : summary.metrics) {
      if (m.name.rfind("seconds_", 0) == 0 && m.name != "seconds_tokenizer" && staged > 0) {
        state.counters["share_" + m.name.substr(8)] = m.value / staged;
      }
    }
  }
  state.counters["square_sgemm_gflop_per_s"] = square;
}
BENCHMARK_CAPTURE(BM_TrainingStep, gam, "gam")->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainingStep, regression, "regression")->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
