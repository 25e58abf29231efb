// Reading skinned FBX through Assimp: the same SkinnedFile as the glTF reader makes of the same
// character (../shared/models/Skeleton.fbx and Skeleton.glb, which Assimp converted from it), the
// Spider's two material meshes, an unskinned mesh hung under a bone, and broken files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fbx_test_files.h"
#include "framework/error.h"
#include "skinning/evaluation.h"
#include "skinning/fbx_records.h"
#include "skinning/gltf_io.h"
#include "skinning/pipeline.h"

namespace fs = std::filesystem;

namespace {

fs::path model(const std::string& name) {
  return fs::path(AUTORIG_SHARED_DIR) / "models" / name;
}

#define SKIP_WITHOUT(name)      \
  if (!fs::exists(model(name))) \
  GTEST_SKIP() << model(name).string() << " is absent (the shared models are not here)"

// The joint carrying most of a vertex's weight, by name.
std::string dominant(const autorig::SkinnedFile& f, std::size_t v) {
  const autorig::Weights& w = f.answer_key;
  int best = -1;
  float most = 0;
  for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i)
    if (w.influences[i].weight > most) {
      most = w.influences[i].weight;
      best = w.influences[i].joint;
    }
  return best < 0 ? "" : f.rig.skeleton[best].id;
}

std::string error_of(const std::string& path) {
  try {
    autorig::read_skinned_fbx(path);
  } catch (const autorig::Error& e) {
    EXPECT_EQ(e.file(), path);
    return e.message();
  }
  ADD_FAILURE() << path << " was read without an error";
  return "";
}

}  // namespace

TEST(FbxRead, SkeletonFbxIsSkeletonGlbVertexForVertex) {
  SKIP_WITHOUT("Skeleton.fbx");
  SKIP_WITHOUT("Skeleton.glb");
  const autorig::SkinnedFile fbx = autorig::read_skinned_fbx(model("Skeleton.fbx").string());
  const autorig::SkinnedFile glb = autorig::read_skinned_gltf(model("Skeleton.glb").string());
  EXPECT_EQ(fbx.document, nullptr);

  ASSERT_EQ(fbx.rig.skeleton.size(), glb.rig.skeleton.size());
  for (std::size_t j = 0; j < glb.rig.skeleton.size(); ++j) {
    const autorig::Joint &a = fbx.rig.skeleton[j], &b = glb.rig.skeleton[j];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.parent, b.parent) << b.id;
    EXPECT_LT((a.position - b.position).norm(), 1e-4) << b.id;
  }
  ASSERT_EQ(fbx.mesh.vertex_count(), glb.mesh.vertex_count());
  ASSERT_EQ(fbx.mesh.face_vertices, glb.mesh.face_vertices);
  float worst = 0;
  std::size_t other_joint = 0;
  for (std::size_t v = 0; v < glb.mesh.vertex_count(); ++v) {
    worst = std::max(worst, (fbx.mesh.positions[v] - glb.mesh.positions[v]).norm());
    other_joint += dominant(fbx, v) != dominant(glb, v);
  }
  EXPECT_LT(worst, 1e-4f);
  EXPECT_EQ(other_joint, 0u);

  // The weights: the glb's joints are the FBX's, but for the Neck weights its conversion lost
  // (Assimp's glTF exporter skips a bone once a vertex's weights reach 1; these vertices have
  // Torso 1.0 first).
  const int neck = fbx.rig.skeleton.index("Neck");
  std::size_t lost_neck = 0, other_difference = 0;
  for (std::size_t v = 0; v < glb.mesh.vertex_count(); ++v) {
    std::vector<int> a, b;
    for (std::uint32_t i = fbx.answer_key.start[v]; i < fbx.answer_key.start[v + 1]; ++i)
      a.push_back(fbx.answer_key.influences[i].joint);
    for (std::uint32_t i = glb.answer_key.start[v]; i < glb.answer_key.start[v + 1]; ++i)
      b.push_back(glb.answer_key.influences[i].joint);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a == b) continue;
    std::vector<int> without_neck;
    std::copy_if(a.begin(), a.end(), std::back_inserter(without_neck),
                 [&](int j) { return j != neck; });
    if (without_neck == b)
      ++lost_neck;
    else
      ++other_difference;
  }
  EXPECT_EQ(lost_neck, 148u);
  EXPECT_EQ(other_difference, 0u);
}

TEST(FbxRead, SkeletonFbxAndGlbScoreTheSameWithEveryStrategy) {
  SKIP_WITHOUT("Skeleton.fbx");
  SKIP_WITHOUT("Skeleton.glb");
  const autorig::SkinnedFile fbx = autorig::read_skinned_fbx(model("Skeleton.fbx").string());
  const autorig::SkinnedFile glb = autorig::read_skinned_gltf(model("Skeleton.glb").string());
  for (const autorig::RigidStrategyInfo& strategy : autorig::rigid_strategies()) {
    autorig::RigidSkinOptions options;
    options.strategy = strategy.name;
    autorig::EvalSummary e[2];
    std::vector<int> joints[2];
    const autorig::SkinnedFile* files[2] = {&fbx, &glb};
    for (int k = 0; k < 2; ++k) {
      const autorig::RigidSkinResult r =
          autorig::rigid_skin(files[k]->mesh, files[k]->rig, options);
      e[k] = autorig::evaluate(
          autorig::shell_truth(r.shells, files[k]->answer_key, files[k]->rig.skeleton.size()),
          r.assignments);
      for (const autorig::ShellAssignment& a : r.assignments) joints[k].push_back(a.joint);
    }
    EXPECT_EQ(e[0].shells, 17u) << strategy.name;
    EXPECT_EQ(e[0].shells, e[1].shells) << strategy.name;
    EXPECT_EQ(e[0].correct, e[1].correct) << strategy.name;
    EXPECT_EQ(e[0].flagged, e[1].flagged) << strategy.name;
    EXPECT_EQ(e[0].wrong_unflagged, e[1].wrong_unflagged) << strategy.name;
    EXPECT_EQ(joints[0], joints[1]) << strategy.name << ": the shells went to other joints";
    // Rigid shells: the FBX's Neck weights (lost in the glb) make two torso shells blended.
    EXPECT_EQ(e[0].rigid, 15u) << strategy.name;
    EXPECT_EQ(e[1].rigid, 17u) << strategy.name;

    // Scored against the glb's weights, the FBX's assignment gives the glb's figures, every one.
    const autorig::RigidSkinResult r = autorig::rigid_skin(fbx.mesh, fbx.rig, options);
    const autorig::EvalSummary with_glb_key = autorig::evaluate(
        autorig::shell_truth(r.shells, glb.answer_key, glb.rig.skeleton.size()), r.assignments);
    EXPECT_EQ(with_glb_key.rigid, e[1].rigid) << strategy.name;
    EXPECT_EQ(with_glb_key.rigid_correct, e[1].rigid_correct) << strategy.name;
    EXPECT_EQ(with_glb_key.correct, e[1].correct) << strategy.name;
  }
}

TEST(FbxRead, SpiderKeepsItsTwoMaterialMeshesAsOneObjectWithTheirWeights) {
  SKIP_WITHOUT("Spider.fbx");
  const autorig::SkinnedFile f = autorig::read_skinned_fbx(model("Spider.fbx").string());
  ASSERT_EQ(f.primitives.size(), 2u);  // Assimp splits the one geometry by material
  EXPECT_EQ(f.primitives[0].node, f.primitives[1].node);
  EXPECT_EQ(f.mesh.vertex_count(),
            std::size_t{f.primitives[0].vertex_count} + f.primitives[1].vertex_count);
  EXPECT_EQ(f.mesh.object.front(), f.mesh.object.back());
  EXPECT_EQ(f.rig.skeleton.size(), 39u);  // every bone, the unweighted ones (Root, feet) too
  EXPECT_EQ(f.rig.skeleton[0].id, "Root");
  EXPECT_TRUE(f.rig.skeleton.find("Head").has_value());
  std::size_t unweighted = 0;
  for (std::size_t v = 0; v < f.mesh.vertex_count(); ++v)
    unweighted += f.answer_key.start[v] == f.answer_key.start[v + 1];
  EXPECT_EQ(unweighted, 0u);

  const autorig::RigidSkinResult r = autorig::rigid_skin(f.mesh, f.rig, {});
  EXPECT_EQ(r.shells.count(), 15u);  // the models' README: eight legs, 15 shells
  const autorig::EvalSummary e = autorig::evaluate(
      autorig::shell_truth(r.shells, f.answer_key, f.rig.skeleton.size()), r.assignments);
  EXPECT_EQ(e.shells, 15u);
  EXPECT_EQ(e.rigid, 6u);  // mostly blended: 6 shells at 0.95 or more on one joint
}

TEST(FbxRead, AnUnskinnedMeshUnderABoneIsPlacedByItAndBoundRigidlyToIt) {
  const fs::path path = fbx_test::fbx_test_dir("rigid_cap") / "leg.fbx";
  fbx_test::write_file(path, fbx_test::leg_fbx());
  const autorig::SkinnedFile f = autorig::read_skinned_fbx(path.string());
  ASSERT_EQ(f.rig.skeleton.size(), 2u);
  EXPECT_EQ(f.rig.skeleton[0].id, "hip");
  EXPECT_EQ(f.rig.skeleton[1].id, "knee");
  EXPECT_EQ(f.rig.skeleton[1].parent, 0);
  EXPECT_LT((f.rig.skeleton[1].position - Eigen::Vector3d(0, 2, 0)).norm(), 1e-9);

  ASSERT_EQ(f.mesh.vertex_count(), 9u);  // the body's 6, then the cap's 3
  ASSERT_EQ(f.mesh.face_count(), 3u);
  EXPECT_LT((f.mesh.positions[6] - autorig::Vec3f(0, 3, 0)).norm(), 1e-6f);  // knee + 1 up
  EXPECT_LT((f.mesh.positions[7] - autorig::Vec3f(0.5f, 3, 0)).norm(), 1e-6f);
  EXPECT_NE(f.mesh.object[6], f.mesh.object[0]);
  for (std::size_t v = 0; v < 9; ++v) EXPECT_EQ(dominant(f, v), v < 3 ? "hip" : "knee") << v;
  EXPECT_EQ(f.answer_key.start[7] - f.answer_key.start[6], 1u);
  EXPECT_FLOAT_EQ(f.answer_key.influences[f.answer_key.start[6]].weight, 1.0f);
  EXPECT_NE(
      std::find_if(f.warnings.begin(), f.warnings.end(),
                   [](const std::string& w) { return w.find("rigidly") != std::string::npos; }),
      f.warnings.end());

  std::vector<std::string> warnings;
  EXPECT_EQ(autorig::read_input_mesh(path.string(), warnings).vertex_count(), 9u);
}

TEST(FbxRead, ATruncatedFileIsOneErrorNamingIt) {
  const fs::path dir = fbx_test::fbx_test_dir("truncated");
  const std::string leg = fbx_test::leg_fbx();
  fbx_test::write_file(dir / "ascii.fbx", leg.substr(0, leg.size() / 4));
  EXPECT_NE(error_of((dir / "ascii.fbx").string()).find("cannot be read"), std::string::npos);
  fbx_test::write_file(dir / "header.fbx", std::string("Kaydara FBX Binary  \0\x1a\0", 23));
  EXPECT_NE(error_of((dir / "header.fbx").string()).find("cannot be read"), std::string::npos);
  if (!fs::exists(model("Skeleton.fbx"))) return;
  std::ifstream in(model("Skeleton.fbx"), std::ios::binary);
  const std::string whole{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (std::size_t cut : {whole.size() / 10, whole.size() / 2, whole.size() - 100}) {
    const fs::path part = dir / ("skeleton_" + std::to_string(cut) + ".fbx");
    fbx_test::write_file(part, whole.substr(0, cut));
    EXPECT_NE(error_of(part.string()).find("cannot be read"), std::string::npos) << cut;
  }
}

TEST(FbxRead, AFileThatIsNotFbxIsRefusedBeforeAssimpSeesIt) {
  const fs::path dir = fbx_test::fbx_test_dir("not_fbx");
  fbx_test::write_file(dir / "cube.fbx", "o cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(error_of((dir / "cube.fbx").string()).find("not an FBX file"), std::string::npos);
  fbx_test::write_file(dir / "empty.fbx", "");
  EXPECT_NE(error_of((dir / "empty.fbx").string()).find("not an FBX file"), std::string::npos);
  EXPECT_NE(error_of((dir / "missing.fbx").string()), "");
}

TEST(FbxRead, AFileWithoutAMeshOrWithoutBonesSaysWhatIsMissing) {
  const fs::path dir = fbx_test::fbx_test_dir("incomplete");
  fbx_test::write_file(dir / "bones_only.fbx", fbx_test::leg_fbx({.meshes = false}));
  EXPECT_NE(error_of((dir / "bones_only.fbx").string()).find("has no mesh"), std::string::npos);
  fbx_test::write_file(dir / "unskinned.fbx", fbx_test::leg_fbx({.skin = false}));
  EXPECT_NE(error_of((dir / "unskinned.fbx").string()).find("has no bones"), std::string::npos);
}

TEST(FbxRead, ASkinClusterNamingAMissingVertexIsAnErrorNotAnAbort) {
  // Assimp's own check (an assertion that aborts in Debian's build) catches it first.
  const fs::path path = fbx_test::fbx_test_dir("bad_index") / "leg.fbx";
  fbx_test::write_file(path, fbx_test::leg_fbx({.bad_index = true}));
  EXPECT_NE(error_of(path.string()).find("cannot be read"), std::string::npos);
  // and the next file reads as usual
  fbx_test::write_file(path, fbx_test::leg_fbx());
  EXPECT_EQ(autorig::read_skinned_fbx(path.string()).mesh.vertex_count(), 9u);
}

// Found by the fuzz harness (tests/data/fuzz/fbx/): Debian's Assimp gives two bones of one name
// one aiBone and frees it twice; the file is refused with the name instead.
TEST(FbxRead, TwoBonesOfOneNameAreAnErrorNotADoubleFree) {
  std::string leg = fbx_test::leg_fbx();
  leg.replace(leg.find("\"Model::knee\""), 13, "\"Model::hip\"");
  const fs::path path = fbx_test::fbx_test_dir("one_name") / "leg.fbx";
  fbx_test::write_file(path, leg);
  EXPECT_NE(error_of(path.string()).find("two bones are named 'hip'"), std::string::npos)
      << error_of(path.string());
}

// Found by the fuzz harness: an ASCII array declaring more elements than the file holds made
// Assimp reserve gigabytes; it is refused first, at its place. A '*' inside a name is no count.
TEST(FbxRead, AnAsciiArrayCountBeyondTheFileIsRefused) {
  std::string leg = fbx_test::leg_fbx();
  const fs::path dir = fbx_test::fbx_test_dir("array_count");
  std::string huge = leg;
  huge.replace(huge.find("Vertices: *18"), 13, "Vertices: *1800000000");
  fbx_test::write_file(dir / "huge.fbx", huge);
  const std::string error = error_of((dir / "huge.fbx").string());
  EXPECT_NE(error.find("the FBX cannot be read: an array declares more elements (*1800000000)"),
            std::string::npos)
      << error;
  std::string starred = leg;
  starred.replace(starred.find("\"Model::body\""), 13, "\"Model::body*99999999999\"");
  fbx_test::write_file(dir / "starred.fbx", starred);
  EXPECT_EQ(autorig::read_skinned_fbx((dir / "starred.fbx").string()).mesh.vertex_count(), 9u);
}

namespace {

// Found by the fuzz harness: a model connected under its own child made Assimp's converter recurse
// until the stack overflowed. The cycle is found in the Connections first and refused.
std::string ascii_cycle_error(const std::string& connection) {
  std::string leg = fbx_test::leg_fbx();
  const std::size_t at = leg.find("\tC: \"OO\",310,300\n");
  leg.insert(at, connection);
  const fs::path path = fbx_test::fbx_test_dir("model_cycle") / "leg.fbx";
  fbx_test::write_file(path, leg);
  return error_of(path.string());
}

}  // namespace

TEST(FbxRead, AModelUnderItsOwnChildIsRefusedBeforeAssimpRecurses) {
  const std::string error = ascii_cycle_error("\tC: \"OO\",300,310\n");
  EXPECT_NE(
      error.find("its models are connected in a cycle, each under the next and the last under "
                 "the first ('hip' (300), 'knee' (310))"),
      std::string::npos)
      << error;
  EXPECT_NE(ascii_cycle_error("\tC: \"OO\",310,310\n").find("first ('knee' (310))"),
            std::string::npos);
  // A mesh under a bone that skins it links the bone to itself through its cluster, skin and
  // geometry, which are no models: not a cycle (the body under the hip).
  std::string leg = fbx_test::leg_fbx();
  leg.replace(leg.find("\tC: \"OO\",200,0\n"), 15, "\tC: \"OO\",200,300\n");
  const fs::path path = fbx_test::fbx_test_dir("model_cycle") / "body_under_hip.fbx";
  fbx_test::write_file(path, leg);
  EXPECT_GT(autorig::read_skinned_fbx(path.string()).mesh.vertex_count(), 0u);
}

TEST(FbxRead, AModelUnderItsOwnChildInABinaryFbxIsRefused) {
  const fs::path skeleton = fs::path(AUTORIG_SHARED_DIR) / "models" / "Skeleton.fbx";
  if (!fs::exists(skeleton)) GTEST_SKIP() << skeleton << " is absent: no binary FBX to change";
  std::ifstream in(skeleton, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The Models and their connections (a 'C' record: "OO", then the child's and the parent's id).
  std::vector<std::int64_t> models;
  std::vector<std::size_t> links;  // offsets of the connections' child ids
  autorig::fbx_detail::walk_binary_fbx(bytes, [&](const autorig::fbx_detail::BinaryRecord& r) {
    std::int64_t id = 0;
    if (r.name == "Model" && r.parent == "Objects") {
      std::memcpy(&id, bytes.data() + r.properties + 1, 8);
      models.push_back(id);
    } else if (r.name == "C" && r.parent == "Connections" &&
               bytes.compare(r.properties, 7, std::string("S\x02\0\0\0OO", 7)) == 0) {
      links.push_back(r.properties + 8);
    }
    return true;
  });
  auto id_at = [&](std::size_t at) {
    std::int64_t id = 0;
    std::memcpy(&id, bytes.data() + at, 8);
    return id;
  };
  auto is_model = [&](std::int64_t id) {
    return std::find(models.begin(), models.end(), id) != models.end();
  };
  // A model A under a model B; B's own connection up is turned to point at A.
  for (std::size_t a : links) {
    const std::int64_t child = id_at(a), parent = id_at(a + 9);
    if (!is_model(child) || !is_model(parent)) continue;
    for (std::size_t b : links)
      if (id_at(b) == parent) std::memcpy(bytes.data() + b + 9, &child, 8);
    break;
  }
  const fs::path path = fbx_test::fbx_test_dir("model_cycle") / "skeleton_cycle.fbx";
  fbx_test::write_file(path, bytes);
  const std::string error = error_of(path.string());
  EXPECT_NE(error.find("its models are connected in a cycle"), std::string::npos) << error;
}
