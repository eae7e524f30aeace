#include "evaluation/demo_collection.hpp"

#include <stdexcept>

#include "evaluation/rollout.hpp"
#include "files/run_metadata.hpp"

namespace gambench::host {
namespace {

// A state-only task has no image_size key; asking it for frames is still an error.
std::vector<std::string> task_overrides(const PluginRegistry& plugins, const DemoCollectionRequest& request) {
  std::vector<std::string> overrides = request.overrides;
  const PluginRecord* record = plugins.find(PluginKind::task, request.task);
  if (request.image_size > 0 || (record != nullptr && record->schema.find("image_size") != nullptr)) {
    overrides.push_back("image_size=" + std::to_string(request.image_size));
  }
  return overrides;
}

DemoFileInfo file_info_for(const TaskInfo& info, const DemoCollectionRequest& request, int attempts, int discarded) {
  DemoFileInfo file_info;
  file_info.task = info.name;
  file_info.instruction = info.instruction;
  file_info.env_args = {{"control_hz", info.control_hz}, {"physics_hz", info.physics_hz},
                        {"max_steps", info.max_steps},   {"image_size", request.image_size}};
  file_info.metadata = {{"git_commit", git_commit()},
                        {"build_fingerprint", PluginRegistry::host_fingerprint()},
                        {"seed", request.seed},
                        {"held_out", request.held_out},
                        {"attempts", attempts},
                        {"discarded", discarded}};
  return file_info;
}

}  // namespace

std::size_t DemoCollection::steps() const {
  std::size_t total = 0;
  for (const auto& demo : dataset.demos) total += demo.actions.size();
  return total;
}

DemoCollection collect_demonstrations(const PluginRegistry& plugins, const DemoCollectionRequest& request,
                                      ProgressLine& progress) {
  auto task = make_task(plugins, request.task, task_overrides(plugins, request));
  DemoCollection collection;
  // The held-out demos come after the training ones, from the same seed sequence, so the
  // first `episodes` demos are the same whether or not any are held out.
  const int wanted = request.episodes + request.held_out;
  auto& demos = collection.dataset.demos;
  while (static_cast<int>(demos.size()) < wanted && collection.attempts < 3 * wanted) {
    const std::uint64_t seed = request.seed + static_cast<std::uint64_t>(collection.attempts++);
    Demo demo;
    const auto outcome = run_expert_episode(*task, task->random_episode(seed), seed, &demo);
    if (!outcome.error.empty()) throw std::runtime_error("task '" + request.task + "': " + outcome.error);
    if (outcome.success) {
      demo.held_out = static_cast<int>(demos.size()) >= request.episodes;
      demos.push_back(std::move(demo));
    } else {
      ++collection.discarded;
    }
    progress.update("collect " + request.task, demos.size(), static_cast<std::size_t>(wanted), "demos",
                    std::to_string(collection.discarded) + " discarded");
  }
  progress.finish();
  if (static_cast<int>(demos.size()) < wanted) {
    throw std::runtime_error("task '" + request.task + "': only " + std::to_string(demos.size()) + " of " +
                             std::to_string(wanted) + " demonstrations succeeded in " +
                             std::to_string(collection.attempts) + " attempts; nothing written");
  }
  collection.file_info = file_info_for(task->info(), request, collection.attempts, collection.discarded);
  return collection;
}

}  // namespace gambench::host
