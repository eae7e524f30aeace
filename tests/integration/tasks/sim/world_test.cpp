// The world's collision shapes: a mesh's convex hull is bounded by the mesh and our
// 1 mm margin (counted by the hull, its compound and the query: 3 mm), not Bullet's 4 cm
// default (goals read these bounds).
#include <gtest/gtest.h>

#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>

#include "sim/widowx.hpp"
#include "sim/world.hpp"

namespace gambench::sim {
namespace {

TEST(World, AMeshHullsBoundsAreTheMeshsPlusTheMargin) {
  World world;
  const UrdfModel bowl = load_urdf(asset_path("objects/black_bowl.urdf"));  // a 3 cm high octagonal hull
  const RigidObject& object = world.add_object("bowl", bowl, make_transform(Vec3d(0.3, 0, 0), Mat3d::Identity()));
  btVector3 lo, hi;
  object.collider()->getCollisionShape()->getAabb(object.collider()->getWorldTransform(), lo, hi);
  const double margin = world.options().collision_margin;
  EXPECT_NEAR(lo.z(), 0.0, 3 * margin + 1e-6);
  EXPECT_NEAR(hi.z(), 0.03, 3 * margin + 1e-6);
  EXPECT_NEAR(hi.x() - lo.x(), 2 * 0.0238, 6 * margin + 1e-6);  // across the vertices
}

}  // namespace
}  // namespace gambench::sim
