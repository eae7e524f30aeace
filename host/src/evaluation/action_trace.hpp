// Every executed action of an evaluation as JSON lines (`gambench eval --trace`):
// streamed to FILE.partial, one flushed line per action, and renamed to FILE when the
// evaluation ends, so a killed run leaves no truncated FILE and a crashing policy does
// not take the steps before it along.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include <gambench/types.hpp>

#include "evaluation/rollout.hpp"

namespace gambench::host {

class ActionTraceWriter final {
 public:
  // Creates FILE's folder and opens FILE.partial; a ConfigErrors naming `option` (the
  // command-line option that asked for the trace) if it cannot be written.
  ActionTraceWriter(std::filesystem::path path, std::string option);

  // One line: the episode, the step's observation (end effector, gripper, objects), the
  // task's evaluation of it (`state`, from the second step of an episode on) and the
  // action; `demonstrated`, in open loop, the demo's action at this step.
  void write(std::size_t episode, const EpisodeSpec& spec, const PolicyStep& step,
             const Action* demonstrated = nullptr);

  // Closes FILE.partial and renames it to FILE.
  void finish();

  ~ActionTraceWriter();
  ActionTraceWriter(const ActionTraceWriter&) = delete;
  ActionTraceWriter& operator=(const ActionTraceWriter&) = delete;

 private:
  std::filesystem::path path_, partial_;
  std::string option_;
  int fd_ = -1;
};

}  // namespace gambench::host
