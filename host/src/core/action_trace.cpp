#include "core/action_trace.hpp"

#include <gambench/atomic_write.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/config_loader.hpp"
#include "core/episode_journal.hpp"

namespace gambench::host {
namespace {

nlohmann::json pose_json(const Vec3& position, const Vec3& rotation) {
  return {{"position", position}, {"rotation", rotation}};
}

nlohmann::json action_json(const Action& action) {
  return {{"position", action.position}, {"rotation", action.rotation}, {"gripper", action.gripper}};
}

}  // namespace

ActionTraceWriter::ActionTraceWriter(std::filesystem::path path, std::string option)
    : path_(std::move(path)), partial_(journal_path_for(path_)), option_(std::move(option)) {
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  stream_.open(partial_);
  if (!stream_) throw ConfigErrors({ConfigDiagnostic{option_, "cannot write " + partial_.string()}});
}

void ActionTraceWriter::write(std::size_t episode, const EpisodeSpec& spec, const PolicyStep& step,
                              const Action* demonstrated) {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& object : step.observation->objects) {
    objects.push_back({{"name", object.name}, {"pose", pose_json(object.pose.position, object.pose.rotation)}});
  }
  const Proprio& proprio = step.observation->proprio;
  nlohmann::json line = {
      {"episode", episode},
      {"task", spec.task},
      {"grid_index", spec.index},
      {"seed", spec.seed},
      {"step", step.step},
      {"replan", step.replan},
      {"chunk_index", step.chunk_index},
      {"end_effector", pose_json(proprio.end_effector.position, proprio.end_effector.rotation)},
      {"gripper", proprio.gripper},
      {"objects", objects},
      {"action", action_json(*step.action)}};
  if (demonstrated != nullptr) line["demonstrated"] = action_json(*demonstrated);
  stream_ << line.dump() << '\n' << std::flush;
}

void ActionTraceWriter::finish() {
  stream_.close();
  if (!stream_) throw std::runtime_error(option_ + ": writing " + partial_.string() + " failed");
  rename_into_place(partial_, path_);
}

}  // namespace gambench::host
