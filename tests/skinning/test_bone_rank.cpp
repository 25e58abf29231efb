// bone_rank and the default `auto` on shells the tests make: a ball centred on a joint is
// equivalent and goes to the side the rig convention names; joints that do not deform take
// nothing; the features do not depend on the model's scale; the output covers every shell; `auto`
// picks bone_fit for a template's rig and bone_rank for an imported one.
#include <gtest/gtest.h>

#include <stdexcept>

#include "rigid_test_helpers.h"
#include "skinning/bone_rank_model.h"
#include "skinning/parallel.h"
#include "skinning/rank_features.h"
#include "skinning/rigid.h"

using namespace rigid_test;
using autorig::BallSide;
using autorig::rigid_bone_rank;

namespace {

autorig::Skeleton straight_chain(const std::string& module = "") {
  return skeleton({{"A", "", Vec3(0, 0, 0), module},
                   {"B", "A", Vec3(0, 10, 0), module},
                   {"C", "B", Vec3(0, 20, 0), module}});
}

StrategyRun run_with(const Mesh& mesh, const autorig::Skeleton& sk,
                     const autorig::RigidOptions& options) {
  StrategyRun r;
  r.skeleton = &sk;
  r.shells = autorig::find_shells(mesh);
  const autorig::ChainSet chains = hierarchy_chains(sk);
  r.shell = rigid_bone_rank({mesh, r.shells, sk, chains}, options);
  return r;
}

}  // namespace

TEST(BoneRank, ABallCentredOnAJointIsEquivalentAndGoesToTheConventionsSide) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_sphere(mesh, Vec3(0, 10, 0), 1.5, 16, 24);
  autorig::RigidOptions parent, child;
  parent.ball_side = BallSide::parent;
  child.ball_side = BallSide::child;
  const StrategyRun p = run_with(mesh, sk, parent), c = run_with(mesh, sk, child);
  EXPECT_TRUE(p.shell[0].equivalent) << p.shell[0].reason;
  EXPECT_EQ(p.joint(0), "A") << p.shell[0].reason;
  EXPECT_EQ(c.joint(0), "B") << c.shell[0].reason;
  EXPECT_EQ(p.candidate(0, 1), "B");
  EXPECT_NE(p.shell[0].reason.find("move it the same"), std::string::npos) << p.shell[0].reason;
  EXPECT_DOUBLE_EQ(p.shell[0].confidence, c.shell[0].confidence);
}

TEST(BoneRank, ABoxAcrossAJointIsNotABall) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 8, -1), Vec3(1, 12, 1));
  const StrategyRun r = run_with(mesh, sk, {});
  EXPECT_FALSE(r.shell[0].equivalent) << r.shell[0].reason;
}

TEST(BoneRank, APieceAlongABoneGoesToItAndAJointThatDoesNotDeformTakesNothing) {
  autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 2, -1), Vec3(1, 8, 1));    // along A's bone
  add_box(mesh, Vec3(-1, 12, -1), Vec3(1, 18, 1));  // along B's bone
  const StrategyRun r = run_with(mesh, sk, {});
  EXPECT_EQ(r.joint(0), "A") << r.shell[0].reason;
  EXPECT_EQ(r.joint(1), "B") << r.shell[1].reason;
  sk[0].deform = false;
  const StrategyRun off = run_with(mesh, sk, {});
  for (const auto& a : off.shell) {
    EXPECT_NE(a.joint, 0) << a.reason;
    for (int c : a.candidates) EXPECT_NE(c, 0);
  }
}

TEST(BoneRank, TheFeaturesAndTheChoiceDoNotDependOnTheModelsScale) {
  Mesh small, big;
  add_box(small, Vec3(-1, 2, -1), Vec3(1, 8, 1));
  add_sphere(small, Vec3(0, 10, 0), 1.5);
  add_box(small, Vec3(-1, 21, -1), Vec3(1, 26, 1));
  for (const Vec3f& p : small.positions) add_vertex(big, (100 * p).cast<double>());
  big.face_start = small.face_start;
  big.face_vertices = small.face_vertices;
  const autorig::Skeleton sk = straight_chain(), sk100 = [] {
    autorig::Skeleton s = straight_chain();
    for (std::size_t j = 0; j < s.size(); ++j) s[j].position *= 100;
    return s;
  }();
  const StrategyRun a = run_with(small, sk, {}), b = run_with(big, sk100, {});
  ASSERT_EQ(a.shell.size(), b.shell.size());
  for (std::size_t s = 0; s < a.shell.size(); ++s) {
    EXPECT_EQ(a.joint(s), b.joint(s));
    // The mesh is stored in floats: a feature on a tree's threshold may round to either side.
    EXPECT_NEAR(a.shell[s].confidence, b.shell[s].confidence, 0.02);
  }
}

TEST(BoneRank, EveryShellGetsAJointAConfidenceAndTwoCandidates) {
  const autorig::Skeleton sk = straight_chain();
  Mesh mesh;
  for (int i = 0; i < 12; ++i) add_box(mesh, Vec3(-1 + i, 2 * i, -1), Vec3(i, 2 * i + 1.5, 1));
  const StrategyRun r = run_with(mesh, sk, {});
  ASSERT_EQ(r.shell.size(), 12u);
  for (const auto& a : r.shell) {
    EXPECT_GE(a.joint, 0);
    EXPECT_GE(a.confidence, 0.0);
    EXPECT_LE(a.confidence, 1.0);
    EXPECT_GE(a.candidates.size(), 2u);
    EXPECT_EQ(a.candidates.size(), a.candidate_scores.size());
    EXPECT_EQ(a.candidates.front(), a.joint);
    EXPECT_EQ(a.flagged, a.confidence < autorig::RigidOptions{}.review_threshold);
  }
  autorig::Skeleton none;
  const StrategyRun empty = run_with(mesh, none, {});
  for (const auto& a : empty.shell) {
    EXPECT_EQ(a.joint, -1);
    EXPECT_TRUE(a.flagged);
  }
}

TEST(BoneRank, AutoUsesBoneFitOnATemplatesRigAndBoneRankOnAnImportedOne) {
  Mesh mesh;
  add_sphere(mesh, Vec3(0, 10, 0), 1.5);
  add_box(mesh, Vec3(-1, 12, -1), Vec3(1, 18, 1));
  const autorig::Skeleton imported = straight_chain(), made = straight_chain("spine_C");
  EXPECT_FALSE(autorig::built_from_template(imported));
  EXPECT_TRUE(autorig::built_from_template(made));
  const auto same = [](const StrategyRun& x, const StrategyRun& y) {
    for (std::size_t s = 0; s < x.shell.size(); ++s)
      if (x.shell[s].joint != y.shell[s].joint || x.shell[s].reason != y.shell[s].reason)
        return false;
    return true;
  };
  EXPECT_TRUE(same(run(autorig::rigid_auto, mesh, made, hierarchy_chains(made)),
                   run(autorig::rigid_bone_fit, mesh, made, hierarchy_chains(made))));
  EXPECT_TRUE(same(run(autorig::rigid_auto, mesh, imported, hierarchy_chains(imported)),
                   run(rigid_bone_rank, mesh, imported, hierarchy_chains(imported))));
}

TEST(BoneRank, TheShippedModelHasTreesAndACalibrationThatRisesWithTheProbability) {
  const autorig::bone_rank::Parameters& p = autorig::bone_rank::shipped_parameters();
  EXPECT_GT(p.candidate.roots.size(), 10u);
  EXPECT_GT(p.calibration_scale, 0.0);
  EXPECT_LT(autorig::bone_rank::calibrated(0.3, p), autorig::bone_rank::calibrated(0.9, p));
}

TEST(ParallelRanges, CoversEveryIndexOnceAndPassesAnExceptionToTheCaller) {
  std::vector<int> seen(5000, 0);
  autorig::parallel_ranges(seen.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) ++seen[i];
  });
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_THROW(autorig::parallel_ranges(5000,
                                        [&](std::size_t, std::size_t e) {
                                          if (e == 5000) throw std::runtime_error("last range");
                                        }),
               std::runtime_error);
}
