// The rig templates shipped in configs/, built with their guides: the joints must land where the
// anatomy says (arms out to the sides, claws on the lower wrists, the tail back and down ...).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "framework/builder.h"
#include "framework/rig_template.h"
#include "framework/skeleton_json.h"
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

// The rig templates in configs/ by name: every *.json there but guides and the schema.
std::vector<std::string> config_names() {
  std::vector<std::string> names;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(AUTORIG_SOURCE_DIR) + "/configs")) {
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".json" || file.find(".guides.") != std::string::npos ||
        file.find(".schema.") != std::string::npos)
      continue;
    names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Skinning's guess of a template chain's end marker before the builder said so: a leaf made by a
// module that its chain reaches from the joint before it.
bool guessed_end_marker(const Rig& rig, int j) {
  const int before = rig.chains.previous(j);
  return rig.skeleton.children(j).empty() && !rig.skeleton[j].module.empty() && before != j &&
         rig.chains.next(before) == j;
}

Rig build_config(const std::string& name) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  RigTemplate rig_template = load_template(dir + name + ".json");
  GuideFile guides = load_guides(dir + name + ".guides.json");
  return build_rig(rig_template, &guides);
}

Vec3 at(const Rig& rig, const std::string& id) {
  return rig.skeleton[rig.skeleton.index(id)].position;
}

std::string parent_of(const Rig& rig, const std::string& id) {
  int parent = rig.skeleton[rig.skeleton.index(id)].parent;
  return parent < 0 ? "" : rig.skeleton[parent].id;
}

// Every left joint has a right twin at the mirrored position.
void expect_mirrored(const Rig& rig) {
  int pairs = 0;
  for (const Joint& joint : rig.skeleton.joints()) {
    std::size_t l = joint.id.find("_L_");
    if (l == std::string::npos) l = joint.id.find("_L");
    if (l == std::string::npos || joint.side != "left") continue;
    std::string twin = joint.id;
    twin[l + 1] = 'R';
    ASSERT_TRUE(rig.skeleton.find(twin)) << twin;
    expect_near(at(rig, twin), Vec3(-joint.position.x(), joint.position.y(), joint.position.z()),
                1e-9);
    ++pairs;
  }
  EXPECT_GT(pairs, 0);
}

void expect_human_body(const Rig& rig) {
  // Arms reach out to the sides, at shoulder height.
  EXPECT_GT(at(rig, "arm_L_shoulder").x(), at(rig, "arm_L_clavicle").x());
  EXPECT_GT(at(rig, "arm_L_elbow").x(), at(rig, "arm_L_shoulder").x() + 20);
  EXPECT_GT(at(rig, "arm_L_wrist").x(), at(rig, "arm_L_elbow").x() + 15);
  EXPECT_GT(at(rig, "arm_L_shoulder").y(), at(rig, "spine_C_1").y() + 30);
  // Fingers start at the hand and point away from the body.
  for (const char* finger : {"thumb", "index", "middle", "ring", "pinky"}) {
    std::string base = std::string("hand_") + finger + "_L_1",
                tip = std::string("hand_") + finger + "_L_end";
    EXPECT_EQ(parent_of(rig, base), "arm_L_wrist");
    EXPECT_LT((at(rig, base) - at(rig, "arm_L_wrist")).norm(), 15.0) << finger;
    EXPECT_GT(at(rig, tip).x(), at(rig, base).x()) << finger;
  }
  // Legs stand under the hips, knees above ankles, toes forward on the ground.
  EXPECT_GT(at(rig, "leg_L_hip").x(), 0);
  EXPECT_GT(at(rig, "leg_L_hip").y(), at(rig, "leg_L_knee").y());
  EXPECT_GT(at(rig, "leg_L_knee").y(), at(rig, "leg_L_ankle").y());
  EXPECT_LT(at(rig, "leg_L_toe").y(), 5);
  EXPECT_GT(at(rig, "leg_L_toe").z(), at(rig, "leg_L_ankle").z());
  // The head sits on the neck, the eyes in front, the jaw below.
  EXPECT_GT(at(rig, "head_C_end").y(), at(rig, "head_C").y());
  EXPECT_GT(at(rig, "head_L_eye").z(), at(rig, "head_C").z());
  EXPECT_GT(at(rig, "head_L_eye").x(), 0);
  EXPECT_LT(at(rig, "head_C_jaw_end").y(), at(rig, "head_C_jaw").y());
  expect_mirrored(rig);
}

TEST(Configs, BipedIsAHumanStandingInTPose) {
  Rig rig = build_config("biped");
  EXPECT_EQ(rig.name, "biped");
  expect_human_body(rig);
  // root 2, spine 6, neck 3, head 6, arms 10, hands 38, legs 10.
  EXPECT_EQ(rig.skeleton.size(), 75u);
  EXPECT_GT(at(rig, "leg_L_hip").y(), 85);
  EXPECT_LT(at(rig, "head_C_end").y(), 200);
}

TEST(Configs, BrachurHasFourArmsClawsOnTheLowerPairAndATail) {
  Rig rig = build_config("brachur");
  expect_human_body(rig);
  EXPECT_GE(rig.skeleton.size(), 60u);
  // The extended biped's upper arms gained corrective shoulders.
  EXPECT_TRUE(rig.skeleton.find("arm_L_shoulder_up"));
  EXPECT_TRUE(rig.skeleton.find("arm_R_shoulder_fwd"));
  // The lower pair hangs below the upper one and reaches out and forward.
  EXPECT_LT(at(rig, "lower_arm_L_shoulder").y(), at(rig, "arm_L_shoulder").y() - 20);
  EXPECT_GT(at(rig, "lower_arm_L_wrist").x(), at(rig, "lower_arm_L_shoulder").x() + 20);
  EXPECT_GT(at(rig, "lower_arm_L_wrist").z(), at(rig, "lower_arm_L_shoulder").z());
  // Claws hang from the lower wrists, their fingers pointing further out.
  for (const char* side : {"L", "R"}) {
    std::string wrist = std::string("lower_arm_") + side + "_wrist",
                base = std::string("claw_") + side + "_base";
    EXPECT_EQ(parent_of(rig, base), wrist);
    EXPECT_LT((at(rig, base) - at(rig, wrist)).norm(), 10.0);
    for (const char* finger : {"upper", "lower"}) {
      std::string tip = std::string("claw_") + side + "_" + finger + "_end";
      EXPECT_GT((at(rig, tip) - at(rig, wrist)).norm(), (at(rig, base) - at(rig, wrist)).norm())
          << tip;
    }
  }
  EXPECT_GT(at(rig, "claw_L_upper_end").y(), at(rig, "claw_L_lower_end").y());
  // A tail of at least eight joints from the pelvis, going back (-Z) and down.
  EXPECT_EQ(parent_of(rig, "tail_C_1"), "spine_C_1");
  std::vector<std::string> tail;
  for (int i = 1; i <= 9; ++i) tail.push_back("tail_C_" + std::to_string(i));
  tail.push_back("tail_C_end");
  for (std::size_t i = 1; i < tail.size(); ++i) {
    EXPECT_LT(at(rig, tail[i]).z(), at(rig, tail[i - 1]).z()) << tail[i];
    EXPECT_LE(at(rig, tail[i]).y(), at(rig, tail[i - 1]).y()) << tail[i];
  }
  EXPECT_LT(at(rig, "tail_C_end").z(), -100);
}

TEST(Configs, QuadrupedStandsOnFourLegsUnderALevelSpine) {
  Rig rig = build_config("quadruped");
  // The spine runs from the hips (back) to the chest (front), nearly level.
  Vec3 hips = at(rig, "spine_C_1"), chest = at(rig, "spine_C_end");
  EXPECT_GT(chest.z() - hips.z(), 40);
  EXPECT_LT(std::abs(chest.y() - hips.y()), 0.2 * (chest.z() - hips.z()));
  // Front legs under the chest, hind legs under the hips, all four toes on the ground.
  for (const char* side : {"L", "R"}) {
    std::string front = std::string("front_leg_") + side + "_",
                hind = std::string("hind_leg_") + side + "_";
    EXPECT_EQ(parent_of(rig, front + "scapula"), "spine_C_5");
    EXPECT_EQ(parent_of(rig, hind + "hip"), "spine_C_1");
    EXPECT_NEAR(at(rig, front + "toe").y(), 0.0, 2.0);
    EXPECT_NEAR(at(rig, hind + "toe").y(), 0.0, 2.0);
    EXPECT_GT(at(rig, front + "toe").z(), 10);
    EXPECT_LT(at(rig, hind + "toe").z(), -10);
  }
  // The head is ahead of the chest and the tail goes back and down from the hips.
  EXPECT_GT(at(rig, "head_C_end").z(), chest.z());
  EXPECT_LT(at(rig, "tail_C_end").z(), hips.z() - 20);
  EXPECT_LT(at(rig, "tail_C_end").y(), hips.y());
  expect_mirrored(rig);
}

}  // namespace
TEST(Configs, OnlyTheRootsPlacementJointMovesNoMeshAndTheSkeletonFileSaysSo) {
  for (const char* name : {"biped", "brachur", "quadruped"}) {
    const Rig rig = build_config(name);
    for (std::size_t i = 0; i < rig.skeleton.size(); ++i)
      EXPECT_EQ(rig.skeleton[i].deform, rig.skeleton[i].id != "root_C")
          << name << " " << rig.skeleton[i].id;
    const Rig back =
        rig_from_skeleton_json(nlohmann::json::parse(skeleton_to_text(rig)), "x.skeleton.json");
    for (std::size_t i = 0; i < rig.skeleton.size(); ++i)
      EXPECT_EQ(back.skeleton[i].deform, rig.skeleton[i].deform);
  }
}

TEST(Configs, ChainEndMarkersAreTheLeavesAModulesChainEndsOnInEveryTemplateAndItsSkeletonFile) {
  const std::vector<std::string> names = config_names();
  ASSERT_GE(names.size(), 3u) << "configs/ holds fewer rig templates than the three it ships";
  for (const std::string& name : names) {
    const Rig rig = build_config(name);
    const Rig back =
        rig_from_skeleton_json(nlohmann::json::parse(skeleton_to_text(rig)), name + ".json");
    ASSERT_EQ(back.skeleton.size(), rig.skeleton.size());
    int markers = 0;
    for (int j = 0; j < static_cast<int>(rig.skeleton.size()); ++j) {
      EXPECT_EQ(rig.skeleton[j].chain_end_marker, guessed_end_marker(rig, j))
          << name << " " << rig.skeleton[j].id;
      EXPECT_EQ(back.skeleton[j].chain_end_marker, guessed_end_marker(back, j))
          << name << " " << back.skeleton[j].id << " read back";
      markers += rig.skeleton[j].chain_end_marker;
    }
    EXPECT_GT(markers, 0) << name;
  }
}

TEST(Configs, ASkeletonFileWithoutModulesLikeAnImportedOneHasNoChainEndMarkers) {
  nlohmann::json file = nlohmann::json::parse(skeleton_to_text(build_config("brachur")));
  for (nlohmann::json& joint : file["joints"]) joint["module"] = "";
  file.erase("chains");  // chains from the hierarchy, as for an imported skeleton
  const Rig rig = rig_from_skeleton_json(file, "imported.skeleton.json");
  for (const Joint& joint : rig.skeleton.joints()) EXPECT_FALSE(joint.chain_end_marker) << joint.id;
}

// The templates in configs/ are what users copy: none may give a warning (a second root, a side
// guided on the other side, a module far from its parent), through build or validate.
TEST(Configs, NoTemplateGivesAWarning) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  for (const std::string& name : config_names()) {
    GuideFile guides = load_guides(dir + name + ".guides.json");
    std::vector<std::string> warnings;
    build_rig(load_template(dir + name + ".json"), &guides, &warnings);
    for (const std::string& w : warnings) ADD_FAILURE() << name << ": " << w;
    EXPECT_TRUE(validate_rig(load_template(dir + name + ".json"), &guides).empty()) << name;
  }
}

// Their parents are given by module and label, so a template that extends one with its own
// naming pattern keeps them: every config builds the same joints (renamed) under another pattern.
TEST(Configs, EveryTemplateBuildsUnderAnotherNamingPattern) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  const std::string out = std::string(AUTORIG_BINARY_DIR) + "/test_output/configs_renamed/";
  std::filesystem::create_directories(out);
  for (const std::string& name : config_names()) {
    const std::string file = out + name + ".json";
    std::ofstream(file)
        << R"({"extends": ")" << dir << name
        << R"(.json", "naming": {"pattern": "{side}_{name}_{index}_jnt", "padding": 2}})";
    GuideFile guides = load_guides(dir + name + ".guides.json");
    const Rig renamed = build_rig(load_template(file), &guides);
    const Rig rig = build_config(name);
    ASSERT_EQ(renamed.skeleton.size(), rig.skeleton.size()) << name;
    for (std::size_t i = 0; i < rig.skeleton.size(); ++i) {
      // Renamed: a naming pattern the extending template ignored would leave the IDs as they were.
      EXPECT_NE(renamed.skeleton[i].id, rig.skeleton[i].id) << name;
      expect_near(renamed.skeleton[i].position, rig.skeleton[i].position, 1e-9);
      EXPECT_EQ(renamed.skeleton[i].parent, rig.skeleton[i].parent)
          << name << " " << rig.skeleton[i].id;
    }
  }
}

}  // namespace autorig::testing
