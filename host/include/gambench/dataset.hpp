// Demonstrations as they reach a policy's train().
#pragma once

#include <string>
#include <vector>

#include "gambench/types.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

enum class ActionConvention : std::uint32_t {
  absolute = 0,  // absolute end-effector targets (ours)
  delta = 1,     // per-step end-effector deltas (LIBERO, robomimic)
};

struct Demo {
  std::string task;
  std::string instruction;
  EpisodeSpec spec;
  std::string strategy;     // which of the expert's strategies produced it
  double speed_scale = 1.0; // the expert's global speed factor
  double control_hz = 5.0;
  // Kept out of training: policies report their open-loop error on it. Demo files mark
  // these demos as robomimic does, in the mask/valid list.
  bool held_out = false;
  ActionConvention convention = ActionConvention::absolute;
  std::vector<Observation> observations;  // observations[i] precedes actions[i]
  std::vector<Action> actions;
};

struct Dataset {
  std::string key;  // content hash of the files it was read from
  std::vector<Demo> demos;
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
