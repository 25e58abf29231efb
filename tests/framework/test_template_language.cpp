// The template language beyond joint IDs: parents by module and joint label, named joints in a
// chain, repeated modules ("count"), per-module orientation, and the warnings for templates that
// build but are probably wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/builder.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/registry.h"
#include "framework/schema.h"
#include "framework/skeleton_json.h"

using namespace autorig;
using nlohmann::json;

namespace {

RigTemplate load(const std::string& text, const std::string& file = "test.json") {
  return load_template_json(parse_json_text(text, file), file);
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

// A built rig with the warnings the builder gave.
struct Built {
  Rig rig;
  std::vector<std::string> warnings;
};

Built build_warned(const std::string& text) {
  Built out;
  out.rig = build_rig(load(text), nullptr, &out.warnings);
  return out;
}

Rig build(const std::string& text, const std::string& file = "test.json") {
  return build_rig(load(text, file));
}

Error build_error(const std::string& text) {
  try {
    build(text);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "the template built, but an error was expected";
  return Error("", "", "");
}

std::string parent_of(const Rig& rig, const std::string& id) {
  const Skeleton& s = rig.skeleton;
  int parent = s[s.index(id)].parent;
  return parent < 0 ? "" : s[parent].id;
}

// A spine, a mirrored arm and a hand; `arm_parent` and `hand_parent` are JSON values.
std::string arms(const std::string& arm_parent, const std::string& hand_parent,
                 const std::string& naming = "") {
  return R"({ )" + naming + R"( "modules": [
    {"type": "basic_spine", "name": "spine", "length": 3, "guides": {"start": [0, 100, 0], "end": [0, 140, 0]}},
    {"type": "human_arm", "name": "arm", "side": "left", "mirror": true, "parent": )" +
         arm_parent + R"(,
     "guides": {"points": [[3, 140, 0], [15, 140, -1], [45, 138, -4], [72, 138, 0], [80, 138, 0]]}},
    {"type": "hand", "name": "hand", "side": "left", "mirror": true, "parent": )" +
         hand_parent + R"(, "fingers": ["index"], "finger_lengths": [2],
     "guides": {"index": {"start": [81, 138, 0], "end": [90, 138, 0]}}}
  ]})";
}

const std::string kStudioNaming = R"("naming": {"pattern": "{side}_{name}_{index}_jnt"},)";

}  // namespace

// --- Parents by module and joint label (issue 12, item 6) -------------------------------------

TEST(ParentByModule, DottedAndObjectFormsNameTheSameJointsAsIDs) {
  Rig by_id = build(arms(R"("spine_C_3")", R"("arm_L_wrist")"));
  Rig dotted = build(arms(R"("spine.3")", R"("arm.wrist")"));
  Rig object =
      build(arms(R"({"module": "spine", "joint": "3"})", R"({"module": "arm", "joint": "wrist"})"));
  EXPECT_EQ(skeleton_to_text(by_id), skeleton_to_text(dotted));
  EXPECT_EQ(skeleton_to_text(by_id), skeleton_to_text(object));
  // The twin hangs from the mirrored joint, as with IDs.
  EXPECT_EQ(parent_of(dotted, "hand_index_R_1"), "arm_R_wrist");
  EXPECT_EQ(parent_of(dotted, "arm_R_clavicle"), "spine_C_3");
}

TEST(ParentByModule, WorksWithAStudioNamingPattern) {
  Rig rig = build(arms(R"("spine.end")", R"({"module": "arm", "joint": "wrist"})", kStudioNaming));
  EXPECT_EQ(parent_of(rig, "L_arm_clavicle_jnt"), "C_spine_end_jnt");
  EXPECT_EQ(parent_of(rig, "R_hand_index_1_jnt"), "R_arm_wrist_jnt");
}

TEST(ParentByModule, ObjectFormWithoutJointIsTheModulesFirstJoint) {
  Rig rig = build(R"({"modules": [
    {"type": "root", "name": "root", "guides": {"cog": [0, 10, 0]}},
    {"type": "basic_chain", "name": "antenna", "length": 1, "parent": {"module": "root"},
     "guides": {"start": [0, 1, 0], "end": [0, 2, 0]}}]})");
  EXPECT_EQ(parent_of(rig, "antenna_C_1"), "root_C");
}

TEST(ParentByModule, TheBipedExtendedWithAStudioNamingPatternBuilds) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  const std::string file = std::string(AUTORIG_BINARY_DIR) + "/test_output/studio_biped.json";
  std::filesystem::create_directories(std::filesystem::path(file).parent_path());
  std::ofstream(file) << R"({"extends": ")" + dir + R"(biped.json",
    "naming": {"pattern": "{side}_{name}_{index}_jnt", "padding": 2}})";
  RigTemplate studio = load_template(file);
  GuideFile guides = load_guides(dir + "biped.guides.json");
  Rig rig = build_rig(studio, &guides);
  Rig biped = build_rig(load_template(dir + "biped.json"), &guides);
  ASSERT_EQ(rig.skeleton.size(), biped.skeleton.size());
  EXPECT_EQ(parent_of(rig, "L_arm_clavicle_jnt"), "C_spine_05_jnt");
  EXPECT_EQ(parent_of(rig, "L_hand_thumb_01_jnt"), "L_arm_wrist_jnt");
  for (std::size_t i = 0; i < rig.skeleton.size(); ++i)
    EXPECT_TRUE(rig.skeleton[i].position.isApprox(biped.skeleton[i].position, 1e-12))
        << rig.skeleton[i].id;
}

TEST(ParentByModule, AnUnknownModuleSuggestsTheClosestName) {
  Error e = build_error(arms(R"("spnie.3")", R"("arm_L_wrist")"));
  EXPECT_EQ(e.pointer(), "/modules/1/parent");
  EXPECT_NE(e.message().find("parent module 'spnie'"), std::string::npos) << e.message();
  EXPECT_NE(e.message().find("did you mean 'spine'?"), std::string::npos) << e.message();
  Error o = build_error(arms(R"({"module": "spnie", "joint": "3"})", R"("arm_L_wrist")"));
  EXPECT_EQ(o.pointer(), "/modules/1/parent/module");
  EXPECT_NE(o.message().find("did you mean 'spine'?"), std::string::npos) << o.message();
}

TEST(ParentByModule, AnUnknownLabelSuggestsTheClosestLabelAndListsThem) {
  Error e = build_error(arms(R"("spine_C_3")", R"({"module": "arm", "joint": "wirst"})"));
  EXPECT_EQ(e.pointer(), "/modules/2/parent/joint");
  EXPECT_NE(e.message().find("has no joint 'wirst' (did you mean 'wrist'?)"), std::string::npos)
      << e.message();
  EXPECT_NE(e.message().find("clavicle, shoulder, elbow, wrist, end"), std::string::npos)
      << e.message();
  Error d = build_error(arms(R"("spine.ned")", R"("arm_L_wrist")"));
  EXPECT_EQ(d.pointer(), "/modules/1/parent");
  EXPECT_NE(d.message().find("did you mean 'end'?"), std::string::npos) << d.message();
}

TEST(ParentByModule, AModuleOnBothSidesNeedsItsSideFromTheCenter) {
  std::string t = R"({"modules": [
    {"type": "basic_spine", "name": "spine", "length": 1, "guides": {"start": [0, 0, 0], "end": [0, 1, 0]}},
    {"type": "basic_chain", "name": "arm", "side": "left", "mirror": true, "length": 1, "parent": "spine.1",
     "guides": {"start": [1, 1, 0], "end": [2, 1, 0]}},
    {"type": "basic_chain", "name": "strap", "length": 1, "parent": PARENT,
     "guides": {"start": [0, 2, 0], "end": [0, 3, 0]}}]})";
  auto with = [&](const std::string& parent) {
    std::string s = t;
    return s.replace(s.find("PARENT"), 6, parent);
  };
  Error e = build_error(with(R"("arm.end")"));
  EXPECT_EQ(e.pointer(), "/modules/2/parent");
  EXPECT_NE(e.message().find("is on both sides; say which"), std::string::npos) << e.message();
  Rig rig = build(with(R"({"module": "arm", "side": "right", "joint": "end"})"));
  EXPECT_EQ(parent_of(rig, "strap_C_1"), "arm_R_end");
}

TEST(ParentByModule, AParentObjectIsCheckedForForm) {
  Error e = build_error(arms(R"({"joint": "3"})", R"("arm_L_wrist")"));
  EXPECT_EQ(e.pointer(), "/modules/1/parent");
  EXPECT_NE(e.message().find("needs \"module\""), std::string::npos) << e.message();
  Error k = build_error(arms(R"({"module": "spine", "jiont": "3"})", R"("arm_L_wrist")"));
  EXPECT_EQ(k.pointer(), "/modules/1/parent/jiont");
  EXPECT_NE(k.message().find("did you mean 'joint'?"), std::string::npos) << k.message();
}

// --- Named joints and repeated modules (issue 12, item 7) -------------------------------------

const char* kSpider = R"({"modules": [
  {"type": "basic_spine", "name": "body", "length": 2, "guides": {"start": [0, 10, -5], "end": [0, 10, 5]}},
  {"type": "basic_chain", "name": "leg", "side": "left", "mirror": true, "count": 4,
   "joint_names": ["coxa", "femur", "tibia", "tarsus"], "parent": "body.2",
   "guides": [
     {"points": [[1, 10, 3], [3, 12, 5], [6, 13, 7], [9, 8, 9], [11, 0, 10]]},
     {"points": [[1, 10, 1], [3, 12, 2], [6, 13, 3], [9, 8, 4], [11, 0, 4]]},
     {"points": [[1, 10, -1], [3, 12, -2], [6, 13, -3], [9, 8, -4], [11, 0, -4]]},
     {"points": [[1, 10, -3], [3, 12, -5], [6, 13, -7], [9, 8, -9], [11, 0, -10]]}]}]})";

// A guide's joint number matches whatever the naming's padding, as a parent's does: "2" and "02"
// both place antenna_C_02, and a number the chain lacks is still an error.
TEST(GuidesByJoint, ANumberPlacesItsJointWhateverThePadding) {
  for (const char* label : {"2", "02", "antenna_C_02"}) {
    Rig rig = build(std::string(R"({"naming": {"padding": 2}, "modules": [
      {"type": "basic_chain", "name": "antenna", "length": 3,
       "guides": {"start": [0, 1, 0], "end": [0, 4, 0], "joints": {")") +
                    label + R"(": [5, 5, 5]}}}]})");
    EXPECT_EQ(rig.skeleton[1].id, "antenna_C_02");
    EXPECT_TRUE(rig.skeleton[1].position.isApprox(Vec3(5, 5, 5))) << label;
  }
  EXPECT_THROW(build(R"({"naming": {"padding": 2}, "modules": [
      {"type": "basic_chain", "name": "antenna", "length": 3,
       "guides": {"start": [0, 1, 0], "end": [0, 4, 0], "joints": {"7": [5, 5, 5]}}}]})"),
               Error);
}

TEST(NamedJoints, AChainsJointsTakeTheirNames) {
  Rig rig = build(R"({"modules": [
    {"type": "basic_chain", "name": "leg", "side": "left", "joint_names": ["coxa", "femur", "tibia", "tarsus"],
     "guides": {"start": [1, 0, 0], "end": [5, 0, 0], "joints": {"tibia": [3, 1, 0]}}}]})");
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < rig.skeleton.size(); ++i) ids.push_back(rig.skeleton[i].id);
  EXPECT_EQ(ids, (std::vector<std::string>{"leg_L_coxa", "leg_L_femur", "leg_L_tibia",
                                           "leg_L_tarsus", "leg_L_end"}));
  EXPECT_TRUE(rig.skeleton[2].position.isApprox(Vec3(3, 1, 0)));
}

TEST(NamedJoints, WorkInEveryBasicChainAndInAClaw) {
  Rig rig = build(R"({"modules": [
    {"type": "basic_spine", "name": "spine", "joint_names": ["pelvis", "chest"], "guides": {"start": [0, 0, 0], "end": [0, 2, 0]}},
    {"type": "claw", "name": "claw", "parent": "spine.chest", "joint_names": ["dactyl"],
     "guides": {"base": [0, 3, 0], "upper": {"start": [0, 3, 1], "end": [0, 4, 1]}, "lower": {"start": [0, 3, -1], "end": [0, 4, -1]}}}]})");
  EXPECT_EQ(parent_of(rig, "claw_C_base"), "spine_C_chest");
  EXPECT_EQ(parent_of(rig, "claw_C_upper_end"), "claw_C_upper_dactyl");
}

TEST(NamedJoints, AreCheckedAgainstTheLengthAndEachOther) {
  auto message = [](const std::string& module) {
    return build_error(R"({"modules": [)" + module + "]}").message();
  };
  EXPECT_NE(
      message(R"({"type": "basic_chain", "name": "leg", "length": 3, "joint_names": ["a", "b"]})")
          .find("option 'length' is 3 but 'joint_names' names 2 joints"),
      std::string::npos);
  EXPECT_NE(message(R"({"type": "basic_chain", "name": "leg", "joint_names": ["a", "a"]})")
                .find("names 'a' twice"),
            std::string::npos);
  EXPECT_NE(message(R"({"type": "basic_chain", "name": "leg", "joint_names": ["a", "end"]})")
                .find("is the end joint's label"),
            std::string::npos);
  EXPECT_NE(message(R"({"type": "basic_chain", "name": "leg", "joint_names": ["a b"]})")
                .find("must be letters, digits and underscores"),
            std::string::npos);
  EXPECT_NE(message(R"({"type": "basic_chain", "name": "leg"})").find("missing option 'length'"),
            std::string::npos);
  EXPECT_NE(message(R"({"type": "basic_chain", "name": "leg", "joint_names": []})")
                .find("give the chain's joint names or its length"),
            std::string::npos);
}

TEST(RepeatedModules, ACountMakesNumberedCopiesEachWithItsGuides) {
  Built built = build_warned(kSpider);
  const Rig& rig = built.rig;
  EXPECT_EQ(rig.skeleton.size(), 3u + 8u * 5u);
  for (const char* id : {"leg1_L_coxa", "leg4_L_end", "leg1_R_tarsus", "leg4_R_end"})
    EXPECT_TRUE(rig.skeleton.find(id)) << id;
  EXPECT_EQ(parent_of(rig, "leg3_R_coxa"), "body_C_2");
  const Skeleton& s = rig.skeleton;
  EXPECT_TRUE(s[s.index("leg2_L_end")].position.isApprox(Vec3(11, 0, 4)));
  EXPECT_TRUE(s[s.index("leg2_R_end")].position.isApprox(Vec3(-11, 0, 4)));
  EXPECT_TRUE(s[s.index("leg4_L_coxa")].position.isApprox(Vec3(1, 10, -3)));
  EXPECT_TRUE(built.warnings.empty()) << joined(built.warnings);
}

TEST(RepeatedModules, CopiesCanBeParentsAndAreGuidedFromAGuidesFile) {
  std::string t = R"({"modules": [
    {"type": "basic_spine", "name": "body", "length": 1, "guides": {"start": [0, 0, 0], "end": [0, 1, 0]}},
    {"type": "basic_chain", "name": "leg", "side": "left", "count": 2, "length": 1, "parent": "body.1"},
    {"type": "basic_finger", "name": "claw", "side": "left", "length": 1, "parent": "leg2.end",
     "guides": {"start": [3, 0, 0], "end": [4, 0, 0]}}]})";
  GuideFile guides = load_guides_json(json::parse(R"({"modules": {"leg": [
    {"start": [1, 0, 0], "end": [2, 0, 0]}, {"start": [1, 0, 1], "end": [3, 0, 1]}]}})"),
                                      "g.json");
  Rig rig = build_rig(load(t), &guides);
  EXPECT_EQ(parent_of(rig, "claw_L_1"), "leg2_L_end");
  EXPECT_TRUE(rig.skeleton[rig.skeleton.index("leg2_L_end")].position.isApprox(Vec3(3, 0, 1)));
  GuideFile short_list = load_guides_json(
      json::parse(R"({"modules": {"leg": [{"start": [1, 0, 0], "end": [2, 0, 0]}]}})"), "g.json");
  try {
    build_rig(load(t), &short_list);
    ADD_FAILURE() << "a guides list of the wrong length built";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "g.json");
    EXPECT_EQ(e.pointer(), "/modules/leg");
    EXPECT_NE(e.message().find("2 copies but 1 guides objects"), std::string::npos) << e.message();
  }
}

TEST(RepeatedModules, CountAndGuideListsAreChecked) {
  Error zero = build_error(
      R"({"modules": [{"type": "basic_chain", "name": "leg", "length": 1, "count": 0}]})");
  EXPECT_EQ(zero.pointer(), "/modules/0/count");
  Error list =
      build_error(R"({"modules": [{"type": "basic_chain", "name": "leg", "length": 1, "count": 2,
    "guides": [{"start": [0, 0, 0], "end": [1, 0, 0]}]}]})");
  EXPECT_EQ(list.pointer(), "/modules/0/guides");
  EXPECT_NE(list.message().find("\"count\": 2 but 1 guides objects"), std::string::npos);
  Error no_count = build_error(R"({"modules": [{"type": "basic_chain", "name": "leg", "length": 1,
    "guides": [{"start": [0, 0, 0], "end": [1, 0, 0]}]}]})");
  EXPECT_NE(no_count.message().find("is for a module with a \"count\""), std::string::npos);
  // A copy's guide errors point into its own guides object.
  Error bad =
      build_error(R"({"modules": [{"type": "basic_chain", "name": "leg", "length": 1, "count": 2,
    "guides": [{"start": [0, 0, 0], "end": [1, 0, 0]}, {"start": [0, 0], "end": [1, 0, 0]}]}]})");
  EXPECT_EQ(bad.pointer(), "/modules/0/guides/1/start");
}

TEST(RepeatedModules, AnExtendingTemplateReplacesOrRemovesAllCopies) {
  const std::string dir = std::string(AUTORIG_BINARY_DIR) + "/test_output/copies";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/base.json") << R"({"modules": [
    {"type": "basic_spine", "name": "body", "length": 1},
    {"type": "basic_chain", "name": "leg", "side": "left", "count": 3, "length": 2, "parent": "body.1"},
    {"type": "basic_tail", "name": "tail", "parent": "body.1"}]})";
  std::ofstream(dir + "/fewer.json") << R"({"extends": "base.json", "modules": [
    {"type": "basic_chain", "name": "leg", "side": "left", "count": 2, "length": 2, "parent": "body.1"}]})";
  std::ofstream(dir + "/none.json") << R"({"extends": "base.json", "remove": ["leg"]})";
  std::vector<std::string> names;
  for (const ModuleSpec& m : load_template(dir + "/fewer.json").modules) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"body", "leg1", "leg2", "tail"}));
  EXPECT_EQ(load_template(dir + "/none.json").modules.size(), 2u);
}

TEST(RepeatedModules, TheSchemaAndTheModuleListShowCountAndJointNames) {
  nlohmann::ordered_json schema = rig_template_schema();
  const auto& chain = schema["definitions"]["module_basic_chain"];
  EXPECT_TRUE(chain["properties"].contains("count"));
  EXPECT_TRUE(chain["properties"].contains("joint_names"));
  EXPECT_TRUE(chain["properties"].contains("orientation"));
  EXPECT_TRUE(chain["properties"]["options"]["properties"].contains("joint_names"));
  // The chain's length is required unless its joints are named.
  std::string all_of = chain["allOf"].dump();
  EXPECT_NE(all_of.find(R"({"required":["joint_names"]})"), std::string::npos) << all_of;
  const ModuleType& type = ModuleRegistry::instance().get("basic_tail");
  EXPECT_TRUE(std::any_of(type.options.begin(), type.options.end(),
                          [](const OptionSpec& o) { return o.name == "joint_names"; }));
}

// --- Per-module orientation (issue 12, item 8) ------------------------------------------------

TEST(ModuleOrientation, AModuleCanAimAnotherAxis) {
  Rig rig = build(R"({"modules": [
    {"type": "basic_spine", "name": "spine", "length": 2, "guides": {"start": [0, 0, 0], "end": [0, 0, 10]}},
    {"type": "basic_tail", "name": "tail", "length": 2, "parent": "spine.1", "orientation": {"aim": "-z", "up": "x"},
     "guides": {"start": [0, 0, -1], "end": [0, -10, -1]}}]})");
  const Skeleton& s = rig.skeleton;
  auto axis = [&](const std::string& id, const Vec3& local) {
    return (s[s.index(id)].orientation * local).eval();
  };
  // The spine keeps the template's convention (X down the bone); the tail aims -Z down its bone.
  EXPECT_TRUE(axis("spine_C_1", Vec3::UnitX()).isApprox(Vec3::UnitZ(), 1e-9));
  EXPECT_TRUE(axis("tail_C_1", -Vec3::UnitZ()).isApprox(-Vec3::UnitY(), 1e-9));
  EXPECT_EQ(rig.axes.aim, 0);  // the skeleton file's axes are still the template's
}

TEST(ModuleOrientation, KeysNotGivenComeFromTheTemplateAndBadOnesAreErrors) {
  RigTemplate t = load(R"({"orientation": {"aim": "y", "up": "x"}, "modules": [
    {"type": "basic_tail", "name": "tail", "orientation": {"up": "z"}}]})");
  ASSERT_TRUE(t.modules[0].axes.has_value());
  EXPECT_EQ(t.modules[0].axes->aim, 1);
  EXPECT_EQ(t.modules[0].axes->up, 2);
  Error e = build_error(
      R"({"modules": [{"type": "basic_tail", "name": "tail", "orientation": {"aim": "w"}}]})");
  EXPECT_EQ(e.pointer(), "/modules/0/orientation/aim");
  Error same = build_error(
      R"({"modules": [{"type": "basic_tail", "name": "tail", "orientation": {"aim": "y"}}]})");
  EXPECT_EQ(same.pointer(), "/modules/0/orientation");
  EXPECT_NE(same.message().find("must be different axes"), std::string::npos);
}

// --- Warnings for templates that build but are wrong (issue 12, item 3) -----------------------

TEST(TemplateWarnings, ACleanTemplateHasNone) {
  Built rig = build_warned(arms(R"("spine.3")", R"("arm.wrist")"));
  EXPECT_TRUE(rig.warnings.empty()) << joined(rig.warnings);
  EXPECT_FALSE(skeleton_to_json(rig.rig, rig.warnings).contains("warnings"));
}

TEST(TemplateWarnings, AModuleWithoutParentIsASecondRoot) {
  Built rig = build_warned(R"({"modules": [
    {"type": "basic_spine", "name": "spine", "length": 1, "guides": {"start": [0, 0, 0], "end": [0, 1, 0]}},
    {"type": "basic_tail", "name": "tail", "length": 1, "guides": {"start": [0, 0, -1], "end": [0, 0, -2]}}]})");
  ASSERT_EQ(rig.warnings.size(), 1u) << joined(rig.warnings);
  EXPECT_NE(rig.warnings[0].find("test.json: at /modules/1: module 'tail' has no \"parent\", so it "
                                 "is a second root of the skeleton beside module 'spine'"),
            std::string::npos)
      << rig.warnings[0];
  // The skeleton file carries them too.
  EXPECT_EQ(skeleton_to_json(rig.rig, rig.warnings)["warnings"], rig.warnings);
}

TEST(TemplateWarnings, ALeftModuleGuidedOnTheRightSide) {
  std::string wrong = arms(R"("spine.3")", R"("arm.wrist")");
  for (const char* x : {"[3,", "[15,", "[45,", "[72,", "[80,", "[81,", "[90,"}) {
    std::string from = x;
    std::string to = "[-" + from.substr(1);
    for (auto at = wrong.find(from); at != std::string::npos; at = wrong.find(from, at + 2))
      wrong.replace(at, from.size(), to);
  }
  Built rig = build_warned(wrong);
  ASSERT_EQ(rig.warnings.size(), 2u) << joined(rig.warnings);  // the arm and the hand, not twins
  EXPECT_NE(rig.warnings[0].find("at /modules/1: module 'arm' is on the left side but its joints "
                                 "are guided on the right"),
            std::string::npos)
      << rig.warnings[0];
  EXPECT_NE(rig.warnings[1].find("module 'hand' is on the left side"), std::string::npos);
}

TEST(TemplateWarnings, AHandFarFromItsWrist) {
  std::string far = arms(R"("spine.3")", R"("arm.wrist")");
  const std::string near = R"("start": [81, 138, 0], "end": [90, 138, 0])";
  far.replace(far.find(near), near.size(), R"("start": [72, 138, 150], "end": [81, 138, 150])");
  Built rig = build_warned(far);
  ASSERT_EQ(rig.warnings.size(), 1u) << joined(rig.warnings);
  EXPECT_NE(rig.warnings[0].find("at /modules/2: module 'hand' starts 150 units from its parent "
                                 "joint 'arm_L_wrist'"),
            std::string::npos)
      << rig.warnings[0];
  // Scale-free: the same rig in metres warns the same.
  std::string metres = R"({"modules": [
    {"type": "basic_spine", "name": "spine", "length": 1, "guides": {"start": [0, 1.0, 0], "end": [0, 1.4, 0]}},
    {"type": "basic_finger", "name": "finger", "length": 1, "parent": "spine.end",
     "guides": {"start": [0, 1.4, 1.5], "end": [0, 1.5, 1.5]}}]})";
  ASSERT_EQ(build_warned(metres).warnings.size(), 1u) << joined(build_warned(metres).warnings);
}

TEST(TemplateWarnings, ValidateReportsThemToo) {
  RigTemplate t = load(R"({"modules": [
    {"type": "basic_spine", "name": "spine", "length": 1, "guides": {"start": [0, 0, 0], "end": [0, 10, 0]}},
    {"type": "basic_chain", "name": "strap", "side": "right", "length": 1, "parent": "spine.end",
     "guides": {"start": [1, 10, 0], "end": [2, 10, 0]}}]})");
  std::vector<std::string> warnings = validate_rig(t);
  ASSERT_EQ(warnings.size(), 1u) << joined(warnings);
  EXPECT_NE(warnings[0].find("module 'strap' is on the right side"), std::string::npos);
}
