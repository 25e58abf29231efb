// `--mode auto|rigid|smooth` on `skin`, `eval` and `rig`, and overrides that force a shell's
// treatment, as a user meets them: the option taken (and a bad value refused as a usage error that
// writes nothing), the report's per-shell "treatment" and summary "smooth_shells", the printed
// summary line, and the weights in every output format (.glb read back with skinning's glTF
// reader, the .json weights, Maya's deformerWeights .xml) with several influences per vertex where
// a shell is smooth and one where it is rigid. A tube around a two-joint chain is made here; the
// deer of ../shared/models/corpus/organic is used where that folder is present.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../skinning/gltf_test_builder.h"
#include "../skinning/xml_tree.h"
#include "cli_runner.h"
#include "skinning/gltf_io.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// An open tube of radius 0.2 around gltf_test::two_bones()'s chain (root at the origin, tip at
// y = 1), from y = 0 to y = 1.9: 20 rings of 12 vertices, all on root in the file. Both bones bend
// it, so bone heat blends it.
std::string tube_glb() {
  gltf_test::Builder b = gltf_test::two_bones();
  std::vector<float> positions;
  const int rings = 20, segments = 12;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * 3.14159265358979323846 * s / segments;
      positions.insert(positions.end(),
                       {static_cast<float>(0.2 * std::cos(a)), static_cast<float>(0.1 * r),
                        static_cast<float>(0.2 * std::sin(a))});
    }
  std::vector<std::uint16_t> indices;
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      auto at = [&](int rr, int ss) {
        return static_cast<std::uint16_t>(rr * segments + ss % segments);
      };
      indices.insert(indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r, s),
                                     at(r + 1, s + 1), at(r + 1, s)});
    }
  const std::size_t n = positions.size() / 3;
  std::vector<std::uint8_t> joints(4 * n, 0);
  std::vector<float> weights(4 * n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) weights[4 * v] = 1;
  gltf_test::json& prim = b.doc["meshes"][0]["primitives"][0];
  prim["attributes"]["POSITION"] = b.accessor(positions, gltf_test::kFloat, "VEC3");
  prim["attributes"]["JOINTS_0"] = b.accessor(joints, gltf_test::kUnsignedByte, "VEC4");
  prim["attributes"]["WEIGHTS_0"] = b.accessor(weights, gltf_test::kFloat, "VEC4");
  prim["indices"] = b.accessor(indices, gltf_test::kUnsignedShort, "SCALAR");
  return b.glb();
}

fs::path deer() {
  return fs::path(AUTORIG_SHARED_DIR) / "models" / "corpus" / "organic" / "q_deer.glb";
}

#define SKIP_WITHOUT_DEER() \
  if (!fs::exists(deer())) GTEST_SKIP() << deer() << " is absent (../shared is not here)"

std::string brachur_template() {
  return source_path("configs/brachur.json").string();
}
std::string brachur_guides() {
  return source_path("configs/brachur.guides.json").string();
}

// A box OBJ around Brachur's lower spine, for the commands that skin a mesh to a template.
std::string spine_box_obj() {
  std::string out = "o box\n";
  for (int i = 0; i < 8; ++i)
    out += fmt::format("v {} {} {}\n", i & 1 ? 3 : -3, i & 2 ? 122 : 113, i & 4 ? 1 : -7);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads)
    out += fmt::format("f {} {} {} {}\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
  return out;
}

// The influences of each vertex of a skinned file's answer key (the weights it holds).
std::vector<std::size_t> influence_counts(const Weights& w) {
  std::vector<std::size_t> out(w.vertex_count());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = w.start[v + 1] - w.start[v];
  return out;
}

std::size_t count_above(const std::vector<std::size_t>& counts, std::size_t n) {
  return static_cast<std::size_t>(
      std::count_if(counts.begin(), counts.end(), [n](std::size_t c) { return c > n; }));
}

// Each vertex's weights by joint name, from the .json weights output.
std::vector<std::map<std::string, double>> json_weights(const json& doc) {
  std::vector<std::map<std::string, double>> out(doc.at("vertex_count").get<std::size_t>());
  for (const json& j : doc.at("joints"))
    for (std::size_t k = 0; k < j.at("vertices").size(); ++k)
      out.at(j["vertices"][k].get<std::size_t>())[j.at("joint").get<std::string>()] =
          j.at("weights")[k].get<double>();
  return out;
}

// The same from a deformerWeights XML (joints by their `source` name; the deer's are Maya-legal
// except for '.', which becomes '_').
std::vector<std::map<std::string, double>> xml_weights(const xml_test::Element& root) {
  std::vector<std::map<std::string, double>> out(std::stoul(root.children.at(1).at("size")));
  for (const xml_test::Element& w : root.children)
    if (w.name == "weights")
      for (const xml_test::Element& p : w.children)
        out.at(std::stoul(p.at("index")))[w.at("source")] = std::stod(p.at("value"));
  return out;
}

std::string maya_name(std::string id) {
  std::replace(id.begin(), id.end(), '.', '_');
  return id;
}

// Runs `autorig skin IN -o OUT --report R` with `extra`; the report parsed (empty on failure).
struct Skinned {
  CliRun run;
  json report;
};

Skinned skin(const fs::path& in, const fs::path& out, const fs::path& dir,
             const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"skin",       in.string(), "-o",
                                   out.string(), "--report",  (dir / "report.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  Skinned s;
  s.run = run_cli(args, dir / "run");
  if (s.run.exit_code == 0) s.report = json::parse(read_file(dir / "report.json"));
  return s;
}

// A run whose every shell is rigid: the report says so, no summary line counts smooth shells, and
// the .glb written holds one influence for each of its `vertices`.
void expect_all_rigid(const Skinned& s, const fs::path& glb, std::size_t vertices) {
  ASSERT_EQ(s.run.exit_code, 0) << s.run.err;
  for (const json& shell : s.report.at("shells")) EXPECT_EQ(shell.at("treatment"), "rigid");
  EXPECT_EQ(s.report.at("summary").at("smooth_shells"), 0);
  EXPECT_EQ(s.run.out.find("smooth ("), std::string::npos) << s.run.out;
  const auto counts = influence_counts(read_skinned_gltf(glb.string()).answer_key);
  ASSERT_EQ(counts.size(), vertices);
  EXPECT_EQ(static_cast<std::size_t>(std::count(counts.begin(), counts.end(), 1u)), vertices);
}

const char* kSmoothLine = "shell smooth (blended over the joints where its skin bends), 0 rigid\n";

}  // namespace

// ---- the option
// ------------------------------------------------------------------------------------

TEST(ModeOption, SkinEvalAndRigTakeEveryMode) {
  const fs::path dir = fresh_test_dir();
  write_file(dir / "tube.glb", tube_glb());
  write_file(dir / "box.obj", spine_box_obj());
  const std::string glb = (dir / "tube.glb").string(), obj = (dir / "box.obj").string();
  const std::string report = (dir / "report.json").string();
  for (const std::string mode : {"auto", "rigid", "smooth", "SMOOTH"}) {
    const std::vector<std::vector<std::string>> commands = {
        {"skin", glb, "-o", (dir / "a.glb").string(), "--report", report},
        {"skin", "--rig", brachur_template(), "--guides", brachur_guides(), "--mesh", obj, "-o",
         (dir / "b.json").string(), "--report", report},
        {"rig", brachur_template(), "--guides", brachur_guides(), "--mesh", obj, "-o",
         (dir / "c.json").string(), "--report", report},
        {"eval", glb},
    };
    for (std::vector<std::string> args : commands) {
      args.insert(args.end(), {"--mode", mode});
      fs::remove(report);
      const CliRun run = run_cli(args, dir / "run");
      EXPECT_EQ(run.exit_code, 0) << args[0] << " --mode " << mode << ": " << run.err;
      if (args[0] == "eval" || mode == "auto") continue;
      // The mode reached the skinning: every shell is treated as it says.
      const json shells = json::parse(read_file(report)).at("shells");
      for (const json& shell : shells)
        EXPECT_EQ(shell.at("treatment"), mode == "rigid" ? "rigid" : "smooth")
            << args[0] << " --mode " << mode;
    }
  }
  for (const char* command : {"skin", "rig", "eval"}) {
    const CliRun help = run_cli({command, "--help"}, dir / "run");
    EXPECT_NE(help.out.find("--mode"), std::string::npos) << command << " --help:\n" << help.out;
  }
}

TEST(ModeOption, AnUnknownModeIsAUsageErrorThatWritesNothing) {
  const fs::path dir = fresh_test_dir();
  write_file(dir / "tube.glb", tube_glb());
  write_file(dir / "box.obj", spine_box_obj());
  const std::string glb = (dir / "tube.glb").string(), out = (dir / "out.glb").string();
  const std::string report = (dir / "out.json").string();
  const std::vector<std::vector<std::string>> commands = {
      {"skin", glb, "-o", out, "--report", report, "--mode", "soft"},
      {"rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
       (dir / "box.obj").string(), "-o", out, "--mode", "blend"},
      {"eval", glb, "--mode", "rigidly"},
      {"skin", glb, "-o", out, "--mode"},  // no value
  };
  for (const auto& args : commands) {
    const CliRun run = run_cli(args, dir / "run");
    EXPECT_EQ(run.exit_code, 1) << args[0] << ": " << run.err;
    EXPECT_EQ(run.err.rfind("autorig: error: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find("--mode"), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(fs::exists(out)) << args[0];
    EXPECT_FALSE(fs::exists(report)) << args[0];
  }
}

TEST(ModeOption, SmoothBlendsTheTubeAndRigidPutsItOnOneJoint) {
  const fs::path dir = fresh_test_dir();
  write_file(dir / "tube.glb", tube_glb());
  const Skinned smooth = skin(dir / "tube.glb", dir / "smooth.glb", dir, {"--mode", "smooth"});
  ASSERT_EQ(smooth.run.exit_code, 0) << smooth.run.err;
  EXPECT_EQ(smooth.report.at("shells").at(0).at("treatment"), "smooth");
  EXPECT_EQ(smooth.report["shells"][0]
                .at("treatment_reason")
                .get<std::string>()
                .rfind("smooth (--mode smooth)", 0),
            0u);
  EXPECT_EQ(smooth.report.at("summary").at("smooth_shells"), 1);
  EXPECT_NE(smooth.run.out.find(std::string("\n1 ") + kSmoothLine), std::string::npos)
      << smooth.run.out;
  const auto blended =
      influence_counts(read_skinned_gltf((dir / "smooth.glb").string()).answer_key);
  ASSERT_EQ(blended.size(), 240u);
  EXPECT_GT(count_above(blended, 1), 24u) << "more than two rings are blended";

  const Skinned rigid = skin(dir / "tube.glb", dir / "rigid.glb", dir, {"--mode", "rigid"});
  expect_all_rigid(rigid, dir / "rigid.glb", 240);
  EXPECT_EQ(rigid.report.at("shells").at(0).at("treatment_reason"), "rigid (--mode rigid)");
}

// ---- the deer
// --------------------------------------------------------------------------------------

TEST(ModeOnTheDeer, AutoMakesTheBodySmoothWithSeveralInfluencesPerVertex) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  const Skinned s = skin(deer(), dir / "out.glb", dir);
  ASSERT_EQ(s.run.exit_code, 0) << s.run.err;
  const json& body = s.report.at("shells").at(0);
  EXPECT_EQ(body.at("treatment"), "smooth");
  EXPECT_EQ(body.at("treatment_reason").get<std::string>().rfind("smooth: its skin bends at", 0),
            0u)
      << body["treatment_reason"];
  EXPECT_GE(s.report.at("summary").at("smooth_shells").get<int>(), 1);
  EXPECT_NE(s.run.out.find(std::string("\n1 ") + kSmoothLine), std::string::npos) << s.run.out;

  const SkinnedFile out = read_skinned_gltf((dir / "out.glb").string());
  const auto counts = influence_counts(out.answer_key);
  ASSERT_EQ(counts.size(), 4276u);
  EXPECT_EQ(std::count(counts.begin(), counts.end(), 0u), 0) << "every vertex weighted";
  EXPECT_EQ(count_above(counts, 4), 0u);
  EXPECT_GT(count_above(counts, 1), counts.size() / 4) << "a body bends almost everywhere";
  EXPECT_GT(count_above(counts, 2), 0u);
  for (std::size_t v = 0; v < counts.size(); ++v) {
    double sum = 0;
    for (std::uint32_t k = out.answer_key.start[v]; k < out.answer_key.start[v + 1]; ++k)
      sum += out.answer_key.influences[k].weight;
    EXPECT_NEAR(sum, 1.0, 1e-6) << "vertex " << v;
  }
}

TEST(ModeOnTheDeer, RigidModeGivesOneInfluencePerVertex) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  expect_all_rigid(skin(deer(), dir / "out.glb", dir, {"--mode", "rigid"}), dir / "out.glb", 4276);
}

TEST(ModeOnTheDeer, AnOverrideMakesTheBodyRigid) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  const Skinned first = skin(deer(), dir / "first.glb", dir);
  ASSERT_EQ(first.run.exit_code, 0) << first.run.err;
  const json& body = first.report.at("shells").at(0);
  ASSERT_EQ(body.at("treatment"), "smooth");
  json overrides = {
      {"overrides",
       {{{"shell", {{"center", body.at("center")}, {"vertices", body.at("welded_vertices")}}},
         {"treatment", "rigid"},
         {"note", "the body, whole"}}}}};
  write_file(dir / "overrides.json", overrides.dump(1));
  const Skinned s =
      skin(deer(), dir / "out.glb", dir, {"--overrides", (dir / "overrides.json").string()});
  expect_all_rigid(s, dir / "out.glb", 4276);
  EXPECT_EQ(s.run.err.find("matches no shell"), std::string::npos) << s.run.err;
  EXPECT_EQ(s.report.at("shells").at(0).at("treatment_reason"), "rigid: an override says so");
}

TEST(ModeOnTheDeer, ABadTreatmentOverrideNamesTheFileAndThePlaceAndWritesNothing) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  const json shell = {{"center", {0, 0, 0}}, {"vertices", 1051}};
  const struct {
    json override_entry;
    std::string pointer, message;
  } cases[] = {
      {{{"shell", shell}, {"treatment", "soft"}},
       "/overrides/0/treatment",
       "expected \"rigid\" or \"smooth\""},
      {{{"shell", shell}, {"treatment", 1}},
       "/overrides/0/treatment",
       "expected \"rigid\" or \"smooth\""},
      {{{"shell", shell}, {"treatment", "smooth"}, {"joint", "Torso"}},
       "/overrides/0/joint",
       "a smooth shell is blended over several joints"},
  };
  for (const auto& c : cases) {
    write_file(dir / "bad.json", json{{"overrides", {c.override_entry}}}.dump());
    const CliRun run =
        run_cli({"skin", deer().string(), "-o", (dir / "out.glb").string(), "--report",
                 (dir / "report.json").string(), "--overrides", (dir / "bad.json").string()},
                dir / "run");
    EXPECT_EQ(run.exit_code, 2) << run.err;
    // One error line (after the reader's warnings): the file, the place in it, what is wrong.
    const std::string expected =
        "autorig: error: " + (dir / "bad.json").string() + ": at " + c.pointer + ": " + c.message;
    EXPECT_EQ(run.err.find(expected), run.err.rfind("autorig: error: ")) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
    EXPECT_FALSE(fs::exists(dir / "report.json"));
  }
}

TEST(ModeOnTheDeer, EvalScoresWhatTheModeSkins) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  std::map<std::string, json> scores;
  for (const char* mode : {"auto", "rigid", "smooth"}) {
    const CliRun run = run_cli({"eval", deer().string(), "--json", "--mode", mode}, dir / "run");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    scores[mode] = json::parse(run.out);
  }
  // The deer is one body that bends at every joint: whole on one joint, its vertices go far from
  // where the artist's weights put them; blended, they stay near.
  const double smooth = scores["smooth"].at("vertex_error_mean").get<double>();
  const double rigid = scores["rigid"].at("vertex_error_mean").get<double>();
  EXPECT_LT(4 * smooth, rigid);
  EXPECT_EQ(scores["auto"].at("vertex_error_mean"), scores["smooth"].at("vertex_error_mean"))
      << "auto makes the body smooth";
}

TEST(ModeOnTheDeer, EvalBreaksTheVertexErrorDownByRegion) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  const CliRun run = run_cli({"eval", deer().string(), "--json", "--by-region"}, dir / "run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json doc = json::parse(run.out);
  const json& regions = doc.at("vertex_error_by_region");
  ASSERT_GT(regions.size(), 5u);
  // Every vertex is in one region (the deer's weights are all finite), the shares add up to the
  // whole error, and the regions' errors to the file's mean.
  std::size_t vertices = 0;
  double share = 0, error = 0, last = 1;
  for (const json& r : regions) {
    vertices += r.at("vertices").get<std::size_t>();
    share += r.at("share").get<double>();
    error += r.at("mean").get<double>() * r.at("vertices").get<double>();
    EXPECT_LE(r.at("share").get<double>(), last) << "the largest share first";
    last = r.at("share").get<double>();
    EXPECT_LE(r.at("weights").size(), 3u);
  }
  EXPECT_EQ(vertices, 4276u);
  EXPECT_NEAR(share, 1.0, 1e-9);
  EXPECT_NEAR(error / 4276, doc.at("vertex_error_mean").get<double>(), 1e-9);
  const CliRun text = run_cli({"eval", deer().string(), "--by-region"}, dir / "run");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("vertex error by region"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("  " + regions[0].at("joint").get<std::string>() + ": "),
            std::string::npos)
      << text.out;
}

TEST(ModeOnTheDeer, TheJsonAndMayaWeightsHoldSeveralWeightsPerVertex) {
  SKIP_WITHOUT_DEER();
  const fs::path dir = fresh_test_dir();
  for (const char* name : {"w.json", "w.xml"}) {
    const CliRun run = run_cli({"skin", deer().string(), "-o", (dir / name).string()}, dir / "run");
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const auto from_json = json_weights(json::parse(read_file(dir / "w.json")));
  const auto from_xml = xml_weights(xml_test::parse(read_file(dir / "w.xml")));
  ASSERT_EQ(from_json.size(), 4276u);
  ASSERT_EQ(from_xml.size(), from_json.size());
  std::size_t several = 0;
  for (std::size_t v = 0; v < from_json.size(); ++v) {
    const auto& j = from_json[v];
    EXPECT_GE(j.size(), 1u) << "vertex " << v;
    EXPECT_LE(j.size(), 4u) << "vertex " << v;
    several += j.size() > 1;
    double sum = 0;
    for (const auto& [joint, w] : j) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-5) << "vertex " << v;
    // The XML holds the same weights, to its 6 decimals (a float's rounding on top).
    ASSERT_EQ(from_xml[v].size(), j.size()) << "vertex " << v;
    for (const auto& [joint, w] : j) {
      const auto it = from_xml[v].find(maya_name(joint));
      ASSERT_NE(it, from_xml[v].end()) << "vertex " << v << " joint " << joint;
      EXPECT_NEAR(it->second, w, 1e-6) << "vertex " << v << " joint " << joint;
    }
  }
  EXPECT_GT(several, from_json.size() / 4);
}

}  // namespace autorig::testing
