// A Bullet world with articulated bodies (btMultiBody from URDF) and rigid objects.
// Rebuilt for every episode, so the same construction and actions give bit-identical
// states (no solver state carries over).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/urdf_model.hpp"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionObject;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btMultiBody;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointMotor;
class btMultiBodyLinkCollider;
class btRigidBody;

namespace gambench::sim {

struct WorldOptions {
  double physics_hz = 500.0;
  int solver_iterations = 60;
  double gravity = -9.81;
  double collision_margin = 0.001;  // metres; Bullet's 4 cm default swallows small objects
};

struct SurfaceMaterial {
  double friction = 0.8;
  double rolling_friction = 0.0;
  double spinning_friction = 0.0;
  double restitution = 0.0;
};

// A collider's identity, for contact reports ("touching table").
struct ColliderTag {
  std::string body;  // body name
  std::string link;  // URDF link whose shapes the collider carries (first of a merged group)
};

struct ContactPoint {
  std::string other_body, other_link;
  Vec3d position;      // on the queried collider's surface, world frame
  Vec3d normal;        // unit, pointing from the other collider into the queried one
  double distance = 0; // negative when penetrating
  double impulse = 0;  // normal impulse of the last step
};

class World;

// A URDF loaded as one btMultiBody. Links joined by fixed joints are merged into one
// Bullet link (their masses, inertias and shapes combined), as Bullet's own importer
// does, so massless tool frames cost nothing and cannot destabilise the solver.
class ArticulatedBody final {
 public:
  const std::string& name() const { return name_; }
  const UrdfModel& model() const { return model_; }
  btMultiBody* multibody() const { return multibody_; }

  // Movable joints in URDF order.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  double joint_position(const std::string& joint) const;
  double joint_velocity(const std::string& joint) const;
  // Teleports joints (zero velocity) and updates link poses; for resets and tests.
  void set_joint_positions(const std::map<std::string, double>& positions);

  // Position control through Bullet's joint motors (implicit, so stable at stiff gains):
  // kp and kd are the motor's position and velocity gains (0..1, per step), max_force
  // in N or N m. A joint with <mimic> follows its master's target automatically.
  void enable_position_control(const std::string& joint, double kp, double kd, double max_force);
  void set_position_target(const std::string& joint, double target);
  // Keeps follower = leader (both joint positions) with a gear constraint, so the two
  // fingers of a parallel gripper close together and centre what they hold.
  void couple_joints(const std::string& leader, const std::string& follower, double max_force);

  // World pose of a URDF link frame (merged links included).
  Transform link_pose(const std::string& link) const;
  // The collider that carries a link's shapes (nullptr for links without collision shapes).
  const btCollisionObject* collider(const std::string& link) const;
  void set_link_material(const std::string& link, const SurfaceMaterial& material);

 private:
  friend class World;
  struct Group {
    int bullet_link = -1;          // -1: the base
    Transform inertial;            // centre of mass frame in the head link's frame
    btMultiBodyLinkCollider* collider = nullptr;
  };
  struct LinkPlace {
    int group = 0;
    Transform offset;  // link frame in its group head's frame
  };
  int bullet_link_of_joint(const std::string& joint) const;

  std::string name_;
  UrdfModel model_;
  btMultiBody* multibody_ = nullptr;
  std::vector<Group> groups_;
  std::map<std::string, LinkPlace> places_;
  std::vector<std::string> joint_names_;
  std::map<std::string, int> joint_links_;  // joint -> bullet link index
  struct Motor {
    btMultiBodyJointMotor* motor = nullptr;
    double kp = 0;
  };
  std::map<std::string, Motor> motors_;
  World* world_ = nullptr;
};

// A single-link URDF as one btRigidBody (static when its mass is 0 or static is asked).
class RigidObject final {
 public:
  const std::string& name() const { return name_; }
  const UrdfModel& model() const { return model_; }
  Transform pose() const;  // the URDF link frame in the world
  void set_pose(const Transform& pose);
  Vec3d linear_velocity() const;
  double mass() const;
  void set_mass(double mass);  // keeps the URDF's inertia shape, scaled
  void set_material(const SurfaceMaterial& material);
  const btCollisionObject* collider() const;
  btRigidBody* body() const { return body_; }

 private:
  friend class World;
  std::string name_;
  UrdfModel model_;
  btRigidBody* body_ = nullptr;
  Transform inertial_;  // centre of mass frame in the link frame
};

class World final {
 public:
  explicit World(const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldOptions& options() const { return options_; }

  ArticulatedBody& add_articulated(const std::string& name, const UrdfModel& model, const Transform& base,
                                   bool fixed_base, const SurfaceMaterial& material = {});
  RigidObject& add_object(const std::string& name, const UrdfModel& model, const Transform& pose,
                          const SurfaceMaterial& material = {}, bool is_static = false);

  ArticulatedBody& articulated(const std::string& name);
  RigidObject& object(const std::string& name);
  const std::vector<std::unique_ptr<RigidObject>>& objects() const { return objects_; }
  const std::vector<std::unique_ptr<ArticulatedBody>>& articulated_bodies() const { return bodies_; }

  // One physics step of 1 / physics_hz.
  void step();
  std::int64_t steps() const { return steps_; }

  // Contacts of a collider with everything, or only with `other_body`, from the last step.
  std::vector<ContactPoint> contacts(const btCollisionObject* collider, const std::string& other_body = "") const;

 private:
  friend class ArticulatedBody;
  btCollisionShape* make_shape(const std::vector<std::pair<Transform, const Shape*>>& shapes);
  void register_collider(btCollisionObject* collider, const std::string& body, const std::string& link);

  WorldOptions options_;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<ColliderTag>> tags_;
  std::vector<std::unique_ptr<ArticulatedBody>> bodies_;
  std::vector<std::unique_ptr<RigidObject>> objects_;
  std::int64_t steps_ = 0;
};

}  // namespace gambench::sim
