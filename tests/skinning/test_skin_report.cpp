// The weights JSON and the per-shell report: sparse per joint, 0-based input order, names,
// every shell's fields, the summary and the flagged list; the same bytes for the same input.
#include <gtest/gtest.h>

#include "rigid_test_helpers.h"
#include "skinning/overrides.h"
#include "skinning/skin_report.h"

using namespace rigid_test;

namespace {

autorig::Skeleton chain3() {
  return skeleton(
      {{"A", "", Vec3(0, 0, 0)}, {"B", "A", Vec3(0, 10, 0)}, {"C", "B", Vec3(0, 20, 0)}});
}

}  // namespace

TEST(WeightsJson, IsSparsePerJointInInputVertexOrderWithNames) {
  const autorig::Skeleton sk = chain3();
  const autorig::Weights w = autorig::Weights::rigid({2, 0, 2, -1, 0});
  const auto j = autorig::weights_to_json(sk, w);
  EXPECT_EQ(j["format"], "autorig-weights");
  EXPECT_EQ(j["vertex_count"], 5);
  ASSERT_EQ(j["joints"].size(), 3u);
  EXPECT_EQ(j["joints"][0]["joint"], "A");
  EXPECT_EQ(j["joints"][0]["vertices"], nlohmann::ordered_json({1, 4}));
  EXPECT_EQ(j["joints"][0]["weights"], nlohmann::ordered_json({1.0, 1.0}));
  EXPECT_TRUE(j["joints"][1]["vertices"].empty());
  EXPECT_EQ(j["joints"][2]["vertices"], nlohmann::ordered_json({0, 2}));
}

TEST(WeightsJson, SmoothWeightsKeepTheirDecimals) {
  const autorig::Skeleton sk = chain3();
  autorig::Weights w;
  w.start = {0, 2};
  w.influences = {{0, 0.3f}, {1, 0.7f}};
  const std::string text = autorig::weights_to_json(sk, w).dump();
  EXPECT_NE(text.find("[0.3]"), std::string::npos) << text;
  EXPECT_NE(text.find("[0.7]"), std::string::npos) << text;
}

TEST(ShellReport, ListsEveryShellWithItsKeyJointConfidenceReasonAndCandidates) {
  const autorig::Skeleton sk = chain3();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9, 1));
  add_split_box(mesh, Vec3(-1, 14, 3), Vec3(1, 16, 5));
  const auto chains = hierarchy_chains(sk);
  const StrategyRun fit =
      run(autorig::rigid_bone_fit, mesh, sk, chains, 1.01);  // everything flagged
  const autorig::RigidInput input{mesh, fit.shells, sk, chains};
  const auto j = autorig::shell_report_to_json(input, fit.shell, "bone_fit");
  EXPECT_EQ(j["format"], "autorig-shell-report");
  EXPECT_EQ(j["strategy"], "bone_fit");
  EXPECT_EQ(j["summary"]["shells"], 2);
  EXPECT_EQ(j["summary"]["flagged"], 2);
  ASSERT_EQ(j["shells"].size(), 2u);
  const auto& s1 = j["shells"][1];
  EXPECT_EQ(s1["id"], 1);
  EXPECT_EQ(s1["vertices"], 24);
  EXPECT_EQ(s1["welded_vertices"], 8);
  const autorig::ShellKey key = autorig::shell_key(mesh, fit.shells, 1);
  EXPECT_EQ(s1["center"][1].get<double>(), key.center.y());
  EXPECT_EQ(s1["joint"], fit.joint(1));
  EXPECT_EQ(s1["confidence"].get<double>(), fit.shell[1].confidence);
  EXPECT_EQ(s1["reason"], fit.shell[1].reason);
  ASSERT_GE(s1["candidates"].size(), 2u);
  EXPECT_EQ(s1["candidates"][0]["joint"], fit.joint(1));
  EXPECT_TRUE(s1["candidates"][0]["distance"].is_number());
  EXPECT_TRUE(s1["flagged"].get<bool>());
  EXPECT_FALSE(s1["overridden"].get<bool>());
  ASSERT_EQ(j["flagged"].size(), 2u);
  EXPECT_EQ(j["flagged"][1]["id"], 1);
  EXPECT_EQ(j["flagged"][1]["candidates"].size(), 2u);
}

TEST(ShellReport, TheSameInputGivesTheSameText) {
  const autorig::Skeleton sk = chain3();
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9, 1));
  add_sphere(mesh, Vec3(0, 10, 0), 1.2);
  const auto chains = hierarchy_chains(sk);
  auto text = [&] {
    const StrategyRun fit = run(autorig::rigid_bone_fit, mesh, sk, chains);
    const autorig::RigidInput input{mesh, fit.shells, sk, chains};
    return autorig::shell_report_to_json(input, fit.shell, "bone_fit").dump(2) +
           autorig::weights_to_json(
               sk, autorig::Weights::rigid(autorig::joints_per_vertex(input, fit.shell)))
               .dump(2);
  };
  EXPECT_EQ(text(), text());
}

namespace {

// `count` boxes of 8 vertices along x (box k from (10k, 0, 0) to (10k + 1, 2, 4)), each a shell,
// skinned to chain3 with every shell but the last `count - flagged` flagged.
struct SummaryCase {
  Mesh mesh;
  autorig::Rig rig;
  autorig::RigidSkinResult result;
};

SummaryCase summary_case(std::size_t count, std::size_t flagged, const std::string& rig_name) {
  SummaryCase c;
  c.mesh.file = "|m|mShape";
  for (std::size_t k = 0; k < count; ++k)
    add_box(c.mesh, Vec3(10.0 * static_cast<double>(k), 0, 0),
            Vec3(10.0 * static_cast<double>(k) + 1, 2, 4));
  c.rig.name = rig_name;
  c.rig.skeleton = chain3();
  c.rig.chains = hierarchy_chains(c.rig.skeleton);
  c.result.strategy = "bone_fit";
  c.result.shells = autorig::find_shells(c.mesh);
  c.result.assignments.resize(c.result.shells.count());
  for (std::size_t k = 0; k < c.result.assignments.size(); ++k) {
    autorig::ShellAssignment& a = c.result.assignments[k];
    a.joint = 0;
    a.candidates = {0, 1, 2};
    a.confidence = 0.125;
    a.reason = "near tie";
    a.flagged = k < flagged;
  }
  return c;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1)
    out.push_back(text.substr(begin, end - begin));
  return out;
}

}  // namespace

TEST(SkinSummary, ListsTheFirstFortyFlaggedShellsWithTheirKeysJointsAndCandidates) {
  SummaryCase c = summary_case(50, 42, "brachur");
  c.result.assignments[1].joint = -1;  // a shell without a joint or candidates
  c.result.assignments[1].candidates.clear();
  c.result.assignments[1].reason.clear();
  c.result.assignments[45].overridden = true;
  const std::string text = autorig::skin_summary(c.mesh.file, c.mesh, c.rig, c.result);
  const std::vector<std::string> lines = lines_of(text);
  ASSERT_EQ(lines.size(), 3u + autorig::summary_flagged_listed + 1u) << text;
  EXPECT_EQ(lines[0],
            "skinned |m|mShape: 400 vertices, 50 shells, 3 joints (brachur), strategy "
            "bone_fit");
  EXPECT_EQ(lines[1], "1 shell set by overrides");
  EXPECT_EQ(lines[2], "42 shells flagged for review:");
  EXPECT_EQ(lines[3],
            "  shell 0 (8 welded vertices, centre [0.5, 1, 2]): A (confidence 0.12); candidates "
            "A, B: near tie");
  EXPECT_EQ(lines[4],
            "  shell 1 (8 welded vertices, centre [10.5, 1, 2]): (none) (confidence 0.12); "
            "candidates none");
  EXPECT_EQ(lines.back(), "  ... and 2 more (the report lists every shell)");
  EXPECT_EQ(autorig::summary_flagged_listed, 40u);
}

TEST(SkinSummary, WithoutARigNameAndNothingFlaggedIsTwoLines) {
  const SummaryCase c = summary_case(50, 0, "");
  EXPECT_EQ(autorig::skin_summary(c.mesh.file, c.mesh, c.rig, c.result),
            "skinned |m|mShape: 400 vertices, 50 shells, 3 joints, strategy bone_fit\n"
            "no shell flagged for review\n");
}
