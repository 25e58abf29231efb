// The skinning commands as a user meets them: `skin` (re-skinning a glTF, or a mesh to a rig),
// `rig`, `eval`, `shells`; their outputs, exit codes and messages. The fixtures are made here: two
// boxes on a three-joint chain written as a skinned .glb byte by byte (so the weights can be
// anything while the geometry stays the same), small OBJ files around the Brachur skeleton, broken
// meshes; where make_example was built beside autorig, its creature too. The real models in
// ../shared/models are scored where that folder is present.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// ---- fixtures
// ------------------------------------------------------------------------------------

struct Box {
  std::array<float, 3> low, high;
};

// Each box as 6 faces of 4 vertices of their own (hard edges split, as exporters do): 24 vertices
// that weld into 8.
void add_box(const Box& box, std::vector<std::array<float, 3>>& positions,
             std::vector<std::uint16_t>& triangles) {
  auto corner = [&](int bits) {
    return std::array<float, 3>{(bits & 1) ? box.high[0] : box.low[0],
                                (bits & 2) ? box.high[1] : box.low[1],
                                (bits & 4) ? box.high[2] : box.low[2]};
  };
  static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& face : faces) {
    auto first = static_cast<std::uint16_t>(positions.size());
    for (int c : face) positions.push_back(corner(c));
    for (int k : {0, 1, 2, 0, 2, 3}) triangles.push_back(static_cast<std::uint16_t>(first + k));
  }
}

// Two boxes along a three-joint chain j0 (0,0,0) -> j1 (0,1,0) -> j2 (0,2,0): box 0 from just above
// j0 toward j1, box 1 from just above j1 toward j2.
struct TwoBoxes {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::uint16_t> triangles;
};

TwoBoxes two_boxes() {
  TwoBoxes out;
  add_box({{-0.2f, 0.05f, -0.2f}, {0.2f, 0.8f, 0.2f}}, out.positions, out.triangles);
  add_box({{-0.15f, 1.05f, -0.15f}, {0.15f, 1.8f, 0.15f}}, out.positions, out.triangles);
  return out;
}

struct VertexWeights {
  std::array<std::uint16_t, 4> joints{};
  std::array<float, 4> weights{};
};

void append(std::string& bin, const void* data, std::size_t size) {
  bin.append(static_cast<const char*>(data), size);
  bin.append((4 - bin.size() % 4) % 4, '\0');
}

// A skinned GLB of the two boxes with the given weights, every byte laid out here.
std::string two_boxes_glb(const std::vector<VertexWeights>& weights) {
  TwoBoxes boxes = two_boxes();
  std::string bin;
  json views = json::array();
  auto view = [&](const void* data, std::size_t size, int target) {
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (target) v["target"] = target;
    append(bin, data, size);
    views.push_back(v);
    return views.size() - 1;
  };
  std::vector<std::array<std::uint16_t, 4>> joints;
  std::vector<std::array<float, 4>> amounts;
  for (const VertexWeights& w : weights) {
    joints.push_back(w.joints);
    amounts.push_back(w.weights);
  }
  const float ibm[3][16] = {
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1},
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -2, 0, 1},
  };
  const std::size_t n = boxes.positions.size();
  auto positions = view(boxes.positions.data(), n * 12, 34962);
  auto joint_view = view(joints.data(), n * 8, 34962);
  auto weight_view = view(amounts.data(), n * 16, 34962);
  auto index_view = view(boxes.triangles.data(), boxes.triangles.size() * 2, 34963);
  auto ibm_view = view(ibm, sizeof ibm, 0);
  json doc = {
      {"asset", {{"version", "2.0"}, {"generator", "test_skin_cli"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 3}}}}},
      {"nodes",
       {{{"name", "j0"}, {"children", {1}}},
        {{"name", "j1"}, {"translation", {0, 1, 0}}, {"children", {2}}},
        {{"name", "j2"}, {"translation", {0, 1, 0}}},
        {{"name", "boxes"}, {"mesh", 0}, {"skin", 0}}}},
      {"skins", {{{"joints", {0, 1, 2}}, {"inverseBindMatrices", 4}, {"skeleton", 0}}}},
      {"meshes",
       {{{"name", "boxes"},
         {"primitives",
          {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}},
            {"indices", 3},
            {"mode", 4}}}}}}},
      {"accessors",
       {{{"bufferView", positions},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"},
         {"min", {-0.2, 0.05, -0.2}},
         {"max", {0.2, 1.8, 0.2}}},
        {{"bufferView", joint_view}, {"componentType", 5123}, {"count", n}, {"type", "VEC4"}},
        {{"bufferView", weight_view}, {"componentType", 5126}, {"count", n}, {"type", "VEC4"}},
        {{"bufferView", index_view},
         {"componentType", 5123},
         {"count", boxes.triangles.size()},
         {"type", "SCALAR"}},
        {{"bufferView", ibm_view}, {"componentType", 5126}, {"count", 3}, {"type", "MAT4"}}}},
      {"bufferViews", views},
      {"buffers", {{{"byteLength", bin.size()}}}},
  };
  std::string text = doc.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  auto u32 = [](std::uint32_t v) {
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
    return s;
  };
  std::string glb =
      "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  glb += u32(static_cast<std::uint32_t>(text.size())) + "JSON" + text;
  glb += u32(static_cast<std::uint32_t>(bin.size())) + std::string("BIN\0", 4) + bin;
  return glb;
}

// The true weights: box 0 on j0, box 1 on j1.
std::vector<VertexWeights> true_weights() {
  std::vector<VertexWeights> out(48);
  for (std::size_t v = 0; v < out.size(); ++v)
    out[v] = {{static_cast<std::uint16_t>(v < 24 ? 0 : 1), 0, 0, 0}, {1, 0, 0, 0}};
  return out;
}

// Weights with nothing to do with the shells: two joints per vertex, varying from vertex to vertex.
std::vector<VertexWeights> scrambled_weights() {
  std::vector<VertexWeights> out(48);
  std::uint32_t state = 12345;
  for (VertexWeights& w : out) {
    state = state * 1103515245u + 12345u;
    auto a = static_cast<std::uint16_t>((state >> 16) % 3),
         b = static_cast<std::uint16_t>((a + 1) % 3);
    float share = 0.5f + static_cast<float>((state >> 8) % 50) / 100.0f;
    w = {{a, b, 0, 0}, {share, 1 - share, 0, 0}};
  }
  return out;
}

// An OBJ of boxes around two Brachur bones: the lower spine and the left shin, hard edges split.
std::string brachur_boxes_obj() {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::uint16_t> triangles;
  add_box({{-3, 113, -7}, {3, 122, 1}}, positions, triangles);
  add_box({{10, 15, -3}, {16, 55, 3}}, positions, triangles);
  std::string out = "# two boxes around Brachur's spine_C_1 and leg_L_knee\no boxes\n";
  for (const auto& p : positions)
    out += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) +
           "\n";
  for (std::size_t i = 0; i < triangles.size(); i += 3)
    out += "f " + std::to_string(triangles[i] + 1) + " " + std::to_string(triangles[i + 1] + 1) +
           " " + std::to_string(triangles[i + 2] + 1) + "\n";
  return out;
}

std::string brachur_template() {
  return source_path("configs/brachur.json").string();
}
std::string brachur_guides() {
  return source_path("configs/brachur.guides.json").string();
}

// Every regular file under `dir` whose name is not the runner's capture files.
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) out.push_back(entry.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The lines of `text` that contain `part`.
std::size_t lines_with(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    count += line.find(part) != std::string::npos ? 1 : 0;
  return count;
}

// "correct a/b  rigid correct c/d" from `eval` or the referee, or "" when absent.
std::string figures(const std::string& text) {
  std::smatch m;
  static const std::regex pattern("correct [0-9]+/[0-9]+  rigid correct [0-9]+/[0-9]+");
  return std::regex_search(text, m, pattern) ? m.str() : "";
}

// "/236  rigid correct" as the referee prints a count of shells that are all rigid.
std::string fmt_shells(std::size_t shells) {
  return "/" + std::to_string(shells) + "  rigid correct ";
}

fs::path make_example_binary() {
  return fs::path(AUTORIG_CLI).parent_path() / "make_example";
}

bool referee_available() {
  return fs::exists(fs::path(AUTORIG_SHARED_DIR) / "referee" / "referee.py") &&
         std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

// Runs the referee's `what` (score, deform) on a re-skinned copy and returns what it printed.
std::string run_referee(const std::string& what, const fs::path& original,
                        const fs::path& reskinned, const fs::path& dir,
                        const std::string& extra = "") {
  fs::path out = dir / "referee.out";
  std::string command = "/usr/bin/python3 '" +
                        (fs::path(AUTORIG_SHARED_DIR) / "referee" / "referee.py").string() + "' " +
                        what + " '" + original.string() + "' '" + reskinned.string() + "' " +
                        extra + " >'" + out.string() + "' 2>&1";
  int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << read_file(out);
  return read_file(out);
}

std::string referee_score(const fs::path& original, const fs::path& reskinned,
                          const fs::path& dir) {
  return run_referee("score", original, reskinned, dir);
}

// ---- re-skinning a glTF
// ----------------------------------------------------------------------------

// Skins `weights`' version of the two boxes, always from the same path (the report names its
// input), with `extra` options, and returns the output glb and report.
std::pair<std::string, std::string> reskin(const fs::path& dir,
                                           const std::vector<VertexWeights>& weights,
                                           const std::vector<std::string>& extra = {}) {
  write_file(dir / "in.glb", two_boxes_glb(weights));
  std::vector<std::string> args = {"skin",     (dir / "in.glb").string(),
                                   "-o",       (dir / "out.glb").string(),
                                   "--report", (dir / "report.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  CliRun run = run_cli(args, dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::pair<std::string, std::string> out{read_file(dir / "out.glb"),
                                          read_file(dir / "report.json")};
  fs::remove(dir / "out.glb");
  fs::remove(dir / "report.json");
  return out;
}

TEST(SkinGltf, GivesTheSameFilesWhateverWeightsTheInputHad) {
  fs::path dir = fresh_test_dir();
  auto from_true = reskin(dir, true_weights());
  auto from_scrambled = reskin(dir, scrambled_weights());
  EXPECT_EQ(from_true.first.substr(0, 4), "glTF");
  EXPECT_TRUE(from_true.first == from_scrambled.first)
      << "the re-skinned glb depends on the input's weights";
  EXPECT_EQ(from_true.second, from_scrambled.second) << "the report depends on the input's weights";
}

TEST(SkinGltf, GivesTheSameFilesWhateverWeightsWithEveryStrategy) {
  fs::path dir = fresh_test_dir();
  for (const char* strategy : {"nearest_center", "u_direction"}) {
    auto from_true = reskin(dir, true_weights(), {"--strategy", strategy});
    auto from_scrambled = reskin(dir, scrambled_weights(), {"--strategy", strategy});
    EXPECT_TRUE(from_true.first == from_scrambled.first) << strategy;
    EXPECT_EQ(from_true.second, from_scrambled.second) << strategy;
  }
}

TEST(SkinGltf, TakesTheBallConventionAndRefusesAnUnknownOne) {
  fs::path dir = fresh_test_dir();
  auto child = reskin(dir, true_weights(), {"--ball-joints", "child"});
  auto plain = reskin(dir, true_weights());
  EXPECT_EQ(child.second, plain.second) << "child is the default";
  reskin(dir, true_weights(), {"--ball-joints", "parent"});
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  CliRun run = run_cli({"skin", (dir / "in.glb").string(), "-o", (dir / "out.glb").string(),
                        "--ball-joints", "middle"},
                       dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("--ball-joints"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(SkinGltf, PrintsTheShellCountAndWhereTheFilesWent) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  fs::path out = dir / "out.glb", report = dir / "out.report.json";
  CliRun run = run_cli(
      {"skin", (dir / "in.glb").string(), "-o", out.string(), "--report", report.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2 shells"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(out.string()), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(report.string()), std::string::npos) << run.out;
  json parsed = json::parse(read_file(report));
  EXPECT_TRUE(parsed.is_object());
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"in.glb", "out.glb", "out.report.json"}));
}

TEST(SkinGltf, WritesTheWeightsAsJsonWhenAskedFor) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(scrambled_weights()));
  CliRun run =
      run_cli({"skin", (dir / "in.glb").string(), "-o", (dir / "weights.json").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NO_THROW(json::parse(read_file(dir / "weights.json")));
}

TEST(SkinGltf, RunningTwiceGivesByteIdenticalFiles) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  for (const char* name : {"1", "2"})
    ASSERT_EQ(run_cli({"skin", (dir / "in.glb").string(), "-o",
                       (dir / (std::string(name) + ".glb")).string(), "--report",
                       (dir / (std::string(name) + ".json")).string()},
                      dir)
                  .exit_code,
              0);
  EXPECT_TRUE(read_file(dir / "1.glb") == read_file(dir / "2.glb"));
  EXPECT_EQ(read_file(dir / "1.json"), read_file(dir / "2.json"));
}

// ---- a mesh and a rig
// ----------------------------------------------------------------------------------

TEST(SkinMeshToRig, WritesAGlbOrTheWeightsAsJson) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", brachur_boxes_obj());
  for (const char* output : {"boxes.glb", "boxes.json"}) {
    CliRun run = run_cli({"skin", "--rig", brachur_template(), "--guides", brachur_guides(),
                          "--mesh", (dir / "boxes.obj").string(), "-o", (dir / output).string()},
                         dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("2 shells"), std::string::npos) << run.out;
  }
  EXPECT_EQ(read_file(dir / "boxes.glb").substr(0, 4), "glTF");
  EXPECT_TRUE(json::parse(read_file(dir / "boxes.json")).is_object());
}

TEST(SkinMeshToRig, TakesASkeletonFileInsteadOfATemplate) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", brachur_boxes_obj());
  ASSERT_EQ(run_cli({"build", brachur_template(), "--guides", brachur_guides(), "-o",
                     (dir / "skeleton.json").string()},
                    dir)
                .exit_code,
            0);
  CliRun from_skeleton = run_cli({"skin", "--rig", (dir / "skeleton.json").string(), "--mesh",
                                  (dir / "boxes.obj").string(), "-o", (dir / "a.json").string()},
                                 dir);
  CliRun from_template =
      run_cli({"skin", "--rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
               (dir / "boxes.obj").string(), "-o", (dir / "b.json").string()},
              dir);
  ASSERT_EQ(from_skeleton.exit_code, 0) << from_skeleton.err;
  ASSERT_EQ(from_template.exit_code, 0) << from_template.err;
  EXPECT_EQ(read_file(dir / "a.json"), read_file(dir / "b.json"));
}

TEST(SkinMeshToRig, RefusesGuidesWithASkeletonFile) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", brachur_boxes_obj());
  ASSERT_EQ(run_cli({"build", brachur_template(), "--guides", brachur_guides(), "-o",
                     (dir / "skeleton.json").string()},
                    dir)
                .exit_code,
            0);
  CliRun run =
      run_cli({"skin", "--rig", (dir / "skeleton.json").string(), "--guides", brachur_guides(),
               "--mesh", (dir / "boxes.obj").string(), "-o", (dir / "out.glb").string()},
              dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("skeleton file"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(RigCommand, BuildsSkinsAndWritesTheGlbReportAndSkeleton) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", brachur_boxes_obj());
  CliRun run = run_cli(
      {"rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
       (dir / "boxes.obj").string(), "-o", (dir / "boxes.glb").string(), "--report",
       (dir / "boxes.report.json").string(), "--skeleton", (dir / "boxes.skeleton.json").string()},
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"boxes.glb", "boxes.report.json", "boxes.skeleton.json"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
    EXPECT_NE(run.out.find((dir / name).string()), std::string::npos)
        << "the summary names " << name << ":\n"
        << run.out;
  }
  // The skeleton is the one `autorig build` writes.
  ASSERT_EQ(run_cli({"build", brachur_template(), "--guides", brachur_guides(), "-o",
                     (dir / "built.json").string()},
                    dir)
                .exit_code,
            0);
  EXPECT_EQ(read_file(dir / "boxes.skeleton.json"), read_file(dir / "built.json"));
}

// ---- overrides
// -------------------------------------------------------------------------------------------

TEST(SkinOverrides, AnOverrideThatMatchesNoShellIsReported) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  write_file(
      dir / "overrides.json",
      R"({"overrides": [{"shell": {"center": [5, 5, 5], "vertices": 8}, "joint": "j2", "note": "nowhere"}]})");
  CliRun run = run_cli({"skin", (dir / "in.glb").string(), "-o", (dir / "out.glb").string(),
                        "--overrides", (dir / "overrides.json").string()},
                       dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(lines_with(run.err, "autorig: warning: "), 2u)
      << "the joint without weight and the override:\n"
      << run.err;
  EXPECT_EQ(lines_with(run.err, "/overrides/0"), 1u)
      << "one warning names the override's place: " << run.err;
  EXPECT_TRUE(fs::exists(dir / "out.glb"));
}

TEST(SkinOverrides, AMatchingOverrideSetsItsShell) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  // Box 0: its 8 welded corners average to (0, 0.425, 0).
  write_file(
      dir / "overrides.json",
      R"({"overrides": [{"shell": {"center": [0, 0.425, 0], "vertices": 8}, "joint": "j2"}]})");
  CliRun run = run_cli({"skin", (dir / "in.glb").string(), "-o", (dir / "out.glb").string(),
                        "--overrides", (dir / "overrides.json").string()},
                       dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(lines_with(run.err, "override"), 0u) << run.err;
  EXPECT_NE(run.out.find("1 shell set by overrides"), std::string::npos) << run.out;
  CliRun eval = run_cli(
      {"eval", (dir / "in.glb").string(), "--overrides", (dir / "overrides.json").string()}, dir);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("correct 1/2"), std::string::npos) << eval.out;
}

TEST(SkinOverrides, AnOverrideNamingAnUnknownJointIsAnError) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  write_file(
      dir / "overrides.json",
      R"({"overrides": [{"shell": {"center": [0, 0.425, 0], "vertices": 8}, "joint": "no_such_joint"}]})");
  CliRun run = run_cli({"skin", (dir / "in.glb").string(), "-o", (dir / "out.glb").string(),
                        "--overrides", (dir / "overrides.json").string()},
                       dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("overrides.json"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

// ---- bad meshes and exit codes
// -------------------------------------------------------------------------

struct BadMesh {
  std::string name, file, bytes;
};

// How ctest lists a case: its file name, not its bytes.
void PrintTo(const BadMesh& mesh, std::ostream* out) {
  *out << mesh.file;
}

std::vector<BadMesh> bad_meshes() {
  std::string glb = two_boxes_glb(true_weights());
  std::string wrong_magic = glb;
  wrong_magic.replace(0, 4, "glTX");
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const std::size_t bin_start = 20 + json_length + 8;
  std::string bad_index = glb;  // the first triangle index made 999 (the boxes have 48 vertices)
  {
    json doc = json::parse(glb.substr(20, json_length));
    std::size_t at = bin_start + doc["bufferViews"][3]["byteOffset"].get<std::size_t>();
    bad_index[at] = static_cast<char>(0xE7);
    bad_index[at + 1] = 0x03;
  }
  std::string nan_glb = glb;  // the first x coordinate made NaN
  const float nan = std::nanf("");
  std::memcpy(nan_glb.data() + bin_start, &nan, 4);
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  return {
      {"TruncatedGlb", "truncated.glb", glb.substr(0, glb.size() / 2)},
      {"GlbWithWrongMagic", "magic.glb", wrong_magic},
      {"GlbIndexOutOfRange", "index.glb", bad_index},
      {"GlbWithNaN", "nan.glb", nan_glb},
      {"ObjIndexOutOfRange", "index.obj", triangle + "f 1 2 4\n"},
      {"ObjWithNaN", "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"ObjWithoutFaces", "nofaces.obj", triangle},
      {"EmptyObj", "empty.obj", ""},
      {"TruncatedBinaryPly", "truncated.ply",
       std::string("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float "
                   "x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int "
                   "vertex_indices\nend_header\n") +
           std::string(10, '\0')},
      {"OffIndexOutOfRange", "index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
      {"TruncatedStl", "truncated.stl", std::string(84, '\0').replace(80, 4, "\x05\0\0\0", 4)},
      {"MissingFile", "missing.obj", ""},
  };
}

class BadMeshInput : public ::testing::TestWithParam<BadMesh> {};

// One clear line on stderr naming the file, exit 2, and no output file (nor a temporary) left.
void expect_refused(const CliRun& run, const BadMesh& bad, const fs::path& dir,
                    const std::vector<std::string>& before) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(line_count(run.err), 1u) << run.err;
  EXPECT_EQ(run.err.rfind("autorig: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(bad.file), std::string::npos) << "the message names the file: " << run.err;
  EXPECT_EQ(files_in(dir), before) << "an output was left behind";
}

TEST_P(BadMeshInput, SkinExitsTwoWithOneMessageAndWritesNothing) {
  const BadMesh& bad = GetParam();
  fs::path dir = fresh_test_dir();
  if (bad.name != "MissingFile") write_file(dir / bad.file, bad.bytes);
  std::vector<std::string> before = files_in(dir);
  const bool gltf = bad.file.ends_with(".glb");
  std::vector<std::string> args =
      gltf ? std::vector<std::string>{"skin", (dir / bad.file).string()}
           : std::vector<std::string>{
                 "skin",           "--rig",  brachur_template(),       "--guides",
                 brachur_guides(), "--mesh", (dir / bad.file).string()};
  args.insert(args.end(),
              {"-o", (dir / "out.glb").string(), "--report", (dir / "out.report.json").string()});
  expect_refused(run_cli(args, dir / "run"), bad, dir, before);
}

TEST_P(BadMeshInput, ShellsExitsTwoWithOneMessage) {
  const BadMesh& bad = GetParam();
  fs::path dir = fresh_test_dir();
  if (bad.name != "MissingFile") write_file(dir / bad.file, bad.bytes);
  std::vector<std::string> before = files_in(dir);
  expect_refused(run_cli({"shells", (dir / bad.file).string()}, dir / "run"), bad, dir, before);
}

std::string bad_mesh_name(const ::testing::TestParamInfo<BadMesh>& param) {
  return param.param.name;
}

INSTANTIATE_TEST_SUITE_P(Meshes, BadMeshInput, ::testing::ValuesIn(bad_meshes()), bad_mesh_name);

TEST(SkinExitCodes, AnUnwritableOutputExitsThreeAndLeavesNothing) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  write_file(dir / "a_file", "not a folder");
  // The report could be written, the glb cannot (its folder is a file): neither may appear.
  CliRun run =
      run_cli({"skin", (dir / "in.glb").string(), "-o", (dir / "a_file" / "out.glb").string(),
               "--report", (dir / "report.json").string()},
              dir / "run");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(lines_with(run.err, "autorig: error: "), 1u) << run.err;
  EXPECT_NE(run.err.find("a_file"), std::string::npos) << run.err;
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"a_file", "in.glb"}));
}

TEST(SkinExitCodes, CommandLineMistakesExitOne) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  write_file(dir / "boxes.obj", brachur_boxes_obj());
  const std::string in = (dir / "in.glb").string(), out = (dir / "out.glb").string();
  const std::vector<std::vector<std::string>> mistakes = {
      {"skin", "-o", out},                                        // no input at all
      {"skin", in},                                               // no output
      {"skin", in, "-o", (dir / "out.txt").string()},             // not .glb or .json
      {"skin", in, "-o", out, "--strategy", "no_such_strategy"},  // unknown strategy
      {"skin", in, "--rig", brachur_template(), "--mesh", (dir / "boxes.obj").string(), "-o",
       out},                                              // both forms
      {"skin", "--rig", brachur_template(), "-o", out},   // --rig without --mesh
      {"rig", brachur_template(), "-o", out},             // rig without --mesh
      {"eval"},                                           // nothing to score
      {"eval", "--corpus", dir.string(), "--by-region"},  // regions are per file
      {"shells"},                                         // nothing to count
  };
  for (const auto& args : mistakes) {
    CliRun run = run_cli(args, dir / "run");
    std::string shown;
    for (const auto& a : args) shown += a + " ";
    EXPECT_EQ(run.exit_code, 1) << shown << "\n" << run.err;
    EXPECT_NE(run.err.find("autorig: error: "), std::string::npos) << shown << "\n" << run.err;
    EXPECT_FALSE(fs::exists(out)) << shown;
  }
}

TEST(SkinExitCodes, AnUnknownStrategyListsTheKnownOnes) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  CliRun run = run_cli(
      {"skin", (dir / "in.glb").string(), "-o", (dir / "out.glb").string(), "--strategy", "u_dir"},
      dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("u_direction"), std::string::npos) << run.err;
}

TEST(SkinDeformJoints, AnUnknownJointNameIsAUsageErrorNamingTheOptionAndTheClosestJoint) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  const std::string in = (dir / "in.glb").string(), out = (dir / "out.glb").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"skin", in, "-o", out, "--no-deform", "j2,j9"},
        std::vector<std::string>{"eval", in, "--deform-joints", "j0,j9"}}) {
    CliRun run = run_cli(args, dir / "run");
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find("autorig: error: " + args[args.size() - 2] +
                           ": the rig has no joint named 'j9' (did you mean 'j0'?)"),
              std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(SkinDeformJoints, TheJointsLeftOutAreInTheSummaryTheReportAndEval) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  const std::string in = (dir / "in.glb").string();
  CliRun skin = run_cli({"skin", in, "-o", (dir / "out.glb").string(), "--report",
                         (dir / "report.json").string(), "--no-deform", "j1"},
                        dir);
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  // j2, the chain's end, is 0.2 above boxes 1.84 across: more than a tenth of that outside them.
  EXPECT_NE(skin.out.find("\nleft out 2 joints that do not deform: j1 (--no-deform), j2 (outside "
                          "the mesh)\n"),
            std::string::npos)
      << skin.out;
  const json report = json::parse(read_file(dir / "report.json"));
  ASSERT_EQ(report.at("left_out_joints").size(), 2u);
  EXPECT_EQ(report["left_out_joints"][0]["joint"], "j1");
  EXPECT_EQ(report["left_out_joints"][0]["rule"], "no_deform");
  EXPECT_EQ(report["left_out_joints"][1]["rule"], "outside");
  for (const json& shell : report.at("shells")) EXPECT_EQ(shell.at("joint"), "j0");
  CliRun eval = run_cli({"eval", in, "--deform-joints", "j0,j1"}, dir);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("\nleft out 1 joint that does not deform: j2 (not in --deform-joints)\n"),
            std::string::npos)
      << eval.out;
  // The seed rules give a shell to every joint: asking them to leave one out is an error.
  CliRun seed = run_cli({"eval", in, "--strategy", "u_direction", "--no-deform", "j2"}, dir);
  EXPECT_EQ(seed.exit_code, 1) << seed.err;
  EXPECT_NE(seed.err.find("u_direction gives a shell to every joint"), std::string::npos)
      << seed.err;
}

TEST(SkinHelp, EverySkinningCommandListsTheStrategies) {
  fs::path dir = fresh_test_dir();
  for (const char* command : {"skin", "rig", "eval"}) {
    CliRun run = run_cli({command, "--help"}, dir);
    EXPECT_EQ(run.exit_code, 0) << command;
    for (const char* strategy : {"nearest_center", "u_direction", "default:"})
      EXPECT_NE(run.out.find(strategy), std::string::npos)
          << command << " --help lacks " << strategy << ":\n"
          << run.out;
  }
}

// ---- eval and shells
// -------------------------------------------------------------------------------------

TEST(EvalCommand, ScoresTheTwoBoxesAgainstTheirOwnWeights) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  CliRun run = run_cli({"eval", (dir / "in.glb").string(), "--strategy", "u_direction"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("in.glb: correct 2/2  rigid correct 2/2"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("wrong shells: none"), std::string::npos) << run.out;
  CliRun json_run = run_cli({"eval", (dir / "in.glb").string(), "--json"}, dir);
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  json parsed = json::parse(json_run.out);
  EXPECT_EQ(parsed.at("shells"), 2);
  EXPECT_EQ(parsed.at("rigid"), 2);
}

TEST(EvalCommand, CountsAShellWithBlendedWeightsAsNotRigid) {
  fs::path dir = fresh_test_dir();
  std::vector<VertexWeights> weights = true_weights();
  for (std::size_t v = 24; v < 48; ++v) weights[v] = {{1, 2, 0, 0}, {0.6f, 0.4f, 0, 0}};
  write_file(dir / "in.glb", two_boxes_glb(weights));
  CliRun run = run_cli({"eval", (dir / "in.glb").string(), "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  json parsed = json::parse(run.out);
  EXPECT_EQ(parsed.at("shells"), 2);
  EXPECT_EQ(parsed.at("rigid"), 1);
}

TEST(ShellsCommand, CountsShellsWithSeamSplitsWelded) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", brachur_boxes_obj());
  CliRun run = run_cli({"shells", (dir / "boxes.obj").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2 shells"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("16 after welding"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("min 24, median 24, max 24"), std::string::npos) << run.out;
  write_file(dir / "in.glb", two_boxes_glb(true_weights()));
  CliRun from_glb = run_cli({"shells", (dir / "in.glb").string(), "--json"}, dir);
  ASSERT_EQ(from_glb.exit_code, 0) << from_glb.err;
  EXPECT_EQ(json::parse(from_glb.out).at("shells"), 2);
}

// ---- the bundled example (make_example)
// --------------------------------------------------------------------

class ExampleCreature : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(make_example_binary()))
      GTEST_SKIP() << "make_example is not built beside autorig (" << make_example_binary() << ")";
    dir_ = fresh_test_dir();
    std::string command = "'" + make_example_binary().string() + "' -o '" + dir_.string() + "' >'" +
                          (dir_ / "make_example.out").string() + "' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir_ / "make_example.out");
    std::smatch m;
    std::string out = read_file(dir_ / "make_example.out");
    ASSERT_TRUE(std::regex_search(out, m, std::regex("([0-9]+) rigid pieces"))) << out;
    pieces_ = std::stoul(m[1].str());
  }
  fs::path dir_;
  std::size_t pieces_ = 0;
};

TEST_F(ExampleCreature, HasAtLeastAHundredRigidShellsAndEvalSeesThemAll) {
  EXPECT_GE(pieces_, 100u);
  CliRun shells = run_cli({"shells", (dir_ / "brachur_mesh.obj").string(), "--json"}, dir_);
  ASSERT_EQ(shells.exit_code, 0) << shells.err;
  EXPECT_EQ(json::parse(shells.out).at("shells"), pieces_);
  CliRun eval = run_cli({"eval", (dir_ / "brachur_truth.glb").string(), "--json"}, dir_);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  json parsed = json::parse(eval.out);
  EXPECT_EQ(parsed.at("shells"), pieces_);
  EXPECT_EQ(parsed.at("rigid"), pieces_) << "every piece is on one joint";
}

TEST_F(ExampleCreature, IsTheSameBytesOnEveryRun) {
  fs::path again = dir_ / "again";
  std::string command =
      "'" + make_example_binary().string() + "' -o '" + again.string() + "' >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const char* name : {"brachur_mesh.obj", "brachur_truth.glb"})
    EXPECT_TRUE(read_file(dir_ / name) == read_file(again / name)) << name;
}

TEST_F(ExampleCreature, RigFromTheObjSkinsEveryPieceAndTheRefereeCanScoreIt) {
  CliRun rig = run_cli({"rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
                        (dir_ / "brachur_mesh.obj").string(), "-o", (dir_ / "brachur.glb").string(),
                        "--report", (dir_ / "brachur.report.json").string()},
                       dir_);
  ASSERT_EQ(rig.exit_code, 0) << rig.err;
  EXPECT_NE(rig.out.find(std::to_string(pieces_) + " shells"), std::string::npos) << rig.out;
  if (!referee_available())
    GTEST_SKIP() << "the referee (../shared/referee, python3-numpy) is not available";
  // The OBJ keeps the truth file's vertices in order, and the rig its joint names.
  std::string score = referee_score(dir_ / "brachur_truth.glb", dir_ / "brachur.glb", dir_);
  EXPECT_NE(score.find(fmt_shells(pieces_)), std::string::npos) << score;
}

TEST_F(ExampleCreature, EvalGivesTheRefereesFigures) {
  if (!referee_available())
    GTEST_SKIP() << "the referee (../shared/referee, python3-numpy) is not available";
  CliRun skin = run_cli(
      {"skin", (dir_ / "brachur_truth.glb").string(), "-o", (dir_ / "reskinned.glb").string()},
      dir_);
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  std::string referee = referee_score(dir_ / "brachur_truth.glb", dir_ / "reskinned.glb", dir_);
  CliRun eval = run_cli({"eval", (dir_ / "brachur_truth.glb").string()}, dir_);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_FALSE(figures(referee).empty()) << referee;
  EXPECT_EQ(figures(eval.out), figures(referee)) << "eval:\n"
                                                 << eval.out << "referee:\n"
                                                 << referee;
}

// ---- the real models
// ----------------------------------------------------------------------------------------

// The .glb files' names in `dir`, sorted.
std::vector<std::string> shared_models(const fs::path& dir = fs::path(AUTORIG_SHARED_DIR) /
                                                             "models") {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".glb") out.push_back(entry.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(EvalSharedModels, PrintsTheFiguresAndAgreesWithTheReferee) {
  if (!fs::is_directory(fs::path(AUTORIG_SHARED_DIR) / "models"))
    GTEST_SKIP() << "no " << AUTORIG_SHARED_DIR << "/models: the shared models are not here";
  std::vector<std::string> models = shared_models();
  ASSERT_FALSE(models.empty()) << AUTORIG_SHARED_DIR << "/models holds no .glb model";
  fs::path dir = fresh_test_dir();
  const bool referee = referee_available();
  for (const std::string& name : models) {
    fs::path model = fs::path(AUTORIG_SHARED_DIR) / "models" / name;
    CliRun eval = run_cli({"eval", model.string()}, dir);
    ASSERT_EQ(eval.exit_code, 0) << name << ": " << eval.err;
    EXPECT_NE(eval.out.find(name + ": correct "), std::string::npos) << eval.out;
    EXPECT_FALSE(figures(eval.out).empty()) << eval.out;
    EXPECT_NE(eval.out.find("wrong but not flagged"), std::string::npos) << eval.out;
    if (!referee) continue;
    fs::path reskinned = dir / ("reskinned_" + name);
    CliRun skin = run_cli({"skin", model.string(), "-o", reskinned.string()}, dir);
    ASSERT_EQ(skin.exit_code, 0) << name << ": " << skin.err;
    std::string score = referee_score(model, reskinned, dir);
    EXPECT_EQ(figures(eval.out), figures(score)) << name << "\neval:\n"
                                                 << eval.out << "referee:\n"
                                                 << score;
  }
}

// ---- moving right: eval's deformation measure against `referee.py deform`
// -----------------------------------------------------------

// What both sides say of a re-skinned copy: "moves right a/b  rigid moves right c/d", and every
// shell that does not move right, by the referee's shell number, with its error.
struct DeformVerdict {
  int moves_right = -1, shells = -1;
  std::string rigid;  // "rigid moves right c/d"
  std::map<int, double> failing;

  std::string counts() const {
    if (shells < 0) return "";
    return "moves right " + std::to_string(moves_right) + "/" + std::to_string(shells) + "  " +
           rigid;
  }
  // Leaves a shell out of the counts and of the list.
  void leave_out(int shell) {
    if (!failing.erase(shell)) --moves_right;
    --shells;
  }
};

DeformVerdict referee_deform(const fs::path& model, const fs::path& reskinned,
                             const fs::path& dir) {
  // Its third argument lists that many worst shells, those that do not move right.
  const std::string text = run_referee("deform", model, reskinned, dir, "1000000");
  DeformVerdict v;
  std::smatch m;
  static const std::regex counts(
      "moves right ([0-9]+)/([0-9]+)  (rigid moves right [0-9]+/[0-9]+)");
  if (std::regex_search(text, m, counts)) {
    v.moves_right = std::stoi(m[1].str());
    v.shells = std::stoi(m[2].str());
    v.rigid = m[3].str();
  }
  static const std::regex shell("\n  shell ([0-9]+): error ([0-9.]+) of its size");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), shell);
       it != std::sregex_iterator(); ++it)
    v.failing[std::stoi((*it)[1])] = std::stod((*it)[2]);
  return v;
}

DeformVerdict eval_deform(const nlohmann::json& eval) {
  DeformVerdict v;
  v.moves_right = eval["moves_right"].get<int>();
  v.shells = eval["shells"].get<int>();
  v.rigid = "rigid moves right " + std::to_string(eval["rigid_moves_right"].get<int>()) + "/" +
            std::to_string(eval["rigid"].get<int>());
  for (const nlohmann::json& shell : eval["wrong_shells"])
    if (!shell["moves_right"].get<bool>())
      v.failing[shell["referee_shell"].get<int>()] = shell["deform_error"].get<double>();
  return v;
}

// The referee tests every sampled vertex against every triangle, which takes it up to minutes on
// the larger models; the test keeps to the models under this many vertices, or as many as
// AUTORIG_DEFORM_TEST_MAX_VERTICES says (every model was compared so, once: docs/rigid-skinning.md,
// "Moving right").
int deform_test_max_vertices() {
  const char* limit = std::getenv("AUTORIG_DEFORM_TEST_MAX_VERTICES");
  return limit ? std::atoi(limit) : 3500;
}

TEST(EvalSharedModels, MovesRightAsTheRefereesDeformSaysOnEveryModel) {
  const fs::path root = fs::path(AUTORIG_SHARED_DIR) / "models";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no " << root << ": the shared models are not here";
  if (!referee_available())
    GTEST_SKIP() << "the referee (../shared/referee, python3-numpy) is not available";
  std::vector<fs::path> models;
  for (const fs::path& dir : {root, root / "corpus" / "rigid", root / "corpus" / "organic"})
    for (const std::string& name : shared_models(dir)) models.push_back(dir / name);
  ASSERT_FALSE(models.empty()) << root << " holds no .glb model";
  const fs::path dir = fresh_test_dir();
  std::size_t compared = 0;
  for (const fs::path& model : models) {
    const std::string name = model.filename().string();
    CliRun eval = run_cli({"eval", model.string(), "--json"}, dir);
    ASSERT_EQ(eval.exit_code, 0) << name << ": " << eval.err;
    const nlohmann::json scored = nlohmann::json::parse(eval.out);
    if (scored["vertices"].get<int>() > deform_test_max_vertices()) {
      std::printf("  %s: skipped, over %d vertices (the referee is slow)\n", name.c_str(),
                  deform_test_max_vertices());
      continue;
    }
    const fs::path reskinned = dir / ("reskinned_" + name);
    CliRun skin = run_cli({"skin", model.string(), "-o", reskinned.string()}, dir);
    ASSERT_EQ(skin.exit_code, 0) << name << ": " << skin.err;
    DeformVerdict ours = eval_deform(scored), theirs = referee_deform(model, reskinned, dir);
    EXPECT_FALSE(theirs.counts().empty()) << name;
    // A shell with vertices whose weights are not finite (q_plat_bee.glb) has no verdict from the
    // referee: it skins them to NaN, whose distances Python's max() drops, so the shell gets
    // error 0 whatever its weights. Such shells are compared on neither side; the referee
    // counts none of them as rigid, its rigidity being NaN.
    for (const nlohmann::json& partial : scored["shells_without_some_truth"]) {
      const int shell = partial["referee_shell"].get<int>();
      if (partial["scored"].get<bool>()) ours.leave_out(shell);
      theirs.leave_out(shell);
    }
    EXPECT_EQ(ours.counts(), theirs.counts()) << name;
    std::vector<int> our_shells, their_shells;
    for (const auto& [shell, error] : ours.failing) our_shells.push_back(shell);
    for (const auto& [shell, error] : theirs.failing) their_shells.push_back(shell);
    EXPECT_EQ(our_shells, their_shells) << name << ": the shells that do not move right";
    for (const auto& [shell, error] : theirs.failing)
      if (ours.failing.count(shell)) {
        EXPECT_NEAR(ours.failing.at(shell), error, 0.0006) << name << ": shell " << shell;
      }
    std::printf("  %s: %s (autorig and the referee)\n", name.c_str(), ours.counts().c_str());
    ++compared;
  }
  EXPECT_GT(compared, 0u);
}

}  // namespace
}  // namespace autorig::testing
