// Small fixed-size geometry in double precision, independent of Bullet's btScalar.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>

namespace gambench::sim {

using Vec3d = Eigen::Vector3d;
using Vec4d = Eigen::Vector4d;
using Mat3d = Eigen::Matrix3d;
using Quatd = Eigen::Quaterniond;
using Transform = Eigen::Isometry3d;

inline Vec3d rotation_vector(const Mat3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

inline Mat3d rotation_from_vector(const Vec3d& rotvec) {
  const double angle = rotvec.norm();
  if (angle < 1e-12) return Mat3d::Identity();
  return Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix();
}

inline Transform make_transform(const Vec3d& position, const Mat3d& rotation) {
  Transform t = Transform::Identity();
  t.linear() = rotation;
  t.translation() = position;
  return t;
}

}  // namespace gambench::sim
