#include "sim/world.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <algorithm>
#include <stdexcept>

#include "bullet_convert.hpp"

namespace gambench::sim {
namespace {

// Combined mass properties of several links, in the group head's frame.
struct MassProperties {
  double mass = 0;
  Transform inertial = Transform::Identity();  // centre of mass, principal axes
  Vec3d diagonal = Vec3d::Zero();
};

MassProperties combine(const std::vector<std::pair<Transform, const Inertial*>>& parts) {
  MassProperties out;
  Vec3d centre = Vec3d::Zero();
  for (const auto& [offset, inertial] : parts) {
    out.mass += inertial->mass;
    centre += inertial->mass * (offset * inertial->origin).translation();
  }
  if (out.mass <= 0) return out;
  centre /= out.mass;
  Mat3d tensor = Mat3d::Zero();
  for (const auto& [offset, inertial] : parts) {
    const Transform frame = offset * inertial->origin;
    const Mat3d r = frame.linear();
    const Vec3d d = frame.translation() - centre;
    tensor += r * inertial->diagonal.asDiagonal() * r.transpose();
    tensor += inertial->mass * (d.squaredNorm() * Mat3d::Identity() - d * d.transpose());  // parallel axes
  }
  Eigen::SelfAdjointEigenSolver<Mat3d> solver(tensor);
  Mat3d axes = solver.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1;
  out.inertial = make_transform(centre, axes);
  // A point mass has no rotational inertia; Bullet needs some, so give it a tiny sphere's.
  out.diagonal = solver.eigenvalues().cwiseMax(1e-7 * out.mass);
  return out;
}

void apply_material(btCollisionObject* object, const SurfaceMaterial& material) {
  object->setFriction(btScalar(material.friction));
  object->setRollingFriction(btScalar(material.rolling_friction));
  object->setSpinningFriction(btScalar(material.spinning_friction));
  object->setRestitution(btScalar(material.restitution));
}

}  // namespace

// ---- World -----------------------------------------------------------------------

World::World(const WorldOptions& options)
    : options_(options),
      configuration_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(configuration_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btMultiBodyConstraintSolver>()),
      world_(std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                        configuration_.get())) {
  if (!(options.physics_hz > 0)) throw std::invalid_argument("World: physics_hz must be positive");
  world_->setGravity(btVector3(0, 0, btScalar(options.gravity)));
  world_->getSolverInfo().m_numIterations = options.solver_iterations;
}

World::~World() {
  // Constraints first, then bodies and colliders, then the shapes they reference.
  for (int i = world_->getNumMultiBodyConstraints() - 1; i >= 0; --i) {
    auto* constraint = world_->getMultiBodyConstraint(i);
    world_->removeMultiBodyConstraint(constraint);
    delete constraint;
  }
  for (int i = world_->getNumCollisionObjects() - 1; i >= 0; --i) {
    btCollisionObject* object = world_->getCollisionObjectArray()[i];
    if (auto* body = btRigidBody::upcast(object)) {
      world_->removeRigidBody(body);
    } else {
      world_->removeCollisionObject(object);
    }
    delete object;
  }
  for (auto& body : bodies_) {
    world_->removeMultiBody(body->multibody_);
    delete body->multibody_;
  }
}

void World::register_collider(btCollisionObject* collider, const std::string& body, const std::string& link) {
  tags_.push_back(std::make_unique<ColliderTag>(ColliderTag{body, link}));
  collider->setUserPointer(tags_.back().get());
}

btCollisionShape* World::make_shape(const std::vector<std::pair<Transform, const Shape*>>& shapes) {
  auto compound = std::make_unique<btCompoundShape>();
  const btScalar margin = btScalar(options_.collision_margin);
  for (const auto& [frame, shape] : shapes) {
    const Geometry& g = shape->geometry;
    std::unique_ptr<btCollisionShape> child;
    switch (g.type) {
      case GeometryType::box:
        child = std::make_unique<btBoxShape>(to_bt(Vec3d(0.5 * g.size)));
        break;
      case GeometryType::cylinder:  // URDF cylinders run along z
        child = std::make_unique<btCylinderShapeZ>(btVector3(btScalar(g.size.x()), btScalar(g.size.y()),
                                                             btScalar(0.5 * g.size.z())));
        break;
      case GeometryType::sphere:
        child = std::make_unique<btSphereShape>(btScalar(g.size.x()));
        break;
      case GeometryType::mesh: {
        // Moving and static meshes alike become convex hulls: robust and cheap; a
        // concave static prop should be split into several collision elements.
        auto hull = std::make_unique<btConvexHullShape>();
        for (const auto& v : g.mesh->vertices) hull->addPoint(to_bt(v), false);
        hull->optimizeConvexHull();
        // The cached bounds include the margin: set ours (not Bullet's 4 cm default) first.
        hull->setMargin(margin);
        hull->recalcLocalAabb();
        child = std::move(hull);
        break;
      }
    }
    child->setMargin(margin);
    compound->addChildShape(to_bt(frame), child.get());
    shapes_.push_back(std::move(child));
  }
  compound->setMargin(margin);
  shapes_.push_back(std::move(compound));
  return shapes_.back().get();
}

ArticulatedBody& World::add_articulated(const std::string& name, const UrdfModel& model, const Transform& base,
                                        bool fixed_base, const SurfaceMaterial& material) {
  auto body = std::make_unique<ArticulatedBody>();
  body->name_ = name;
  body->model_ = model;
  body->world_ = this;

  // Group links: a fixed joint joins its child to the parent's group.
  std::vector<std::vector<std::string>> members;
  body->places_[model.links[0].name] = {0, Transform::Identity()};
  members.push_back({model.links[0].name});
  std::vector<const Joint*> group_joint{nullptr};
  for (const Joint& joint : model.joints) {
    const auto& parent_place = body->places_.at(joint.parent);
    if (joint.type == JointType::fixed) {
      body->places_[joint.child] = {parent_place.group, parent_place.offset * joint.origin};
      members[static_cast<std::size_t>(parent_place.group)].push_back(joint.child);
    } else {
      body->places_[joint.child] = {static_cast<int>(members.size()), Transform::Identity()};
      members.push_back({joint.child});
      group_joint.push_back(&joint);
      body->joint_names_.push_back(joint.name);
    }
  }

  std::vector<MassProperties> mass(members.size());
  for (std::size_t g = 0; g < members.size(); ++g) {
    std::vector<std::pair<Transform, const Inertial*>> parts;
    for (const auto& link : members[g]) parts.emplace_back(body->places_.at(link).offset, &model.link(link).inertial);
    mass[g] = combine(parts);
    if (g > 0 && mass[g].mass <= 0) {
      throw UrdfError(model.file.string() + ": link '" + members[g][0] + "' moves but has no mass");
    }
  }
  if (!fixed_base && mass[0].mass <= 0) {
    throw UrdfError(model.file.string() + ": a free base needs mass on link '" + members[0][0] + "'");
  }

  const int num_links = static_cast<int>(members.size()) - 1;
  auto* mb = new btMultiBody(num_links, btScalar(mass[0].mass), to_bt(mass[0].diagonal), fixed_base, false);
  body->multibody_ = mb;
  mb->setBaseWorldTransform(to_bt(base * mass[0].inertial));
  mb->setHasSelfCollision(false);
  mb->setLinearDamping(0);
  mb->setAngularDamping(0);

  body->groups_.resize(members.size());
  body->groups_[0] = {-1, mass[0].inertial, nullptr};
  for (int g = 1; g <= num_links; ++g) {
    const Joint& joint = *group_joint[static_cast<std::size_t>(g)];
    const auto& parent_place = body->places_.at(joint.parent);
    const Transform parent_to_joint = parent_place.offset * joint.origin;
    const Transform offset_in_a = mass[static_cast<std::size_t>(parent_place.group)].inertial.inverse() * parent_to_joint;
    const Transform offset_in_b = mass[static_cast<std::size_t>(g)].inertial.inverse();
    const Mat3d rot_parent_to_this = offset_in_b.linear() * offset_in_a.linear().transpose();
    const Vec3d axis = offset_in_b.linear() * joint.axis;
    const int parent_link = body->groups_[static_cast<std::size_t>(parent_place.group)].bullet_link;
    const btVector3 inertia = to_bt(mass[static_cast<std::size_t>(g)].diagonal);
    const btScalar link_mass = btScalar(mass[static_cast<std::size_t>(g)].mass);
    if (joint.type == JointType::prismatic) {
      mb->setupPrismatic(g - 1, link_mass, inertia, parent_link, to_bt(rot_parent_to_this), to_bt(axis),
                         to_bt(Vec3d(offset_in_a.translation())), to_bt(Vec3d(-offset_in_b.translation())), true);
    } else {
      mb->setupRevolute(g - 1, link_mass, inertia, parent_link, to_bt(rot_parent_to_this), to_bt(axis),
                        to_bt(Vec3d(offset_in_a.translation())), to_bt(Vec3d(-offset_in_b.translation())), true);
    }
    body->groups_[static_cast<std::size_t>(g)] = {g - 1, mass[static_cast<std::size_t>(g)].inertial, nullptr};
    body->joint_links_[joint.name] = g - 1;
  }
  mb->finalizeMultiDof();
  world_->addMultiBody(mb);

  for (std::size_t g = 0; g < members.size(); ++g) {
    std::vector<std::pair<Transform, const Shape*>> shapes;
    for (const auto& link : members[g]) {
      for (const auto& shape : model.link(link).collisions) {
        shapes.emplace_back(body->groups_[g].inertial.inverse() * body->places_.at(link).offset * shape.origin, &shape);
      }
    }
    // Every link gets a collider, an empty compound if it has no shapes: Bullet files
    // a link's motor and limit constraints under its collider's simulation island, so
    // constraints on a link without one are never solved.
    const int bullet_link = body->groups_[g].bullet_link;
    auto* collider = new btMultiBodyLinkCollider(mb, bullet_link);
    collider->setCollisionShape(make_shape(shapes));
    apply_material(collider, material);
    register_collider(collider, name, members[g][0]);
    const bool is_static = bullet_link < 0 && fixed_base;
    world_->addCollisionObject(collider,
                               is_static ? int(btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::DefaultFilter),
                               is_static ? int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter)
                                         : int(btBroadphaseProxy::AllFilter));
    if (bullet_link < 0) {
      mb->setBaseCollider(collider);
    } else {
      mb->getLink(bullet_link).m_collider = collider;
    }
    body->groups_[g].collider = shapes.empty() ? nullptr : collider;
  }

  for (std::size_t g = 1; g < members.size(); ++g) {
    const Joint& joint = *group_joint[g];
    if (joint.type == JointType::revolute || joint.type == JointType::prismatic) {
      auto* limit = new btMultiBodyJointLimitConstraint(mb, static_cast<int>(g) - 1, btScalar(joint.lower),
                                                        btScalar(joint.upper));
      world_->addMultiBodyConstraint(limit);
    }
    // Coulomb friction of the joint: a motor that drives its velocity to zero with at
    // most the friction force, so a drawer stays where it is left.
    if (joint.friction > 0) {
      auto* friction = new btMultiBodyJointMotor(mb, static_cast<int>(g) - 1, 0,
                                                 btScalar(joint.friction / options_.physics_hz));
      world_->addMultiBodyConstraint(friction);
    }
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb->forwardKinematics(scratch_q, scratch_m);
  mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);

  bodies_.push_back(std::move(body));
  return *bodies_.back();
}

RigidObject& World::add_object(const std::string& name, const UrdfModel& model, const Transform& pose,
                               const SurfaceMaterial& material, bool is_static) {
  if (model.links.size() != 1) {
    throw UrdfError(model.file.string() + ": object '" + name + "' must have exactly one link, has " +
                    std::to_string(model.links.size()));
  }
  const Link& link = model.links[0];
  if (link.collisions.empty()) throw UrdfError(model.file.string() + ": link '" + link.name + "' has no <collision>");
  auto object = std::make_unique<RigidObject>();
  object->name_ = name;
  object->model_ = model;
  object->inertial_ = link.inertial.origin;
  std::vector<std::pair<Transform, const Shape*>> shapes;
  for (const auto& shape : link.collisions) shapes.emplace_back(object->inertial_.inverse() * shape.origin, &shape);
  btCollisionShape* shape = make_shape(shapes);
  const double mass = is_static ? 0.0 : link.inertial.mass;
  if (!is_static && mass <= 0) throw UrdfError(model.file.string() + ": object '" + name + "' has no mass");
  btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), nullptr, shape,
                                                is_static ? btVector3(0, 0, 0) : to_bt(link.inertial.diagonal));
  info.m_startWorldTransform = to_bt(pose * object->inertial_);
  auto* body = new btRigidBody(info);
  body->setActivationState(DISABLE_DEACTIVATION);
  apply_material(body, material);
  register_collider(body, name, link.name);
  world_->addRigidBody(body);
  object->body_ = body;
  objects_.push_back(std::move(object));
  return *objects_.back();
}

ArticulatedBody& World::articulated(const std::string& name) {
  for (auto& body : bodies_) {
    if (body->name() == name) return *body;
  }
  throw std::invalid_argument("World: no articulated body '" + name + "'");
}

RigidObject& World::object(const std::string& name) {
  for (auto& object : objects_) {
    if (object->name() == name) return *object;
  }
  throw std::invalid_argument("World: no object '" + name + "'");
}

void World::step() {
  const btScalar dt = btScalar(1.0 / options_.physics_hz);
  world_->stepSimulation(dt, 0, dt);
  // Keep every link's cached world transform current (links without colliders too).
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  for (auto& body : bodies_) body->multibody_->forwardKinematics(scratch_q, scratch_m);
  ++steps_;
}

std::vector<ContactPoint> World::contacts(const btCollisionObject* collider, const std::string& other_body) const {
  std::vector<ContactPoint> out;
  if (collider == nullptr) return out;
  constexpr btScalar kTouching = btScalar(0.002);  // metres of separation still counted as touching
  for (int i = 0; i < dispatcher_->getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(i);
    const bool is_a = manifold->getBody0() == collider;
    const bool is_b = manifold->getBody1() == collider;
    if (!is_a && !is_b) continue;
    const btCollisionObject* other = is_a ? manifold->getBody1() : manifold->getBody0();
    const auto* tag = static_cast<const ColliderTag*>(other->getUserPointer());
    const std::string body = tag != nullptr ? tag->body : "";
    if (!other_body.empty() && body != other_body) continue;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      const btManifoldPoint& point = manifold->getContactPoint(j);
      if (point.getDistance() > kTouching) continue;
      ContactPoint contact;
      contact.other_body = body;
      contact.other_link = tag != nullptr ? tag->link : "";
      // m_normalWorldOnB points from body 1 (B) towards body 0 (A).
      contact.normal = is_a ? from_bt(point.m_normalWorldOnB) : from_bt(-point.m_normalWorldOnB);
      contact.position = is_a ? from_bt(point.getPositionWorldOnA()) : from_bt(point.getPositionWorldOnB());
      contact.distance = point.getDistance();
      contact.impulse = point.getAppliedImpulse();
      out.push_back(contact);
    }
  }
  return out;
}

// ---- ArticulatedBody ---------------------------------------------------------------

int ArticulatedBody::bullet_link_of_joint(const std::string& joint) const {
  const auto found = joint_links_.find(joint);
  if (found == joint_links_.end()) {
    throw std::invalid_argument("body '" + name_ + "': no movable joint '" + joint + "'");
  }
  return found->second;
}

double ArticulatedBody::joint_position(const std::string& joint) const {
  return multibody_->getJointPos(bullet_link_of_joint(joint));
}

double ArticulatedBody::joint_velocity(const std::string& joint) const {
  return multibody_->getJointVel(bullet_link_of_joint(joint));
}

void ArticulatedBody::set_joint_positions(const std::map<std::string, double>& positions) {
  for (const auto& [joint, value] : positions) {
    const int link = bullet_link_of_joint(joint);
    multibody_->setJointPos(link, btScalar(value));
    multibody_->setJointVel(link, 0);
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  multibody_->forwardKinematics(scratch_q, scratch_m);
  multibody_->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

void ArticulatedBody::enable_position_control(const std::string& joint, double kp, double kd, double max_force) {
  const int link = bullet_link_of_joint(joint);
  const double max_impulse = max_force / world_->options().physics_hz;
  auto* motor = new btMultiBodyJointMotor(multibody_, link, 0, btScalar(max_impulse));
  motor->setPositionTarget(multibody_->getJointPos(link), btScalar(kp));
  motor->setVelocityTarget(0, btScalar(kd));
  world_->world_->addMultiBodyConstraint(motor);
  motors_[joint] = {motor, kp};
}

void ArticulatedBody::set_position_target(const std::string& joint, double target) {
  const auto motor = motors_.find(joint);
  if (motor == motors_.end()) {
    throw std::invalid_argument("body '" + name_ + "': joint '" + joint + "' is not position controlled");
  }
  const Joint& spec = model_.joint(joint);
  if (spec.type == JointType::revolute || spec.type == JointType::prismatic) {
    target = std::clamp(target, spec.lower, spec.upper);
  }
  motor->second.motor->setPositionTarget(btScalar(target), btScalar(motor->second.kp));
  // Mimic joints follow their master.
  for (const Joint& other : model_.joints) {
    if (other.mimic && other.mimic->joint == joint && motors_.count(other.name)) {
      set_position_target(other.name, other.mimic->multiplier * target + other.mimic->offset);
    }
  }
}

void ArticulatedBody::couple_joints(const std::string& leader, const std::string& follower, double max_force) {
  const int a = bullet_link_of_joint(leader), b = bullet_link_of_joint(follower);
  btMatrix3x3 identity;
  identity.setIdentity();
  auto* gear = new btMultiBodyGearConstraint(multibody_, a, multibody_, b, btVector3(0, 0, 0), btVector3(0, 0, 0),
                                             identity, identity);
  gear->setGearRatio(-1);  // -q_leader + q_follower = 0
  gear->setErp(0.2);       // also pull positions together, not only velocities
  gear->setMaxAppliedImpulse(btScalar(max_force / world_->options().physics_hz));
  world_->world_->addMultiBodyConstraint(gear);
}

Transform ArticulatedBody::link_pose(const std::string& link) const {
  const auto place = places_.find(link);
  if (place == places_.end()) throw std::invalid_argument("body '" + name_ + "': no link '" + link + "'");
  const Group& group = groups_[static_cast<std::size_t>(place->second.group)];
  const btTransform com = group.bullet_link < 0 ? multibody_->getBaseWorldTransform()
                                                : multibody_->getLink(group.bullet_link).m_cachedWorldTransform;
  return from_bt(com) * group.inertial.inverse() * place->second.offset;
}

const btCollisionObject* ArticulatedBody::collider(const std::string& link) const {
  const auto place = places_.find(link);
  if (place == places_.end()) throw std::invalid_argument("body '" + name_ + "': no link '" + link + "'");
  return groups_[static_cast<std::size_t>(place->second.group)].collider;
}

void ArticulatedBody::set_link_material(const std::string& link, const SurfaceMaterial& material) {
  auto* object = const_cast<btCollisionObject*>(collider(link));
  if (object == nullptr) throw std::invalid_argument("body '" + name_ + "': link '" + link + "' has no collider");
  apply_material(object, material);
}

// ---- RigidObject -------------------------------------------------------------------

Transform RigidObject::pose() const { return from_bt(body_->getWorldTransform()) * inertial_.inverse(); }

void RigidObject::set_pose(const Transform& pose) {
  body_->setWorldTransform(to_bt(pose * inertial_));
  body_->setLinearVelocity(btVector3(0, 0, 0));
  body_->setAngularVelocity(btVector3(0, 0, 0));
}

Vec3d RigidObject::linear_velocity() const { return from_bt(body_->getLinearVelocity()); }

double RigidObject::mass() const { return body_->getInvMass() > 0 ? 1.0 / body_->getInvMass() : 0.0; }

void RigidObject::set_mass(double new_mass) {
  const double old_mass = mass();
  if (old_mass <= 0 || new_mass <= 0) throw std::invalid_argument("object '" + name_ + "': mass must stay positive");
  const btVector3 inertia = btVector3(btScalar(1) / body_->getInvInertiaDiagLocal().x(),
                                      btScalar(1) / body_->getInvInertiaDiagLocal().y(),
                                      btScalar(1) / body_->getInvInertiaDiagLocal().z()) *
                            btScalar(new_mass / old_mass);
  body_->setMassProps(btScalar(new_mass), inertia);
  body_->updateInertiaTensor();
}

void RigidObject::set_material(const SurfaceMaterial& material) { apply_material(body_, material); }

const btCollisionObject* RigidObject::collider() const { return body_; }

}  // namespace gambench::sim
