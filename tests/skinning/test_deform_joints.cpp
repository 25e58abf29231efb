// Which joints deform (skinning/deform_joints.h): the words of a name, the name rule, the outside
// rule, the --deform-joints / --no-deform options and their errors, the report and summary lines,
// the rigid-skin stage applying it (for bone_fit, not for the seed rules), and, where
// ../shared/models is present, the seed rules through that stage on every shared model.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/error.h"
#include "rigid_test_helpers.h"
#include "skinning/deform_joints.h"
#include "skinning/gltf_io.h"
#include "skinning/pipeline.h"
#include "skinning/skin_report.h"

using namespace rigid_test;
using autorig::DeformJointOptions;
using autorig::DeformJoints;
using autorig::LeftOutRule;

namespace {

using Words = std::vector<std::string>;

// The joints of `d` that do not deform, by name.
Words not_deforming(const autorig::Skeleton& sk, const DeformJoints& d) {
  Words out;
  for (std::size_t j = 0; j < sk.size(); ++j)
    if (!d.deform.at(j)) out.push_back(sk[j].id);
  return out;
}

// A leg of an imported rig inside the box [-2, 2] x [0, 22] x [-2, 2], with an IK target and a
// pole inside it too.
autorig::Skeleton leg_with_controls() {
  return skeleton({{"root", "", Vec3(0, 0, 0)},
                   {"hip", "root", Vec3(0, 20, 0)},
                   {"knee", "hip", Vec3(0, 10, 1)},
                   {"foot", "knee", Vec3(0, 1, 0)},
                   {"LegIKTarget_L", "root", Vec3(0, 1, 0)},
                   {"pole_knee_R", "root", Vec3(0, 10, 1.5)}});
}

const autorig::Box kLegBox{Vec3(-2, 0, -2), Vec3(2, 22, 2)};

std::string error_of(const autorig::Skeleton& sk, const DeformJointOptions& options) {
  try {
    autorig::decide_deform_joints(sk, kLegBox, options);
  } catch (const autorig::Error& e) {
    return e.pointer() + ": " + e.message();
  }
  return "";
}

}  // namespace

TEST(DeformJoints, ANameSplitsAtSeparatorsDigitsAndCapitals) {
  EXPECT_EQ(autorig::name_tokens("LegIKTarget_L"), (Words{"Leg", "IK", "Target", "L"}));
  EXPECT_EQ(autorig::name_tokens("spine.001"), (Words{"spine", "001"}));
  EXPECT_EQ(autorig::name_tokens("Bip01 L Finger0Nub"),
            (Words{"Bip", "01", "L", "Finger", "0", "Nub"}));
  EXPECT_EQ(autorig::name_tokens("mixamorig:LeftHand"), (Words{"mixamorig", "Left", "Hand"}));
  EXPECT_EQ(autorig::name_tokens("r-LEGCONTROL"), (Words{"r", "LEGCONTROL"}));
  EXPECT_EQ(autorig::name_tokens("__"), Words{});
}

TEST(DeformJoints, TheNameRuleMatchesControlWordsAsWholeWordsOnly) {
  EXPECT_EQ(autorig::non_deforming_token("IK_Foot_L"), "IK");
  EXPECT_EQ(autorig::non_deforming_token("pole_knee_R"), "pole");
  EXPECT_EQ(autorig::non_deforming_token("PoleTarget.L"), "Pole");
  EXPECT_EQ(autorig::non_deforming_token("LegIKTarget_L"), "IK");
  EXPECT_EQ(autorig::non_deforming_token("ik_hand_gun"), "ik");  // Unreal's IK bones
  EXPECT_EQ(autorig::non_deforming_token("arm_CTRL"), "CTRL");
  EXPECT_EQ(autorig::non_deforming_token("Eye_Aim"), "Aim");
  EXPECT_EQ(autorig::non_deforming_token("MCH-thigh_parent"), "MCH");
  EXPECT_EQ(autorig::non_deforming_token("Bip01 Footsteps"), "Footsteps");  // 3ds Max Biped's
  EXPECT_EQ(autorig::non_deforming_token("r-LEGCONTROL"), "LEGCONTROL");    // a long word's ending
  // Words that only hold a control word, and the joints that do deform.
  for (const char* name :
       {"spine", "Spike", "Bike_frame", "Mike", "Pinky1.L", "upperarm_twist_01_l", "Weapon", "Gun",
        "Root", "HeadTop_End", "Eyes", "Aiming", "Targets_L", "polearm", "kneecap"})
    EXPECT_EQ(autorig::non_deforming_token(name), "") << name;
}

TEST(DeformJoints, JointsNamedAsControlsDoNotDeformAndSayWhichWord) {
  const autorig::Skeleton sk = leg_with_controls();
  const DeformJoints d = autorig::decide_deform_joints(sk, kLegBox, {});
  EXPECT_EQ(not_deforming(sk, d), (Words{"LegIKTarget_L", "pole_knee_R"}));
  ASSERT_EQ(d.left_out.size(), 2u);
  EXPECT_EQ(d.left_out[0].joint, 4);
  EXPECT_EQ(d.left_out[0].rule, LeftOutRule::name);
  EXPECT_EQ(d.left_out[0].why, "name: IK");
  EXPECT_EQ(d.left_out[1].why, "name: pole");
}

TEST(DeformJoints, ARigThatNamesItsDeformBonesDefLeavesOutEveryOtherJoint) {
  // A Rigify leg exported with all its bones: the original (ORG-) and deform (DEF-) chains on the
  // same places, a mechanism bone whose child is a DEF bone, and an IK control.
  const autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, 0, 0)},
                                         {"ORG-thigh.L", "root", Vec3(0, 20, 0)},
                                         {"DEF-thigh.L", "ORG-thigh.L", Vec3(0, 20, 0)},
                                         {"MCH-shin_parent.L", "DEF-thigh.L", Vec3(0, 10, 1)},
                                         {"DEF-shin.L", "MCH-shin_parent.L", Vec3(0, 10, 1)},
                                         {"thigh_ik.L", "root", Vec3(0, 20, 0.5)},
                                         {"DEF_foot.L", "DEF-shin.L", Vec3(0, 1, 0)}});
  const DeformJoints d = autorig::decide_deform_joints(sk, kLegBox, {});
  EXPECT_EQ(not_deforming(sk, d),
            (Words{"root", "ORG-thigh.L", "MCH-shin_parent.L", "thigh_ik.L"}));
  ASSERT_EQ(d.left_out.size(), 4u);
  EXPECT_EQ(d.left_out[0].why, "name: not a DEF bone");  // root
  EXPECT_EQ(d.left_out[1].why, "name: not a DEF bone");  // ORG-thigh.L
  // The MCH bone parents a DEF bone, so the control words spare it; the DEF rule does not.
  EXPECT_EQ(d.left_out[2].why, "name: not a DEF bone");
  EXPECT_EQ(d.left_out[3].why, "name: ik");
  for (const autorig::LeftOutJoint& l : d.left_out) EXPECT_EQ(l.rule, LeftOutRule::name);
  // One joint named DEF is not a naming convention: nothing else is left out for it.
  const autorig::Skeleton one = skeleton({{"root", "", Vec3(0, 0, 0)},
                                          {"hip", "root", Vec3(0, 20, 0)},
                                          {"DEF_knee", "hip", Vec3(0, 10, 1)}});
  EXPECT_TRUE(autorig::decide_deform_joints(one, kLegBox, {}).left_out.empty());
  // "Defender" is not the word DEF, and a template's joints keep the builder's flags.
  const autorig::Skeleton words = skeleton({{"Defender", "", Vec3(0, 0, 0)},
                                            {"DEF-a", "Defender", Vec3(0, 20, 0)},
                                            {"DEF-b", "DEF-a", Vec3(0, 10, 1)},
                                            {"made", "DEF-b", Vec3(0, 5, 0), "arm_L"}});
  EXPECT_EQ(not_deforming(words, autorig::decide_deform_joints(words, kLegBox, {})),
            Words{"Defender"});
  // --deform-joints is the whole answer.
  DeformJointOptions listed;
  listed.only = {"ORG-thigh.L", "DEF-shin.L"};
  EXPECT_EQ(not_deforming(sk, autorig::decide_deform_joints(sk, kLegBox, listed)),
            (Words{"root", "DEF-thigh.L", "MCH-shin_parent.L", "thigh_ik.L", "DEF_foot.L"}));
}

TEST(DeformJoints, AJointFarOutsideTheMeshDoesNotDeformButItsChildrenStillDo) {
  // The box's diagonal is about 22.7: a tenth of it is 2.27.
  const autorig::Skeleton sk = skeleton({{"Base", "", Vec3(0, -5, 0)},  // 5 below the box
                                         {"hip", "Base", Vec3(0, 20, 0)},
                                         {"knee", "hip", Vec3(0, 10, 1)},
                                         {"heel", "knee", Vec3(0, 0, -3)},   // 1 outside: kept
                                         {"far", "knee", Vec3(30, 10, 0)},   // outside
                                         {"back", "far", Vec3(0, 10, 0)}});  // a child inside
  const DeformJoints d = autorig::decide_deform_joints(sk, kLegBox, {});
  EXPECT_EQ(not_deforming(sk, d), (Words{"Base", "far"}));
  ASSERT_EQ(d.left_out.size(), 2u);
  EXPECT_EQ(d.left_out[0].rule, LeftOutRule::outside);
  EXPECT_EQ(d.left_out[0].why, "outside the mesh");
  // The fraction is an option.
  DeformJointOptions wide;
  wide.outside_fraction = 0.25;
  EXPECT_EQ(not_deforming(sk, autorig::decide_deform_joints(sk, kLegBox, wide)), Words{"far"});
}

TEST(DeformJoints, TheRulesNeverLeaveNoJointAndSparedTemplateJoints) {
  // Every joint outside the mesh (a rig placed away from its mesh): the outside rule is dropped.
  const autorig::Skeleton away =
      skeleton({{"a", "", Vec3(100, 0, 0)}, {"b", "a", Vec3(100, 10, 0)}});
  const DeformJoints d = autorig::decide_deform_joints(away, kLegBox, {});
  EXPECT_TRUE(not_deforming(away, d).empty());
  EXPECT_TRUE(d.left_out.empty());
  // A template's joints keep the builder's flags, whatever their names and places.
  const autorig::Skeleton made = skeleton({{"arm_ik", "", Vec3(0, 5, 0), "arm_L"},
                                           {"far", "arm_ik", Vec3(50, 5, 0), "arm_L"},
                                           {"hand", "far", Vec3(0, 5, 0), "arm_L"}});
  EXPECT_TRUE(autorig::decide_deform_joints(made, kLegBox, {}).left_out.empty());
  // A joint the rig itself marks is not listed again.
  autorig::Skeleton marked = leg_with_controls();
  marked[4].deform = false;
  const DeformJoints m = autorig::decide_deform_joints(marked, kLegBox, {});
  EXPECT_EQ(not_deforming(marked, m), (Words{"LegIKTarget_L", "pole_knee_R"}));
  ASSERT_EQ(m.left_out.size(), 1u);
  EXPECT_EQ(m.left_out[0].joint, 5);
  // With the rules off only the rig's own flags remain.
  DeformJointOptions off;
  off.automatic = false;
  EXPECT_EQ(not_deforming(marked, autorig::decide_deform_joints(marked, kLegBox, off)),
            Words{"LegIKTarget_L"});
}

TEST(DeformJoints, NoDeformAddsJointsAndDeformJointsIsTheWholeList) {
  const autorig::Skeleton sk = leg_with_controls();
  DeformJointOptions never;
  never.never = {"foot"};
  const DeformJoints n = autorig::decide_deform_joints(sk, kLegBox, never);
  EXPECT_EQ(not_deforming(sk, n), (Words{"foot", "LegIKTarget_L", "pole_knee_R"}));
  EXPECT_EQ(n.left_out[0].rule, LeftOutRule::never_option);
  EXPECT_EQ(n.left_out[0].why, "--no-deform");
  // Only the listed joints deform, even one the name rule would leave out, and the rules are off.
  DeformJointOptions only;
  only.only = {"hip", "knee", "LegIKTarget_L"};
  const DeformJoints o = autorig::decide_deform_joints(sk, kLegBox, only);
  EXPECT_EQ(not_deforming(sk, o), (Words{"root", "foot", "pole_knee_R"}));
  for (const autorig::LeftOutJoint& l : o.left_out) {
    EXPECT_EQ(l.rule, LeftOutRule::only_option);
    EXPECT_EQ(l.why, "not in --deform-joints");
  }
  // The rig's own control joint deforms when the list names it.
  autorig::Skeleton marked = leg_with_controls();
  marked[0].deform = false;
  only.only = {"root"};
  EXPECT_TRUE(autorig::decide_deform_joints(marked, kLegBox, only).deform[0]);
}

TEST(DeformJoints, AnUnknownNameIsAnErrorNamingTheOptionAndTheClosestJoint) {
  const autorig::Skeleton sk = leg_with_controls();
  DeformJointOptions never;
  never.never = {"foot", "kne"};
  EXPECT_EQ(error_of(sk, never),
            "--no-deform: the rig has no joint named 'kne' (did you mean 'knee'?)");
  DeformJointOptions only;
  only.only = {"legiktarget_l"};  // names are exact: a different case is another name
  EXPECT_EQ(error_of(sk, only),
            "--deform-joints: the rig has no joint named 'legiktarget_l' (did you mean "
            "'LegIKTarget_L'?)");
  only.only = {"zzzzzzzz"};
  EXPECT_EQ(error_of(sk, only), "--deform-joints: the rig has no joint named 'zzzzzzzz'");
  only.only = {"knee"};
  only.never = {"knee"};
  EXPECT_EQ(error_of(sk, only),
            "--no-deform: joint 'knee' is also in --deform-joints: it cannot both deform and not");
  DeformJointOptions all;
  all.never = {"root", "hip", "knee", "foot"};
  EXPECT_NE(error_of(sk, all).find("no joint would deform"), std::string::npos);
  // The Python module names its keywords instead.
  DeformJointOptions python;
  python.never = {"kne"};
  python.never_option = "no_deform";
  EXPECT_EQ(error_of(sk, python).rfind("no_deform: ", 0), 0u);
}

TEST(DeformJoints, TheSummaryLineAndTheReportListTheJointsLeftOut) {
  const autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, 0, 0)},
                                         {"hip", "root", Vec3(0, 20, 0)},
                                         {"IK_Foot_L", "root", Vec3(0, 1, 0)},
                                         {"pole_knee_R", "root", Vec3(0, 10, 1)},
                                         {"Prop", "root", Vec3(0, 60, 0)}});
  const DeformJoints d = autorig::decide_deform_joints(sk, kLegBox, {});
  EXPECT_EQ(autorig::left_out_summary(sk, d.left_out),
            "left out 3 joints that do not deform: IK_Foot_L (name: IK), pole_knee_R (name: "
            "pole), Prop (outside the mesh)");
  EXPECT_EQ(autorig::left_out_summary(sk, {d.left_out[0]}),
            "left out 1 joint that does not deform: IK_Foot_L (name: IK)");
  EXPECT_EQ(autorig::left_out_summary(sk, {}), "");

  Mesh mesh;
  add_box(mesh, Vec3(-2, 0, -2), Vec3(2, 22, 2));
  autorig::Rig rig;
  rig.skeleton = sk;
  rig.chains = hierarchy_chains(sk);
  const autorig::RigidSkinResult result = autorig::rigid_skin(mesh, rig, {});
  EXPECT_EQ(result.deform.left_out.size(), 3u);
  const autorig::RigidInput input{mesh, result.shells, rig.skeleton, rig.chains};
  const auto report = autorig::shell_report_to_json(input, result.assignments, result.strategy,
                                                    result.deform.left_out);
  EXPECT_EQ(report["summary"]["left_out_joints"], 3);
  ASSERT_EQ(report["left_out_joints"].size(), 3u);
  EXPECT_EQ(report["left_out_joints"][0]["joint"], "IK_Foot_L");
  EXPECT_EQ(report["left_out_joints"][0]["index"], 2);
  EXPECT_EQ(report["left_out_joints"][0]["rule"], "name");
  EXPECT_EQ(report["left_out_joints"][0]["why"], "name: IK");
  EXPECT_EQ(report["left_out_joints"][2]["rule"], "outside");
  const std::string summary = autorig::skin_summary("mesh", mesh, rig, result);
  EXPECT_NE(summary.find("\nleft out 3 joints that do not deform: IK_Foot_L (name: IK)"),
            std::string::npos)
      << summary;
}

TEST(DeformJoints, TheStageKeepsShellsOffTheJointsLeftOutForBoneFitOnly) {
  // A piece on the IK target's spot beside the foot: bone_fit would weigh the target; left out by
  // its name it can take nothing.
  const autorig::Skeleton sk = skeleton({{"root", "", Vec3(0, 0, 0)},
                                         {"hip", "root", Vec3(0, 20, 0)},
                                         {"knee", "hip", Vec3(0, 10, 1)},
                                         {"foot", "knee", Vec3(0, 1, 0)},
                                         {"IK_Target", "root", Vec3(3, 5, 0)}});
  Mesh mesh;
  add_box(mesh, Vec3(2.5, 4, -0.5), Vec3(3.5, 6, 0.5));
  add_box(mesh, Vec3(-1, 11, -1), Vec3(1, 19, 1));
  autorig::Rig rig;
  rig.skeleton = sk;
  rig.chains = hierarchy_chains(sk);
  const autorig::RigidSkinResult fit = autorig::rigid_skin(mesh, rig, {});
  EXPECT_FALSE(fit.deform.deform[4]);
  for (const autorig::ShellAssignment& a : fit.assignments) {
    EXPECT_NE(a.joint, 4);
    for (int c : a.candidates) EXPECT_NE(c, 4);
  }
  // The seed rules are the seed's: the stage changes nothing of theirs, and refuses the options.
  for (autorig::RigidStrategy seed : {autorig::rigid_u_direction, autorig::rigid_nearest_center}) {
    const std::string name = seed == autorig::rigid_u_direction ? "u_direction" : "nearest_center";
    autorig::RigidSkinOptions options;
    options.strategy = name;
    const autorig::RigidSkinResult r = autorig::rigid_skin(mesh, rig, options);
    EXPECT_TRUE(r.deform.left_out.empty()) << name;
    const StrategyRun direct = run(seed, mesh, sk, rig.chains);
    ASSERT_EQ(r.assignments.size(), direct.shell.size());
    for (std::size_t s = 0; s < direct.shell.size(); ++s)
      EXPECT_EQ(r.assignments[s].joint, direct.shell[s].joint) << name << " shell " << s;
    options.deform.never = {"IK_Target"};
    EXPECT_THROW(autorig::rigid_skin(mesh, rig, options), autorig::Error) << name;
  }
}

// ---- the shared real models (skipped where ../shared/models is absent) ----

TEST(DeformJointsRealModels, TheSeedRulesThroughTheStageAreTheSeedRulesOnEveryModel) {
  if (!shared_models_present())
    GTEST_SKIP() << "no " << shared_models() << ": the shared models are not here";
  // The stage changes no shell of theirs, so they keep the referee's counts (RealModels in
  // test_strategies.cpp checks those on the strategies called directly).
  std::vector<std::filesystem::path> files;
  for (const char* folder : {"", "/corpus/rigid"})
    for (const auto& e : std::filesystem::directory_iterator(shared_models() + folder))
      if (e.path().extension() == ".glb") files.push_back(e.path());
  std::size_t compared = 0;
  for (const std::filesystem::path& file : files) {
    autorig::SkinnedFile f;
    try {
      f = autorig::read_skinned_gltf(file.string());
    } catch (const autorig::Error&) {
      continue;  // a file the reader refuses (non-finite weights) is no test of the stage
    }
    ++compared;
    for (autorig::RigidStrategy seed :
         {autorig::rigid_u_direction, autorig::rigid_nearest_center}) {
      autorig::RigidSkinOptions options;
      options.strategy = seed == autorig::rigid_u_direction ? "u_direction" : "nearest_center";
      const autorig::RigidSkinResult r = autorig::rigid_skin(f.mesh, f.rig, options);
      EXPECT_TRUE(r.deform.left_out.empty()) << file;
      const StrategyRun direct = run(seed, f.mesh, f.rig.skeleton, f.rig.chains);
      ASSERT_EQ(r.assignments.size(), direct.shell.size()) << file;
      for (std::size_t s = 0; s < direct.shell.size(); ++s)
        ASSERT_EQ(r.assignments[s].joint, direct.shell[s].joint)
            << file << " " << options.strategy << " shell " << s;
    }
  }
  EXPECT_GE(compared, 20u);  // the 6 shared models and the corpus, but for a refused one
}
