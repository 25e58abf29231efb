// check_mesh_fits_rig and MeshPlacement (skinning/mesh_fit.h): a mesh in other units or with
// another up axis than its rig is refused, one that fits is not, and every shared model (each
// mesh against its own skeleton, which fits it by construction) passes the check, so the
// thresholds leave real characters alone: skeletons without end joints, flat snakes, props.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "framework/error.h"
#include "skinning/mesh_fit.h"
#include "skinning/pipeline.h"

namespace autorig {
namespace {
namespace fs = std::filesystem;

// A standing figure: joints from the feet (y = 0) to the head (y = 170), arms along X.
Skeleton figure() {
  Skeleton s;
  auto add = [&](const std::string& id, int parent, Vec3 p) {
    Joint j;
    j.id = id;
    j.parent = parent;
    j.position = p;
    return s.add(j);
  };
  int hips = add("hips", -1, {0, 95, 0});
  add("head", add("chest", hips, {0, 140, 0}), {0, 170, 0});
  add("hand_L", 1, {60, 140, 0});
  add("hand_R", 1, {-60, 140, 0});
  add("foot_L", add("knee_L", hips, {10, 50, 0}), {10, 0, 5});
  return s;
}

// A small box (8 corners, 6 quads) around each of `joints`' positions, as a body of rigid pieces.
Mesh boxes_at(const Skeleton& joints) {
  Mesh m;
  m.file = "body.obj";
  static const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const Joint& j : joints.joints()) {
    const auto first = static_cast<std::uint32_t>(m.positions.size());
    for (int c = 0; c < 8; ++c)
      m.positions.push_back(
          (j.position + 4.0 * Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1)).cast<float>());
    for (const auto& quad : quads) {
      m.face_start.push_back(static_cast<std::uint32_t>(m.face_vertices.size()));
      for (std::uint32_t v : quad) m.face_vertices.push_back(first + v);
    }
  }
  m.face_start.push_back(static_cast<std::uint32_t>(m.face_vertices.size()));
  return m;
}

Mesh fitting_body() {
  return boxes_at(figure());
}

// The leg alone: a part of the character, inside its skeleton's box.
Mesh leg() {
  Skeleton s;
  for (const char* id : {"knee_L", "foot_L"}) {
    Joint j = figure()[static_cast<std::size_t>(*figure().find(id))];
    j.parent = -1;
    s.add(j);
  }
  return boxes_at(s);
}

std::string refusal(const Mesh& mesh, const Skeleton& skeleton, const MeshFitCheck& check = {}) {
  try {
    check_mesh_fits_rig(mesh, skeleton, check);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MeshFit, ABodyThatFitsItsSkeletonPasses) {
  EXPECT_EQ(refusal(fitting_body(), figure()), "");
  // A part of the character (a leg) is no mismatch either.
  EXPECT_EQ(refusal(leg(), figure()), "");
}

TEST(MeshFit, ABodyInMetresIsRefusedWithTheScaleThatFixesIt) {
  const Mesh metres = mesh_in_rig_space(fitting_body(), {0.01, "y"});
  const std::string message = refusal(metres, figure());
  EXPECT_NE(message.find("body.obj: "), std::string::npos) << message;
  EXPECT_NE(message.find("times smaller than its rig"), std::string::npos) << message;
  EXPECT_NE(message.find("--mesh-scale 100"), std::string::npos) << message;
  // Scaled back, it passes; with the check turned off (the scale was given), it passes as it is.
  EXPECT_EQ(refusal(mesh_in_rig_space(metres, {100, "y"}), figure()), "");
  MeshFitCheck given;
  given.scale = false;
  EXPECT_EQ(refusal(metres, figure(), given), "");
  // In millimetres, it is ten times bigger: refused too.
  EXPECT_NE(
      refusal(mesh_in_rig_space(fitting_body(), {10, "y"}), figure()).find("--mesh-scale 0.1"),
      std::string::npos);
}

TEST(MeshFit, AZUpBodyIsRefusedWithTheUpAxisThatFixesIt) {
  // The rig's Y up is the mesh's Z: the inverse of the turn --mesh-up z makes.
  Mesh z_up = fitting_body();
  const Mat3 back = MeshPlacement{1.0, "z"}.turn().transpose();
  for (Vec3f& p : z_up.positions) p = (back * p.cast<double>()).cast<float>();
  const std::string message = refusal(z_up, figure());
  EXPECT_NE(message.find("lies along other axes"), std::string::npos) << message;
  EXPECT_NE(message.find("--mesh-up z"), std::string::npos) << message;
  EXPECT_EQ(refusal(mesh_in_rig_space(z_up, {1.0, "z"}), figure()), "");
}

TEST(MeshFit, EveryTurnTakesItsAxisToPlusYAndTheRigBackToTheMesh) {
  const std::vector<std::pair<std::string, Vec3>> ups = {
      {"y", Vec3::UnitY()},   {"z", Vec3::UnitZ()},   {"x", Vec3::UnitX()}, {"-y", -Vec3::UnitY()},
      {"-z", -Vec3::UnitZ()}, {"-x", -Vec3::UnitX()}, {"+Z", Vec3::UnitZ()}};
  for (const auto& [up, axis] : ups) {
    const Mat3 r = MeshPlacement{1.0, up}.turn();
    EXPECT_TRUE((r * axis).isApprox(Vec3::UnitY())) << up;
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << up;
    EXPECT_TRUE(is_mesh_up_axis(up)) << up;
  }
  // "z": a Z-up character facing -Y faces +Z, as templates do.
  EXPECT_TRUE((MeshPlacement{1.0, "z"}.turn() * -Vec3::UnitY()).isApprox(Vec3::UnitZ()));
  EXPECT_FALSE(is_mesh_up_axis("w"));
  EXPECT_THROW(MeshPlacement({1.0, "w"}).turn(), Error);

  Rig rig;
  rig.skeleton = figure();
  const MeshPlacement placement{100.0, "z"};
  const Rig back = rig_in_mesh_space(rig, placement);
  const Mat3 r = placement.turn();
  for (std::size_t j = 0; j < rig.skeleton.size(); ++j)
    EXPECT_TRUE((r * back.skeleton[j].position * 100.0).isApprox(rig.skeleton[j].position))
        << rig.skeleton[j].id;
}

TEST(MeshFit, NoSharedModelTripsItAgainstItsOwnSkeleton) {
  const fs::path root = fs::path(AUTORIG_SHARED_DIR) / "models";
  if (!fs::is_directory(root))
    GTEST_SKIP() << root << " is absent (the shared models are not here)";
  std::size_t checked = 0;
  for (const fs::path& dir : {root, root / "corpus" / "rigid", root / "corpus" / "organic"}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().string();
      if (!has_extension(name, ".glb") && !has_extension(name, ".gltf") &&
          !has_extension(name, ".fbx"))
        continue;
      SkinnedFile file = read_skinned_file(name);
      EXPECT_EQ(refusal(file.mesh, file.rig.skeleton), "") << name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20u);
}

}  // namespace
}  // namespace autorig
