// The control rig the modules contribute (framework/controls.h) and its sections of the skeleton
// file (framework/controls_json.h): what each module makes, the template options that switch and
// size it, the round trip, and the errors of a broken file.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "framework/builder.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/skeleton_json.h"

using namespace autorig;
using nlohmann::json;

namespace {

Rig build(const std::string& text) {
  return build_rig(load_template_json(parse_json_text(text, "test.json"), "test.json"));
}

std::string arm_template(const std::string& arm_options) {
  return R"({"name": "arms", "modules": [
    {"type": "root", "name": "root", "guides": {"start": [0, 0, 0], "end": [0, 100, 0]}},
    {"type": "basic_spine", "name": "spine", "length": 2, "parent": "root_C_cog",
     "guides": {"start": [0, 100, 0], "end": [0, 140, 0]}},
    {"type": "human_arm", "name": "arm", "side": "left", "mirror": true, "parent": "spine_C_2",)" +
         arm_options + R"(
     "guides": {"points": [[3, 140, 0], [15, 140, -1], [45, 138, -8], [72, 138, 0], [80, 138, 0]]}},
    {"type": "basic_tail", "name": "tail", "length": 3, "ik": true, "parent": "root_C_cog",
     "guides": {"start": [0, 100, -5], "end": [0, 90, -60]}}
  ]})";
}

const Control& control(const Rig& rig, const std::string& name) {
  const Control* c = rig.controls.find(name);
  if (!c) throw std::runtime_error("no control " + name);
  return *c;
}

Vec3 at(const Rig& rig, const std::string& joint) {
  return rig.skeleton[static_cast<std::size_t>(rig.skeleton.index(joint))].position;
}

// The same JSON, numbers within the file's rounding (a quaternion is normalised again on reading,
// which can move its ninth decimal).
bool same_json(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
  if (a.is_number() && b.is_number()) return std::abs(a.get<double>() - b.get<double>()) <= 3e-9;
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_json(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !same_json(it.value(), b[it.key()])) return false;
    return true;
  }
  return a == b;
}

}  // namespace

TEST(Controls, EveryJointTheAnimatorTurnsHasOneFkControlInItsParentsSpace) {
  const Rig rig = build(arm_template(""));
  for (const Joint& j : rig.skeleton.joints()) {
    int fk = 0;
    for (const Control& c : rig.controls.controls)
      for (const Constraint& x : c.constraints)
        fk += x.kind == ConstraintKind::fk && x.joints == std::vector<std::string>{j.id};
    const bool driven_only = j.id.find("_twist_") != std::string::npos;
    EXPECT_EQ(fk, j.chain_end_marker || driven_only ? 0 : 1) << j.id;
  }
  EXPECT_EQ(control(rig, "arm_L_elbow_fk_ctrl").parent.control, "arm_L_shoulder_fk_ctrl");
  EXPECT_EQ(control(rig, "arm_L_clavicle_fk_ctrl").parent.joint, "spine_C_2");
  EXPECT_EQ(control(rig, "spine_C_1_fk_ctrl").parent.joint, "root_C_cog");
  EXPECT_EQ(control(rig, "root_C_cog_ctrl").parent.control, "root_C_ctrl");
  EXPECT_EQ(control(rig, "root_C_ctrl").parent.control, "root_C_world_ctrl");
  EXPECT_TRUE(control(rig, "root_C_world_ctrl").parent.empty());
  // Blue on the left, red on the right.
  EXPECT_GT(control(rig, "arm_L_elbow_fk_ctrl").colour[2], 0.9);
  EXPECT_GT(control(rig, "arm_R_elbow_fk_ctrl").colour[0], 0.9);
}

TEST(Controls, AnArmHasIkToTheWristWithAPoleInItsPlaneAndASwitch) {
  const Rig rig = build(arm_template(""));
  const Control& ik = control(rig, "arm_L_ik_ctrl");
  ASSERT_EQ(ik.constraints.size(), 2u);
  const Constraint& solve = ik.constraints[0];
  EXPECT_EQ(solve.kind, ConstraintKind::ik);
  EXPECT_EQ(solve.joints, (std::vector<std::string>{"arm_L_shoulder", "arm_L_elbow"}));
  EXPECT_EQ(solve.tip, "arm_L_wrist");
  EXPECT_EQ(solve.pole, "arm_L_pole_ctrl");
  EXPECT_LT((ik.position - at(rig, "arm_L_wrist")).norm(), 1e-9);
  EXPECT_EQ(ik.parent.joint, "root_C");
  // The pole: in the plane of shoulder, elbow and wrist, on the side the elbow bends to.
  const Vec3 s = at(rig, "arm_L_shoulder"), e = at(rig, "arm_L_elbow"), w = at(rig, "arm_L_wrist");
  const Vec3 pole = control(rig, "arm_L_pole_ctrl").position;
  const Vec3 normal = (e - s).cross(w - s).normalized();
  const double length = (e - s).norm() + (w - e).norm();
  EXPECT_LT(std::abs((pole - s).dot(normal)), 1e-9 * length);
  const Vec3 line = (w - s).normalized();
  const Vec3 bend = (e - s) - (e - s).dot(line) * line;
  EXPECT_GT((pole - e).dot(bend), 0);
  EXPECT_NEAR((pole - e).norm(), 0.5 * length, 1e-9 * length);
  // The switch: an arm starts in FK; FK constraints are on at 0, IK ones at 1.
  const Control& settings = control(rig, "arm_L_settings_ctrl");
  ASSERT_EQ(settings.attributes.size(), 1u);
  EXPECT_EQ(settings.attributes[0].name, "ik_fk");
  EXPECT_EQ(settings.attributes[0].value, 0);
  ASSERT_TRUE(solve.weight);
  EXPECT_EQ(solve.weight->on, 1);
  EXPECT_EQ(control(rig, "arm_L_elbow_fk_ctrl").constraints[0].weight->on, 0);
  EXPECT_FALSE(control(rig, "arm_L_clavicle_fk_ctrl").constraints[0].weight);
}

TEST(Controls, TemplateOptionsSwitchAndSizeThem) {
  const Rig plain = build(arm_template(""));
  const Rig fk_only = build(arm_template(R"("ik": false, "control_scale": 2,)"));
  EXPECT_EQ(fk_only.controls.find("arm_L_ik_ctrl"), nullptr);
  EXPECT_EQ(fk_only.controls.find("arm_L_pole_ctrl"), nullptr);
  EXPECT_EQ(fk_only.controls.find("arm_L_settings_ctrl"), nullptr);
  EXPECT_FALSE(control(fk_only, "arm_L_elbow_fk_ctrl").constraints[0].weight);
  EXPECT_NEAR(control(fk_only, "arm_L_elbow_fk_ctrl").size,
              2 * control(plain, "arm_L_elbow_fk_ctrl").size, 1e-12);
  const Rig ik_only = build(arm_template(R"("fk": false,)"));
  EXPECT_EQ(ik_only.controls.find("arm_L_elbow_fk_ctrl"), nullptr);
  EXPECT_EQ(ik_only.controls.find("arm_L_settings_ctrl"), nullptr);
  EXPECT_FALSE(control(ik_only, "arm_L_ik_ctrl").constraints[0].weight);
  // A tail's IK reaches its end joint, with no pole.
  const Control& tail = control(plain, "tail_C_ik_ctrl");
  EXPECT_EQ(tail.constraints[0].joints,
            (std::vector<std::string>{"tail_C_1", "tail_C_2", "tail_C_3"}));
  EXPECT_EQ(tail.constraints[0].tip, "tail_C_end");
  EXPECT_TRUE(tail.constraints[0].pole.empty());
  EXPECT_EQ(tail.constraints.size(), 1u);  // the end marker takes no rotation
}

TEST(Controls, TwistAndCorrectiveJointsAreDrivenNotAnimated) {
  const Rig rig = build(arm_template(R"("twist_joints": 2, "corrective_shoulder": true,)"));
  std::vector<double> forearm;
  int correctives = 0;
  for (const Driver& d : rig.controls.drivers) {
    if (d.joint.rfind("arm_L_forearm_twist_", 0) == 0) {
      EXPECT_EQ(d.kind, DriverKind::twist);
      EXPECT_EQ(d.source, "arm_L_wrist");
      forearm.push_back(d.weight);
    }
    if (d.joint.rfind("arm_L_shoulder_", 0) == 0 && d.source == "arm_L_shoulder") ++correctives;
  }
  ASSERT_EQ(forearm.size(), 2u);
  EXPECT_NEAR(forearm[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(forearm[1], 2.0 / 3, 1e-12);
  EXPECT_EQ(correctives, 3);
  EXPECT_EQ(rig.controls.find("arm_L_forearm_twist_1_fk_ctrl"), nullptr);
}

TEST(Controls, TheHeadFollowsTheNeckOrTheRig) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  const Rig rig = load_rig(dir + "biped.json", dir + "biped.guides.json");
  const Control& head = control(rig, "head_C_ctrl");
  EXPECT_EQ(head.kind, ControlKind::head);
  ASSERT_EQ(head.attributes.size(), 1u);
  EXPECT_EQ(head.attributes[0].name, "follow");
  ASSERT_EQ(head.constraints.size(), 2u);
  EXPECT_TRUE(head.constraints[1].joints.empty());
  EXPECT_EQ(head.constraints[1].target.joint, "root_C");
  EXPECT_EQ(control(rig, "head_C_jaw_fk_ctrl").parent.control, "head_C_ctrl");
}

TEST(Controls, TheSkeletonFileRoundTrips) {
  for (const char* name : {"biped", "brachur", "quadruped", "spider"}) {
    const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
    const Rig rig = load_rig(dir + name + ".json", dir + name + ".guides.json");
    ASSERT_FALSE(rig.controls.controls.empty()) << name;
    const std::string text = skeleton_to_text(rig);
    const Rig back = rig_from_skeleton_json(parse_json_text(text, name), name);
    // The controls and drivers come back as they were written (the joints' own round trip is
    // the skeleton file's, tested with it).
    const nlohmann::ordered_json written = skeleton_to_json(rig), reread = skeleton_to_json(back);
    EXPECT_TRUE(same_json(reread["controls"], written["controls"])) << name;
    EXPECT_TRUE(same_json(reread.value("drivers", nlohmann::ordered_json()),
                          written.value("drivers", nlohmann::ordered_json())))
        << name;
    ASSERT_EQ(back.controls.controls.size(), rig.controls.controls.size());
    for (std::size_t k = 0; k < rig.controls.controls.size(); ++k) {
      EXPECT_EQ(back.controls.controls[k].constraints, rig.controls.controls[k].constraints);
      EXPECT_EQ(back.controls.controls[k].parent, rig.controls.controls[k].parent);
    }
    EXPECT_EQ(back.controls.drivers, rig.controls.drivers);
  }
}

TEST(Controls, ABrokenSectionIsOneErrorAtItsPlace) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  const json good = skeleton_to_json(load_rig(dir + "biped.json", dir + "biped.guides.json"));
  auto error_of = [&](const std::function<void(json&)>& spoil) {
    json j = good;
    spoil(j);
    try {
      rig_from_skeleton_json(j, "rig.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of([](json& j) { j["controls"][3]["kind"] = "lasso"; }).find("/controls/3/kind"),
            std::string::npos);
  EXPECT_NE(error_of([](json& j) {
              j["controls"][3]["constraints"][0]["joints"][0] = "nope";
            }).find("/controls/3/constraints/0/joints/0"),
            std::string::npos);
  EXPECT_NE(error_of([](json& j) {
              j["controls"][4]["parent"] = {{"control", "nope"}};
            }).find("unknown control 'nope'"),
            std::string::npos);
  const std::string no_attribute = error_of([](json& j) {
    for (json& c : j["controls"])
      if (c["kind"] == "settings") c["attributes"] = json::array();
  });
  EXPECT_NE(no_attribute.find("has no attribute 'ik_fk'"), std::string::npos) << no_attribute;
  EXPECT_NE(error_of([](json& j) { j["controls"][0]["size"] = -1; }).find("/controls/0/size"),
            std::string::npos);
  EXPECT_NE(error_of([](json& j) { j["drivers"] = json::object(); }).find("/drivers"),
            std::string::npos);
  EXPECT_EQ(error_of([](json&) {}), "no error");
}

TEST(Controls, AnImportedSkeletonHasNone) {
  const std::string dir = std::string(AUTORIG_SOURCE_DIR) + "/configs/";
  json j = skeleton_to_json(load_rig(dir + "biped.json", dir + "biped.guides.json"));
  j.erase("controls");
  j.erase("drivers");
  const Rig rig = rig_from_skeleton_json(j, "rig.json");
  EXPECT_TRUE(rig.controls.empty());
  EXPECT_FALSE(skeleton_to_json(rig).contains("controls"));
}
