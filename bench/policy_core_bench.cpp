// SAF and ALP on a batch of 256 chunks of 30x7, single-threaded. The "per_chunk"
// counter is seconds per chunk (shown in us by --benchmark_counters_tabular). And the
// executor's attention, forward and backward, for a batch of 64 and 256 samples x 4
// heads of 31 x 16: libtorch's bmm against small_batched_attention.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "policy_core/alp.hpp"
#include "policy_core/saf.hpp"
#include "policy_core/small_attention.hpp"

namespace {

using namespace gambench::policy_core;

constexpr int64_t kBatch = 256;
constexpr int64_t kSteps = 30;

torch::Tensor random_chunks(torch::ScalarType type) {
  torch::manual_seed(0);
  // Random walks: realistic step sizes, every chunk a different generic shape.
  auto steps = 0.01 * torch::randn({kBatch, kSteps, 7}, torch::TensorOptions().dtype(type));
  auto chunks = steps.cumsum(1);
  chunks.index_put_({torch::indexing::Ellipsis, 6}, chunks.index({torch::indexing::Ellipsis, 6}).sign());
  return chunks;
}

void set_per_chunk(benchmark::State& state) {
  state.counters["per_chunk"] =
      benchmark::Counter(static_cast<double>(kBatch), benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}

void BM_SafFrame(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto chunks = random_chunks(torch::kFloat64);
  for (auto _ : state) benchmark::DoNotOptimize(saf_frame(chunks).basis);
  set_per_chunk(state);
}
BENCHMARK(BM_SafFrame)->Unit(benchmark::kMicrosecond);

void BM_SafFull(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto chunks = random_chunks(torch::kFloat32);
  for (auto _ : state) benchmark::DoNotOptimize(saf(chunks).canonical);
  set_per_chunk(state);
}
BENCHMARK(BM_SafFull)->Unit(benchmark::kMicrosecond);

void BM_SafInverse(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto chunks = random_chunks(torch::kFloat32);
  const SafResult result = saf(chunks);
  for (auto _ : state) benchmark::DoNotOptimize(decanonicalize(result.canonical, result.frame));
  set_per_chunk(state);
}
BENCHMARK(BM_SafInverse)->Unit(benchmark::kMicrosecond);

void BM_AlpTarget(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto ground_truth = random_chunks(torch::kFloat32);
  const auto predicted = ground_truth * 0.8 + 0.001;
  for (auto _ : state) benchmark::DoNotOptimize(alp_target(ground_truth, predicted));
  set_per_chunk(state);
}
BENCHMARK(BM_AlpTarget)->Unit(benchmark::kMicrosecond);

void BM_AlpTargetWithBackward(benchmark::State& state) {
  torch::set_num_threads(1);
  const auto ground_truth = random_chunks(torch::kFloat32);
  for (auto _ : state) {
    auto predicted = (ground_truth * 0.8 + 0.001).requires_grad_(true);
    auto loss = (alp_target(ground_truth, predicted) - predicted).pow(2).mean() + velocity_loss(predicted, ground_truth);
    loss.backward();
    benchmark::DoNotOptimize(predicted.grad());
  }
  set_per_chunk(state);
}
BENCHMARK(BM_AlpTargetWithBackward)->Unit(benchmark::kMicrosecond);

}  // namespace

// Forward and backward of softmax(Q Kᵀ / 4) V over state.range(0) samples x 4 heads.
template <bool kSmall>
void BM_ExecutorAttention(benchmark::State& state) {
  torch::set_num_threads(1);
  torch::manual_seed(0);
  const int64_t matrices = 4 * state.range(0);
  const auto q = torch::randn({matrices, 31, 16}).requires_grad_(), k = torch::randn({matrices, 31, 16}).requires_grad_(),
             v = torch::randn({matrices, 31, 16}).requires_grad_();
  for (auto _ : state) {
    const auto out = kSmall ? small_batched_attention(q, k, v)
                            : torch::softmax(torch::bmm(q, k.transpose(1, 2)) * 0.25, 2).bmm(v);
    out.sum().backward();
  }
  state.counters["per_sample"] = benchmark::Counter(static_cast<double>(state.range(0)),
                                                    benchmark::Counter::kIsIterationInvariantRate |
                                                        benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(BM_ExecutorAttention, false)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond)->Name("BM_ExecutorAttention/bmm");
BENCHMARK_TEMPLATE(BM_ExecutorAttention, true)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond)->Name("BM_ExecutorAttention/small");

BENCHMARK_MAIN();
