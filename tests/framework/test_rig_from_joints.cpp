// rig_from_joints (framework/rig_from_joints.h): joints in any order become a parents-first Rig,
// names are made unique (or refused), chains come from the hierarchy, and a cycle is an Error.
#include <gtest/gtest.h>

#include "framework/error.h"
#include "framework/rig_from_joints.h"

using namespace autorig;

namespace {

GivenJoint given(const std::string& name, int parent, Vec3 position = Vec3::Zero()) {
  GivenJoint j;
  j.name = name;
  j.parent = parent;
  j.position = position;
  return j;
}

std::vector<std::string> ids(const Rig& rig) {
  std::vector<std::string> out;
  for (const Joint& j : rig.skeleton.joints()) out.push_back(j.id);
  return out;
}

}  // namespace

TEST(RigFromJoints, MovesAJointListedBeforeItsParentToJustAfterIt) {
  // tip (0) hangs from mid (2), which hangs from root (1).
  const JointsAsRig r = rig_from_joints({given("tip", 2, {0, 2, 0}), given("root", -1),
                                         given("mid", 1, {0, 1, 0}), given("other", 1)},
                                        "r", "<joints>", DuplicateNames::refuse);
  EXPECT_EQ(ids(r.rig), (std::vector<std::string>{"root", "mid", "tip", "other"}));
  EXPECT_EQ(r.input_of, (std::vector<int>{1, 2, 0, 3}));
  EXPECT_EQ(r.skeleton_of, (std::vector<int>{2, 0, 1, 3}));
  EXPECT_EQ(r.rig.skeleton[2].parent, 1);
  EXPECT_EQ(r.rig.skeleton[2].position, Vec3(0, 2, 0));
  EXPECT_EQ(r.rig.name, "r");
  EXPECT_TRUE(r.renamed.empty());
}

TEST(RigFromJoints, RenamesDuplicatesWithANumberNoJointHas) {
  // The second "a" cannot be "a_2": a later joint is called that.
  const JointsAsRig r =
      rig_from_joints({given("a", -1), given("a", 0), given("a_2", 0), given("", 0)}, "r", "f.glb",
                      DuplicateNames::rename);
  EXPECT_EQ(ids(r.rig), (std::vector<std::string>{"a", "a_3", "a_2", "joint3"}));
  ASSERT_EQ(r.renamed.size(), 1u);
  EXPECT_EQ(r.renamed[0].input, 1);
  EXPECT_EQ(r.renamed[0].name, "a");
  EXPECT_EQ(r.renamed[0].unique, "a_3");
}

TEST(RigFromJoints, RefusesADuplicateNameWhenAskedTo) {
  try {
    rig_from_joints({given("a", -1), given("a", 0)}, "r", "<joints>", DuplicateNames::refuse);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "<joints>");
    EXPECT_EQ(e.pointer(), "joint 1 ('a')");
  }
}

TEST(RigFromJoints, ChainsComeFromTheHierarchy) {
  // root -> spine -> {arm, head}: the spine's chain ends at the branch, each child starts one.
  const JointsAsRig r =
      rig_from_joints({given("root", -1), given("spine", 0), given("arm", 1), given("head", 1)},
                      "r", "<joints>", DuplicateNames::refuse);
  ASSERT_EQ(r.rig.chains.size(), 3u);
  EXPECT_EQ(r.rig.chains.chains()[0].joints, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.rig.chains.chains()[1].attach, 1);
  EXPECT_TRUE(r.rig.chains.is_chain_end(1));
}

TEST(RigFromJoints, ACycleIsAnErrorNamingItsJoints) {
  try {
    rig_from_joints({given("root", -1), given("a", 2), given("b", 1)}, "r", "<joints>",
                    DuplicateNames::refuse);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.pointer(), "parents");
    EXPECT_EQ(e.message(), "the parents form a cycle: a -> b -> a");
  }
}

TEST(RigFromJoints, RefusesAParentOutOfRangeAndAPositionThatIsNotFinite) {
  EXPECT_THROW(rig_from_joints({given("a", 1)}, "r", "<joints>", DuplicateNames::refuse), Error);
  GivenJoint far = given("far", -1);
  far.position.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(rig_from_joints({far}, "r", "<joints>", DuplicateNames::refuse), Error);
}
