// Conversions between the sim's double-precision geometry and Bullet's btScalar types.
#pragma once

#include <LinearMath/btTransform.h>

#include "sim/math.hpp"

namespace gambench::sim {

inline btVector3 to_bt(const Vec3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
inline Vec3d from_bt(const btVector3& v) { return Vec3d(v.x(), v.y(), v.z()); }

inline btQuaternion to_bt(const Mat3d& rotation) {
  const Quatd q(rotation);
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}

inline btTransform to_bt(const Transform& t) { return btTransform(to_bt(Mat3d(t.linear())), to_bt(Vec3d(t.translation()))); }

inline Transform from_bt(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Transform out = Transform::Identity();
  out.linear() = Quatd(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = from_bt(t.getOrigin());
  return out;
}

}  // namespace gambench::sim
