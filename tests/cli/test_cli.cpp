// The `autorig` command line as a user meets it: building the shipped configs, the skeleton file
// it writes, the module listing, the schema, help and exit codes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "framework/orientation.h"
#include "framework/registry.h"
#include "framework/rig_template.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct Config {
  std::string template_path, guides_path;
};

Config shipped(const std::string& name) {
  return {source_path("configs/" + name + ".json").string(),
          source_path("configs/" + name + ".guides.json").string()};
}

CliRun build(const Config& config, const fs::path& output, const fs::path& dir) {
  return run_cli(
      {"build", config.template_path, "--guides", config.guides_path, "-o", output.string()}, dir);
}

// Builds a shipped config and returns the parsed skeleton file.
json build_and_read(const std::string& name, const fs::path& dir) {
  fs::path output = dir / (name + ".skeleton.json");
  CliRun run = build(shipped(name), output, dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  if (!fs::exists(output)) return json();
  return json::parse(read_file(output));
}

Vec3 vec(const json& v) {
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}
Quat quat(const json& q) {
  return Quat(q.at(3).get<double>(), q.at(0).get<double>(), q.at(1).get<double>(),
              q.at(2).get<double>());
}

// Joint objects by ID.
std::map<std::string, json> joints_by_id(const json& skeleton) {
  std::map<std::string, json> out;
  for (const json& j : skeleton.at("joints")) out[j.at("id").get<std::string>()] = j;
  return out;
}

class BuildBrachur : public ::testing::Test {
 protected:
  void SetUp() override {
    skeleton_ = build_and_read("brachur", fresh_test_dir());
    ASSERT_TRUE(skeleton_.is_object());
    joints_ = joints_by_id(skeleton_);
  }
  // Chains made by `module` (its main chain first), in file order.
  std::vector<json> chains_of(const std::string& module) const {
    std::vector<json> out;
    for (const json& c : skeleton_.at("chains"))
      if (c.at("module") == module) out.push_back(c);
    return out;
  }
  json skeleton_;
  std::map<std::string, json> joints_;
};

TEST_F(BuildBrachur, GivesAtLeastSixtyJoints) {
  EXPECT_GE(skeleton_.at("joints").size(), 60u);
}

TEST_F(BuildBrachur, ListsEveryParentBeforeItsChildren) {
  std::set<std::string> seen;
  for (const json& j : skeleton_.at("joints")) {
    const json& parent = j.at("parent");
    if (!parent.is_null()) {
      EXPECT_TRUE(seen.count(parent.get<std::string>())) << j.at("id") << " before " << parent;
    }
    EXPECT_TRUE(seen.insert(j.at("id").get<std::string>()).second) << "duplicate " << j.at("id");
  }
}

TEST_F(BuildBrachur, EveryJointNamesAnExistingPreviousAndNextJoint) {
  for (const json& j : skeleton_.at("joints")) {
    for (const char* key : {"previous", "next"}) {
      ASSERT_TRUE(j.contains(key) && j.at(key).is_string()) << j.at("id") << " has no " << key;
      EXPECT_TRUE(joints_.count(j.at(key).get<std::string>()))
          << j.at("id") << " " << key << " " << j.at(key);
    }
  }
}

TEST_F(BuildBrachur, ChainsStartAtTheirAttachJointAndEndOnThemselves) {
  for (const json& c : skeleton_.at("chains")) {
    const json& ids = c.at("joints");
    ASSERT_FALSE(ids.empty());
    const json& first = joints_.at(ids.front().get<std::string>());
    const json& last = joints_.at(ids.back().get<std::string>());
    if (!c.at("attach").is_null()) {
      EXPECT_EQ(first.at("previous"), c.at("attach")) << c.at("name");
    }
    EXPECT_EQ(last.at("next"), ids.back()) << c.at("name");
  }
}

// Arms are the main chains of human_arm modules; the template says which modules those are.
TEST_F(BuildBrachur, HasFourArmsTwoOfThemEndingInClaws) {
  RigTemplate t = load_template(shipped("brachur").template_path);
  std::vector<std::string> arms, claws;
  for (const ModuleSpec& m : t.modules) {
    std::vector<std::string> instances = {t.naming.format(m.name, m.side, "")};
    if (m.mirror) instances.push_back(t.naming.format(m.name, opposite(m.side), ""));
    if (m.type == "human_arm") arms.insert(arms.end(), instances.begin(), instances.end());
    if (m.type == "claw") claws.insert(claws.end(), instances.begin(), instances.end());
  }
  ASSERT_EQ(arms.size(), 4u);
  int arms_with_claws = 0;
  for (const std::string& arm : arms) {
    std::vector<json> chains = chains_of(arm);
    ASSERT_FALSE(chains.empty()) << arm;
    const json& arm_joints = chains.front().at("joints");
    bool has_claw = std::any_of(claws.begin(), claws.end(), [&](const std::string& claw) {
      std::vector<json> claw_chains = chains_of(claw);
      return !claw_chains.empty() &&
             std::find(arm_joints.begin(), arm_joints.end(), claw_chains.front().at("attach")) !=
                 arm_joints.end();
    });
    arms_with_claws += has_claw ? 1 : 0;
  }
  EXPECT_EQ(arms_with_claws, 2);
}

TEST_F(BuildBrachur, HasATailOfAtLeastEightJoints) {
  RigTemplate t = load_template(shipped("brachur").template_path);
  auto tail = std::find_if(t.modules.begin(), t.modules.end(),
                           [](const ModuleSpec& m) { return m.type == "basic_tail"; });
  ASSERT_NE(tail, t.modules.end());
  std::vector<json> chains = chains_of(t.naming.format(tail->name, tail->side, ""));
  ASSERT_FALSE(chains.empty());
  EXPECT_GE(chains.front().at("joints").size(), 8u);
}

// Every mirrored module's twin has the same chains, joint for joint, mirrored across X = 0 in
// position and, by behaviour mirroring, in orientation.
TEST_F(BuildBrachur, MirrorTwinsAreMirrorImages) {
  RigTemplate t = load_template(shipped("brachur").template_path);
  int pairs = 0;
  for (const ModuleSpec& m : t.modules) {
    if (!m.mirror) continue;
    std::vector<json> source = chains_of(t.naming.format(m.name, m.side, ""));
    std::vector<json> twin = chains_of(t.naming.format(m.name, opposite(m.side), ""));
    ASSERT_FALSE(source.empty()) << m.name;
    ASSERT_EQ(source.size(), twin.size()) << m.name;
    for (std::size_t c = 0; c < source.size(); ++c) {
      const json &a = source[c].at("joints"), &b = twin[c].at("joints");
      ASSERT_EQ(a.size(), b.size()) << source[c].at("name");
      for (std::size_t k = 0; k < a.size(); ++k) {
        const json &ja = joints_.at(a[k].get<std::string>()),
                   &jb = joints_.at(b[k].get<std::string>());
        EXPECT_NE(ja.at("side"), jb.at("side"));
        EXPECT_LT((mirror_position(vec(ja.at("position"))) - vec(jb.at("position"))).norm(), 1e-6)
            << ja.at("id") << " and " << jb.at("id");
        Quat expected = mirror_behavior(quat(ja.at("orientation")));
        EXPECT_NEAR(std::abs(expected.dot(quat(jb.at("orientation")))), 1.0, 1e-6)
            << ja.at("id") << " and " << jb.at("id");
        ++pairs;
      }
    }
  }
  EXPECT_GT(pairs, 0);
}

TEST(BuildCommand, BuildingTwiceGivesByteIdenticalFiles) {
  fs::path dir = fresh_test_dir();
  ASSERT_EQ(build(shipped("brachur"), dir / "first.json", dir).exit_code, 0);
  ASSERT_EQ(build(shipped("brachur"), dir / "second.json", dir).exit_code, 0);
  std::string first = read_file(dir / "first.json");
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, read_file(dir / "second.json"));
}

TEST(BuildCommand, EveryShippedConfigBuildsWithItsGuides) {
  fs::path dir = fresh_test_dir();
  for (const char* name : {"biped", "brachur", "quadruped"}) {
    fs::path output = dir / (std::string(name) + ".skeleton.json");
    CliRun run = build(shipped(name), output, dir);
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.err;
    EXPECT_TRUE(fs::exists(output)) << name;
    EXPECT_NE(run.out.find(output.string()), std::string::npos)
        << "the summary names the output: " << run.out;
    EXPECT_NE(run.out.find("joints"), std::string::npos) << run.out;
  }
}

TEST(BuildCommand, DashWritesTheSkeletonToStdoutAndTheSummaryToStderr) {
  fs::path dir = fresh_test_dir();
  ASSERT_EQ(build(shipped("biped"), dir / "file.json", dir).exit_code, 0);
  CliRun run = build(shipped("biped"), "-", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, read_file(dir / "file.json"));
  EXPECT_NE(run.err.find("built biped"), std::string::npos) << run.err;
}

TEST(BuildCommand, CreatesMissingOutputFolders) {
  fs::path dir = fresh_test_dir();
  fs::path output = dir / "a" / "b" / "rig.json";
  EXPECT_EQ(build(shipped("biped"), output, dir).exit_code, 0);
  EXPECT_TRUE(fs::exists(output));
}

TEST(BuildCommand, AnUnwritableOutputExitsThreeAndLeavesNoFile) {
  fs::path dir = fresh_test_dir();
  // A regular file where the output's folder should be: nothing can be created under it.
  fs::path blocker = dir / "not_a_folder";
  { std::ofstream(blocker) << "x"; }
  CliRun run = build(shipped("biped"), blocker / "rig.json", dir);
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(run.err.rfind("autorig: error: ", 0), 0u) << run.err;
  EXPECT_EQ(read_file(blocker), "x");
}

TEST(BuildCommand, AMissingTemplateIsInvalidInput) {
  fs::path dir = fresh_test_dir();
  CliRun run =
      run_cli({"build", (dir / "nowhere.json").string(), "-o", (dir / "out.json").string()}, dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("nowhere.json"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(BuildCommand, AMissingGuidesFileIsInvalidInputAndWritesNothing) {
  fs::path dir = fresh_test_dir();
  Config config = shipped("brachur");
  config.guides_path = (dir / "nowhere.guides.json").string();
  CliRun run = build(config, dir / "out.json", dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("nowhere.guides.json"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(ValidateCommand, AcceptsEveryShippedConfig) {
  fs::path dir = fresh_test_dir();
  for (const char* name : {"biped", "brachur", "quadruped"}) {
    Config config = shipped(name);
    CliRun run = run_cli({"validate", config.template_path, "--guides", config.guides_path}, dir);
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.err;
    EXPECT_EQ(run.out.rfind("ok: ", 0), 0u) << run.out;
    EXPECT_NE(run.out.find(" modules"), std::string::npos) << run.out;
  }
}

TEST(ModulesCommand, JsonListsEveryRegisteredTypeWithItsOptions) {
  CliRun run = run_cli({"modules", "--json"}, fresh_test_dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  json doc = json::parse(run.out);
  std::vector<std::string> listed;
  for (const json& m : doc.at("modules")) {
    listed.push_back(m.at("type").get<std::string>());
    const ModuleType* type = ModuleRegistry::instance().find(listed.back());
    ASSERT_NE(type, nullptr) << listed.back();
    EXPECT_EQ(m.at("help"), type->help);
    ASSERT_EQ(m.at("options").size(), type->options.size()) << listed.back();
    for (std::size_t i = 0; i < type->options.size(); ++i) {
      const json& o = m.at("options")[i];
      EXPECT_EQ(o.at("name"), type->options[i].name);
      EXPECT_EQ(o.at("type"), option_type_name(type->options[i].type));
      EXPECT_EQ(o.at("required"), type->options[i].required());
      if (!type->options[i].required()) {
        EXPECT_EQ(o.at("default"), type->options[i].default_value);
      }
    }
  }
  EXPECT_EQ(listed, ModuleRegistry::instance().names());
  EXPECT_FALSE(listed.empty());
}

TEST(ModulesCommand, TextNamesEveryTypeAndOption) {
  CliRun run = run_cli({"modules"}, fresh_test_dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const auto& [name, type] : ModuleRegistry::instance().types()) {
    EXPECT_NE(run.out.find("\n" + name + "\n"), std::string::npos) << name;
    for (const OptionSpec& o : type.options)
      EXPECT_NE(run.out.find(o.name), std::string::npos) << o.name;
  }
  EXPECT_NE(run.out.find("required"), std::string::npos) << "basic_chain's length is required";
}

TEST(ModulesCommand, ListsOnlyTheTypesAskedFor) {
  CliRun run = run_cli({"modules", "claw", "--json"}, fresh_test_dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  json doc = json::parse(run.out);
  ASSERT_EQ(doc.at("modules").size(), 1u);
  EXPECT_EQ(doc.at("modules")[0].at("type"), "claw");
}

TEST(ModulesCommand, AnUnknownTypeSuggestsTheClosest) {
  CliRun run = run_cli({"modules", "basic_fingr"}, fresh_test_dir());
  EXPECT_EQ(run.exit_code, 1) << "a type named on the command line is a usage error";
  EXPECT_NE(run.err.find("did you mean 'basic_finger'"), std::string::npos) << run.err;
}

TEST(SchemaCommand, MatchesTheCommittedSchemaByteForByte) {
  fs::path dir = fresh_test_dir();
  CliRun run = run_cli({"schema"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string committed = read_file(source_path("configs/rig.schema.json"));
  EXPECT_FALSE(committed.empty()) << "configs/rig.schema.json is missing";
  EXPECT_TRUE(run.out == committed) << "configs/rig.schema.json is out of date; regenerate it with "
                                       "`build/tools/autorig schema -o configs/rig.schema.json`";
  ASSERT_EQ(run_cli({"schema", "-o", (dir / "schema.json").string()}, dir).exit_code, 0);
  EXPECT_EQ(read_file(dir / "schema.json"), run.out);
  EXPECT_NO_THROW(json::parse(run.out));
}

// The module reference in docs/templates.md is the CLI's own output, pasted; this keeps it current.
TEST(Documentation, TheTemplateGuideShowsTheModulesAsTheCliPrintsThem) {
  CliRun run = run_cli({"modules"}, fresh_test_dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string guide = read_file(source_path("docs/templates.md"));
  EXPECT_NE(guide.find(run.out), std::string::npos)
      << "docs/templates.md's module reference is out of date: paste the output of "
         "`build/tools/autorig modules` into it";
}

TEST(CommandLine, HelpDocumentsTheExitCodes) {
  CliRun run = run_cli({"--help"}, fresh_test_dir());
  EXPECT_EQ(run.exit_code, 0);
  for (const char* text :
       {"Exit codes", "0  success", "1  usage error", "2  invalid input", "3  cannot write",
        "4  internal error", "build", "validate", "modules", "schema"})
    EXPECT_NE(run.out.find(text), std::string::npos) << text << " in\n" << run.out;
}

TEST(CommandLine, SubcommandHelpAlsoDocumentsTheExitCodes) {
  CliRun run = run_cli({"build", "--help"}, fresh_test_dir());
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("--output"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("Exit codes"), std::string::npos) << run.out;
}

TEST(CommandLine, UsageErrorsExitOneWithOneErrorLine) {
  fs::path dir = fresh_test_dir();
  std::string brachur = shipped("brachur").template_path;
  const std::vector<std::vector<std::string>> mistakes = {
      {},                                          // no command
      {"frobnicate"},                              // unknown command
      {"build", brachur},                          // no -o
      {"build", "-o", (dir / "x.json").string()},  // no template
      {"validate", brachur, "--no-such-flag"},
      {"validate", brachur, "extra"},
  };
  for (const auto& args : mistakes) {
    CliRun run = run_cli(args, dir);
    std::string shown = args.empty() ? "(nothing)" : args.front();
    EXPECT_EQ(run.exit_code, 1) << shown << ": " << run.err;
    EXPECT_EQ(run.err.rfind("autorig: error: ", 0), 0u) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

TEST(CommandLine, VersionPrintsTheProjectVersion) {
  CliRun run = run_cli({"--version"}, fresh_test_dir());
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_FALSE(run.out.empty());
}

}  // namespace
}  // namespace autorig::testing
