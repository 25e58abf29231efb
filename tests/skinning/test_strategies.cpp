// The rigid strategies on shells the tests make, with known answers: a joint at the end of its
// piece, uneven vertex density, a leaf joint, a bolt near a joint, hubs at joints, side joints,
// chain ends; the seed rules' chain-end and branch choices; the strategy table; joints_per_vertex;
// and, where ../shared/models is present, the real models against the referee's figures.
#include <gtest/gtest.h>

#include <algorithm>

#include "framework/error.h"
#include "rigid_test_helpers.h"
#include "skinning/evaluation.h"
#include "skinning/gltf_io.h"
#include "skinning/rigid.h"

using namespace rigid_test;
using autorig::rigid_bone_fit;
using autorig::rigid_nearest_center;
using autorig::rigid_u_direction;

namespace {

// A straight chain A(0,0,0) -> B(0,10,0) -> C(0,20,0), C a leaf.
autorig::Skeleton straight_chain() {
  return skeleton(
      {{"A", "", Vec3(0, 0, 0)}, {"B", "A", Vec3(0, 10, 0)}, {"C", "B", Vec3(0, 20, 0)}});
}

}  // namespace

TEST(BoneFit, APieceThatStartsAtItsJointGoesToItEvenWhenItsCentreIsNearerTheNextJoint) {
  // The link of A runs from just above A to just below B; its centre (y 5.4) is nearer B.
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9.8, 1));
  const auto chains = hierarchy_chains(sk);
  EXPECT_EQ(run(rigid_nearest_center, mesh, sk, chains).joint(0), "B");
  EXPECT_EQ(run(rigid_u_direction, mesh, sk, chains).joint(0), "A");
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  EXPECT_EQ(fit.joint(0), "A");
  EXPECT_FALSE(fit.shell[0].flagged) << fit.shell[0].reason;
  EXPECT_EQ(fit.candidate(0, 1), "B");
}

TEST(BoneFit, VertexDensityDoesNotVoteOnlyAreaDoes) {
  // A's link reaches a little past B, and its end cap there is finely tessellated: most vertices
  // (and most triangles) sit at y = 10.6, nearer B's bone, on a small part of the surface.
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 0.5, -1), Vec3(1, 10.6, 1));
  add_dense_cap(mesh, 10.6, -1, 1, 30);  // 961 vertices, 1800 triangles on the box's top face
  mesh.add_face({2, 8, 9});              // tie the cap to the box: one shell
  const auto chains = hierarchy_chains(sk);
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  ASSERT_EQ(fit.shells.count(), 1u);
  EXPECT_EQ(run(rigid_nearest_center, mesh, sk, chains).joint(0), "B")
      << "the vertex mean is pulled to the cap";
  EXPECT_EQ(fit.joint(0), "A") << fit.shell[0].reason;
  EXPECT_FALSE(fit.shell[0].flagged) << fit.shell[0].reason;
}

TEST(BoneFit, ALeafJointTakesThePieceBeyondIt) {
  // B is a leaf; its bone continues A -> B's direction. The hand past the wrist is B's.
  const autorig::Skeleton sk = skeleton({{"A", "", Vec3(0, 0, 0)}, {"B", "A", Vec3(0, 10, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9, 1));        // shell 0: A's link
  add_box(mesh, Vec3(-1.5, 11, -1), Vec3(1.5, 18, 1));  // shell 1: beyond the leaf
  const auto chains = hierarchy_chains(sk);
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  EXPECT_EQ(fit.joint(0), "A");
  EXPECT_EQ(fit.joint(1), "B");
  EXPECT_EQ(run(rigid_u_direction, mesh, sk, chains).joint(1), "B");
}

TEST(BoneFit, ABoltOnALinkNearTheNextJointStaysWithTheLink) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 0.5, -1), Vec3(1, 9.5, 1));       // shell 0: A's link
  add_box(mesh, Vec3(1, 8.9, -0.2), Vec3(1.4, 9.3, 0.2));  // shell 1: a bolt on its side, by B
  const auto chains = hierarchy_chains(sk);
  EXPECT_EQ(run(rigid_nearest_center, mesh, sk, chains).joint(1), "B");
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  EXPECT_EQ(fit.joint(1), "A") << fit.shell[1].reason;
}

TEST(BoneFit, ALoneBallCentredOnAJointIsTheHousingAtTheEndOfTheParentBone) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_sphere(mesh, Vec3(0, 10, 0), 1.5);
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(0), "A");
  EXPECT_NE(fit.shell[0].reason.find("housing"), std::string::npos) << fit.shell[0].reason;
  EXPECT_EQ(fit.candidate(0, 1), "B");
}

TEST(BoneFit, TwoPiecesCentredOnOneJointGoToItsTwoSides) {
  // A hinge at B: one piece reaches further down toward A, the other further up toward C.
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-2, 8.9, -0.5), Vec3(2, 10.7, 0.5));  // shell 0: more of it below B
  add_box(mesh, Vec3(-1, 9.3, -1), Vec3(1, 10.9, 1));      // shell 1: more of it above B
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(0), "A") << fit.shell[0].reason;
  EXPECT_EQ(fit.joint(1), "B") << fit.shell[1].reason;
}

TEST(BoneFit, APieceClearlyOnOneSideOfAJointMakesTheCentredOneMateWithTheOtherSide) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-2, 8.2, -0.5), Vec3(2, 10.4, 0.5));  // shell 0: mostly below B (A's fork)
  add_sphere(mesh, Vec3(0, 10, 0), 1.0);                   // shell 1: the ball in it
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(0), "A") << fit.shell[0].reason;
  EXPECT_EQ(fit.joint(1), "B") << fit.shell[1].reason;
}

TEST(BoneFit,
     ASideJointTakesOnlyPiecesThatContainItAndOtherwiseTheShellIsFlaggedWhileItMovesNothing) {
  // Head's bone goes up to HeadTop; Eye is a side leaf in front of it.
  const autorig::Skeleton sk = skeleton({{"Neck", "", Vec3(0, 0, 0)},
                                         {"Head", "Neck", Vec3(0, 10, 0)},
                                         {"HeadTop", "Head", Vec3(0, 20, 0)},
                                         {"Eye", "Head", Vec3(0, 15, 4)}});
  Mesh both;
  add_box(both, Vec3(-1, 14, 3), Vec3(1, 16, 5));  // shell 0: contains Eye
  add_box(both, Vec3(3, 14, 4), Vec3(5, 16, 6));   // shell 1: beside it, Eye does not reach
  const StrategyRun fit = run(rigid_bone_fit, both, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(0), "Eye");
  EXPECT_EQ(fit.joint(1), "Head");
  EXPECT_EQ(fit.candidate(1, 1), "Eye");
  // Without the piece around it, Eye would move nothing: the piece beside it is asked about.
  Mesh beside;
  add_box(beside, Vec3(3, 14, 4), Vec3(5, 16, 6));
  const StrategyRun alone = run(rigid_bone_fit, beside, sk, hierarchy_chains(sk));
  EXPECT_EQ(alone.joint(0), "Head");
  EXPECT_TRUE(alone.shell[0].flagged);
  EXPECT_EQ(alone.candidate(0, 1), "Eye");
  EXPECT_LE(alone.shell[0].confidence, 0.45);
  EXPECT_GT(fit.shell[1].confidence, alone.shell[0].confidence);
}

TEST(BoneFit, AnEyeNestedInItsSocketGoesToTheLookAtJointThatWouldMoveNothing) {
  // A look-at joint between the eyes, as on the Godot robot: Eyes sits in front of the head's bone,
  // inside no piece. Each eye disc sits in a socket, which sits in the head.
  const autorig::Skeleton sk = skeleton({{"Neck", "", Vec3(0, 0, 0)},
                                         {"Head", "Neck", Vec3(0, 10, 0)},
                                         {"HeadTop", "Head", Vec3(0, 20, 0)},
                                         {"Eyes", "Head", Vec3(0, 15, 4)}});
  Mesh mesh;
  add_box(mesh, Vec3(-6, 10.5, -5), Vec3(6, 19.5, 5));          // shell 0: the head
  add_box(mesh, Vec3(2, 14, 3), Vec3(4, 16, 4.8));              // shell 1: the left socket
  add_box(mesh, Vec3(2.5, 14.5, 4.5), Vec3(3.5, 15.5, 4.7));    // shell 2: the left eye
  add_box(mesh, Vec3(-4, 14, 3), Vec3(-2, 16, 4.8));            // shell 3: the right socket
  add_box(mesh, Vec3(-3.5, 14.5, 4.5), Vec3(-2.5, 15.5, 4.7));  // shell 4: the right eye
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(0), "Head");
  EXPECT_EQ(fit.joint(1), "Head");
  EXPECT_EQ(fit.joint(3), "Head");
  EXPECT_EQ(fit.joint(2), "Eyes");
  EXPECT_EQ(fit.joint(4), "Eyes");
  EXPECT_EQ(fit.candidate(2, 1), "Head");
  EXPECT_NE(fit.shell[2].reason.find("nested"), std::string::npos) << fit.shell[2].reason;
  // The sockets are not flagged for Eyes once Eyes moves the eyes.
  EXPECT_FALSE(fit.shell[1].flagged);
  // Once something else goes to Eyes (a piece around it), the discs stay with the head.
  Mesh with_lens = mesh;
  add_box(with_lens, Vec3(-1, 14, 3.5), Vec3(1, 16, 4.5));  // shell 5: contains Eyes
  const StrategyRun lens = run(rigid_bone_fit, with_lens, sk, hierarchy_chains(sk));
  EXPECT_EQ(lens.joint(5), "Eyes");
  EXPECT_EQ(lens.joint(2), "Head");
}

TEST(BoneFit, APieceThatIsANearTieFollowsTheLargerPieceItSitsIn) {
  // A jaw in front of the neck joint, as near the neck's bone as the head's; the skull around it
  // goes with the head, and so does the jaw.
  const autorig::Skeleton sk =
      skeleton({{"Neck", "", Vec3(0, 0, 0)}, {"Head", "Neck", Vec3(0, 3, 0)}});
  Mesh jaw;
  add_box(jaw, Vec3(-1, 0.5, 3), Vec3(1, 5.5, 5));  // shell 0: the jaw, centred on y = 3
  const StrategyRun alone = run(rigid_bone_fit, jaw, sk, hierarchy_chains(sk));
  EXPECT_TRUE(alone.shell[0].flagged) << alone.shell[0].reason;
  Mesh head = jaw;
  add_box(head, Vec3(-3, 2, -3), Vec3(3, 9, 4.5));  // shell 1: the skull
  const StrategyRun fit = run(rigid_bone_fit, head, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(1), "Head");
  EXPECT_FALSE(fit.shell[1].flagged);
  EXPECT_EQ(fit.joint(0), "Head");
  EXPECT_FALSE(fit.shell[0].flagged);
  EXPECT_EQ(fit.candidate(0, 1), "Neck");
  EXPECT_NE(fit.shell[0].reason.find("sits in the larger piece"), std::string::npos)
      << fit.shell[0].reason;
}

TEST(BoneFit, APieceBridgingTwoPiecesOfDifferentJointsIsFlagged) {
  // A -> B -> C -> D. Housings at B and at C go with the bones that end there (A's and B's); a tube
  // on B's bone reaches into both housings, so it could be fastened to either.
  const autorig::Skeleton sk = skeleton({{"A", "", Vec3(0, 0, 0)},
                                         {"B", "A", Vec3(0, 10, 0)},
                                         {"C", "B", Vec3(0, 20, 0)},
                                         {"D", "C", Vec3(0, 30, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(-3, 7, -3), Vec3(3, 13, 3));   // shell 0: the housing at B
  add_box(mesh, Vec3(-3, 17, -3), Vec3(3, 23, 3));  // shell 1: the housing at C
  add_box(mesh, Vec3(-1, 12, -1), Vec3(1, 18, 1));  // shell 2: the tube
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  ASSERT_NE(fit.shell[0].joint, fit.shell[1].joint);
  EXPECT_EQ(fit.joint(2), "B");
  EXPECT_TRUE(fit.shell[2].flagged);
  EXPECT_LE(fit.shell[2].confidence, 0.45);
  // A tube that reaches into one housing only is not asked about.
  Mesh one;
  add_box(one, Vec3(-3, 7, -3), Vec3(3, 13, 3));
  add_box(one, Vec3(-1, 12, -1), Vec3(1, 18, 1));
  const StrategyRun single = run(rigid_bone_fit, one, sk, hierarchy_chains(sk));
  EXPECT_EQ(single.joint(1), "B");
  EXPECT_FALSE(single.shell[1].flagged) << single.shell[1].reason;
}

TEST(BoneFit, APieceOnABranchingRootsBoneIsFlagged) {
  // Whether the root of a hips-like branch carries the pelvis or only moves the whole rig is the
  // rig's convention (the Godot robot's root carries it, Skeleton.glb's does not): ask.
  const autorig::Skeleton hips = skeleton({{"Hips", "", Vec3(0, 0, 0)},
                                           {"Spine", "Hips", Vec3(0, 10, 0)},
                                           {"Chest", "Spine", Vec3(0, 20, 0)},
                                           {"Leg_L", "Hips", Vec3(3, -1, 0)},
                                           {"Knee_L", "Leg_L", Vec3(3, -10, 0)},
                                           {"Leg_R", "Hips", Vec3(-3, -1, 0)},
                                           {"Knee_R", "Leg_R", Vec3(-3, -10, 0)}});
  Mesh pelvis;
  add_box(pelvis, Vec3(-2, 1, -2), Vec3(2, 8, 2));
  const StrategyRun fit = run(rigid_bone_fit, pelvis, hips, hierarchy_chains(hips));
  EXPECT_EQ(fit.joint(0), "Hips");
  EXPECT_TRUE(fit.shell[0].flagged);
  EXPECT_EQ(fit.candidate(0, 1), "Spine");
  // A root with one child (a base, a root bone) is an ordinary bone.
  const autorig::Skeleton line = straight_chain();
  const StrategyRun chain = run(rigid_bone_fit, pelvis, line, hierarchy_chains(line));
  EXPECT_EQ(chain.joint(0), "A");
  EXPECT_FALSE(chain.shell[0].flagged);
}

TEST(BoneFit, AControlJointThatMovesNoMeshTakesNoShell) {
  // A template's placement root on the ground, its bone up to the centre of gravity: a piece beside
  // that bone, between the legs, goes to the nearest joint that moves the mesh.
  autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, 0, 0)},
                                   {"cog", "root", Vec3(0, 20, 0)},
                                   {"hip", "cog", Vec3(3, 19, 0)},
                                   {"knee", "hip", Vec3(3, 10, 0)},
                                   {"ankle", "knee", Vec3(3, 1, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(0.5, 12, -1), Vec3(1.5, 17, 1));
  EXPECT_EQ(run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk)).joint(0), "root");
  autorig::Skeleton placed;
  for (std::size_t i = 0; i < sk.size(); ++i) {
    autorig::Joint j = sk[i];
    j.deform = j.id != "root";
    placed.add(j);
  }
  const StrategyRun fit = run(rigid_bone_fit, mesh, placed, hierarchy_chains(placed));
  EXPECT_EQ(fit.joint(0), "hip");
  for (int c : fit.shell[0].candidates) EXPECT_NE(c, 0);
}

TEST(BoneFit, ASampleEquallyNearTwoBonesCountsHalfToEach) {
  // Two joints at one place with bones along the same line: nothing tells them apart, so the
  // shell is flagged rather than given with full confidence.
  const autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, -10, 0)},
                                         {"a", "root", Vec3(0, 0, 0)},
                                         {"a_end", "a", Vec3(0, 10, 0)},
                                         {"b", "root", Vec3(0, 0, 0.0)},
                                         {"b_end", "b", Vec3(0, 10, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(-1, 2, -1), Vec3(1, 8, 1));
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  EXPECT_TRUE(fit.shell[0].flagged) << fit.shell[0].reason;
}

TEST(BoneFit, ATemplateChainEndTakesNoShellItsLastBoneDoes) {
  // arm_L: shoulder -> elbow -> wrist -> end, made by a module; the hand (wrist .. end) and what
  // hangs past the end belong to the wrist.
  autorig::Skeleton sk = skeleton({{"arm_L_shoulder", "", Vec3(0, 0, 0), "arm_L"},
                                   {"arm_L_elbow", "arm_L_shoulder", Vec3(10, 0, 0), "arm_L"},
                                   {"arm_L_wrist", "arm_L_elbow", Vec3(20, 0, 0), "arm_L"},
                                   {"arm_L_end", "arm_L_wrist", Vec3(24, 0, 0), "arm_L"}});
  autorig::Chain arm{"arm_L", "arm_L", {0, 1, 2, 3}, -1};
  const autorig::ChainSet chains(sk, {arm});
  autorig::mark_chain_end_markers(sk, chains);  // as the builder marks arm_L_end
  Mesh mesh;
  add_box(mesh, Vec3(20.5, -1, -1), Vec3(23.5, 1, 1));  // shell 0: the hand
  add_box(mesh, Vec3(24.5, -1, -1), Vec3(27, 1, 1));    // shell 1: fingers past the end
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  EXPECT_EQ(fit.joint(0), "arm_L_wrist");
  EXPECT_EQ(fit.joint(1), "arm_L_wrist");
  for (const auto& a : fit.shell)
    for (int c : a.candidates) EXPECT_NE(c, 3) << "the end marker is never a candidate";
}

TEST(BoneFit, AnEndJointOnTheNextChainsFirstJointLeavesTheNeckToTheNeck) {
  // spine_C_1 -> spine_C_2 -> spine_C_end, and neck_C_1 (hanging from spine_C_2) where spine_C_end
  // is.
  const autorig::Skeleton sk = skeleton({{"spine_C_1", "", Vec3(0, 0, 0), "spine_C"},
                                         {"spine_C_2", "spine_C_1", Vec3(0, 10, 0), "spine_C"},
                                         {"spine_C_end", "spine_C_2", Vec3(0, 20, 0), "spine_C"},
                                         {"neck_C_1", "spine_C_2", Vec3(0, 20, 0), "neck_C"},
                                         {"neck_C_2", "neck_C_1", Vec3(0, 26, 0), "neck_C"}});
  autorig::Chain spine{"spine_C", "spine_C", {0, 1, 2}, -1};
  autorig::Chain neck{"neck_C", "neck_C", {3, 4}, 1};
  const autorig::ChainSet chains(sk, {spine, neck});
  Mesh mesh;
  add_box(mesh, Vec3(-1, 20.5, -1), Vec3(1, 25.5, 1));  // the neck
  add_box(mesh, Vec3(-2, 11, -2), Vec3(2, 19, 2));      // the chest
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  EXPECT_EQ(fit.joint(0), "neck_C_1");
  EXPECT_EQ(fit.joint(1), "spine_C_2");
}

TEST(BoneFit, AnIkTargetAtTheFootLeavesTheFootToTheFootJoint) {
  // An imported rig: root -> hip -> knee -> foot, and foot_ik (a leaf under the root) on the foot.
  const autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, 0, 0)},
                                         {"hip", "root", Vec3(0, 20, 0)},
                                         {"knee", "hip", Vec3(0, 10, 1)},
                                         {"foot", "knee", Vec3(0, 1, 0)},
                                         {"toe", "foot", Vec3(0, 0, 4)},
                                         {"foot_ik", "root", Vec3(0, 1, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(-1, 0, 0.3), Vec3(1, 1.5, 3.5));  // the foot, between foot and toe
  const StrategyRun fit = run(rigid_bone_fit, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(fit.joint(0), "foot");
  for (int c : fit.shell[0].candidates) EXPECT_NE(c, 5);
}

TEST(BoneFit, ConfidencesAreBetweenZeroAndOneAndFlagsFollowTheThreshold) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9, 1));
  add_sphere(mesh, Vec3(0, 10, 0), 1.5);
  add_box(mesh, Vec3(-1, 11, -1), Vec3(1, 19, 1));
  const auto chains = hierarchy_chains(sk);
  for (double threshold : {0.0, 0.5, 0.7, 1.01}) {
    const StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains, threshold);
    for (const auto& a : fit.shell) {
      EXPECT_GE(a.confidence, 0.0);
      EXPECT_LE(a.confidence, 1.0);
      EXPECT_EQ(a.flagged, a.confidence < threshold);
      EXPECT_FALSE(a.reason.empty());
      EXPECT_GE(a.candidates.size(), 2u);
      EXPECT_EQ(a.candidates.size(), a.candidate_scores.size());
      EXPECT_EQ(a.candidates.front(), a.joint);
    }
  }
}

TEST(BoneFit, ASkeletonOfOneJointTakesEveryShellAndAnEmptyOneNone) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  const autorig::Skeleton one = skeleton({{"only", "", Vec3(5, 5, 5)}});
  const StrategyRun fit = run(rigid_bone_fit, mesh, one, hierarchy_chains(one));
  EXPECT_EQ(fit.joint(0), "only");
  const autorig::Skeleton none;
  const StrategyRun empty = run(rigid_bone_fit, mesh, none, autorig::ChainSet{});
  EXPECT_EQ(empty.shell[0].joint, -1);
  EXPECT_TRUE(empty.shell[0].flagged);
}

TEST(UDirection, AtABranchTheNextJointIsTheChildClosestToTheShellCentre) {
  // root (child of base) branches to left and right. A bar above root, a little to the left:
  // its centre is nearest root, and of root's children left is closer, so U runs base -> left and
  // the bar's lowest-U vertex is its right end, next to `right`. Shift the bar a little to the
  // right and everything mirrors.
  const autorig::Skeleton sk = skeleton({{"base", "", Vec3(0, -10, 0)},
                                         {"root", "base", Vec3(0, 0, 0)},
                                         {"left", "root", Vec3(-10, 0, 0)},
                                         {"right", "root", Vec3(10, 0, 0)}});
  const auto chains = hierarchy_chains(sk);
  Mesh leftish;
  add_box(leftish, Vec3(-9.5, 4.5, -0.5), Vec3(8, 5.5, 0.5));
  EXPECT_EQ(run(rigid_u_direction, leftish, sk, chains).joint(0), "right");
  Mesh rightish;
  add_box(rightish, Vec3(-8, 4.5, -0.5), Vec3(9.5, 5.5, 0.5));
  EXPECT_EQ(run(rigid_u_direction, rightish, sk, chains).joint(0), "left");
}

TEST(UDirection, AJointWithNoChainDirectionKeepsTheShell) {
  // A lone joint: previous and next are both the joint itself.
  const autorig::Skeleton sk = skeleton({{"solo", "", Vec3(0, 0, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(1, 1, 1), Vec3(2, 2, 2));
  const StrategyRun u = run(rigid_u_direction, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(u.joint(0), "solo");
  EXPECT_NE(u.shell[0].reason.find("no chain direction"), std::string::npos);
}

TEST(UDirection, ThePreviousJointOfAChainsFirstJointIsTheJointItHangsFrom) {
  // neck_C_1's previous is spine_C_2 (the chain's attach joint): U runs spine_C_2 -> neck_C_2.
  const autorig::Skeleton sk = skeleton({{"spine_C_1", "", Vec3(0, 0, 0), "spine_C"},
                                         {"spine_C_2", "spine_C_1", Vec3(0, 10, 0), "spine_C"},
                                         {"neck_C_1", "spine_C_2", Vec3(0, 14, 0), "neck_C"},
                                         {"neck_C_2", "neck_C_1", Vec3(0, 30, 0), "neck_C"}});
  autorig::Chain spine{"spine_C", "spine_C", {0, 1}, -1};
  autorig::Chain neck{"neck_C", "neck_C", {2, 3}, 1};
  const autorig::ChainSet chains(sk, {spine, neck});
  Mesh mesh;
  add_box(mesh, Vec3(-1, 11, -1), Vec3(1, 17, 1));  // centre 14: nearest neck_C_1
  // Lowest U along spine_C_2 -> neck_C_2 is y = 11, nearest spine_C_2.
  EXPECT_EQ(run(rigid_u_direction, mesh, sk, chains).joint(0), "spine_C_2");
}

TEST(NearestCenter, TakesTheJointClosestToTheMeanOfTheShellsVertices) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 14, -1), Vec3(1, 17, 1));
  const StrategyRun r = run(rigid_nearest_center, mesh, sk, hierarchy_chains(sk));
  EXPECT_EQ(r.joint(0), "C");
  EXPECT_EQ(r.candidate(0, 1), "B");
  EXPECT_NEAR(r.shell[0].candidate_scores[0], std::hypot(0.0, 4.5), 1e-5);
}

TEST(RigidStrategies, TheDefaultIsAutoAndComesFirst) {
  ASSERT_FALSE(autorig::rigid_strategies().empty());
  EXPECT_EQ(autorig::default_rigid_strategy(), "auto");
  EXPECT_EQ(autorig::rigid_strategies().front().name, "auto");
  EXPECT_EQ(autorig::find_rigid_strategy("bone_rank").run, &autorig::rigid_bone_rank);
  EXPECT_EQ(autorig::find_rigid_strategy("bone_fit").run, &rigid_bone_fit);
  EXPECT_EQ(autorig::find_rigid_strategy("u_direction").run, &rigid_u_direction);
  EXPECT_EQ(autorig::find_rigid_strategy("nearest_center").run, &rigid_nearest_center);
}

TEST(RigidStrategies, AnUnknownNameIsAnErrorThatSuggestsTheClosest) {
  try {
    autorig::find_rigid_strategy("nearest_centre");
    FAIL() << "expected an Error";
  } catch (const autorig::Error& e) {
    EXPECT_NE(e.message().find("nearest_center"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("bone_fit"), std::string::npos) << e.message();
  }
}

TEST(JointsPerVertex, EveryVertexGetsItsShellsJointAndAVertexInNoShellTheNearestJoint) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9, 1));
  const std::uint32_t loose = add_vertex(mesh, Vec3(0.5, 19, 0));
  const auto chains = hierarchy_chains(sk);
  StrategyRun fit = run(rigid_bone_fit, mesh, sk, chains);
  const autorig::RigidInput input{mesh, fit.shells, sk, chains};
  const std::vector<int> joints = autorig::joints_per_vertex(input, fit.shell);
  ASSERT_EQ(joints.size(), mesh.vertex_count());
  for (std::uint32_t v = 0; v < 8; ++v) EXPECT_EQ(joints[v], 0);
  EXPECT_EQ(joints[loose], 2);
  // An override-style change of one shell moves all of its vertices.
  fit.shell[0].joint = 1;
  const std::vector<int> moved = autorig::joints_per_vertex(input, fit.shell);
  for (std::uint32_t v = 0; v < 8; ++v) EXPECT_EQ(moved[v], 1);
}

// ---- the shared real models (skipped where ../shared/models is absent) ----

namespace {

struct ModelFigures {
  const char* file;
  std::size_t nearest_center, u_direction, shells;  // the referee's `table` counts
};

// /usr/bin/python3 ../shared/referee/referee.py table ../shared/models/*.glb
const ModelFigures kReferee[] = {
    {"Skeleton.glb", 13, 13, 17},
    {"godot_3DGodotRobot.glb", 21, 25, 42},
    {"godot_ccdik_robotic_arm.glb", 9, 14, 21},
    {"godot_platformer_enemy.glb", 13, 9, 13},
    {"RobotExpressive.glb", 0, 2, 2},
    {"godot_platformer_robot.glb", 0, 0, 1},
};

autorig::EvalSummary score(const autorig::SkinnedFile& f, const autorig::Shells& shells,
                           autorig::RigidStrategy strategy) {
  const autorig::RigidInput input{f.mesh, shells, f.rig.skeleton, f.rig.chains};
  return autorig::evaluate(autorig::shell_truth(shells, f.answer_key, f.rig.skeleton.size()),
                           strategy(input, autorig::RigidOptions{}));
}

}  // namespace

TEST(RealModels, TheSeedRulesGiveTheRefereesCountsOnEveryModel) {
  if (!shared_models_present())
    GTEST_SKIP() << "no " << shared_models() << ": the shared models are not here";
  for (const ModelFigures& m : kReferee) {
    const autorig::SkinnedFile f = autorig::read_skinned_gltf(shared_models() + "/" + m.file);
    const autorig::Shells shells = autorig::find_shells(f.mesh);
    ASSERT_EQ(shells.count(), m.shells) << m.file;
    EXPECT_EQ(score(f, shells, rigid_nearest_center).correct, m.nearest_center) << m.file;
    EXPECT_EQ(score(f, shells, rigid_u_direction).correct, m.u_direction) << m.file;
  }
}

TEST(RealModels, BoneFitMeetsTheIssuesTargetsOnTheThreeRigidModels) {
  if (!shared_models_present())
    GTEST_SKIP() << "no " << shared_models() << ": the shared models are not here";
  // The issue's bar: at least 67 of the 70 rigid shells right, at least 90% on each file, every
  // wrong shell among the flagged ones, and at most one shell in ten flagged (in each file too).
  const char* files[] = {"godot_ccdik_robotic_arm.glb", "godot_3DGodotRobot.glb", "Skeleton.glb"};
  std::size_t rigid_correct = 0, rigid = 0, seed = 0, shells_total = 0, flagged = 0;
  for (const char* file : files) {
    const autorig::SkinnedFile f = autorig::read_skinned_gltf(shared_models() + "/" + file);
    const autorig::Shells shells = autorig::find_shells(f.mesh);
    const autorig::EvalSummary fit = score(f, shells, rigid_bone_fit);
    const autorig::EvalSummary u = score(f, shells, rigid_u_direction);
    EXPECT_GE(10 * fit.rigid_correct, 9 * fit.rigid) << file;
    EXPECT_EQ(fit.wrong_unflagged, 0u) << file;
    EXPECT_LE(10 * fit.flagged, fit.shells) << file;
    rigid_correct += fit.rigid_correct;
    rigid += fit.rigid;
    seed += u.rigid_correct;
    shells_total += fit.shells;
    flagged += fit.flagged;
  }
  EXPECT_EQ(rigid, 70u);
  EXPECT_EQ(seed, 46u);
  EXPECT_GE(rigid_correct, 67u);
  EXPECT_LE(10 * flagged, shells_total);
}

TEST(RealModels, OnTheOtherModelsBoneFitFlagsEveryShellItGetsWrong) {
  if (!shared_models_present())
    GTEST_SKIP() << "no " << shared_models() << ": the shared models are not here";
  for (const char* file :
       {"godot_platformer_enemy.glb", "godot_platformer_robot.glb", "RobotExpressive.glb"}) {
    const autorig::SkinnedFile f = autorig::read_skinned_gltf(shared_models() + "/" + file);
    const autorig::Shells shells = autorig::find_shells(f.mesh);
    EXPECT_EQ(score(f, shells, rigid_bone_fit).wrong_unflagged, 0u) << file;
  }
}
