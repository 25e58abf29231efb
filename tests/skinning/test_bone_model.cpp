// The bone model of bone_fit (skinning/bone_model.h): the aim axis, where bones reach, which
// joints may take a shell, and the leaf segments.
#include <gtest/gtest.h>

#include "rigid_test_helpers.h"
#include "skinning/bone_model.h"

namespace {

using namespace rigid_test;
using autorig::bone_fit::bone_distance;
using autorig::bone_fit::BoneModel;
using autorig::bone_fit::build_bone_model;

BoneModel bones_of(const autorig::Skeleton& sk) {
  const autorig::ChainSet chains = hierarchy_chains(sk);
  return build_bone_model(sk, autorig::rigid_detail::Neighbours(sk, chains), 100);
}

TEST(BoneModel, TheAimAxisIsTheLocalAxisThatPointsAtTheChildren) {
  const autorig::Skeleton sk =
      skeleton({{"a", "", Vec3(0, 0, 0)}, {"b", "a", Vec3(0, 10, 0)}, {"c", "b", Vec3(0, 20, 0)}});
  EXPECT_EQ(bones_of(sk).aim, 2);  // +Y of the identity orientation
}

TEST(BoneModel, ALeafGetsASegmentOfItsParentBonesLengthAlongTheAim) {
  const autorig::Skeleton sk =
      skeleton({{"a", "", Vec3(0, 0, 0)}, {"b", "a", Vec3(0, 10, 0)}, {"c", "b", Vec3(0, 20, 0)}});
  const BoneModel bones = bones_of(sk);
  EXPECT_DOUBLE_EQ(bones.bone_length[2], 10);
  EXPECT_DOUBLE_EQ(bone_distance(bones, 2, Vec3(1, 25, 0)), 1);
  EXPECT_DOUBLE_EQ(bone_distance(bones, 0, Vec3(1, 5, 0)), 1);
}

TEST(BoneModel, AControlJointHasNoBoneAndTakesNoShell) {
  autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, 0, 0)}, {"hip", "root", Vec3(0, 10, 0)}});
  autorig::Skeleton placed;
  for (std::size_t i = 0; i < sk.size(); ++i) {
    autorig::Joint j = sk[i];
    j.deform = j.id != "root";
    placed.add(j);
  }
  const BoneModel bones = bones_of(placed);
  EXPECT_FALSE(bones.candidate[0]);
  EXPECT_TRUE(bones.segments_of[0].empty());
  EXPECT_TRUE(bones.candidate[1]);
}

TEST(BoneModel, ALeafOffTheLineOfItsParentsBoneIsASideLeaf) {
  const autorig::Skeleton sk = skeleton({{"neck", "", Vec3(0, 0, 0)},
                                         {"head", "neck", Vec3(0, 10, 0)},
                                         {"top", "head", Vec3(0, 20, 0)},
                                         {"eye", "head", Vec3(3, 12, 4)}});
  const BoneModel bones = bones_of(sk);
  EXPECT_EQ(bones.reaches[1], (std::vector<int>{2}));
  EXPECT_TRUE(bones.side_leaf[3]);
  EXPECT_TRUE(bones.candidate[3]);
  EXPECT_FALSE(bones.side_leaf[2]);
}

TEST(BoneModel, ALeafWhereAnotherJointCarriesOnTakesNoShell) {
  const autorig::Skeleton sk = skeleton({{"hips", "", Vec3(0, 0, 0)},
                                         {"knee", "hips", Vec3(0, -10, 0)},
                                         {"foot", "knee", Vec3(0, -20, 0)},
                                         {"toe", "foot", Vec3(0, -20, 5)},
                                         {"ik", "hips", Vec3(0, -20, 0)}});
  const BoneModel bones = bones_of(sk);
  EXPECT_FALSE(bones.candidate[4]);  // an IK target at the foot
  EXPECT_TRUE(bones.candidate[3]);
}

TEST(BoneModel, ARootWithSeveralChildrenIsABranchingRoot) {
  const autorig::Skeleton sk = skeleton({{"hips", "", Vec3(0, 0, 0)},
                                         {"spine", "hips", Vec3(0, 10, 0)},
                                         {"thigh_L", "hips", Vec3(3, -1, 0)},
                                         {"thigh_R", "hips", Vec3(-3, -1, 0)}});
  const BoneModel bones = bones_of(sk);
  EXPECT_TRUE(bones.branching_root[0]);
  EXPECT_FALSE(bones.branching_root[1]);
}

}  // namespace
