// gambench render: watch an episode. To a .png: the scene after reset; to a .mp4: every
// control step as PNG frames in <out>_frames/ and, where ffmpeg is installed, a video.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>

#include "cli/command.hpp"
#include "config/config_loader.hpp"
#include "evaluation/evaluation.hpp"
#include "evaluation/rollout.hpp"
#include "files/png_file.hpp"

namespace gambench::cli {
namespace {

struct RenderOptions {
  std::string task;
  int episode = 0;
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> expert_seed;
  std::string shift = "none";
  std::filesystem::path out;
  int width = 640, height = 480;
  std::vector<std::string> overrides;
};

// Renders after every step of the expert's episode (the task does the stepping).
class FrameRecorder final {
 public:
  FrameRecorder(Task& task, std::filesystem::path dir, int width, int height)
      : task_(task), dir_(std::move(dir)), width_(width), height_(height) {}
  void capture() {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.png", frames_++);
    host::write_png(dir_ / name, task_.render(width_, height_));
  }
  int frames() const { return frames_; }

 private:
  Task& task_;
  std::filesystem::path dir_;
  int width_, height_;
  int frames_ = 0;
};

int render(const GlobalOptions& options, const RenderOptions& render) {
  const host::PluginRegistry registry = load_plugins(options);
  auto task = host::make_task(registry, render.task, render.overrides);
  const auto grid = task->episodes();
  if (render.episode < 0 || render.episode >= static_cast<int>(grid.size())) {
    throw std::invalid_argument("--episode " + std::to_string(render.episode) + " is outside task '" + render.task +
                                "''s grid of " + std::to_string(grid.size()) + " episodes");
  }
  EpisodeSpec spec = grid[static_cast<std::size_t>(render.episode)];
  spec.seed = render.seed;
  try {
    spec.shift = host::parse_shift(render.shift);
  } catch (const std::invalid_argument& e) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"--shift", e.what()}});
  }
  if (render.out.extension() == ".png") {
    task->reset(spec);
    host::write_png(render.out, task->render(render.width, render.height));
    std::cout << "wrote " << render.out.string() << "\n";
    return kExitOk;
  }
  if (render.out.extension() != ".mp4") throw std::invalid_argument("--out must end in .png or .mp4");
  const std::filesystem::path frames_dir = render.out.parent_path() / (render.out.stem().string() + "_frames");
  std::filesystem::create_directories(frames_dir);
  FrameRecorder recorder(*task, frames_dir, render.width, render.height);
  Observation observation = task->reset(spec);
  recorder.capture();
  auto expert = task->expert();
  expert->reset(spec, render.expert_seed.value_or(render.seed));
  StepResult step;
  while (!step.done) {
    step = task->step(expert->act(observation));
    observation = step.observation;
    recorder.capture();
  }
  std::cout << "expert (" << expert->strategy() << ", speed " << expert->speed_scale() << "): "
            << (step.success ? "success" : "failure: " + step.failure_reason) << "\n"
            << "wrote " << recorder.frames() << " frames to " << frames_dir.string() << "\n";
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
    std::cout << "ffmpeg not installed: no video (apt-get install ffmpeg)\n";
    return kExitOk;
  }
  const std::string command = "ffmpeg -y -loglevel error -framerate " + std::to_string(task->info().control_hz) +
                              " -i '" + (frames_dir / "frame_%04d.png").string() +
                              "' -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" + render.out.string() + "'";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("ffmpeg failed: " + command);
  std::cout << "wrote " << render.out.string() << "\n";
  return kExitOk;
}

}  // namespace

void add_render_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("render", "render a grid episode of a task (expert) to PNG frames and MP4");
  auto render_options = std::make_shared<RenderOptions>();
  command->add_option("--task", render_options->task, "task plugin name")->required();
  command->add_option("--episode", render_options->episode, "index in the task's evaluation grid");
  command->add_option("--seed", render_options->seed, "noise seed of the episode (and of the expert by default)");
  command->add_option("--expert-seed", render_options->expert_seed,
                      "seed of the expert's strategy and speed (as printed by 'gambench expert')");
  command->add_option("--out", render_options->out, "output .png (first frame) or .mp4 (whole episode)")->required();
  command->add_option("--width", render_options->width, "frame width")->check(CLI::Range(16, 4096));
  command->add_option("--height", render_options->height, "frame height")->check(CLI::Range(16, 4096));
  command->add_option("--shift", render_options->shift,
                      "evaluation shift kind[:magnitude]: none, visual, camera or dynamics (magnitude 0..1, default 1)");
  command->add_option("--set", render_options->overrides, "task config override key=value (repeatable)");
  command->callback([&options, &run, render_options] {
    run = [&options, render_options] { return render(options, *render_options); };
  });
}

}  // namespace gambench::cli
