// A tabletop task as a task file describes it: objects, layout, goal and expert. The
// reader (task_file.hpp) fills it and checks it; TabletopTask runs it on the WidowX.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gambench/types.hpp>

#include "sim/urdf_model.hpp"
#include "sim/world.hpp"

namespace gambench::tabletop {

using sim::Vec3d;
using sim::Vec4d;
using Box2d = Eigen::Vector4d;  // xmin ymin xmax ymax, metres in the robot base frame

struct ObjectDefinition {
  std::string name;
  sim::UrdfModel model;  // loaded from the asset (model.file), or built from the primitive
  sim::SurfaceMaterial material;
  bool movable = true;           // false: a fixture that never moves
  double rest_z = 0;             // height of the object's frame when it stands on the table
  double yaw_noise = 0;          // uniform noise added to its yaw at every reset (radians)
  std::optional<Vec3d> position; // x, y, yaw where neither the grid nor a random draw places it
  std::string location;          // file:line:column of its table, for messages
  // An articulated fixture (an asset with one prismatic or revolute joint): the joint
  // goals read, the link it moves (what is observed, and what on/in judge), where the
  // joint starts at reset.
  std::string joint, moving_link;
  double joint_start = 0;
  // A movable object that starts on a fixture's top (a bowl on a box), not on the table.
  std::string stands_on;
  bool articulated() const { return !joint.empty(); }
};

// Where random (demonstration) episodes put one object.
struct RandomPlacement {
  std::string object;
  Box2d region;
  std::vector<double> yaws;  // one is picked, plus uniform jitter; empty: the yaw stays 0
  double yaw_jitter = 0.3;
  std::string location;  // where the file set it (or the grid, for a default region)
};

struct Layout {
  std::vector<RandomPlacement> random;  // in object order
  double min_separation = 0.12;         // between any two randomly placed objects (xy, metres)
  double position_noise = 0.004;        // uniform noise on every object's x and y at reset
  std::vector<EpisodeSpec> grid;        // 24 evaluation configurations
  std::string grid_location;
};

enum class PredicateKind { on, in, at, joint_at_least, joint_at_most };

struct Predicate {
  PredicateKind kind = PredicateKind::on;
  std::string object;   // what must be on, in or at
  std::string support;  // on/in: the object it rests on or in
  std::string support_link;  // on/in with an articulated support: its moving link (a drawer)
  Box2d region{0, 0, 0, 0};  // at: where its centre must be (xy)
  double gap_limit = 0.02;   // on/in: its bottom at most this far above the support's top
  bool exclusive = false;    // on/in: touching nothing but the support and the robot
  std::string joint;         // joint_at_least/most: the fixture's joint
  double joint_value = 0;    // and its bound (m or rad)
  std::string text;          // as written: "on(spoon, towel)"
};

// An ordered sequence of stages, each a conjunction of predicates.
struct Goal {
  std::vector<std::vector<Predicate>> stages;
  // Fixtures that nothing but the table may touch (a post to go round): a touch at any
  // step fails the episode as "hit_obstacle".
  std::vector<std::string> avoid;
};

enum class PrimitiveKind { pick, place, push, pull };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::pick;
  std::string object;
  // pick: where and how the gripper holds it.
  double grasp_yaw_offset = 0;       // gripper yaw at the grasp relative to the object's
  double grasp_symmetry = 3.14159265358979323846;  // yaw turns after which the grasp is the same
  double grasp_height = 0;           // tool centre above the object frame
  double grasp_along = 0;            // grasp point along the object's x axis
  // place: onto or into a support, released this far above it.
  std::string support;
  bool into = false;
  double release_clearance = 0.012;
  Eigen::Vector2d place_offset{0, 0};  // from the support's centre, in its frame (two things in one basket)
  // push: to the centre of a region, the fingers closed at push_height above the table.
  Box2d region{0, 0, 0, 0};
  double push_height = 0.02;
  // pull: an articulated fixture's joint moved this far, holding `handle` (a link).
  std::string handle;
  double distance = 0;
  // place: if > 0, the carry goes through a via-point this far to the strategy's side of
  // the straight line, halfway (round an obstacle).
  double detour = 0;
};

struct Strategy {
  std::string name;
  int approach_side = 0;      // +1: via a point left of the straight approach, -1 right, 0 straight
  double lift_height = 0.08;  // carry height above grasp and place
  double grasp_turn = 0;      // every pick's grasp, point and yaw, turned this far about the object's z
  std::vector<std::size_t> order;  // the steps in this order (indices into the primitives); empty: as written
};

// How an episode's behaviour mode is read from what the arm did.
enum class ModeKind {
  none,
  side,   // which side of an obstacle the carried object passed
  grasp,  // the gripper's yaw relative to the object's at the grasp
  order,  // which object was grasped first
};

struct ModeDefinition {
  ModeKind kind = ModeKind::none;
  std::vector<std::string> names;  // one per mode: side {left, right}; grasp one per yaw; order the objects
  std::string obstacle, carried;   // side: passed round, and what passes it
  std::string object;              // grasp: what is grasped
  std::vector<double> yaws;        // grasp: each mode's gripper yaw relative to the object's
  double symmetry = 3.14159265358979323846;  // grasp: the turn after which a grasp is the same
  std::string container;           // order: where the objects go
  bool defined() const { return kind != ModeKind::none; }
};

struct ExpertDefinition {
  std::vector<Primitive> primitives;
  std::vector<Strategy> strategies;
  double approach_offset = 0.06;  // metres from the straight approach to the via-point
  double speed_min = 0.85, speed_max = 1.3;
  double warp = 0.6;  // amplitude of the monotone time warp
  // false: each episode's strategy is drawn at random from its seed; true: consecutive
  // seeds take the strategies in turn, so a set of demos holds each one equally.
  bool cycle_strategies = false;
};

struct TaskDefinition {
  std::filesystem::path file;
  std::string name, instruction, suite;
  int max_steps = 60;
  double control_hz = 5.0;
  std::vector<ObjectDefinition> objects;
  Layout layout;
  Goal goal;
  ExpertDefinition expert;
  ModeDefinition modes;

  const ObjectDefinition& object(const std::string& name) const;
  int object_index(const std::string& name) const;  // -1 if absent
};

// The link of `support` that holds what is put on it (a fixture's base) or in it (its
// moving link, the drawer); empty for a rigid object.
std::string support_link(const ObjectDefinition& support, bool into);

// An episode that places each object where `placed` says (x, y, yaw), else at its
// `position`: every object's "<name>_x", "<name>_y" and "<name>_yaw", in object order.
EpisodeSpec placement_episode(const TaskDefinition& task, std::uint32_t index, const std::map<std::string, Vec3d>& placed);

}  // namespace gambench::tabletop
