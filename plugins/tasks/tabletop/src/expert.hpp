// The scripted demonstrator of a task file: its primitives (pick, place, push, pull) become
// keyframes planned from the first observation, played back along a random speed scale
// and a smooth monotone time warp, so the path is the same at any timing. One strategy
// per episode (via-point side, carry height, grasp turn, step order) applies to every
// primitive; or, to show what averaging does, the mean of every strategy's path.
#pragma once

#include <gambench/task.hpp>
#include <vector>

#include "tabletop/tabletop_task.hpp"

namespace gambench::tabletop {

class TabletopExpert final : public Expert {
 public:
  explicit TabletopExpert(TabletopTask& task) : task_(task) {}

  void reset(const EpisodeSpec& episode, std::uint64_t seed) override;
  Action act(const Observation& observation) override;
  std::string strategy() const override {
    return task_.expert_kind() == "mean_of_strategies" ? "mean_of_strategies" : strategy_.name;
  }
  double speed_scale() const override { return speed_; }
  bool finished() const override { return finished_; }

  struct Keyframe {
    Vec3d position;
    double yaw;
    double gripper;
    double duration;  // seconds at speed 1 to reach this keyframe from the previous one
  };

 private:
  void build_plan(const Observation& observation);
  Action sample(double t) const;

  TabletopTask& task_;
  Strategy strategy_;
  double speed_ = 1, warp_ = 0, total_ = 1;
  int step_ = 0;
  bool finished_ = false;
  std::vector<Keyframe> plan_;
};

}  // namespace gambench::tabletop
