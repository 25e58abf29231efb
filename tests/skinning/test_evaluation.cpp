// Evaluation with the referee's definitions: a shell's truth is the joint of largest summed
// weight, its share the rigidity; the summary counts shells, rigid ones, correct, flagged and
// wrong-but-not-flagged.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/error.h"
#include "rigid_test_helpers.h"
#include "skinning/evaluation.h"
#include "skinning/gltf_io.h"

using namespace rigid_test;

namespace {

// Weights from per-vertex lists of (joint, weight).
autorig::Weights weights(const std::vector<std::vector<autorig::Influence>>& per_vertex) {
  autorig::Weights w;
  w.start.push_back(0);
  for (const auto& list : per_vertex) {
    w.influences.insert(w.influences.end(), list.begin(), list.end());
    w.start.push_back(static_cast<std::uint32_t>(w.influences.size()));
  }
  return w;
}

autorig::ShellAssignment assigned(int joint, bool flagged = false) {
  autorig::ShellAssignment a;
  a.joint = joint;
  a.flagged = flagged;
  return a;
}

}  // namespace

TEST(ShellTruth, IsTheJointOfLargestSummedWeightWithItsShareAsRigidity) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));  // shell 0: vertices 0..7
  add_box(mesh, Vec3(5, 0, 0), Vec3(6, 1, 1));  // shell 1: vertices 8..15
  const autorig::Shells shells = autorig::find_shells(mesh);
  std::vector<std::vector<autorig::Influence>> w(16);
  for (int v = 0; v < 8; ++v)
    w[v] = {{1, 0.5f}, {2, 0.5f}};  // a tie of joints 1 and 2 per vertex ...
  w[0] = {{2, 1.0f}};               // ... broken by vertex 0
  for (int v = 8; v < 16; ++v) w[v] = {{0, 1.0f}};
  w[15] = {{0, 0.2f}, {3, 0.8f}};
  const auto truth = autorig::shell_truth(shells, weights(w), 4);
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0].joint, 2);
  EXPECT_NEAR(truth[0].rigidity, 4.5 / 8, 1e-6);
  EXPECT_EQ(truth[1].joint, 0);
  EXPECT_NEAR(truth[1].rigidity, 7.2 / 8, 1e-6);
}

TEST(ShellTruth, ATieGoesToTheLowerJointAndAShellWithoutWeightToJointZero) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  add_box(mesh, Vec3(5, 0, 0), Vec3(6, 1, 1));
  const autorig::Shells shells = autorig::find_shells(mesh);
  std::vector<std::vector<autorig::Influence>> w(16);
  for (int v = 0; v < 8; ++v) w[v] = {{3, 0.5f}, {1, 0.5f}};
  const auto truth = autorig::shell_truth(shells, weights(w), 4);
  EXPECT_EQ(truth[0].joint, 1);
  EXPECT_NEAR(truth[0].rigidity, 0.5, 1e-6);
  EXPECT_EQ(truth[1].joint, 0);  // numpy's argmax over zeros, as the referee
  EXPECT_EQ(truth[1].rigidity, 0.0);
}

TEST(ShellTruth, AnAnswerKeyOfTheWrongSizeOrJointIsAnError) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  const autorig::Shells shells = autorig::find_shells(mesh);
  EXPECT_THROW(
      autorig::shell_truth(shells, weights(std::vector<std::vector<autorig::Influence>>(7)), 2),
      autorig::Error);
  std::vector<std::vector<autorig::Influence>> w(8, {{5, 1.0f}});
  EXPECT_THROW(autorig::shell_truth(shells, weights(w), 2), autorig::Error);
}

TEST(Evaluate, CountsShellsRigidCorrectFlaggedAndWrongButNotFlagged) {
  const std::vector<autorig::ShellTruth> truth = {
      {0, 1.0}, {1, 0.96}, {2, 0.95}, {3, 0.5}, {4, 0.94}};
  const std::vector<autorig::ShellAssignment> a = {
      assigned(0),        // rigid, correct
      assigned(2, true),  // rigid, wrong, flagged
      assigned(0),        // rigid (0.95 is rigid), wrong, not flagged
      assigned(3, true),  // not rigid, correct, flagged
      assigned(1),        // not rigid, wrong, not flagged
  };
  const autorig::EvalSummary e = autorig::evaluate(truth, a);
  EXPECT_EQ(e.shells, 5u);
  EXPECT_EQ(e.rigid, 3u);
  EXPECT_EQ(e.correct, 2u);
  EXPECT_EQ(e.rigid_correct, 1u);
  EXPECT_EQ(e.flagged, 2u);
  EXPECT_EQ(e.wrong_unflagged, 2u);
}

TEST(ShellTruth, VerticesWithoutTruthAreLeftOutAndAShellOfThemAloneIsNotKnown) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));  // shell 0: vertices 0..7
  add_box(mesh, Vec3(5, 0, 0), Vec3(6, 1, 1));  // shell 1: vertices 8..15
  const autorig::Shells shells = autorig::find_shells(mesh);
  // Vertices 0, 1 and 8..15 had weights that are not finite: the answer key has nothing for them.
  std::vector<std::vector<autorig::Influence>> w(16);
  for (int v = 2; v < 8; ++v) w[v] = {{1, 1.0f}};
  std::vector<std::uint32_t> no_truth = {0, 1};
  for (std::uint32_t v = 8; v < 16; ++v) no_truth.push_back(v);
  const auto truth = autorig::shell_truth(shells, weights(w), 3, no_truth);
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_TRUE(truth[0].known);
  EXPECT_EQ(truth[0].left_out, 2u);
  EXPECT_EQ(truth[0].joint, 1);
  EXPECT_NEAR(truth[0].rigidity, 1.0, 1e-12);
  EXPECT_FALSE(truth[1].known);
  EXPECT_EQ(truth[1].left_out, 8u);
  EXPECT_EQ(truth[1].joint, -1);
  // Evaluation scores the first and leaves the second out of every count.
  const autorig::EvalSummary e =
      autorig::evaluate(truth, {assigned(1), assigned(0)}, std::vector<char>{1, 0});
  EXPECT_EQ(e.shells, 1u);
  EXPECT_EQ(e.unscored, 1u);
  EXPECT_EQ(e.rigid, 1u);
  EXPECT_EQ(e.correct, 1u);
  EXPECT_EQ(e.rigid_moves_right, 1u);
  EXPECT_EQ(e.wrong_unflagged, 0u);
}

TEST(Evaluate, DifferentCountsOfTruthsAndAssignmentsAreAnError) {
  EXPECT_THROW(autorig::evaluate({{0, 1.0}}, {}), autorig::Error);
}

TEST(Evaluate, TheSharedModelsHaveTheRefereesShellAndRigidCounts) {
  if (!shared_models_present())
    GTEST_SKIP() << "no " << shared_models() << ": the shared models are not here";
  // referee.py table: shells and rigid shells per model.
  struct Counts {
    const char* file;
    std::size_t shells, rigid;
  };
  const Counts models[] = {{"Skeleton.glb", 17, 17},
                           {"godot_3DGodotRobot.glb", 42, 32},
                           {"godot_ccdik_robotic_arm.glb", 21, 21},
                           {"godot_platformer_enemy.glb", 13, 0},
                           {"RobotExpressive.glb", 2, 0},
                           {"godot_platformer_robot.glb", 1, 0}};
  for (const Counts& m : models) {
    const autorig::SkinnedFile f = autorig::read_skinned_gltf(shared_models() + "/" + m.file);
    const autorig::Shells shells = autorig::find_shells(f.mesh);
    const auto truth = autorig::shell_truth(shells, f.answer_key, f.rig.skeleton.size());
    std::size_t rigid = 0;
    for (const auto& t : truth) rigid += t.rigidity >= 0.95;
    EXPECT_EQ(truth.size(), m.shells) << m.file;
    EXPECT_EQ(rigid, m.rigid) << m.file;
  }
}

TEST(VertexErrorByRegion, SplitsTheErrorByTheFilesStrongestJointWithBothWeightings) {
  // Five vertices: three the file puts most on joint 0, one it splits evenly between 1 and 2 (the
  // tie goes to the lower joint: 1), one without truth (NaN error). The new weights move some of
  // region 0 to joints 1 and 2.
  const autorig::Weights file = weights(
      {{{0, 1.0f}}, {{0, 0.75f}, {1, 0.25f}}, {{0, 1.0f}}, {{1, 0.5f}, {2, 0.5f}}, {{2, 1.0f}}});
  const autorig::Weights fresh = weights({{{0, 0.5f}, {1, 0.5f}},
                                          {{0, 0.75f}, {1, 0.25f}},
                                          {{0, 0.8f}, {2, 0.2f}},
                                          {{1, 1.0f}},
                                          {{2, 1.0f}}});
  const std::vector<double> errors{0.3, 0.0, 0.0, 0.1, std::nan("")};
  const auto regions = autorig::vertex_error_by_region(file, fresh, errors);
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_EQ(regions[0].joint, 0);
  EXPECT_EQ(regions[0].vertices, 3u);
  EXPECT_DOUBLE_EQ(regions[0].share, 0.75);
  EXPECT_DOUBLE_EQ(regions[0].mean, 0.1);
  ASSERT_EQ(regions[0].splits.size(), 3u);
  EXPECT_EQ(regions[0].splits[0].joint, 0) << "the largest difference first";
  EXPECT_NEAR(regions[0].splits[0].file, 2.75 / 3, 1e-6);
  EXPECT_NEAR(regions[0].splits[0].fresh, 2.05 / 3, 1e-6);
  EXPECT_EQ(regions[0].splits[1].joint, 1);
  EXPECT_EQ(regions[0].splits[2].joint, 2);
  EXPECT_NEAR(regions[0].splits[2].file, 0.0, 1e-12);
  EXPECT_EQ(autorig::vertex_error_by_region(file, fresh, errors, 1)[0].splits.size(), 1u);
  EXPECT_EQ(regions[1].joint, 1) << "the tie between 1 and 2 goes to the lower joint";
  EXPECT_EQ(regions[1].vertices, 1u) << "the vertex without truth is not counted";
  EXPECT_DOUBLE_EQ(regions[1].share, 0.25);
  EXPECT_DOUBLE_EQ(regions[1].p95, 0.1);
  EXPECT_THROW(autorig::vertex_error_by_region(file, fresh, {0.1}), autorig::Error);
}
