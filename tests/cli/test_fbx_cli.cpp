// FBX input at the command line: `eval`, `skin` and `shells` on ../shared/models/Skeleton.fbx
// (against Skeleton.glb, the same character converted by Assimp) and Spider.fbx, and broken FBX
// files (exit 2, one error naming the file, no output).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../skinning/fbx_test_files.h"
#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

fs::path model(const std::string& name) {
  return fs::path(AUTORIG_SHARED_DIR) / "models" / name;
}

#define SKIP_WITHOUT(name)      \
  if (!fs::exists(model(name))) \
  GTEST_SKIP() << model(name).string() << " is absent (the shared models are not here)"

// `eval`'s text without the file's name and the figures that come from the rigidity of the
// file's weights (Skeleton.glb lost the FBX's Neck weights in its conversion: see
// docs/rigid-skinning.md, "Skinned input files"), and so without how the shells move against
// those weights: the counts, each shell's deformation, the vertex error, and the shells listed as
// wrong only for how they move (their joint is their truth).
std::string without_name_and_rigidity(std::string text, const std::string& name) {
  if (text.rfind(name + ": ", 0) == 0) text = text.substr(name.size());
  const std::size_t flagged = text.find("flagged shells:");
  std::string wrong = text.substr(0, flagged);
  wrong = std::regex_replace(
      wrong, std::regex("  shell [^\\n]*: ([^ ]+) \\(confidence [^)]*\\), truth \\1 [^\\n]*\\n"),
      "");
  text = wrong + text.substr(flagged);
  text = std::regex_replace(text, std::regex("rigid moves right [0-9]+/[0-9]+"), "rigid moves -");
  text = std::regex_replace(text, std::regex("wrong but not flagged [0-9]+"), "wrong but not -");
  text = std::regex_replace(
      text, std::regex(", (does not move|moves) right \\(deform error [0-9.]+\\)"), "");
  text = std::regex_replace(text, std::regex("rigid correct [0-9]+/[0-9]+"), "rigid correct -");
  text = std::regex_replace(text, std::regex("\\([0-9]+ rigid\\)"), "(- rigid)");
  // The vertex error compares every vertex's skinning with those weights too.
  text = std::regex_replace(text, std::regex("vertex error mean [0-9.]+, p95 [0-9.]+"),
                            "vertex error -");
  return std::regex_replace(text, std::regex("rigidity [0-9.]+"), "rigidity -");
}

bool referee_available() {
  return fs::exists(fs::path(AUTORIG_SHARED_DIR) / "referee" / "referee.py") &&
         std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

TEST(FbxCli, EvalOfSkeletonFbxGivesTheFiguresOfSkeletonGlbWithEveryStrategy) {
  SKIP_WITHOUT("Skeleton.fbx");
  SKIP_WITHOUT("Skeleton.glb");
  const fs::path dir = fresh_test_dir();
  for (const std::string strategy : {"bone_fit", "u_direction", "nearest_center"}) {
    CliRun fbx = run_cli({"eval", model("Skeleton.fbx").string(), "--strategy", strategy}, dir);
    CliRun glb = run_cli({"eval", model("Skeleton.glb").string(), "--strategy", strategy}, dir);
    ASSERT_EQ(fbx.exit_code, 0) << fbx.err;
    ASSERT_EQ(glb.exit_code, 0) << glb.err;
    EXPECT_NE(fbx.out.find("Skeleton.fbx: correct "), std::string::npos) << fbx.out;
    EXPECT_NE(fbx.out.find(" 17 shells (15 rigid)"), std::string::npos) << fbx.out;
    EXPECT_NE(glb.out.find(" 17 shells (17 rigid)"), std::string::npos) << glb.out;
    // Every other figure, every wrong and flagged shell with its centre, joint, confidence and
    // candidates: the same.
    EXPECT_EQ(without_name_and_rigidity(fbx.out, "Skeleton.fbx"),
              without_name_and_rigidity(glb.out, "Skeleton.glb"))
        << strategy;
  }
}

TEST(FbxCli, SkinOfAnFbxWritesANewGlbAndTheWeightsOfTheGlb) {
  SKIP_WITHOUT("Skeleton.fbx");
  SKIP_WITHOUT("Skeleton.glb");
  const fs::path dir = fresh_test_dir();
  CliRun glb = run_cli({"skin", model("Skeleton.fbx").string(), "-o", (dir / "out.glb").string(),
                        "--report", (dir / "report.json").string()},
                       dir);
  ASSERT_EQ(glb.exit_code, 0) << glb.err;
  EXPECT_NE(glb.out.find("skinned glTF -> " + (dir / "out.glb").string()), std::string::npos)
      << glb.out;
  EXPECT_EQ(read_file(dir / "out.glb").substr(0, 4), "glTF");
  EXPECT_TRUE(fs::exists(dir / "report.json"));

  // The written glb reads back with the FBX's vertices and skeleton: eval scores our own weights.
  CliRun back = run_cli({"eval", (dir / "out.glb").string()}, dir);
  ASSERT_EQ(back.exit_code, 0) << back.err;
  EXPECT_NE(back.out.find("correct 17/17  rigid correct 17/17  rigid moves right 17/17  flagged"),
            std::string::npos)
      << back.out;
  EXPECT_NE(back.out.find(", 2045 vertices, 12 joints"), std::string::npos) << back.out;

  // Weights as JSON: the same as from the glb, vertex for vertex.
  CliRun fbx_json =
      run_cli({"skin", model("Skeleton.fbx").string(), "-o", (dir / "fbx.json").string()}, dir);
  CliRun glb_json =
      run_cli({"skin", model("Skeleton.glb").string(), "-o", (dir / "glb.json").string()}, dir);
  ASSERT_EQ(fbx_json.exit_code, 0) << fbx_json.err;
  ASSERT_EQ(glb_json.exit_code, 0) << glb_json.err;
  EXPECT_EQ(read_file(dir / "fbx.json"), read_file(dir / "glb.json"));

  // The glb written from the FBX has the glb's vertices, so the referee scores it against the glb.
  if (!referee_available()) return;
  const fs::path out = dir / "referee.out";
  const std::string command = "/usr/bin/python3 '" +
                              (fs::path(AUTORIG_SHARED_DIR) / "referee" / "referee.py").string() +
                              "' score '" + model("Skeleton.glb").string() + "' '" +
                              (dir / "out.glb").string() + "' >'" + out.string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(out);
  CliRun eval = run_cli({"eval", model("Skeleton.glb").string()}, dir);
  const std::regex figures("correct [0-9]+/[0-9]+  rigid correct [0-9]+/[0-9]+");
  std::smatch ours, referee;
  const std::string scored = read_file(out);
  ASSERT_TRUE(std::regex_search(eval.out, ours, figures)) << eval.out;
  ASSERT_TRUE(std::regex_search(scored, referee, figures)) << scored;
  EXPECT_EQ(ours.str(), referee.str()) << scored << "\n" << eval.out;
}

TEST(FbxCli, SpiderFbxIsReadByEvalSkinAndShells) {
  SKIP_WITHOUT("Spider.fbx");
  const fs::path dir = fresh_test_dir();
  CliRun eval = run_cli({"eval", model("Spider.fbx").string()}, dir);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(eval.out, m,
                        std::regex("^Spider\\.fbx: correct [0-9]+/15  rigid correct [0-9]+/6  "
                                   "rigid moves right [0-9]+/6  flagged [0-9]+  wrong but not "
                                   "flagged [0-9]+\n")))
      << eval.out;
  EXPECT_NE(eval.out.find(", 5386 vertices, 39 joints"), std::string::npos) << eval.out;

  CliRun shells = run_cli({"shells", model("Spider.fbx").string()}, dir);
  ASSERT_EQ(shells.exit_code, 0) << shells.err;
  EXPECT_NE(shells.out.find(": 15 shells; 5386 vertices"), std::string::npos) << shells.out;

  CliRun skin =
      run_cli({"skin", model("Spider.fbx").string(), "-o", (dir / "spider.glb").string()}, dir);
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  CliRun back = run_cli({"shells", (dir / "spider.glb").string()}, dir);
  ASSERT_EQ(back.exit_code, 0) << back.err;
  EXPECT_NE(back.out.find(": 15 shells; 5386 vertices"), std::string::npos) << back.out;
}

TEST(FbxCli, ABrokenFbxExitsTwoWithOneErrorAndNoOutput) {
  const fs::path dir = fresh_test_dir();
  const std::string leg = fbx_test::leg_fbx();
  struct Broken {
    std::string name, bytes, expected;
  };
  const std::vector<Broken> files = {
      {"truncated.fbx", leg.substr(0, leg.size() / 4), "cannot be read"},
      {"truncated_binary.fbx", std::string("Kaydara FBX Binary  \0\x1a\0\xe8\x1c", 25),
       "cannot be read"},
      {"obj_named.fbx", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not an FBX file"},
      {"no_mesh.fbx", fbx_test::leg_fbx({.meshes = false}), "has no mesh"},
      {"no_bones.fbx", fbx_test::leg_fbx({.skin = false}), "has no bones"},
      {"bad_cluster.fbx", fbx_test::leg_fbx({.bad_index = true}), "cannot be read"},
  };
  for (const Broken& b : files) {
    const fs::path in = dir / b.name;
    fbx_test::write_file(in, b.bytes);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"skin", in.string(), "-o", (dir / "out.glb").string()},
          std::vector<std::string>{"eval", in.string()},
          std::vector<std::string>{"shells", in.string()}}) {
      CliRun run = run_cli(args, dir);
      EXPECT_EQ(run.exit_code, 2) << b.name << " " << args[0] << ": " << run.err;
      EXPECT_EQ(run.err.rfind("autorig: error: " + in.string() + ": ", 0), 0u) << run.err;
      EXPECT_NE(run.err.find(b.expected), std::string::npos) << run.err;
      EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
      EXPECT_TRUE(run.out.empty()) << run.out;
      EXPECT_FALSE(fs::exists(dir / "out.glb")) << b.name;
    }
  }
}

}  // namespace
}  // namespace autorig::testing
