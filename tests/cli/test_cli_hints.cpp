// What the command line tells a new user who slips (issue 12, item 10): a mistyped command gets the
// closest one, the mesh formats are named in full (FBX included) in help and errors, and a skeleton
// file given where a template is expected is named as one.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

TEST(CommandHints, AMistypedCommandSuggestsTheClosestOne) {
  fs::path dir = fresh_test_dir();
  for (const auto& [typed, meant] : std::vector<std::pair<std::string, std::string>>{
           {"biuld", "build"}, {"vaildate", "validate"}, {"skni", "skin"}}) {
    CliRun run = run_cli({typed, "configs/biped.json"}, dir);
    EXPECT_EQ(run.exit_code, 1) << typed << ": " << run.err;
    EXPECT_NE(run.err.find("unknown command '" + typed + "' (did you mean '" + meant + "'?)"),
              std::string::npos)
        << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  CliRun far = run_cli({"xyzzyq"}, dir);
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_NE(far.err.find("the commands are build, validate"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

TEST(CommandHints, MeshHelpAndTheMeshFormatErrorNameEveryFormatFbxIncluded) {
  fs::path dir = fresh_test_dir();
  for (const char* command : {"rig", "skin", "shells"}) {
    CliRun help = run_cli({command, "--help"}, dir);
    EXPECT_EQ(help.exit_code, 0);
    for (const char* format : {"OBJ", "PLY", "OFF", "STL", "glTF", "FBX"})
      EXPECT_NE(help.out.find(format), std::string::npos) << command << " --help: " << format;
  }
  std::ofstream(dir / "body.dae") << "<COLLADA/>";
  CliRun run = run_cli({"rig", source_path("configs/biped.json").string(), "--guides",
                        source_path("configs/biped.guides.json").string(), "--mesh",
                        (dir / "body.dae").string(), "-o", (dir / "out.glb").string()},
                       dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("(expected .obj, .ply, .off, .stl, .gltf, .glb or .fbx)"),
            std::string::npos)
      << run.err;
}

TEST(CommandHints, ASkeletonFileGivenAsATemplateIsNamedAsOne) {
  fs::path dir = fresh_test_dir();
  fs::path skeleton = dir / "biped.skeleton.json";
  ASSERT_EQ(run_cli({"build", source_path("configs/biped.json").string(), "--guides",
                     source_path("configs/biped.guides.json").string(), "-o", skeleton.string()},
                    dir)
                .exit_code,
            0);
  for (const char* command : {"validate", "build"}) {
    std::vector<std::string> args = {command, skeleton.string()};
    if (std::string(command) == "build") args.insert(args.end(), {"-o", (dir / "x.json").string()});
    CliRun run = run_cli(args, dir);
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
    const std::vector<std::string> parts = {
        skeleton.string() + ": at /format: this is a skeleton file", "not a rig template",
        "autorig skin --rig " + skeleton.string()};
    for (const std::string& part : parts)
      EXPECT_NE(run.err.find(part), std::string::npos) << part << " in " << run.err;
    EXPECT_EQ(run.err.find("unknown key"), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

}  // namespace
}  // namespace autorig::testing
