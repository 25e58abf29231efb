#include <gtest/gtest.h>

#include "framework/orientation.h"

using namespace autorig;

namespace {
Vec3 axis(const Quat& q, int i) {
  return q.toRotationMatrix().col(i);
}
}  // namespace

TEST(Orientation, TheAimAxisRunsAlongEachBone) {
  std::vector<Vec3> p = {{0, 0, 0}, {3, 1, 0}, {5, 0, -1}, {8, 2, 1}};
  AxisConvention axes;
  auto q = orient_chain(p, axes, Quat::Identity());
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    EXPECT_NEAR(axis(q[i], 0).dot((p[i + 1] - p[i]).normalized()), 1.0, 1e-9) << i;
}

TEST(Orientation, TheEndJointTakesItsParentsOrientation) {
  std::vector<Vec3> p = {{0, 0, 0}, {0, 2, 0}, {1, 3, 0}};
  auto q = orient_chain(p, AxisConvention{}, Quat::Identity());
  EXPECT_NEAR(q[2].angularDistance(q[1]), 0.0, 1e-12);
  auto single =
      orient_chain({{1, 1, 1}}, AxisConvention{}, Quat(Eigen::AngleAxisd(0.5, Vec3::UnitY())));
  EXPECT_NEAR(single[0].angularDistance(Quat(Eigen::AngleAxisd(0.5, Vec3::UnitY()))), 0.0, 1e-12);
}

TEST(Orientation, ABentLimbBendsAboutThePlaneNormal) {
  // An arm in the XZ plane, elbow pulled back: every joint's Z axis is the plane's normal (Y).
  std::vector<Vec3> p = {{0, 0, 0}, {10, 0, -2}, {20, 0, 0}};
  auto q = orient_chain(p, AxisConvention{}, Quat::Identity());
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(std::abs(axis(q[i], 2).dot(Vec3::UnitY())), 1.0, 1e-9);
  EXPECT_NEAR(axis(q[0], 2).dot(axis(q[1], 2)), 1.0, 1e-9);  // one bend axis for the whole limb
}

TEST(Orientation, AStraightChainLeansItsUpAxisTowardTheUpVector) {
  std::vector<Vec3> p = {{0, 0, 0}, {0, 0, 5}, {0, 0, 10}};
  AxisConvention axes;
  auto q = orient_chain(p, axes, Quat::Identity());
  EXPECT_NEAR(axis(q[0], 1).dot(Vec3::UnitY()), 1.0, 1e-9);
}

TEST(Orientation, AxesAreChosenPerTemplate) {
  AxisConvention axes;
  axes.aim = 1;  // Y down the bone
  axes.up = 2;
  axes.up_negative = true;
  std::vector<Vec3> p = {{0, 0, 0}, {4, 0, 0}};
  auto q = orient_chain(p, axes, Quat::Identity());
  EXPECT_NEAR(axis(q[0], 1).dot(Vec3::UnitX()), 1.0, 1e-9);
  EXPECT_NEAR(q[0].toRotationMatrix().determinant(), 1.0, 1e-9);
}

TEST(Orientation, BehaviourMirroringGivesMirrorImagePosesForTheSameLocalRotation) {
  Quat left = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  Quat right = mirror_behavior(left);
  EXPECT_NEAR(right.toRotationMatrix().determinant(), 1.0, 1e-9);
  Quat bend(Eigen::AngleAxisd(0.9, Vec3::UnitZ()));
  Vec3 child(7, 0, 0);
  // The right child's offset points back up the chain (negative X), as Maya's Behavior mirror does.
  Vec3 left_world = left * (bend * child);
  Vec3 right_world = right * (bend * Vec3(-child));
  EXPECT_NEAR((mirror_position(left_world) - right_world).norm(), 0.0, 1e-9);
  EXPECT_NEAR(mirror_behavior(right).angularDistance(left), 0.0, 1e-9);
}
