// Inputs past autorig's limits, at the command line (docs/architecture.md, "Input limits"): JSON
// nested 10^5 deep in each JSON input, names and paths longer than the limits, numbers beyond a
// double in a glTF, buffer URIs that leave the asset's folder or name no regular file, a declared
// count of 2^31 vertices, and an FBX bone name that is not UTF-8. Each is exit code 2 with one
// error naming the file (never a crash, a stall or "internal error") and writes nothing, or, for
// the bone name, valid UTF-8 in every output.
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../skinning/fbx_test_files.h"
#include "../skinning/gltf_test_builder.h"
#include "cli_runner.h"

// AddressSanitizer: GCC says so with __SANITIZE_ADDRESS__, clang (14) only through __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define AUTORIG_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AUTORIG_TEST_ASAN 1
#endif
#endif

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']');
}

// A template that builds: a root module and its guide.
const char* kRootTemplate =
    R"({"modules": [{"type": "root", "name": "root", "guides": {"cog": [0, 1, 0]}}]})";

// Refused as invalid input: exit code 2, an error naming `file`, holding `part`; no crash and no
// internal error.
void expect_input_error(const CliRun& run, const std::string& file, const std::string& part) {
  const std::string err = run.err.substr(0, 600);
  EXPECT_EQ(run.signal, 0) << "killed by signal " << run.signal << "\n" << err;
  EXPECT_EQ(run.exit_code, 2) << err;
  EXPECT_EQ(run.err.find("internal error"), std::string::npos) << err;
  EXPECT_NE(run.err.find("autorig: error: " + file), std::string::npos) << err;
  EXPECT_NE(run.err.find(part), std::string::npos) << "expected \"" << part << "\" in:\n" << err;
}

TEST(InputLimitsCli, JsonNestedAHundredThousandDeepInAnyJsonInputIsAnErrorNotACrash) {
  const fs::path dir = fresh_test_dir();
  const std::string deep = nested(100000);
  const fs::path root = dir / "root.json", deep_template = dir / "deep_template.json",
                 deep_guides = dir / "deep.guides.json",
                 deep_overrides = dir / "deep.overrides.json";
  write_file(root, kRootTemplate);
  write_file(deep_template,
             R"({"modules": [{"type": "root", "name": "root", "guides": {"cog": )" + deep + "}}]}");
  write_file(deep_guides, "{\"root_C_cog\": " + deep + "}");
  write_file(deep_overrides, "{\"overrides\": " + deep + "}");
  expect_input_error(run_cli({"validate", deep_template.string()}, dir), deep_template.string(),
                     "deeper than 128 levels");
  expect_input_error(run_cli({"validate", root.string(), "--guides", deep_guides.string()}, dir),
                     deep_guides.string() + ":1:", "deeper than 128 levels");
  const fs::path out = dir / "out" / "weights.json";
  expect_input_error(
      run_cli({"skin", "--rig", root.string(), "--mesh", test_data_path("meshes/pieces.obj"), "-o",
               out.string(), "--overrides", deep_overrides.string()},
              dir),
      deep_overrides.string(), "deeper than 128 levels");
  EXPECT_FALSE(fs::exists(out));

  // glTF extras: the document is written as text, with the deep value put in by hand.
  gltf_test::Builder b = gltf_test::two_bones();
  b.doc["nodes"][0]["extras"] = "DEEP";
  std::string text = b.gltf_with_data_uri();
  text.replace(text.find("\"DEEP\""), 6, deep);
  const fs::path gltf = dir / "deep_extras.gltf";
  write_file(gltf, text);
  expect_input_error(run_cli({"skin", gltf.string(), "-o", (dir / "out" / "x.glb").string()}, dir),
                     gltf.string() + ":", "deeper than 128 levels");
  EXPECT_FALSE(fs::exists(dir / "out" / "x.glb"));
}

TEST(InputLimitsCli, AHundredThousandCharacterModuleNameOrNamingPatternIsAnErrorAtOnce) {
  const fs::path dir = fresh_test_dir();
  const std::string long_name(100000, 'a');
  const fs::path name = dir / "long_name.json", pattern = dir / "long_pattern.json";
  write_file(name, R"({"modules": [{"type": "root", "name": ")" + long_name + "\"}]}");
  write_file(pattern, R"({"naming": {"pattern": "{)" + long_name +
                          R"(}"}, "modules": [{"type": "root", "name": "root"}]})");
  expect_input_error(run_cli({"validate", name.string()}, dir), name.string(),
                     "at /modules/0/name: the module name is 100000 bytes long");
  expect_input_error(run_cli({"validate", pattern.string()}, dir), pattern.string(),
                     "at /naming/pattern: the naming pattern is 100002 bytes long");
}

TEST(InputLimitsCli, OverLongPathsAreInputErrorsSayingSo) {
  const fs::path dir = fresh_test_dir();
  const std::string long_component(300, 'b');
  std::string long_path;
  while (long_path.size() < 5000) long_path += "folder/";  // 5005 bytes
  CliRun run = run_cli({"validate", long_path + "x.json"}, dir);
  expect_input_error(run, "folder/folder/", "the path is 5011 bytes long; a path is at most 4095");
  run = run_cli({"validate", (dir / (long_component + ".json")).string()}, dir);
  expect_input_error(run, dir.string(), "a name in the path is 305 bytes long");
  run = run_cli({"shells", long_path + "x.obj"}, dir);
  expect_input_error(run, "folder/folder/", "the path is 5010 bytes long; a path is at most 4095");
  run = run_cli({"skin", (dir / long_component).string() + ".glb", "-o", (dir / "o.glb").string()},
                dir);
  expect_input_error(run, dir.string(), "a name in the path is 304 bytes long");
  // A name too long inside a template ("extends"), which the system refuses.
  const fs::path extends = dir / "extends.json";
  write_file(extends, "{\"extends\": \"" + long_component + ".json\", \"modules\": []}");
  run = run_cli({"validate", extends.string()}, dir);
  expect_input_error(run,
                     extends.string() + ": at /extends: ", "cannot read the extended template");
}

TEST(InputLimitsCli, ANumberBeyondADoubleInAGltfIsAnInputError) {
  const fs::path dir = fresh_test_dir();
  gltf_test::Builder b = gltf_test::two_bones();
  b.doc["nodes"][1]["translation"] = {0, "HUGE", 0};
  std::string text = b.gltf_with_data_uri();
  text.replace(text.find("\"HUGE\""), 6, "1e999");
  const fs::path gltf = dir / "huge.gltf";
  write_file(gltf, text);
  expect_input_error(run_cli({"eval", gltf.string()}, dir), gltf.string() + ":",
                     "not a valid glTF file: the number 1e999 is too large");
}

// two_bones() as a .gltf in `folder` whose one buffer is at `uri`; its bytes are written to
// `bin` (when not empty).
fs::path gltf_with_buffer_at(const fs::path& folder, const std::string& name,
                             const std::string& uri, const fs::path& bin = {}) {
  gltf_test::Builder b = gltf_test::two_bones();
  json doc = b.doc;
  doc["buffers"] = json::array({json{{"byteLength", b.bin.size()}, {"uri", uri}}});
  const fs::path path = folder / name;
  write_file(path, doc.dump(1));
  if (!bin.empty()) write_file(bin, std::string(b.bin.begin(), b.bin.end()));
  return path;
}

TEST(InputLimitsCli, BufferUrisLeavingTheAssetsFolderOrNamingNoRegularFileAreRefused) {
  const fs::path dir = fresh_test_dir();
  const fs::path asset = dir / "asset", outside = dir / "outside" / "secret.bin";
  const fs::path ok_bin = asset / "buffer.bin";
  gltf_with_buffer_at(asset, "ok.gltf", "buffer.bin", ok_bin);
  gltf_with_buffer_at(asset, "unused.gltf", "x", outside);  // writes the same bytes outside
  fs::create_directories(asset / "sub");
  fs::create_symlink(outside, asset / "link_out.bin");
  fs::create_symlink("/dev/zero", asset / "zero.bin");
  fs::create_symlink(ok_bin, asset / "link_in.bin");
  ASSERT_EQ(::mkfifo((asset / "pipe.bin").c_str(), 0600), 0);

  const fs::path out = dir / "out" / "o.glb";
  auto skin = [&](const fs::path& gltf) {
    return run_cli({"skin", gltf.string(), "-o", out.string()}, dir);
  };
  const std::string abs = outside.string();
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"../outside/secret.bin", "outside the asset's folder"},
      {"sub/../../outside/secret.bin", "outside the asset's folder"},
      {abs, "only a relative path inside the asset's folder"},
      {"file://" + abs, "only a relative path inside the asset's folder"},
      {"%2F" + abs.substr(1), "only a relative path inside the asset's folder"},
      {"/dev/zero", "only a relative path inside the asset's folder"},
      {"link_out.bin", "outside the asset's folder"},
      {"zero.bin", "outside the asset's folder"},
      {"sub", "not a regular file"},
      {".", "not a regular file"},
      {"pipe.bin", "not a regular file"},
      {"missing.bin", "cannot open the buffer file missing.bin"},
      {std::string(300, 'c') + ".bin", "a name in the URI is 304 bytes long"},
  };
  for (const auto& [uri, part] : refused) {
    const fs::path gltf = gltf_with_buffer_at(asset, "refused.gltf", uri);
    expect_input_error(skin(gltf), gltf.string() + ": at /buffers/0/uri: ", part);
    EXPECT_FALSE(fs::exists(out)) << uri;
  }
  for (const std::string uri : {"buffer.bin", "sub/../buffer.bin", "link_in.bin", "./buffer.bin"}) {
    const CliRun run = skin(gltf_with_buffer_at(asset, "inside.gltf", uri));
    EXPECT_EQ(run.exit_code, 0) << uri << "\n" << run.err;
    EXPECT_TRUE(fs::exists(out)) << uri;
    fs::remove(out);
  }
  // A data URI still reads, and a file longer than byteLength gives only byteLength bytes.
  write_file(asset / "data.gltf", gltf_test::two_bones().gltf_with_data_uri());
  EXPECT_EQ(skin(asset / "data.gltf").exit_code, 0);
  std::ofstream(ok_bin, std::ios::binary | std::ios::app) << std::string(1 << 16, 'x');
  EXPECT_EQ(skin(asset / "ok.gltf").exit_code, 0);
  EXPECT_LT(fs::file_size(out), std::size_t{1} << 16) << "the file's tail reached the output";
}

// Runs autorig with `args` in a 3 GB address space, so that an allocation of many gigabytes fails
// at once rather than swapping (a sanitizer's shadow memory needs more, so that build runs
// without the limit); expects exit code 2 and returns the error.
std::string expect_exit_two_in_little_memory(const std::vector<std::string>& args,
                                             const fs::path& dir) {
  std::string command = "ulimit -v 3000000; '" + std::string(AUTORIG_CLI) + "'";
#if defined(AUTORIG_TEST_ASAN)
  command = "'" + std::string(AUTORIG_CLI) + "'";
#endif
  for (const std::string& arg : args) command += " '" + arg + "'";
  const fs::path err = dir / "err.txt";
  const int status = std::system((command + " >/dev/null 2>'" + err.string() + "'").c_str());
  const std::string message = read_file(err);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status << "\n" << message;
  EXPECT_EQ(message.find("internal error"), std::string::npos) << message;
  return message;
}

TEST(InputLimitsCli, ADeclaredCountOfTwoToThe31VerticesIsRefusedBeforeAnythingIsAllocated) {
  const fs::path dir = fresh_test_dir();
  gltf_test::Builder b = gltf_test::two_bones();
  const json& prim = b.doc["meshes"][0]["primitives"][0];
  for (const char* attribute : {"POSITION", "JOINTS_0", "WEIGHTS_0"})
    b.doc["accessors"][prim["attributes"][attribute].get<int>()]["count"] = 1u << 31;
  b.doc["accessors"][prim["indices"].get<int>()]["count"] = 3u << 29;
  const std::string glb = (dir / "count_2_31.glb").string();
  write_file(glb, b.glb());
  const fs::path out = dir / "o.glb";
  const std::string message =
      expect_exit_two_in_little_memory({"skin", glb, "-o", out.string()}, dir);
  EXPECT_NE(message.find("/count: 2147483648 elements of 12 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("do not fit in bufferView"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out));
}

TEST(InputLimitsCli, ABinaryFbxArrayDeclaringMoreThanItsBytesHoldIsRefusedBeforeAssimpAllocates) {
  const fs::path skeleton = fs::path(AUTORIG_SHARED_DIR) / "models" / "Skeleton.fbx";
  if (!fs::exists(skeleton)) GTEST_SKIP() << skeleton << " is absent: no binary FBX to change";
  const fs::path dir = fresh_test_dir();
  std::string bytes = read_file(skeleton);
  // A node's name is followed by its properties: "Vertices", 'd', then the array's count.
  const std::size_t at = bytes.find(std::string("Vertices") + 'd');
  ASSERT_NE(at, std::string::npos);
  for (const std::uint32_t count : {0xFFFFFFFFu, 1u << 31}) {
    std::memcpy(bytes.data() + at + 9, &count, 4);
    const fs::path fbx = dir / ("count_" + std::to_string(count) + ".fbx");
    write_file(fbx, bytes);
    const std::string message = expect_exit_two_in_little_memory({"eval", fbx.string()}, dir);
    EXPECT_NE(message.find(fbx.string() + ": at byte "), std::string::npos) << message;
    EXPECT_NE(message.find("its array 'Vertices' declares " + std::to_string(count) + " elements"),
              std::string::npos)
        << message;
  }
}

TEST(InputLimitsCli, ABoneNameThatIsNotUtf8GivesValidUtf8InEveryOutput) {
  const fs::path dir = fresh_test_dir();
  std::string leg = fbx_test::leg_fbx();
  leg.replace(leg.find("Model::hip"), 10, "Model::h\xFF\xFEp");
  const fs::path fbx = dir / "bad_name.fbx";
  write_file(fbx, leg);
  const std::string weights = (dir / "w.json").string(), report = (dir / "r.json").string(),
                    glb = (dir / "o.glb").string();
  CliRun run = run_cli({"skin", fbx.string(), "-o", weights, "--report", report}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = run_cli({"skin", fbx.string(), "-o", glb}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string replaced = "h\xEF\xBF\xBD\xEF\xBF\xBDp";  // each bad byte a U+FFFD
  // The hip left out: eval lists it, and its shells, as wrong, against their truth the hip.
  run = run_cli({"eval", fbx.string(), "--json", "--no-deform", replaced}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // nlohmann refuses to parse text that is not UTF-8, so each parse checks the whole output.
  for (const std::string& text : {read_file(weights), read_file(report), run.out}) {
    EXPECT_TRUE(json::accept(text)) << text.substr(0, 300);
    EXPECT_NE(text.find(replaced), std::string::npos) << text.substr(0, 300);
  }
  const std::string bytes = gltf_test::read_bytes(glb);
  ASSERT_GT(bytes.size(), 20u);
  const std::string chunk = bytes.substr(20, gltf_test::le32(bytes, 12));
  EXPECT_TRUE(json::accept(chunk));
  EXPECT_NE(chunk.find(replaced), std::string::npos);
}

TEST(InputLimitsCli, JointNamesLongerThanTheLimitAreInputErrors) {
  const fs::path dir = fresh_test_dir();
  const std::string long_name(300, 'n');
  std::string leg = fbx_test::leg_fbx();
  leg.replace(leg.find("Model::knee"), 11, "Model::" + long_name);
  const fs::path fbx = dir / "long_bone.fbx";
  write_file(fbx, leg);
  expect_input_error(run_cli({"eval", fbx.string()}, dir), fbx.string(),
                     "has a name of 300 bytes; a name is at most 255");
  gltf_test::Builder b = gltf_test::two_bones();
  b.doc["nodes"][1]["name"] = long_name;
  const std::string glb = (dir / "long_joint_name.glb").string();
  write_file(glb, b.glb());
  expect_input_error(run_cli({"eval", glb}, dir), glb,
                     "at /nodes/1/name: the joint's name is 300 bytes long");
}

}  // namespace
}  // namespace autorig::testing
