// Overrides: the file format, keys that survive renumbering and re-split seams, unmatched
// overrides reported, unknown joints and broken files as errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "framework/error.h"
#include "rigid_test_helpers.h"
#include "skinning/overrides.h"

using namespace rigid_test;
using autorig::Error;

namespace {

autorig::Skeleton chain3() {
  return skeleton(
      {{"A", "", Vec3(0, 0, 0)}, {"B", "A", Vec3(0, 10, 0)}, {"C", "B", Vec3(0, 20, 0)}});
}

// Two pieces: A's link and a split box near B (the one a rigger fixes).
Mesh two_pieces() {
  Mesh mesh;
  add_box(mesh, Vec3(-1, 1, -1), Vec3(1, 9, 1));
  add_split_box(mesh, Vec3(2, 9, -1), Vec3(4, 11, 1));
  return mesh;
}

std::string override_file(const autorig::ShellKey& key, const std::string& joint,
                          const std::string& name) {
  return temp_file(
      name,
      fmt::format(
          R"({{"overrides": [{{"shell": {{"center": [{:.17g}, {:.17g}, {:.17g}], "vertices": {}}},
                                       "joint": "{}", "note": "the guard"}}]}})",
          key.center.x(), key.center.y(), key.center.z(), key.welded_vertices, joint));
}

// The same mesh with its vertices in another order (faces renumbered to match).
Mesh renumbered(const Mesh& mesh) {
  std::vector<std::uint32_t> order(mesh.vertex_count());
  std::iota(order.begin(), order.end(), 0u);
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 5, order.end());
  std::vector<std::uint32_t> new_index(order.size());
  Mesh out;
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    new_index[order[i]] = i;
    out.positions.push_back(mesh.positions[order[i]]);
  }
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    std::vector<std::uint32_t> face;
    for (std::uint32_t k = mesh.face_start[f]; k < mesh.face_start[f + 1]; ++k)
      face.push_back(new_index[mesh.face_vertices[k]]);
    out.add_face(face.data(), face.size());
  }
  return out;
}

}  // namespace

TEST(ShellKey, IsTheCentreOfTheWeldedPositionsAndTheirCount) {
  const Mesh mesh = two_pieces();
  const autorig::Shells shells = autorig::find_shells(mesh);
  const autorig::ShellKey key = autorig::shell_key(mesh, shells, 1);
  EXPECT_EQ(shells.size(1), 24u);
  EXPECT_EQ(key.welded_vertices, 8u);
  EXPECT_NEAR((key.center - Vec3(3, 10, 0)).norm(), 0, 1e-6);
}

TEST(Overrides, AnOverrideSetsTheShellsJointAndMarksItOverridden) {
  const Mesh mesh = two_pieces();
  const autorig::Skeleton sk = chain3();
  const auto chains = hierarchy_chains(sk);
  StrategyRun fit = run(autorig::rigid_bone_fit, mesh, sk, chains);
  const std::string path = override_file(autorig::shell_key(mesh, fit.shells, 1), "C", "set.json");
  const autorig::OverrideSet set = autorig::load_overrides(path);
  ASSERT_EQ(set.overrides.size(), 1u);
  EXPECT_EQ(set.overrides[0].note, "the guard");
  EXPECT_EQ(set.overrides[0].pointer, "/overrides/0");
  const autorig::RigidInput input{mesh, fit.shells, sk, chains};
  const std::vector<std::string> unmatched = autorig::apply_overrides(set, input, fit.shell);
  EXPECT_TRUE(unmatched.empty());
  EXPECT_EQ(fit.joint(1), "C");
  EXPECT_TRUE(fit.shell[1].overridden);
  EXPECT_FALSE(fit.shell[1].flagged);
  EXPECT_EQ(fit.shell[1].confidence, 1.0);
  EXPECT_NE(fit.shell[1].reason.find("the guard"), std::string::npos);
  EXPECT_FALSE(fit.shell[0].overridden);
}

TEST(Overrides, SurviveRenumberedVerticesAndResplitSeams) {
  const Mesh original = two_pieces();
  const autorig::Skeleton sk = chain3();
  const auto chains = hierarchy_chains(sk);
  const autorig::Shells shells = autorig::find_shells(original);
  const std::string path =
      override_file(autorig::shell_key(original, shells, 1), "C", "renumber.json");
  const autorig::OverrideSet set = autorig::load_overrides(path);

  // A re-export: vertex order changed, and the split box re-split (written as shared corners).
  Mesh reexport;
  add_split_box(reexport, Vec3(-1, 1, -1), Vec3(1, 9, 1));  // the link now split
  add_box(reexport, Vec3(2, 9, -1), Vec3(4, 11, 1));        // the guard now with shared corners
  reexport = renumbered(reexport);
  StrategyRun fit = run(autorig::rigid_bone_fit, reexport, sk, chains);
  ASSERT_EQ(fit.shells.count(), 2u);
  const autorig::RigidInput input{reexport, fit.shells, sk, chains};
  EXPECT_TRUE(autorig::apply_overrides(set, input, fit.shell).empty());
  std::size_t overridden = 0;
  for (std::size_t s = 0; s < fit.shells.count(); ++s)
    if (fit.shell[s].overridden) {
      ++overridden;
      EXPECT_EQ(fit.joint(s), "C");
      EXPECT_NEAR((autorig::shell_key(reexport, fit.shells, s).center - Vec3(3, 10, 0)).norm(), 0,
                  1e-5);
    }
  EXPECT_EQ(overridden, 1u);
}

TEST(Overrides, AnOverrideThatMatchesNoShellIsReportedAndChangesNothing) {
  const Mesh mesh = two_pieces();
  const autorig::Skeleton sk = chain3();
  const auto chains = hierarchy_chains(sk);
  StrategyRun fit = run(autorig::rigid_bone_fit, mesh, sk, chains);
  const auto before = fit.shell;
  autorig::ShellKey wrong = autorig::shell_key(mesh, fit.shells, 1);
  wrong.welded_vertices = 9;  // no shell has nine
  const autorig::OverrideSet set =
      autorig::load_overrides(override_file(wrong, "C", "unmatched.json"));
  const autorig::RigidInput input{mesh, fit.shells, sk, chains};
  const std::vector<std::string> unmatched = autorig::apply_overrides(set, input, fit.shell);
  ASSERT_EQ(unmatched.size(), 1u);
  EXPECT_NE(unmatched[0].find("/overrides/0"), std::string::npos) << unmatched[0];
  EXPECT_NE(unmatched[0].find("matches no shell"), std::string::npos) << unmatched[0];
  for (std::size_t s = 0; s < fit.shell.size(); ++s) EXPECT_EQ(fit.shell[s].joint, before[s].joint);
}

TEST(Overrides, AnUnknownJointIsAnErrorThatSuggestsTheClosestName) {
  const Mesh mesh = two_pieces();
  const autorig::Skeleton sk = skeleton(
      {{"arm_L_shoulder", "", Vec3(0, 0, 0)}, {"arm_L_elbow", "arm_L_shoulder", Vec3(0, 10, 0)}});
  const auto chains = hierarchy_chains(sk);
  StrategyRun fit = run(autorig::rigid_bone_fit, mesh, sk, chains);
  const auto before = fit.shell;
  const autorig::OverrideSet set = autorig::load_overrides(
      override_file(autorig::shell_key(mesh, fit.shells, 1), "arm_L_elbw", "unknown.json"));
  const autorig::RigidInput input{mesh, fit.shells, sk, chains};
  try {
    autorig::apply_overrides(set, input, fit.shell);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.pointer(), "/overrides/0/joint");
    EXPECT_NE(e.message().find("arm_L_elbow"), std::string::npos) << e.message();
  }
  for (std::size_t s = 0; s < fit.shell.size(); ++s) EXPECT_FALSE(fit.shell[s].overridden);
}

TEST(Overrides, BrokenJsonIsAnErrorWithLineAndColumn) {
  const std::string path =
      temp_file("broken.json",
                "{\"overrides\": [\n  {\"shell\": {\"center\": [1, 2, 3] \"vertices\": 8}}\n]}\n");
  try {
    autorig::load_overrides(path);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 2);
    EXPECT_GT(e.column(), 0);
  }
}

TEST(Overrides, WrongShapesAreErrorsThatSayWhere) {
  struct Case {
    const char* text;
    const char* pointer;
    const char* words;
  };
  const Case cases[] = {
      {R"({"overides": []})", "", "did you mean 'overrides'"},
      {R"({"overrides": {}})", "/overrides", "list"},
      {R"({"overrides": [{"joint": "A"}]})", "/overrides/0", "shell"},
      {R"({"overrides": [{"shell": {"center": [1, 2], "vertices": 3}, "joint": "A"}]})",
       "/overrides/0/shell/center", "three"},
      {R"({"overrides": [{"shell": {"center": [1, 2, 3], "vertices": 0}, "joint": "A"}]})",
       "/overrides/0/shell/vertices", "positive"},
      {R"({"overrides": [{"shell": {"center": [1, 2, 3], "vertices": 4}, "joint": 7}]})",
       "/overrides/0/joint", "name"},
      {R"({"overrides": [{"shell": {"center": [1, 2, 3], "vertices": 4}, "joint": "A", "nite": "x"}]})",
       "/overrides/0", "note"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = temp_file("shape" + std::to_string(i++) + ".json", c.text);
    try {
      autorig::load_overrides(path);
      ADD_FAILURE() << "expected an Error for " << c.text;
    } catch (const Error& e) {
      EXPECT_EQ(e.pointer(), c.pointer) << c.text;
      EXPECT_NE(e.message().find(c.words), std::string::npos) << c.text << ": " << e.message();
    }
  }
}

TEST(Overrides, AMissingFileIsAnError) {
  EXPECT_THROW(autorig::load_overrides("/nonexistent/overrides.json"), Error);
}
