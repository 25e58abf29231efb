#include <gtest/gtest.h>

#include "framework/chain.h"
#include "framework/error.h"
#include "framework/skeleton.h"

using namespace autorig;

namespace {

Joint joint(const std::string& id, int parent, Vec3 p) {
  Joint j;
  j.id = id;
  j.parent = parent;
  j.position = p;
  return j;
}

// root -> a -> b -> {c1 -> c1b, c2}
Skeleton branching() {
  Skeleton s;
  s.add(joint("root", -1, {0, 0, 0}));
  s.add(joint("a", 0, {0, 1, 0}));
  s.add(joint("b", 1, {0, 2, 0}));
  s.add(joint("c1", 2, {1, 3, 0}));
  s.add(joint("c1b", 3, {2, 4, 0}));
  s.add(joint("c2", 2, {-1, 3, 0}));
  return s;
}

}  // namespace

TEST(Skeleton, LooksJointsUpByIdAndRefusesDuplicates) {
  Skeleton s = branching();
  EXPECT_EQ(s.find("c1").value(), 3);
  EXPECT_FALSE(s.find("nope").has_value());
  EXPECT_THROW(s.add(joint("a", 0, {0, 0, 0})), Error);
  EXPECT_THROW(s.index("nope"), Error);
}

TEST(Skeleton, RefusesAParentThatDoesNotComeFirst) {
  Skeleton s;
  s.add(joint("root", -1, {0, 0, 0}));
  EXPECT_THROW(s.add(joint("x", 5, {0, 0, 0})), Error);
  EXPECT_THROW(s.add(joint("y", 1, {0, 0, 0})), Error);  // itself: a cycle
}

TEST(Skeleton, ValidateCatchesACycleMadeByEditingTheTable) {
  Skeleton s = branching();
  s[1].parent = 4;  // a now hangs from its own descendant
  EXPECT_THROW(s.validate(), Error);
  Skeleton t = branching();
  t[2].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(t.validate(), Error);
}

TEST(Skeleton, LocalTransformsComposeBackToWorld) {
  Skeleton s = branching();
  s[1].orientation = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  s[2].orientation = Quat(Eigen::AngleAxisd(-0.3, Vec3::UnitX()));
  Transform w = s.world(0) * s.local(1) * s.local(2);
  EXPECT_NEAR((w.translation - s[2].position).norm(), 0.0, 1e-12);
  EXPECT_NEAR(w.rotation.angularDistance(s[2].orientation), 0.0, 1e-12);
}

TEST(ChainSet, EveryJointAnswersPreviousAndNext) {
  Skeleton s = branching();
  std::vector<Chain> chains = {
      {"spine", "spine", {0, 1, 2}, -1}, {"c1", "c", {3, 4}, 2}, {"c2", "c", {5}, 2}};
  ChainSet set(s, chains);
  EXPECT_EQ(set.previous(0), 0);  // the rig's root answers itself
  EXPECT_EQ(set.next(0), 1);
  EXPECT_EQ(set.previous(3), 2);  // a chain's first joint answers with the joint it attaches to
  EXPECT_EQ(set.next(4), 4);      // a chain end answers itself
  EXPECT_EQ(set.previous(5), 2);
  EXPECT_EQ(set.next(5), 5);
  EXPECT_TRUE(set.is_chain_end(2));
}

TEST(ChainSet, RefusesAJointInTwoChainsOrInNone) {
  Skeleton s = branching();
  EXPECT_THROW(ChainSet(s, {{"x", "", {0, 1, 2, 3, 4, 5}, -1}, {"y", "", {3}, 2}}), Error);
  EXPECT_THROW(ChainSet(s, {{"x", "", {0, 1, 2}, -1}}), Error);
}

TEST(ChainsFromHierarchy, OneChildContinuesABranchStartsNewChains) {
  Skeleton s = branching();
  std::vector<Chain> chains = chains_from_hierarchy(s);
  ASSERT_EQ(chains.size(), 3u);
  EXPECT_EQ(chains[0].joints, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(chains[1].joints, (std::vector<int>{3, 4}));
  EXPECT_EQ(chains[1].attach, 2);
  EXPECT_EQ(chains[2].joints, (std::vector<int>{5}));
  ChainSet set(s, chains);
  EXPECT_EQ(set.next(2), 2);  // a branching joint ends its chain
  EXPECT_EQ(set.previous(5), 2);
}

namespace {

TEST(ParentsFirst, KeepsTheOrderAndMovesAJointListedBeforeItsParentAfterIt) {
  // 0's parent is 2, 2's is 3, 1 and 3 are roots.
  const autorig::ParentsFirst sorted = autorig::parents_first({2, -1, 3, -1});
  EXPECT_EQ(sorted.order, (std::vector<int>{3, 2, 0, 1}));
  EXPECT_EQ(sorted.place, (std::vector<int>{2, 3, 1, 0}));
  EXPECT_TRUE(sorted.cycle.empty());
}

TEST(ParentsFirst, ACycleIsReportedWithItsJoints) {
  // 0 is a root; 1 -> 3 -> 2 -> 1 is a cycle.
  const autorig::ParentsFirst sorted = autorig::parents_first({-1, 3, 1, 2});
  EXPECT_EQ(sorted.cycle, (std::vector<int>{1, 3, 2}));
  EXPECT_TRUE(sorted.order.empty());
  EXPECT_TRUE(sorted.place.empty());
}

}  // namespace
