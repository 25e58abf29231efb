// read_skinned_gltf must give exactly what the referee's bind_space() gives
// (../shared/referee/gltf_read.py): the real models in ../shared/models, and small files made
// here for every case the models do not show (strides, normalised weights, sparse accessors,
// several skins, joints listed before their parents ...), and one Error for every broken file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "framework/error.h"
#include "gltf_test_builder.h"
#include "skinning/gltf_io.h"
#include "skinning/pipeline.h"

namespace fs = std::filesystem;
using autorig::Error;
using autorig::read_skinned_gltf;
using autorig::SkinnedFile;
using autorig::Vec3;
using autorig::Vec3f;
using namespace gltf_test;

namespace {

const std::string models = std::string(AUTORIG_SHARED_DIR) + "/models";

struct RefereeJoint {
  const char* name;
  int parent;  // referee index of the parent joint, -1 for a root
  Vec3 bind;
};

struct RefereeModel {
  const char* file;
  std::size_t vertices, triangles, joints;
  RefereeJoint first, last;  // the referee's first and last joint (its own order)
};

// From the referee, once: `referee.py table` (vertices=, joints=) and gltf_read.bind_space()
// (len(tris), names, parents, joint_pos) on each model.
const RefereeModel referee_models[] = {
    {"RobotExpressive.glb",
     1108,
     544,
     43,
     {"Bone", -1, {-4.7982608e-06, 0.00174053968, -0.0237618256}},
     {"PoleTarget.R", 0, {-0.00645718184, -0.0153543371, -0.0131809879}}},
    {"Skeleton.glb",
     2045,
     1810,
     12,
     {"Hips", -1, {0.013542736, 0.122061924, -1.27492952}},
     {"R.DownLeg.001", 10, {1.52110693, 0.1212168, 0.199568696}}},
    {"godot_3DGodotRobot.glb",
     11848,
     6072,
     25,
     {"spine", -1, {-7.86568968e-16, 0.524575692, 0.0172703294}},
     {"toe.R", 23, {-0.166615662, 0.0795886648, 0.144859349}}},
    {"godot_ccdik_robotic_arm.glb",
     1546,
     3016,
     9,
     {"Root", -1, {0, -0.000657522585, 0}},
     {"Joint_05_Jaw_Left", 6, {0.618594633, 7.10994199, 0.460793418}}},
    {"godot_platformer_enemy.glb",
     655,
     818,
     11,
     {"MASTER", -1, {0, 0, 0}},
     {"l-backleg001", 9, {-1.05436005, 0.0471274881, -0.654576399}}},
    {"godot_platformer_robot.glb",
     1396,
     1911,
     27,
     {"MASTER", -1, {6.36169315e-24, -0.00338310021, 9.79152932e-17}},
     {"l-ARMORIENT", 0, {-0.471554971, 1.03092167, -0.153075927}}},
};

double sum_of(const autorig::Weights& w, std::size_t v) {
  double s = 0;
  for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i) s += w.influences[i].weight;
  return s;
}

float weight_of(const autorig::Weights& w, std::size_t v, int joint) {
  for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i)
    if (w.influences[i].joint == joint) return w.influences[i].weight;
  return 0;
}

bool has_warning(const SkinnedFile& f, const std::string& part) {
  for (const std::string& w : f.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

void expect_error(const std::string& path, const std::string& part) {
  try {
    read_skinned_gltf(path);
    ADD_FAILURE() << path << " was read without an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(GltfRead, SharedModelsHaveTheRefereesVerticesTrianglesAndJoints) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  for (const RefereeModel& m : referee_models) {
    SCOPED_TRACE(m.file);
    SkinnedFile f = read_skinned_gltf(models + "/" + m.file);
    EXPECT_EQ(f.mesh.vertex_count(), m.vertices);
    EXPECT_EQ(f.mesh.face_count(), m.triangles);
    EXPECT_EQ(f.rig.skeleton.size(), m.joints);
    EXPECT_EQ(f.joint_node.size(), m.joints);
    EXPECT_EQ(f.answer_key.vertex_count(), m.vertices);
    EXPECT_EQ(f.mesh.object.size(), m.vertices);
    EXPECT_NO_THROW(f.rig.skeleton.validate());
    for (const RefereeJoint& want : {m.first, m.last}) {
      auto j = f.rig.skeleton.find(want.name);
      ASSERT_TRUE(j.has_value()) << want.name;
      EXPECT_LT((f.rig.skeleton[*j].position - want.bind).norm(), 1e-7) << want.name;
      EXPECT_EQ(f.rig.skeleton[*j].parent < 0, want.parent < 0) << want.name;
    }
    std::uint32_t covered = 0;
    for (const auto& p : f.primitives) {
      EXPECT_EQ(p.first_vertex, covered);
      covered += p.vertex_count;
    }
    EXPECT_EQ(covered, m.vertices);
  }
}

TEST(GltfRead, SharedModelsAnswerKeysSumToOne) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  for (const RefereeModel& m : referee_models) {
    SCOPED_TRACE(m.file);
    SkinnedFile f = read_skinned_gltf(models + "/" + m.file);
    for (std::size_t v = 0; v < f.answer_key.vertex_count(); ++v)
      ASSERT_NEAR(sum_of(f.answer_key, v), 1.0, 1e-6) << v;
  }
}

TEST(GltfRead, SkeletonGlbWeightsNotSummingToOneAreRenormalisedWithAWarning) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  SkinnedFile f = read_skinned_gltf(models + "/Skeleton.glb");
  // The Khronos validator reports 44 ACCESSOR_WEIGHTS_NON_NORMALIZED errors on it, one a vertex.
  EXPECT_TRUE(has_warning(f, "44 vertices have weights that do not sum to 1"))
      << (f.warnings.empty() ? "" : f.warnings[0]);
  EXPECT_TRUE(has_warning(f, "(WEIGHTS_0 of /meshes/0/primitives/0): renormalised"));
  // And 752 on RobotExpressive.glb, in two primitives.
  SkinnedFile robot = read_skinned_gltf(models + "/RobotExpressive.glb");
  EXPECT_TRUE(has_warning(robot, "752 vertices have weights that do not sum to 1"))
      << (robot.warnings.empty() ? "" : robot.warnings[0]);
}

TEST(GltfRead, RobotExpressiveTwoSkinsGiveOneSkeletonOfTheirUnion) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  SkinnedFile f = read_skinned_gltf(models + "/RobotExpressive.glb");
  ASSERT_EQ(f.primitives.size(), 4u);  // Hand.R and Hand.L, two primitives each
  EXPECT_EQ(f.primitives[0].skin, 0);
  EXPECT_EQ(f.primitives[2].skin, 1);
  EXPECT_EQ(f.mesh.object_of(0), 72u);  // node index, so welding stays inside one node
  EXPECT_EQ(f.mesh.object_of(f.mesh.vertex_count() - 1), 73u);
}

TEST(GltfRead, TwoBonesGivesPositionsTrianglesJointsAndTheAnswerKey) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("two_bones.glb"));
  ASSERT_EQ(f.mesh.vertex_count(), 4u);
  EXPECT_EQ(f.mesh.positions[3], Vec3f(1, 1, 0));
  EXPECT_EQ(f.mesh.face_vertices, (std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3}));
  ASSERT_EQ(f.rig.skeleton.size(), 2u);
  EXPECT_EQ(f.rig.skeleton[0].id, "root");
  EXPECT_EQ(f.rig.skeleton[1].id, "tip");
  EXPECT_EQ(f.rig.skeleton[1].parent, 0);
  EXPECT_LT((f.rig.skeleton[1].position - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_EQ(f.joint_node, (std::vector<int>{0, 1}));
  EXPECT_EQ(weight_of(f.answer_key, 0, 0), 1.0f);
  EXPECT_EQ(weight_of(f.answer_key, 3, 1), 1.0f);
  EXPECT_EQ(f.rig.chains.size(), 1u);
  EXPECT_EQ(f.rig.chains.next(0), 1);
  ASSERT_EQ(f.primitives.size(), 1u);
  EXPECT_EQ(f.primitives[0].node, 2);
  EXPECT_EQ(f.primitives[0].vertex_count, 4u);
  EXPECT_TRUE(f.warnings.empty()) << f.warnings[0];
}

TEST(GltfRead, ADataUriGltfReadsLikeTheGlb) {
  Builder b = two_bones();
  SkinnedFile glb = read_skinned_gltf(b.write_glb("same.glb"));
  SkinnedFile text = read_skinned_gltf(Builder::write("same.gltf", b.gltf_with_data_uri()));
  EXPECT_EQ(glb.mesh.positions, text.mesh.positions);
  EXPECT_EQ(glb.mesh.face_vertices, text.mesh.face_vertices);
  EXPECT_EQ(glb.rig.skeleton.size(), text.rig.skeleton.size());
}

TEST(GltfRead, ReadInputMeshGivesTheSkinnedMeshOfAGlb) {
  std::vector<std::string> warnings;
  autorig::Mesh mesh = autorig::read_input_mesh(two_bones().write_glb("as_mesh.glb"), warnings);
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.face_count(), 2u);
}

TEST(GltfRead, JointOrientationIsTheBindRotationWithoutScale) {
  Builder b = two_bones();
  // tip: rotated 90 degrees about z and scaled by 2 at bind; IBM = inverse of that.
  std::vector<float> ibm = {1, 0,     0, 0, 0,    1, 0, 0, 0, 0, 1,    0, 0,     0, 0, 1,
                            0, -0.5f, 0, 0, 0.5f, 0, 0, 0, 0, 0, 0.5f, 0, -0.5f, 0, 0, 1};
  b.doc["skins"][0]["inverseBindMatrices"] = b.accessor(ibm, kFloat, "MAT4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("rotated.glb"));
  autorig::Quat want(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  EXPECT_LT(f.rig.skeleton[1].orientation.angularDistance(want), 1e-6);
  EXPECT_LT((f.rig.skeleton[1].position - Vec3(0, 1, 0)).norm(), 1e-6);
  EXPECT_NO_THROW(f.rig.skeleton.validate());
}

TEST(GltfRead, NormalisedByteWeightsShortJointsAndInterleavedStridesAreRead) {
  Builder b = two_bones();
  // One interleaved view, 8 bytes a vertex: 4 normalised ubyte weights, then 4 bytes of other data.
  std::vector<std::uint8_t> weights = {255, 0,   0, 0, 9, 9, 9, 9, 128, 127, 0, 0, 9, 9, 9, 9,
                                       0,   255, 0, 0, 9, 9, 9, 9, 0,   255, 0, 0, 9, 9, 9, 9};
  int wv = b.view(weights.data(), weights.size(), 8);
  std::vector<std::uint16_t> joints = {0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["WEIGHTS_0"] = b.accessor_on(wv, 0, kUnsignedByte, 4, "VEC4", true);
  attributes["JOINTS_0"] = b.accessor(joints, kUnsignedShort, "VEC4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("normalised.glb"));
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 0, 0), 1.0f);
  EXPECT_NEAR(weight_of(f.answer_key, 1, 0), 128.0 / 255, 1e-6);
  EXPECT_NEAR(weight_of(f.answer_key, 1, 1), 127.0 / 255, 1e-6);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 3, 1), 1.0f);
}

TEST(GltfRead, InterleavedPositionsWithAStrideAreRead) {
  Builder b = two_bones();
  std::vector<float> interleaved = {0, 0, 0, 7, 1, 0, 0, 7, 0, 1, 0, 7, 1, 1, 0, 7};
  int v = b.view(interleaved.data(), interleaved.size() * 4, 16);
  b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] =
      b.accessor_on(v, 0, kFloat, 4, "VEC3");
  SkinnedFile f = read_skinned_gltf(b.write_glb("strided.glb"));
  EXPECT_EQ(f.mesh.positions[1], Vec3f(1, 0, 0));
  EXPECT_EQ(f.mesh.positions[3], Vec3f(1, 1, 0));
}

TEST(GltfRead, SparsePositionsAreSubstituted) {
  Builder b = two_bones();
  std::vector<std::uint16_t> at = {2};
  std::vector<float> values = {5, 6, 7};
  int iv = b.view(at.data(), 2), vv = b.view(values.data(), 12);
  json& position =
      b.doc["accessors"][b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  position["sparse"] = {{"count", 1},
                        {"indices", {{"bufferView", iv}, {"componentType", kUnsignedShort}}},
                        {"values", {{"bufferView", vv}}}};
  SkinnedFile f = read_skinned_gltf(b.write_glb("sparse.glb"));
  EXPECT_EQ(f.mesh.positions[2], Vec3f(5, 6, 7));
  EXPECT_EQ(f.mesh.positions[1], Vec3f(1, 0, 0));
}

TEST(GltfRead, AMissingInverseBindMatrixTakesTheJointsWorldTransformsWithAWarning) {
  Builder b = two_bones();
  b.doc["skins"][0].erase("inverseBindMatrices");
  SkinnedFile f = read_skinned_gltf(b.write_glb("no_ibm.glb"));
  EXPECT_TRUE(has_warning(f, "1 of 1 skins have no inverseBindMatrices (skin 0)"));
  EXPECT_TRUE(has_warning(f, "world transforms in the file are taken as the bind pose"));
  // Not the identity (both joints at the origin): tip where its node stands.
  EXPECT_LT(f.rig.skeleton[0].position.norm(), 1e-12);
  EXPECT_LT((f.rig.skeleton[1].position - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 3, 1), 1.0f);
}

TEST(GltfRead, WithoutInverseBindMatricesTheWholeNodeHierarchyGivesTheBindPose) {
  Builder b = two_bones();
  b.doc["skins"][0].erase("inverseBindMatrices");
  b.doc["skins"][0]["name"] = "arm";
  // root under a node that is no joint: moved by (0, 0, 2) and turned 90 degrees about z; tip
  // (1 up from root) scaled by 2 with a matrix.
  b.doc["scenes"][0]["nodes"] = {3, 2};
  b.node({{"name", "armature"},
          {"children", {0}},
          {"translation", {0, 0, 2}},
          {"rotation", {0, 0, std::sqrt(0.5), std::sqrt(0.5)}}});
  b.doc["nodes"][1].erase("translation");
  b.doc["nodes"][1]["matrix"] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 1, 0, 1};
  SkinnedFile f = read_skinned_gltf(b.write_glb("no_ibm_hierarchy.glb"));
  EXPECT_TRUE(has_warning(f, "(skin 0 'arm')"));
  ASSERT_EQ(f.rig.skeleton.size(), 2u);
  EXPECT_LT((f.rig.skeleton[0].position - Vec3(0, 0, 2)).norm(), 1e-9);
  EXPECT_LT((f.rig.skeleton[1].position - Vec3(-1, 0, 2)).norm(), 1e-9);  // (0,1,0) turned
  autorig::Quat turned(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  EXPECT_LT(f.rig.skeleton[1].orientation.angularDistance(turned), 1e-6);  // scale left out
}

TEST(GltfRead, ABrokenNodeTransformIsAnErrorAtItsPointer) {
  Builder b = two_bones();
  b.doc["nodes"][1]["translation"] = {0, 1};
  expect_error(b.write_glb("short_translation.glb"), "/nodes/1/translation");
  b = two_bones();
  b.doc["nodes"][1]["rotation"] = {0, 0, 0, 0};
  expect_error(b.write_glb("zero_rotation.glb"), "the rotation quaternion is zero");
}

TEST(GltfRead, WeightsOffByMoreThanTheValidatorsToleranceAreCountedWithTheirAccessor) {
  Builder b = two_bones();
  const float one_ulp = std::nextafter(1.0f, 2.0f), two_ulps = std::nextafter(one_ulp, 2.0f);
  // Vertex 0 sums to 0.9995 (as in Skeleton.glb); vertex 1 to 1 exactly; vertex 2 one float
  // step over 1 (within 2e-7, not reported), vertex 3 two steps (over it, reported).
  std::vector<float> weights = {0.5f,    0.4995f, 0, 0, 0.75f,    0.25f, 0, 0,
                                one_ulp, 0,       0, 0, two_ulps, 0,     0, 0};
  std::vector<std::uint8_t> joints = {0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["WEIGHTS_0"] = b.accessor(weights, kFloat, "VEC4");
  attributes["JOINTS_0"] = b.accessor(joints, kUnsignedByte, "VEC4");
  const int accessor = attributes["WEIGHTS_0"].get<int>();
  SkinnedFile f = read_skinned_gltf(b.write_glb("off_sums.glb"));
  EXPECT_TRUE(has_warning(f,
                          "2 vertices have weights that do not sum to 1 (off by up to 0.0005) "
                          "in accessor " +
                              std::to_string(accessor) +
                              " (WEIGHTS_0 of /meshes/0/primitives/0): renormalised"))
      << (f.warnings.empty() ? "" : f.warnings[0]);
  for (std::size_t v = 0; v < 4; ++v) EXPECT_NEAR(sum_of(f.answer_key, v), 1.0, 1e-6) << v;
  EXPECT_NEAR(weight_of(f.answer_key, 0, 0), 0.5 / 0.9995, 1e-6);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 3, 1), 1.0f);
}

TEST(GltfRead, JointsThatCarryNoWeightAreKeptWithAWarningNamingTheSkin) {
  Builder b = two_bones();
  // A third joint "helper" (child of tip) in the skin, which no vertex uses.
  b.doc["nodes"][1]["children"] = {3};
  int helper = b.node({{"name", "helper"}, {"translation", {0, 1, 0}}});
  b.doc["skins"][0]["joints"] = {0, 1, helper};
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -2, 0, 1};
  b.doc["skins"][0]["inverseBindMatrices"] = b.accessor(ibm, kFloat, "MAT4");
  b.doc["skins"][0]["name"] = "body";
  SkinnedFile f = read_skinned_gltf(b.write_glb("unused_joint.glb"));
  EXPECT_TRUE(has_warning(f,
                          "1 of 3 joints carry no weight in the file (skin 0 'body': 1 of 3): "
                          "helper; kept in the skeleton"))
      << (f.warnings.empty() ? "" : f.warnings[0]);
  ASSERT_EQ(f.rig.skeleton.size(), 3u);
  EXPECT_EQ(f.rig.skeleton[2].id, "helper");
  EXPECT_EQ(f.rig.skeleton[2].parent, 1);
  EXPECT_LT((f.rig.skeleton[2].position - Vec3(0, 2, 0)).norm(), 1e-9);
}

TEST(GltfRead, ZeroWeightsOnJointsTheSkinLacksAreIgnoredWithAWarning) {
  Builder b = two_bones();
  // Lanes 1..3 of vertex 0 name joints 7, 8, 9 of a two-joint skin, with weight 0.
  std::vector<std::uint8_t> joints = {0, 7, 8, 9, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["JOINTS_0"] = b.accessor(joints, kUnsignedByte, "VEC4");
  const int accessor = attributes["JOINTS_0"].get<int>();
  SkinnedFile f = read_skinned_gltf(b.write_glb("zero_on_missing.glb"));
  EXPECT_TRUE(has_warning(f, "3 zero weights name a joint their skin lacks in accessor " +
                                 std::to_string(accessor) +
                                 " (JOINTS_0 of /meshes/0/primitives/0): ignored"))
      << (f.warnings.empty() ? "" : f.warnings[0]);
  EXPECT_EQ(f.answer_key.start[1] - f.answer_key.start[0], 1u);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 0, 0), 1.0f);
}

TEST(GltfRead, WeightsNotSummingToOneAreRenormalisedAndRepeatedJointsMerged) {
  Builder b = two_bones();
  std::vector<float> weights = {0.5f, 0.25f, 0.25f, 0, 2, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  std::vector<std::uint8_t> joints = {0, 1, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["WEIGHTS_0"] = b.accessor(weights, kFloat, "VEC4");
  attributes["JOINTS_0"] = b.accessor(joints, kUnsignedByte, "VEC4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("unnormalised.glb"));
  EXPECT_EQ(f.answer_key.start[1] - f.answer_key.start[0], 2u);  // joint 1 twice: one entry
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 0, 1), 0.5f);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 1, 1), 1.0f);  // 2 renormalised
  EXPECT_TRUE(has_warning(f, "1 vertices have weights that do not sum to 1"));
  EXPECT_TRUE(has_warning(f, "1 vertices name one joint twice in accessor "));
}

TEST(GltfRead, WeightsThatAreNotFiniteLeaveTheirVerticesWithoutTruthAndAreRecorded) {
  Builder b = two_bones();
  // Vertex 1: NaN beside a good weight; vertex 2: infinity on a joint the skin lacks.
  std::vector<float> weights = {1, 0, 0, 0, 0.5f, NAN, 0.5f, 0, INFINITY, 0, 0, 0, 1, 0, 0, 0};
  std::vector<std::uint8_t> joints = {0, 0, 0, 0, 0, 1, 1, 0, 9, 0, 0, 0, 1, 0, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["WEIGHTS_0"] = b.accessor(weights, kFloat, "VEC4");
  attributes["JOINTS_0"] = b.accessor(joints, kUnsignedByte, "VEC4");
  const int accessor = attributes["WEIGHTS_0"].get<int>();
  SkinnedFile f;
  ASSERT_NO_THROW(f = read_skinned_gltf(b.write_glb("not_finite.glb")));
  EXPECT_EQ(f.not_finite_weights.vertices, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(f.not_finite_weights.places,
            "accessor " + std::to_string(accessor) + " (WEIGHTS_0 of /meshes/0/primitives/0)");
  ASSERT_EQ(f.answer_key.vertex_count(), 4u);
  EXPECT_EQ(f.answer_key.start[2] - f.answer_key.start[1], 0u);  // no truth at all
  EXPECT_EQ(f.answer_key.start[3] - f.answer_key.start[2], 0u);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 3, 1), 1.0f);
  // The commands say what they do about them; the reader's warnings do not mention them, nor do
  // they count those vertices as unweighted.
  for (const std::string& w : f.warnings) {
    EXPECT_EQ(w.find("finite"), std::string::npos) << w;
    EXPECT_EQ(w.find("no weight"), std::string::npos) << w;
  }
  EXPECT_TRUE(f.negative_weights.vertices.empty());
}

TEST(GltfRead, NegativeWeightsAreTakenAsZeroAndTheirVerticesRecorded) {
  Builder b = two_bones();
  std::vector<float> weights = {1.5f, -0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  std::vector<std::uint8_t> joints = {0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["WEIGHTS_0"] = b.accessor(weights, kFloat, "VEC4");
  attributes["JOINTS_0"] = b.accessor(joints, kUnsignedByte, "VEC4");
  SkinnedFile f;
  ASSERT_NO_THROW(f = read_skinned_gltf(b.write_glb("negative.glb")));
  EXPECT_EQ(f.negative_weights.vertices, (std::vector<std::uint32_t>{0}));
  EXPECT_TRUE(has_warning(f, "1 negative weights in accessor "));
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 0, 1), 0.0f);
  EXPECT_TRUE(f.not_finite_weights.vertices.empty());
}

TEST(GltfRead, MoreThanFourInfluencesComeFromJointsAndWeightsOne) {
  Builder b = two_bones();
  std::vector<float> w1 = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0};
  std::vector<std::uint8_t> j1 = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  attributes["WEIGHTS_1"] = b.accessor(w1, kFloat, "VEC4");
  attributes["JOINTS_1"] = b.accessor(j1, kUnsignedByte, "VEC4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("eight.glb"));
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 3, 0), 0.5f);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 3, 1), 0.5f);
}

TEST(GltfRead, UnskinnedMeshesAndNonTrianglePrimitivesAreNotPartOfTheMesh) {
  Builder b = two_bones();
  json lines = b.doc["meshes"][0]["primitives"][0];
  lines["mode"] = 1;
  b.doc["meshes"][0]["primitives"].push_back(lines);
  b.node({{"name", "prop"}, {"mesh", 0}}, true);  // no skin
  b.node({{"name", "moved"}, {"mesh", 0}, {"skin", 0}, {"translation", {9, 9, 9}}}, true);
  SkinnedFile f = read_skinned_gltf(b.write_glb("mixed.glb"));
  ASSERT_EQ(f.primitives.size(), 2u);  // "body" and "moved", triangles only
  EXPECT_EQ(f.mesh.vertex_count(), 8u);
  EXPECT_EQ(f.mesh.positions[7], Vec3f(1, 1, 0));  // a skinned node's own transform is ignored
  EXPECT_EQ(f.mesh.object_of(7), 4u);
  EXPECT_EQ(f.mesh.face_vertices[6], 4u);  // the second copy's triangles point at its own vertices
}

TEST(GltfRead, JointsListedBeforeTheirParentsComeAfterThemInTheSkeleton) {
  Builder b = two_bones();
  b.doc["skins"][0]["joints"] = {1, 0};  // tip first; its inverse bind matrices swap too
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1};
  b.doc["skins"][0]["inverseBindMatrices"] = b.accessor(ibm, kFloat, "MAT4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("child_first.glb"));
  ASSERT_EQ(f.rig.skeleton.size(), 2u);
  EXPECT_EQ(f.rig.skeleton[0].id, "root");
  EXPECT_EQ(f.joint_node, (std::vector<int>{0, 1}));
  EXPECT_EQ(f.rig.skeleton[1].parent, 0);
  // Skin joint 0 is "tip" now, so the vertices on skin joint 0 are on skeleton joint 1.
  EXPECT_EQ(weight_of(f.answer_key, 0, 1), 1.0f);
  EXPECT_EQ(weight_of(f.answer_key, 3, 1), 0.0f);
  EXPECT_EQ(weight_of(f.answer_key, 3, 0), 1.0f);
}

TEST(GltfRead, ParentsSkipNodesThatAreNoJoints) {
  Builder b = two_bones();
  // root -> helper (no joint) -> tip
  b.doc["nodes"][0]["children"] = {3};
  b.node({{"name", "helper"}, {"children", {1}}});
  SkinnedFile f = read_skinned_gltf(b.write_glb("helper.glb"));
  EXPECT_EQ(f.rig.skeleton[1].parent, 0);
}

TEST(GltfRead, UnnamedAndRepeatedJointNamesGetUniqueIds) {
  Builder b = two_bones();
  b.doc["nodes"][1]["name"] = "root";
  SkinnedFile f = read_skinned_gltf(b.write_glb("same_names.glb"));
  EXPECT_EQ(f.rig.skeleton[1].id, "root_2");
  EXPECT_TRUE(has_warning(f, "unique"));
  b.doc["nodes"][1].erase("name");
  SkinnedFile g = read_skinned_gltf(b.write_glb("no_name.glb"));
  EXPECT_EQ(g.rig.skeleton[1].id, "joint1");  // the referee's name for it
}

TEST(GltfRead, ASecondSkinIsBroughtIntoTheFirstSkinsSpaceThroughASharedJoint) {
  Builder b = two_bones_and_a_second_skin();
  SkinnedFile f = read_skinned_gltf(b.write_glb("two_skins.glb"));
  ASSERT_EQ(f.mesh.vertex_count(), 7u);
  EXPECT_LT((f.mesh.positions[4] - Vec3f(0, 1, 0)).norm(), 1e-6);
  EXPECT_LT((f.mesh.positions[6] - Vec3f(0, 2, 0)).norm(), 1e-6);
  ASSERT_EQ(f.rig.skeleton.size(), 3u);
  EXPECT_EQ(f.rig.skeleton[2].id, "end");
  EXPECT_EQ(f.rig.skeleton[2].parent, 1);
  EXPECT_LT((f.rig.skeleton[2].position - Vec3(0, 2, 0)).norm(), 1e-9);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 6, 2), 1.0f);
  EXPECT_FLOAT_EQ(weight_of(f.answer_key, 4, 1), 1.0f);
}

TEST(GltfRead, BrokenFilesGiveOneErrorNamingTheFile) {
  expect_error(gltf_test::output_path("missing.glb"), "does not exist");
  expect_error(Builder::write("not_gltf.glb", "this is no glTF"), "not a valid glTF");
  expect_error(Builder::write("empty.glb", ""), "not a valid glTF");
  std::string glb = two_bones().glb();
  expect_error(Builder::write("short.glb", glb.substr(0, 10)), "truncated GLB");
  expect_error(Builder::write("cut.glb", glb.substr(0, glb.size() - 8)), "truncated GLB");
  std::string version = glb;
  version[4] = 1;
  expect_error(Builder::write("version.glb", version), "GLB version 1");

  Builder b = two_bones();
  b.doc["skins"] = json::array();
  b.doc["nodes"][2].erase("skin");
  expect_error(b.write_glb("no_skin.glb"), "no skin");

  b = two_bones();
  std::vector<std::uint16_t> bad = {0, 1, 9, 2, 1, 3};
  b.doc["meshes"][0]["primitives"][0]["indices"] = b.accessor(bad, kUnsignedShort, "SCALAR");
  expect_error(b.write_glb("bad_index.glb"), "index 9 is out of range");

  b = two_bones();
  std::vector<std::uint8_t> joints = {0, 0, 0, 0, 5, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  b.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] =
      b.accessor(joints, kUnsignedByte, "VEC4");
  expect_error(b.write_glb("bad_joint.glb"), "uses joint 5 of a skin with 2 joints");

  b = two_bones();
  b.doc["nodes"][1]["children"] = {0};
  expect_error(b.write_glb("cycle.glb"), "cycle");

  b = two_bones();
  std::vector<float> one = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  b.doc["skins"][0]["inverseBindMatrices"] = b.accessor(one, kFloat, "MAT4");
  expect_error(b.write_glb("few_ibm.glb"), "1 matrices for 2 joints");

  b = two_bones();
  b.doc["accessors"][b.doc["meshes"][0]["primitives"][0]["indices"].get<int>()]["count"] = 402;
  expect_error(b.write_glb("long_accessor.glb"), "do not fit in bufferView");

  b = two_bones();
  std::vector<float> five = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 2, 0};
  b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = b.accessor(five, kFloat, "VEC3");
  expect_error(b.write_glb("more_positions.glb"), "JOINTS_0 must have one element per vertex (5)");

  b = two_bones();  // a count its bufferView cannot hold is refused before anything is read
  b.doc["accessors"][b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()]
       ["count"] = 5;
  expect_error(b.write_glb("positions_past_their_view.glb"),
               "/count: 5 elements of 12 bytes (stride 12) from byte 0 do not fit in bufferView");

  b = two_bones();  // without a bufferView, elements are zeros that no byte bounds
  b.doc["accessors"].push_back(
      {{"componentType", kFloat}, {"count", (1u << 20) + 1}, {"type", "VEC3"}});
  expect_error(b.write_glb("zeros.glb"),
               "an accessor without a bufferView may have at most 1048576 elements, not 1048577");

  b = two_bones();
  b.doc["accessors"][0]["sparse"] = {{"count", 9},
                                     {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                     {"values", {{"bufferView", 0}}}};
  expect_error(b.write_glb("sparse_count.glb"),
               "sparse count 9 is more than the accessor's count 2");

  b = two_bones();
  b.doc["bufferViews"][0]["byteLength"] = 100000;
  expect_error(b.write_glb("long_view.glb"), "reaches past the end of its buffer");

  b = two_bones();
  b.doc["asset"]["version"] = "1.0";
  expect_error(b.write_glb("version_one.glb"), "not a valid glTF 2.0 file");

  b = two_bones();
  b.doc["nodes"][2]["mesh"] = 7;
  expect_error(b.write_glb("no_mesh.glb"), "mesh 7 does not exist");

  b = two_bones();
  b.doc["nodes"][0]["children"] = {"one"};
  expect_error(b.write_glb("bad_child.glb"), "expected a non-negative integer");

  b = two_bones();
  std::vector<float> nan = {0, 0, 0, 1, NAN, 0, 0, 1, 0, 1, 1, 0};
  b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = b.accessor(nan, kFloat, "VEC3");
  expect_error(b.write_glb("nan.glb"), "not finite");

  b = two_bones();
  b.doc["meshes"][0]["primitives"][0]["mode"] = 0;
  expect_error(b.write_glb("points.glb"), "no skinned triangle mesh");
}

TEST(GltfRead, CuttingOrCorruptingAGlbAnywhereGivesAFileOrAnErrorNeverACrash) {
  const std::string glb = two_bones().glb();
  int serial = 0;
  auto attempt = [&](const std::string& bytes) {
    std::string path =
        Builder::write("fuzz_" + std::to_string(serial++) + ".glb", bytes);  // one test: no clash
    try {
      read_skinned_gltf(path);
    } catch (const Error&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << path << ": " << e.what();
    }
    fs::remove(path);
  };
  for (std::size_t size = 0; size < glb.size(); size += 3) attempt(glb.substr(0, size));
  for (std::size_t at = 0; at < glb.size(); ++at) {
    std::string changed = glb;
    changed[at] = static_cast<char>(changed[at] ^ 0x5A);
    attempt(changed);
  }
}
