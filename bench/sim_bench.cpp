// The simulation's costs in one run: a raw Bullet step of the arm scene, a controlled
// control period (IK + 100 physics steps at 500 Hz / 5 Hz), and frames at 96x96 and
// 640x480. Read the ratio controlled/raw from the same run, not against other machines.
#include <benchmark/benchmark.h>
#include <chrono>

#include "arm_scene.hpp"
#include "sim/renderer.hpp"

namespace {

using namespace gambench::sim;

void BM_RawPhysicsStep(benchmark::State& state) {
  test::ArmScene scene(true);
  for (auto _ : state) scene.world->step();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RawPhysicsStep);

void BM_ControlPeriod(benchmark::State& state) {
  test::ArmScene scene(true);
  const Mat3d down = test::ArmScene::top_down(0.0);
  int i = 0;
  for (auto _ : state) {
    // Alternate between two targets so IK always has work to do.
    const Vec3d target = (i++ % 2) ? Vec3d(0.3, 0.05, 0.1) : Vec3d(0.25, -0.05, 0.15);
    benchmark::DoNotOptimize(scene.controller->apply(target, rotation_vector(down), 1.0, 100));
  }
  // Physics steps per second, comparable with BM_RawPhysicsStep's items_per_second.
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_ControlPeriod)->Unit(benchmark::kMillisecond);

// Both in one loop, so the ratio compares like with like on this machine right now.
void BM_ControlledOverRawRatio(benchmark::State& state) {
  test::ArmScene controlled(true), raw(true);
  const Mat3d down = test::ArmScene::top_down(0.0);
  double control_seconds = 0, raw_seconds = 0;
  int i = 0;
  for (auto _ : state) {
    const Vec3d target = (i++ % 2) ? Vec3d(0.3, 0.05, 0.1) : Vec3d(0.25, -0.05, 0.15);
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(controlled.controller->apply(target, rotation_vector(down), 1.0, 100));
    const auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < 100; ++k) raw.world->step();
    const auto t2 = std::chrono::steady_clock::now();
    control_seconds += std::chrono::duration<double>(t1 - t0).count();
    raw_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["controlled_over_raw"] = control_seconds / raw_seconds;
}
BENCHMARK(BM_ControlledOverRawRatio)->Unit(benchmark::kMillisecond);

void BM_RenderFrame(benchmark::State& state) {
  std::string error;
  auto renderer = Renderer::create(error);
  if (!renderer) {
    state.SkipWithError(error.c_str());
    return;
  }
  test::ArmScene scene(true);
  Camera camera;
  camera.pose = Camera::look_at(Vec3d(0.95, -0.65, 0.6), Vec3d(0.15, 0.0, 0.12));
  camera = camera.resized(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(renderer->render(draw_items(*scene.world), camera, Lighting{}));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderFrame)->Args({96, 96})->Args({640, 480})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
