#include "evaluation/action_trace.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <gambench/atomic_write.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unistd.h>

#include "config/config_loader.hpp"
#include "evaluation/episode_journal.hpp"
#include "evaluation/episode_record.hpp"

namespace gambench::host {
namespace {

nlohmann::json pose_json(const Vec3& position, const Vec3& rotation) {
  return {{"position", position}, {"rotation", rotation}};
}

nlohmann::json action_json(const Action& action) {
  return {{"position", action.position}, {"rotation", action.rotation}, {"gripper", action.gripper}};
}

// What the task made of the observation: enough to follow an episode through its
// phases and stages (a tabletop task's `phase_reached` is among the diagnostics).
nlohmann::json state_json(const StepResult& state) {
  return {{"grasped", state.grasped},
          {"success", state.success},
          {"stages_completed", state.stages_completed},
          {"failure_reason", state.failure_reason},
          {"diagnostics", diagnostics_json(state.diagnostics)}};
}

}  // namespace

ActionTraceWriter::ActionTraceWriter(std::filesystem::path path, std::string option)
    : path_(std::move(path)), partial_(journal_path_for(path_)), option_(std::move(option)) {
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    throw ConfigErrors({ConfigDiagnostic{option_, "cannot write " + partial_.string() + ": " + std::strerror(errno)}});
  }
}

ActionTraceWriter::~ActionTraceWriter() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

[[noreturn]] void trace_write_failed(const std::string& option, const std::filesystem::path& partial, int error) {
  throw std::runtime_error(option + ": writing " + partial.string() + " failed: " + std::strerror(error) +
                           "; the steps traced before are kept in it");
}

}  // namespace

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
  if (step.state != nullptr) line["state"] = state_json(*step.state);
  if (demonstrated != nullptr) line["demonstrated"] = action_json(*demonstrated);
  const std::string text = line.dump() + '\n';
  if (const int error = write_fully(fd_, text.data(), text.size()); error != 0) trace_write_failed(option_, partial_, error);
}

void ActionTraceWriter::finish() {
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) trace_write_failed(option_, partial_, errno);
  rename_into_place(partial_, path_);
}

}  // namespace gambench::host
