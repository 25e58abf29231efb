// `skin` and `eval` on a Draco-compressed glTF (KHR_draco_mesh_compression), made here with the
// Draco encoder (tests/skinning/draco_test_files.h): they work as on the file uncompressed, and a
// broken stream is an input error (exit 2) that names the file and the extension, with no output.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../skinning/draco_test_files.h"
#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

fs::path write_in(const fs::path& dir, const std::string& name, const gltf_test::Builder& b) {
  const fs::path path = dir / name;
  write_file(path, b.glb());
  return path;
}

TEST(DracoCli, SkinAndEvalGiveWhatTheUncompressedFileGives) {
  const fs::path dir = fresh_test_dir();
  const gltf_test::GridMesh g = gltf_test::grid_mesh();
  gltf_test::DracoOptions options;
  options.edgebreaker = true;
  options.position_bits = 12;
  const fs::path plain = write_in(dir, "grid.glb", gltf_test::grid_glb(g, false));
  const fs::path draco = write_in(dir, "grid_draco.glb", gltf_test::grid_glb(g, true, options));

  const CliRun eval_plain = run_cli({"eval", plain.string(), "--json"}, dir);
  const CliRun eval_draco = run_cli({"eval", draco.string(), "--json"}, dir);
  ASSERT_EQ(eval_plain.exit_code, 0) << eval_plain.err;
  ASSERT_EQ(eval_draco.exit_code, 0) << eval_draco.err;
  const auto plain_report = nlohmann::json::parse(eval_plain.out);
  const auto draco_report = nlohmann::json::parse(eval_draco.out);
  for (const char* key : {"vertices", "shells", "correct", "flagged", "wrong_unflagged"}) {
    ASSERT_TRUE(plain_report.contains(key)) << key << ": " << eval_plain.out;
    EXPECT_EQ(draco_report[key], plain_report[key]) << key << ": " << eval_draco.out;
  }
  // The positions are quantised to 12 bits: the deformation errors barely move.
  EXPECT_NEAR(draco_report["vertex_error_mean"].get<double>(),
              plain_report["vertex_error_mean"].get<double>(), 1e-3)
      << eval_draco.out;

  const fs::path out = dir / "grid_draco.reskinned.glb";
  const CliRun skin = run_cli({"skin", draco.string(), "-o", out.string()}, dir);
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(gltf_test::glb_json(out.string()).dump().find("KHR_draco"), std::string::npos);
  const CliRun again = run_cli({"eval", out.string()}, dir);
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST(DracoCli, ABrokenStreamExitsTwoNamingTheFileAndWritesNothing) {
  const fs::path dir = fresh_test_dir();
  const gltf_test::GridMesh g = gltf_test::grid_mesh();
  std::vector<int> ids;
  const std::string stream = gltf_test::draco_stream(g, {}, ids);
  const fs::path broken = write_in(
      dir, "broken.glb", gltf_test::grid_glb(g, true, {}, stream.substr(0, stream.size() / 3)));
  const fs::path out = dir / "broken_out.glb";
  for (const char* command : {"skin", "eval"}) {
    CliRun run = command == std::string("skin")
                     ? run_cli({command, broken.string(), "-o", out.string()}, dir)
                     : run_cli({command, broken.string()}, dir);
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
    EXPECT_NE(run.err.find(broken.string()), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression"),
              std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find("is broken"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace autorig::testing
