#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/builder.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/registry.h"
#include "framework/skeleton_json.h"

using namespace autorig;
using nlohmann::json;

namespace {

Rig build(const std::string& text, const std::string& file = "test.json") {
  return build_rig(load_template_json(parse_json_text(text, file), file));
}

Error build_error(const std::string& text, const std::string& file = "test.json") {
  try {
    build(text, file);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "the template built, but an error was expected";
  return Error("", "", "");
}

const char* kArms = R"({
  "name": "arms",
  "modules": [
    {"type": "basic_spine", "name": "spine", "length": 2, "guides": {"start": [0, 100, 0], "end": [0, 140, 0]}},
    {"type": "human_arm", "name": "arm", "side": "left", "mirror": true, "parent": "spine_C_2",
     "guides": {"points": [[3, 140, 0], [15, 140, -1], [45, 138, -4], [72, 138, 0], [80, 138, 0]]}},
    {"type": "basic_finger", "name": "finger", "side": "left", "mirror": true, "parent": "arm_L_wrist",
     "guides": {"start": [74, 138, 2], "end": [84, 138, 2]}}
  ]})";

std::string temp_dir() {
  std::string dir = std::string(AUTORIG_BINARY_DIR) + "/test_output/builder";
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace

TEST(Builder, ListsParentsBeforeChildren) {
  Rig rig = build(kArms);
  for (std::size_t i = 0; i < rig.skeleton.size(); ++i)
    EXPECT_LT(rig.skeleton[i].parent, static_cast<int>(i)) << rig.skeleton[i].id;
  EXPECT_EQ(rig.skeleton[0].id, "spine_C_1");
  EXPECT_EQ(rig.skeleton[0].parent, -1);
}

TEST(Builder, ModulesListedBeforeTheirParentsStillComeOutParentsFirst) {
  Rig rig = build(R"({"modules": [
    {"type": "basic_finger", "name": "finger", "length": 1, "parent": "spine_C_1", "guides": {"start": [0,1,0], "end": [0,2,0]}},
    {"type": "basic_spine", "name": "spine", "length": 1, "guides": {"start": [0,0,0], "end": [0,1,0]}}]})");
  EXPECT_EQ(rig.skeleton[0].id, "spine_C_1");
  EXPECT_EQ(rig.skeleton[rig.skeleton.index("finger_C_1")].parent, 0);
}

TEST(Mirroring, NamesSwapSidesAndParentsFollowTheirTwin) {
  Rig rig = build(kArms);
  const Skeleton& s = rig.skeleton;
  for (const char* id : {"arm_R_clavicle", "arm_R_wrist", "finger_R_1", "finger_R_end"})
    EXPECT_TRUE(s.find(id)) << id;
  EXPECT_EQ(s[s.index("finger_R_1")].parent, s.index("arm_R_wrist"));
  EXPECT_EQ(s[s.index("arm_R_clavicle")].parent, s.index("spine_C_2"));
  EXPECT_EQ(s[s.index("arm_R_elbow")].side, "right");
}

TEST(Mirroring, PositionsMirrorAcrossXZero) {
  Rig rig = build(kArms);
  const Skeleton& s = rig.skeleton;
  for (const Joint& j : s.joints()) {
    if (j.side != "left") continue;
    std::string twin = j.id;
    twin.replace(twin.find("_L"), 2, "_R");
    const Joint& r = s[s.index(twin)];
    EXPECT_NEAR((r.position - mirror_position(j.position)).norm(), 0.0, 1e-9) << j.id;
  }
}

TEST(Mirroring, OrientationsAreBehaviourMirrored) {
  Rig rig = build(kArms);
  const Skeleton& s = rig.skeleton;
  for (const Joint& j : s.joints()) {
    if (j.side != "left") continue;
    std::string twin = j.id;
    twin.replace(twin.find("_L"), 2, "_R");
    EXPECT_NEAR(s[s.index(twin)].orientation.angularDistance(mirror_behavior(j.orientation)), 0.0,
                1e-9)
        << j.id;
  }
  // The right arm's aim axis points back up the chain, so its children sit at negative local X.
  Transform local = s.local(s.index("arm_R_elbow"));
  EXPECT_LT(local.translation.x(), 0.0);
  EXPECT_NEAR(local.translation.y(), 0.0, 1e-9);
  EXPECT_NEAR(local.translation.z(), 0.0, 1e-9);
}

TEST(Mirroring, AMirroredLimbBendsTheSameWay) {
  Rig rig = build(kArms);
  const Skeleton& s = rig.skeleton;
  // Bend both elbows by the same local rotation about their bend axis (Z) and compare the wrists.
  auto bent_wrist = [&](const std::string& side) {
    int elbow = s.index("arm_" + side + "_elbow"), wrist = s.index("arm_" + side + "_wrist");
    Transform e = s.world(elbow);
    Transform bend{Vec3::Zero(), Quat(Eigen::AngleAxisd(0.8, Vec3::UnitZ()))};
    return (e * bend * s.local(wrist)).translation;
  };
  Vec3 left = bent_wrist("L"), right = bent_wrist("R");
  EXPECT_NEAR((mirror_position(left) - right).norm(), 0.0, 1e-9);
  // And the bend keeps the wrist in the arm's plane (the plane normal is the bend axis).
  Vec3 shoulder = s[s.index("arm_L_shoulder")].position, elbow = s[s.index("arm_L_elbow")].position,
       wrist = s[s.index("arm_L_wrist")].position;
  Vec3 normal = (elbow - shoulder).cross(wrist - elbow).normalized();
  EXPECT_NEAR((left - elbow).dot(normal), 0.0, 1e-9);
}

TEST(Mirroring, ACentreModuleCannotBeMirrored) {
  Error e = build_error(R"({"modules": [{"type": "basic_spine", "name": "spine", "mirror": true,
    "guides": {"start": [0,0,0], "end": [0,1,0]}}]})");
  EXPECT_EQ(e.pointer(), "/modules/0/mirror");
}

TEST(Builder, AParentThatDoesNotExistIsNamedWithASuggestion) {
  Error e = build_error(R"({"modules": [
    {"type": "basic_spine", "name": "spine", "length": 2, "guides": {"start": [0,0,0], "end": [0,1,0]}},
    {"type": "basic_neck", "name": "neck", "parent": "spine_C_3", "guides": {"start": [0,1,0], "end": [0,2,0]}}]})");
  EXPECT_EQ(e.pointer(), "/modules/1/parent");
  EXPECT_NE(std::string(e.what()).find("did you mean 'spine_C_"), std::string::npos) << e.what();
}

TEST(Builder, AParentCycleIsReported) {
  Error e = build_error(R"({"modules": [
    {"type": "basic_chain", "name": "a", "length": 1, "parent": "b_C_1", "guides": {"start": [0,0,0], "end": [0,1,0]}},
    {"type": "basic_chain", "name": "b", "length": 1, "parent": "a_C_end", "guides": {"start": [0,1,0], "end": [0,2,0]}}]})");
  EXPECT_NE(std::string(e.what()).find("parent cycle"), std::string::npos) << e.what();
}

TEST(Builder, DuplicateIdsAreReportedWithBothModules) {
  Error e = build_error(R"({"modules": [
    {"type": "basic_chain", "name": "a", "length": 1, "guides": {"start": [0,0,0], "end": [0,1,0]}},
    {"type": "basic_chain", "name": "a", "length": 2, "guides": {"start": [0,1,0], "end": [0,2,0]}}]})");
  EXPECT_EQ(e.pointer(), "/modules/1");
  EXPECT_NE(std::string(e.what()).find("duplicate joint ID 'a_C_1'"), std::string::npos)
      << e.what();
}

TEST(Registry, AnUnknownTypeListsTheKnownTypesAndSuggestsTheClosest) {
  Error e = build_error(R"({"modules": [{"type": "basic_fingr", "name": "f"}]})");
  EXPECT_EQ(e.pointer(), "/modules/0/type");
  std::string what = e.what();
  EXPECT_NE(what.find("did you mean 'basic_finger'"), std::string::npos) << what;
  for (const std::string& name : ModuleRegistry::instance().names())
    EXPECT_NE(what.find(name), std::string::npos) << name;
}

TEST(Registry, EveryTypeDeclaresHelpForItselfAndEachOption) {
  ASSERT_GE(ModuleRegistry::instance().names().size(), 11u);
  for (const auto& [name, type] : ModuleRegistry::instance().types()) {
    EXPECT_FALSE(type.help.empty()) << name;
    for (const OptionSpec& o : type.options) EXPECT_FALSE(o.help.empty()) << name << "." << o.name;
  }
}

TEST(Options, WrongTypesRangesAndUnknownOptionsAreErrors) {
  auto spine = [](const std::string& extra) {
    return std::string(
               R"({"modules": [{"type": "basic_spine", "name": "s", "guides": {"start": [0,0,0], "end": [0,1,0]}, )") +
           extra + "}]}";
  };
  EXPECT_EQ(build_error(spine(R"("length": "three")")).pointer(), "/modules/0/length");
  EXPECT_EQ(build_error(spine(R"("length": 0)")).pointer(), "/modules/0/length");
  EXPECT_EQ(build_error(spine(R"("length": -2)")).pointer(), "/modules/0/length");
  EXPECT_EQ(build_error(spine(R"("length": 1000000000)")).pointer(), "/modules/0/length");
  EXPECT_EQ(build_error(spine(R"("length": 2.5)")).pointer(), "/modules/0/length");
  EXPECT_EQ(build_error(spine(R"("options": {"lenght": 2})")).pointer(),
            "/modules/0/options/lenght");
  EXPECT_EQ(build_error(spine(R"("length": 2, "options": {"length": 3})")).pointer(),
            "/modules/0/options/length");
  Error missing = build_error(
      R"({"modules": [{"type": "basic_chain", "name": "c", "guides": {"start": [0,0,0], "end": [0,1,0]}}]})");
  EXPECT_NE(std::string(missing.what()).find("missing option 'length'"), std::string::npos)
      << missing.what();
  Rig ok = build(spine(R"("options": {"length": 3})"));
  EXPECT_EQ(ok.skeleton.size(), 4u);
}

TEST(Template, BrokenJsonGivesLineAndColumn) {
  Error e = build_error("{\n  \"modules\": [\n    {\"type\" \"root\"}\n  ]\n}", "broken.json");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 13);
  EXPECT_NE(std::string(e.what()).find("broken.json:3:13"), std::string::npos) << e.what();
}

TEST(Template, ANumberTooLargeForADoubleIsAnInputErrorWithItsPlace) {
  Error e = build_error(
      "{\"modules\": [\n  {\"type\": \"root\", \"name\": \"r\", \"guides\": {\"start\": [0, 1e999, "
      "0]}}]}",
      "big.json");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("1e999"), std::string::npos) << e.what();
}

TEST(Template, UnknownKeysAndBadNamingAreErrors) {
  EXPECT_EQ(build_error(R"({"modulez": []})").pointer(), "/modulez");
  EXPECT_EQ(build_error(R"({"naming": {"pattern": "{name}_{side}"}, "modules": []})").pointer(),
            "/naming/pattern");
  EXPECT_EQ(
      build_error(R"({"naming": {"sides": {"left": "X", "right": "X"}}, "modules": []})").pointer(),
      "/naming/sides");
  EXPECT_EQ(
      build_error(R"({"modules": [{"type": "root", "name": "r", "side": "middle"}]})").pointer(),
      "/modules/0/side");
}

TEST(Template, NamingPatternAndSidesComeFromTheTemplate) {
  Rig rig = build(
      R"({"naming": {"pattern": "{side}_{name}{index}", "sides": {"left": "lf", "right": "rt"}, "padding": 2},
    "modules": [{"type": "basic_finger", "name": "finger", "side": "left", "mirror": true, "length": 2,
                 "guides": {"start": [1,0,0], "end": [3,0,0]}}]})");
  for (const char* id :
       {"lf_finger01", "lf_finger02", "lf_fingerend", "rt_finger01", "rt_fingerend"})
    EXPECT_TRUE(rig.skeleton.find(id)) << id;
}

TEST(Guides, AGuidesFileOverridesTheTemplateAndOneTemplateServesTwoCharacters) {
  RigTemplate t = load_template_json(parse_json_text(R"({"modules": [
    {"type": "basic_tail", "name": "tail", "length": 4, "guides": {"start": [0,0,0], "end": [0,0,-4]}}]})",
                                                     "t.json"),
                                     "t.json");
  GuideFile small = load_guides_json(
      json::parse(R"({"modules": {"tail": {"start": [0,1,0], "end": [0,1,-2]}}})"), "small.json");
  GuideFile tweak = load_guides_json(json::parse(R"({"tail_C_2": [5,5,5]})"), "tweak.json");
  Rig a = build_rig(t), b = build_rig(t, &small), c = build_rig(t, &tweak);
  EXPECT_NEAR(a.skeleton[4].position.z(), -4, 1e-12);
  EXPECT_NEAR(b.skeleton[4].position.z(), -2, 1e-12);
  EXPECT_NEAR(b.skeleton[0].position.y(), 1, 1e-12);
  EXPECT_EQ(c.skeleton[c.skeleton.index("tail_C_2")].position, Vec3(5, 5, 5));
  GuideFile unknown =
      load_guides_json(json::parse(R"({"joints": {"tail_C_9": [0,0,0]}})"), "u.json");
  try {
    build_rig(t, &unknown);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "u.json");
    EXPECT_EQ(e.pointer(), "/joints/tail_C_9");
  }
}

TEST(Guides, AnExplicitRightSideGuideOverridesTheMirror) {
  RigTemplate t = load_template_json(parse_json_text(kArms, "arms.json"), "arms.json");
  GuideFile g =
      load_guides_json(json::parse(R"({"joints": {"arm_R_elbow": [-40, 130, -10]}})"), "g.json");
  Rig rig = build_rig(t, &g);
  EXPECT_EQ(rig.skeleton[rig.skeleton.index("arm_R_elbow")].position, Vec3(-40, 130, -10));
  EXPECT_NEAR(rig.skeleton[rig.skeleton.index("arm_L_elbow")].position.x(), 45, 1e-12);
}

TEST(Guides, ATwinCanBeGuidedOnItsOwnByItsInstanceName) {
  RigTemplate t = load_template_json(parse_json_text(kArms, "arms.json"), "arms.json");
  GuideFile g = load_guides_json(
      json::parse(R"({"modules": {"finger_R": {"start": [-70, 130, 0], "end": [-70, 120, 0]}}})"),
      "g.json");
  Rig rig = build_rig(t, &g);
  EXPECT_EQ(rig.skeleton[rig.skeleton.index("finger_R_end")].position, Vec3(-70, 120, 0));
  EXPECT_NEAR(rig.skeleton[rig.skeleton.index("finger_L_end")].position.x(), 84, 1e-12);
}

TEST(Extends, AChildAddsAndReplacesModulesByName) {
  std::string dir = temp_dir();
  write(dir + "/base.json", R"({"name": "base", "modules": [
    {"type": "basic_spine", "name": "spine", "length": 3, "guides": {"start": [0,0,0], "end": [0,3,0]}},
    {"type": "basic_neck", "name": "neck", "parent": "spine_C_3", "guides": {"start": [0,3,0], "end": [0,4,0]}},
    {"type": "basic_tail", "name": "tail", "parent": "spine_C_1", "guides": {"start": [0,0,0], "end": [0,0,-5]}}]})");
  write(dir + "/child.json",
        R"({"extends": "base.json", "name": "child", "remove": ["tail"], "modules": [
    {"type": "basic_spine", "name": "spine", "length": 5, "guides": {"start": [0,0,0], "end": [0,3,0]}},
    {"type": "basic_chain", "name": "horn", "length": 2, "parent": "neck_C_end", "guides": {"start": [0,4,0], "end": [0,5,1]}}]})");
  Rig rig = build_rig(load_template(dir + "/child.json"));
  EXPECT_EQ(rig.name, "child");
  EXPECT_TRUE(rig.skeleton.find("spine_C_5"));
  EXPECT_TRUE(rig.skeleton.find("horn_C_end"));
  EXPECT_FALSE(rig.skeleton.find("tail_C_1"));
  EXPECT_EQ(rig.skeleton[0].id, "spine_C_1");  // the replaced module keeps its place
}

TEST(Extends, AMissingOrCyclicBaseIsAnError) {
  std::string dir = temp_dir();
  write(dir + "/missing.json", R"({"extends": "nowhere.json", "modules": []})");
  write(dir + "/loop_a.json", R"({"extends": "loop_b.json"})");
  write(dir + "/loop_b.json", R"({"extends": "loop_a.json"})");
  for (const char* f : {"/missing.json", "/loop_a.json"}) {
    try {
      load_template(dir + f);
      FAIL() << f;
    } catch (const Error& e) {
      EXPECT_EQ(e.pointer(), "/extends") << e.what();
    }
  }
}

TEST(SkeletonFile, TheSameRigGivesTheSameTextAndReadsBack) {
  Rig rig = build(kArms);
  std::string text = skeleton_to_text(rig);
  EXPECT_EQ(text, skeleton_to_text(build(kArms)));
  Rig back = rig_from_skeleton_json(json::parse(text), "arms.skeleton.json");
  ASSERT_EQ(back.skeleton.size(), rig.skeleton.size());
  for (std::size_t i = 0; i < rig.skeleton.size(); ++i) {
    EXPECT_EQ(back.skeleton[i].id, rig.skeleton[i].id);
    EXPECT_EQ(back.skeleton[i].parent, rig.skeleton[i].parent);
    EXPECT_NEAR((back.skeleton[i].position - rig.skeleton[i].position).norm(), 0, 1e-8);
    EXPECT_EQ(back.chains.previous(static_cast<int>(i)), rig.chains.previous(static_cast<int>(i)));
    EXPECT_EQ(back.chains.next(static_cast<int>(i)), rig.chains.next(static_cast<int>(i)));
  }
}

TEST(SkeletonFile, AFailedWriteLeavesNoFile) {
  std::string dir = temp_dir();
  std::filesystem::create_directories(dir + "/blocker");
  // The target is an existing folder: the rename fails, and neither target nor temporary remains a
  // file.
  EXPECT_THROW(write_file_atomically(dir + "/blocker", "text"), OutputError);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}
