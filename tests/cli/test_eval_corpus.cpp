// `autorig eval --corpus DIR...` as a developer uses it, and weights that are not finite numbers
// in an input, which `skin` replaces and `eval` leaves out. The corpus is a folder of small skinned
// files made here: boxes along a three-joint chain, each box weighted to a joint the test chooses,
// written with the test glTF builder. The shared q_plat_bee.glb (whose weights are partly NaN) is
// used where ../shared is present.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../skinning/gltf_test_builder.h"
#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct BoxSpec {
  float low, high;  // along y; every box spans [-0.2, 0.2] in x and z
  int joint;        // the joint its weights put it on
};

// A skinned file of boxes along the chain j0 (0,0,0) -> j1 (0,1,0) -> j2 (0,2,0): each box as 8
// shared corners and 12 triangles, every corner on the box's joint at weight 1. `nan_vertices`
// get NaN weights instead.
gltf_test::Builder boxes_file(const std::vector<BoxSpec>& boxes,
                              const std::vector<std::size_t>& nan_vertices = {}) {
  using namespace gltf_test;
  Builder b;
  b.node({{"name", "j0"}, {"children", {1}}}, true);
  b.node({{"name", "j1"}, {"translation", {0, 1, 0}}, {"children", {2}}});
  b.node({{"name", "j2"}, {"translation", {0, 1, 0}}});
  std::vector<float> ibm;
  for (int j = 0; j < 3; ++j)
    for (float v : {1.f, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f,
                    -static_cast<float>(j), 0.f, 1.f})
      ibm.push_back(v);
  b.add("skins", {{"joints", {0, 1, 2}}, {"inverseBindMatrices", b.accessor(ibm, kFloat, "MAT4")}});
  std::vector<float> positions, weights;
  std::vector<std::uint8_t> joints;
  std::vector<std::uint16_t> indices;
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const BoxSpec& box : boxes) {
    const auto first = static_cast<std::uint16_t>(positions.size() / 3);
    for (int i = 0; i < 8; ++i) {
      for (float p : {i & 1 ? 0.2f : -0.2f, i & 2 ? box.high : box.low, i & 4 ? 0.2f : -0.2f})
        positions.push_back(p);
      for (int lane = 0; lane < 4; ++lane) {
        joints.push_back(lane == 0 ? static_cast<std::uint8_t>(box.joint) : 0);
        weights.push_back(lane == 0 ? 1.f : 0.f);
      }
    }
    for (const auto& q : quads)
      for (int k : {0, 1, 2, 0, 2, 3}) indices.push_back(static_cast<std::uint16_t>(first + q[k]));
  }
  for (std::size_t v : nan_vertices) weights[4 * v] = NAN;
  json prim = {{"attributes",
                {{"POSITION", b.accessor(positions, kFloat, "VEC3")},
                 {"JOINTS_0", b.accessor(joints, kUnsignedByte, "VEC4")},
                 {"WEIGHTS_0", b.accessor(weights, kFloat, "VEC4")}}},
               {"indices", b.accessor(indices, kUnsignedShort, "SCALAR")}};
  b.add("meshes", {{"name", "boxes"}, {"primitives", {prim}}});
  b.node({{"name", "boxes"}, {"mesh", 0}, {"skin", 0}}, true);
  return b;
}

// Box 0 between j0 and j1, box 1 between j1 and j2.
const BoxSpec lower{0.05f, 0.8f, 0}, upper{1.05f, 1.8f, 1};

// A corpus: two right files (one a .gltf), one whose upper box the artist put on j2, a file that
// is not a glTF, a text file and a subfolder that are not part of it.
fs::path make_corpus(const fs::path& dir) {
  const fs::path corpus = dir / "corpus";
  fs::create_directories(corpus / "sub");
  write_file(corpus / "a_right.glb", boxes_file({lower, upper}).glb());
  write_file(corpus / "c_right.gltf", boxes_file({lower, upper}).gltf_with_data_uri());
  write_file(corpus / "b_upper_on_j2.glb", boxes_file({lower, {1.05f, 1.8f, 2}}).glb());
  write_file(corpus / "broken.glb", "this is not a glTF file");
  write_file(corpus / "notes.txt", "not a model");
  write_file(corpus / "sub" / "deeper.glb", boxes_file({lower}).glb());
  return corpus;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The numbers of a per-file line: correct, shells, rigid correct, rigid, rigid moves right,
// flagged, wrong but not flagged (the vertex error after them is not read here).
std::vector<int> line_figures(const std::string& line) {
  static const std::regex pattern(
      ": correct ([0-9]+)/([0-9]+)  rigid correct ([0-9]+)/([0-9]+)  rigid moves right "
      "([0-9]+)/[0-9]+  flagged ([0-9]+)  wrong but not flagged ([0-9]+)  vertex error mean "
      "[0-9.]+, p95 [0-9.]+$");
  std::smatch m;
  if (!std::regex_search(line, m, pattern)) return {};
  std::vector<int> out;
  for (std::size_t k = 1; k < m.size(); ++k) out.push_back(std::stoi(m[k].str()));
  return out;
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

std::string four_decimals(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", x);
  return text;
}

TEST(EvalCorpus, GivesEachFileItsEvalLineThenTheTotalsAndTheCalibrationTable) {
  const fs::path dir = fresh_test_dir();
  const fs::path corpus = make_corpus(dir);
  fs::remove(corpus / "broken.glb");
  CliRun run = run_cli({"eval", "--corpus", corpus.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), 3u + 1u + 1u + 11u) << run.out;
  // Sorted by name; each line is what `eval FILE` prints first, then the figures of its second
  // line.
  const char* names[] = {"a_right.glb", "b_upper_on_j2.glb", "c_right.gltf"};
  std::vector<int> sum(7, 0);
  double vertex_mean = 0, vertex_p95 = 0;
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(lines[f].rfind(std::string(names[f]) + ": correct ", 0), 0u) << lines[f];
    CliRun single = run_cli({"eval", (corpus / names[f]).string()}, dir);
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const std::string second = lines_of(single.out).at(1);
    EXPECT_EQ(lines[f], first_line(single.out) + "  " + second.substr(0, second.find(" (")));
    CliRun json_run = run_cli({"eval", (corpus / names[f]).string(), "--json"}, dir);
    ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
    vertex_mean += json::parse(json_run.out).at("vertex_error_mean").get<double>() / 3;
    vertex_p95 += json::parse(json_run.out).at("vertex_error_p95").get<double>() / 3;
    const std::vector<int> figures = line_figures(lines[f]);
    ASSERT_EQ(figures.size(), 7u) << lines[f];
    for (std::size_t k = 0; k < 7; ++k) sum[k] += figures[k];
  }
  EXPECT_EQ(lines[0],
            "a_right.glb: correct 2/2  rigid correct 2/2  rigid moves right 2/2  "
            "flagged 0  wrong but not flagged 0  vertex error mean 0.0000, p95 0.0000");
  EXPECT_EQ(sum[1], 6);  // shells
  EXPECT_EQ(lines[3].rfind("total (", 0), 0u) << lines[3];
  auto share = [](int part, int whole) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f%%", 100.0 * part / whole);
    return std::string(text);
  };
  // "total (STRATEGY, 3 files): ...", whichever strategy is the default.
  const std::string total = lines[3].substr(lines[3].find(", ") + 2);
  const std::string expected =
      "3 files): shells " + std::to_string(sum[1]) + "  rigid " + std::to_string(sum[3]) +
      "  rigid moves right " + std::to_string(sum[4]) + "/" + std::to_string(sum[3]) + " (" +
      share(sum[4], sum[3]) + ")  flagged " + std::to_string(sum[5]) + " (" +
      share(sum[5], sum[1]) + " of shells)  silent errors " + std::to_string(sum[6]) + " (" +
      share(sum[6], sum[1]) + " of shells)  vertex error mean " + four_decimals(vertex_mean) +
      ", p95 " + four_decimals(vertex_p95) + " (means over files)";
  EXPECT_EQ(total, expected);
  // The table: a heading, ten bins that hold every shell once, and the row of 0.9 and more.
  EXPECT_EQ(lines[4].rfind("confidence", 0), 0u) << lines[4];
  int binned = 0;
  static const std::regex row("^(\\S.*\\S)\\s+([0-9]+)\\s+(-|[0-9.]+%)$");
  for (std::size_t k = 0; k < 11; ++k) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(lines[5 + k], m, row)) << lines[5 + k];
    if (k < 10) binned += std::stoi(m[2].str());
  }
  EXPECT_EQ(binned, sum[1]);
  EXPECT_EQ(lines[5].rfind("[0.0, 0.1)", 0), 0u) << lines[5];
  EXPECT_EQ(lines[14].rfind("[0.9, 1.0]", 0), 0u) << lines[14];
  EXPECT_EQ(lines[15].rfind(">= 0.9", 0), 0u) << lines[15];
}

TEST(EvalCorpus, AFileThatCannotBeReadHasAnErrorLineAndTheOthersStillRun) {
  const fs::path dir = fresh_test_dir();
  const fs::path corpus = make_corpus(dir);
  CliRun run = run_cli({"eval", "--corpus", corpus.string()}, dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_GE(lines.size(), 5u) << run.out;
  EXPECT_EQ(lines[0].rfind("a_right.glb: correct ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("b_upper_on_j2.glb: correct ", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("broken.glb: error: ", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("c_right.gltf: correct ", 0), 0u) << lines[3];
  EXPECT_NE(lines[4].find(", 4 files, 1 could not be scored): shells 6 "), std::string::npos)
      << lines[4];
  EXPECT_NE(run.err.find("1 of 4 files could not be scored"), std::string::npos) << run.err;
}

TEST(EvalCorpus, JsonGivesEveryFileTheTotalsAndTheTable) {
  const fs::path dir = fresh_test_dir();
  const fs::path corpus = make_corpus(dir);
  CliRun run = run_cli({"eval", "--corpus", corpus.string(), "--json"}, dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  const json doc = json::parse(run.out);
  ASSERT_EQ(doc.at("files").size(), 4u);
  EXPECT_TRUE(doc["files"][2].contains("error")) << doc["files"][2];
  int shells = 0, flagged = 0;
  for (const json& f : doc["files"])
    if (!f.contains("error")) {
      shells += f.at("shells").get<int>();
      flagged += f.at("flagged").get<int>();
    }
  EXPECT_EQ(doc.at("total").at("shells"), shells);
  EXPECT_EQ(doc["total"].at("flagged"), flagged);
  EXPECT_EQ(doc["total"].at("files"), 4);
  EXPECT_EQ(doc["total"].at("failed"), 1);
  ASSERT_EQ(doc.at("calibration").size(), 11u);
  int binned = 0;
  for (std::size_t k = 0; k < 10; ++k) binned += doc["calibration"][k].at("shells").get<int>();
  EXPECT_EQ(binned, shells);
  EXPECT_EQ(doc["calibration"][10].at("bin"), ">= 0.9");
}

TEST(EvalCorpus, TakesSeveralFoldersAndRefusesWhatIsNoFolder) {
  const fs::path dir = fresh_test_dir();
  const fs::path corpus = make_corpus(dir);
  fs::remove(corpus / "broken.glb");
  CliRun run = run_cli({"eval", "--corpus", corpus.string(), (corpus / "sub").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("\ndeeper.glb: correct 1/1 "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(", 4 files): shells 7 "), std::string::npos) << run.out;
  CliRun missing = run_cli({"eval", "--corpus", (dir / "nowhere").string()}, dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("not a folder"), std::string::npos) << missing.err;
  CliRun both =
      run_cli({"eval", (corpus / "a_right.glb").string(), "--corpus", corpus.string()}, dir);
  EXPECT_EQ(both.exit_code, 1) << both.err;
}

// The total line names the mode where it is not the default, and the JSON always does.
TEST(EvalCorpus, TheTotalNamesAModeThatIsNotTheDefault) {
  const fs::path dir = fresh_test_dir();
  const fs::path corpus = make_corpus(dir);
  fs::remove(corpus / "broken.glb");
  CliRun smooth = run_cli({"eval", "--corpus", corpus.string(), "--mode", "smooth"}, dir);
  ASSERT_EQ(smooth.exit_code, 0) << smooth.err;
  EXPECT_NE(smooth.out.find(", mode smooth, 3 files): shells 6 "), std::string::npos) << smooth.out;
  CliRun plain = run_cli({"eval", "--corpus", corpus.string()}, dir);
  EXPECT_EQ(plain.out.find(", mode "), std::string::npos) << plain.out;
  CliRun json_run =
      run_cli({"eval", "--corpus", corpus.string(), "--mode", "rigid", "--json"}, dir);
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  EXPECT_EQ(json::parse(json_run.out).at("total").at("mode"), "rigid");
}

// A file whose name is not UTF-8 (a byte 0xFF in it) is named in every JSON output with U+FFFD in
// place of the bad byte, where the run once ended in an internal error.
TEST(EvalCorpus, AFileNameThatIsNotUtf8IsWrittenWithAReplacementCharacter) {
  const fs::path dir = fresh_test_dir();
  const fs::path corpus = dir / "corpus";
  fs::create_directories(corpus);
  const fs::path odd = corpus / "odd\xFFname.glb";
  write_file(odd, boxes_file({lower, upper}).glb());
  const std::string replaced = "odd\xEF\xBF\xBDname.glb";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"eval", odd.string(), "--json"},
        std::vector<std::string>{"eval", "--corpus", corpus.string(), "--json"}}) {
    CliRun run = run_cli(args, dir);
    ASSERT_EQ(run.exit_code, 0) << args[1] << ": " << run.err;
    EXPECT_NE(json::parse(run.out).dump().find(replaced), std::string::npos) << run.out;
  }
  const fs::path report = dir / "report.json";
  CliRun skin = run_cli(
      {"skin", odd.string(), "-o", (dir / "out.glb").string(), "--report", report.string()}, dir);
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  EXPECT_NE(read_file(report).find(replaced), std::string::npos) << read_file(report);
}

// ---- weights that are not finite numbers

// The two boxes, vertices 9 and 10 of the upper box with NaN weights.
std::string nan_boxes_glb() {
  return boxes_file({lower, upper}, {9, 10}).glb();
}

TEST(NotFiniteWeights, SkinReplacesThemAndSaysHowManyOnce) {
  const fs::path dir = fresh_test_dir();
  write_file(dir / "nan.glb", nan_boxes_glb());
  CliRun run = run_cli({"skin", (dir / "nan.glb").string(), "-o", (dir / "out.glb").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("nan.glb: 2 vertices had weights that are not finite numbers (in "
                         "accessor 3 (WEIGHTS_0 of /meshes/0/primitives/0)); their weights were "
                         "replaced"),
            std::string::npos)
      << run.err;
  std::size_t mentions = 0;
  for (std::size_t at = run.err.find("not finite"); at != std::string::npos;
       at = run.err.find("not finite", at + 1))
    ++mentions;
  EXPECT_EQ(mentions, 1u) << run.err;
  // The output has the same weights as the same file without NaN.
  write_file(dir / "clean.glb", boxes_file({lower, upper}).glb());
  CliRun clean =
      run_cli({"skin", (dir / "clean.glb").string(), "-o", (dir / "clean_out.glb").string()}, dir);
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_TRUE(read_file(dir / "out.glb") == read_file(dir / "clean_out.glb"));
}

TEST(NotFiniteWeights, EvalLeavesThoseVerticesOutWithAWarning) {
  const fs::path dir = fresh_test_dir();
  write_file(dir / "nan.glb", nan_boxes_glb());
  CliRun run = run_cli({"eval", (dir / "nan.glb").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(first_line(run.out),
            "nan.glb: correct 2/2  rigid correct 2/2  rigid moves right 2/2  "
            "flagged 0  wrong but not flagged 0");
  EXPECT_NE(run.err.find("nan.glb: 2 vertices have weights that are not finite numbers"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("shell 1 on 6 of its 8 vertices"), std::string::npos) << run.err;
  CliRun json_run = run_cli({"eval", (dir / "nan.glb").string(), "--json"}, dir);
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  const json doc = json::parse(json_run.out);
  EXPECT_EQ(doc.at("not_finite_weights"), 2);
  EXPECT_EQ(doc.at("vertex_error_left_out"), 2);  // the referee would give them NaN
  EXPECT_NE(run.out.find("; 2 vertices without truth left out)\n"), std::string::npos) << run.out;
  ASSERT_EQ(doc.at("shells_without_some_truth").size(), 1u);
  EXPECT_EQ(doc["shells_without_some_truth"][0].at("left_out"), 2);
  EXPECT_EQ(doc["shells_without_some_truth"][0].at("scored"), true);
}

TEST(NotFiniteWeights, AShellWithoutAnyFiniteWeightIsNotScored) {
  const fs::path dir = fresh_test_dir();
  write_file(dir / "nan.glb", boxes_file({lower, upper}, {8, 9, 10, 11, 12, 13, 14, 15}).glb());
  CliRun run = run_cli({"eval", (dir / "nan.glb").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(first_line(run.out),
            "nan.glb: correct 1/1  rigid correct 1/1  rigid moves right 1/1  "
            "flagged 0  wrong but not flagged 0");
  EXPECT_NE(run.out.find("1 more without truth, not scored"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("shell 1 not scored"), std::string::npos) << run.err;
}

TEST(NotFiniteWeights, TheSharedBeeIsScoredWithAWarning) {
  const fs::path bee =
      fs::path(AUTORIG_SHARED_DIR) / "models" / "corpus" / "rigid" / "q_plat_bee.glb";
  if (!fs::exists(bee)) GTEST_SKIP() << "no " << bee << ": the shared models are not here";
  const fs::path dir = fresh_test_dir();
  CliRun run = run_cli({"eval", bee.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.rfind("q_plat_bee.glb: correct ", 0), 0u) << run.out;
  EXPECT_NE(run.err.find("q_plat_bee.glb: 12 vertices have weights that are not finite numbers"),
            std::string::npos)
      << run.err;
  CliRun skin = run_cli({"skin", bee.string(), "-o", (dir / "bee.glb").string()}, dir);
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  EXPECT_NE(skin.err.find("q_plat_bee.glb: 12 vertices had weights that are not finite numbers"),
            std::string::npos)
      << skin.err;
}

}  // namespace
}  // namespace autorig::testing
