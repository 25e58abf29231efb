// The few geometric types the framework passes around (Eigen underneath).
#pragma once

#include <Eigen/Geometry>

namespace autorig {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

// A rigid transform: rotate, then translate.
struct Transform {
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();

  Vec3 apply(const Vec3& p) const { return rotation * p + translation; }
  Transform inverse() const {
    Quat r = rotation.conjugate();
    return {-(r * translation), r};
  }
  Transform operator*(const Transform& o) const {
    return {rotation * o.translation + translation, (rotation * o.rotation).normalized()};
  }
};

}  // namespace autorig
