// A mesh in other units or with another up axis than its rig (issue 12, item 2): `skin --rig` and
// `rig` refuse it with exit code 2, naming the mesh, both boxes and the option that fixes it, and
// --mesh-scale / --mesh-up take it into the rig's space. The mesh is made here: one box along every
// bone of the biped built from configs/, written in centimetres (the rig's units), in metres, and
// Z-up.
#include <algorithm>
#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../skinning/gltf_test_builder.h"
#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Point = std::array<double, 3>;

std::string biped() {
  return source_path("configs/biped.json").string();
}
std::string biped_guides() {
  return source_path("configs/biped.guides.json").string();
}

// The biped's joints, as `autorig build` writes them; built once (into the first caller's `dir`).
const json& biped_joints(const fs::path& dir) {
  static const json joints = [&] {
    fs::path skeleton = dir / "biped.skeleton.json";
    CliRun build =
        run_cli({"build", biped(), "--guides", biped_guides(), "-o", skeleton.string()}, dir);
    EXPECT_EQ(build.exit_code, 0) << build.err;
    return json::parse(read_file(skeleton)).at("joints");
  }();
  return joints;
}

// A box around every bone (parent joint to joint) of the biped, 2 units thicker than the bone,
// each box its own 8 vertices and 6 quads; `place` maps a rig-space point to the file's.
std::string body_obj(const fs::path& dir, const std::function<Point(const Point&)>& place) {
  const json& joints = biped_joints(dir);
  std::map<std::string, Point> at;
  for (const json& j : joints) at[j.at("id").get<std::string>()] = j.at("position").get<Point>();
  std::string vertices, faces;
  int count = 0;
  for (const json& j : joints) {
    if (j.at("parent").is_null()) continue;
    Point a = at.at(j.at("parent").get<std::string>()), b = at.at(j.at("id").get<std::string>());
    Point lo, hi;
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(a[c], b[c]) - 1;
      hi[c] = std::max(a[c], b[c]) + 1;
    }
    for (int corner = 0; corner < 8; ++corner) {
      Point p = place(
          {corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1], corner & 4 ? hi[2] : lo[2]});
      vertices += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
                  std::to_string(p[2]) + "\n";
    }
    static const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                    {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads)
      faces += "f " + std::to_string(count + q[0] + 1) + " " + std::to_string(count + q[1] + 1) +
               " " + std::to_string(count + q[2] + 1) + " " + std::to_string(count + q[3] + 1) +
               "\n";
    count += 8;
  }
  return vertices + faces;
}

Point as_is(const Point& p) {
  return p;
}
Point in_metres(const Point& p) {
  return {p[0] / 100, p[1] / 100, p[2] / 100};
}
// A Z-up tool's copy of a Y-up mesh: its Z is the rig's Y, its -Y the rig's Z.
Point z_up(const Point& p) {
  return {p[0], -p[2], p[1]};
}

CliRun skin(const fs::path& dir, const std::string& mesh, const std::string& output,
            std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"skin",   "--rig", biped(), "--guides", biped_guides(),
                                   "--mesh", mesh,    "-o",    output};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cli(args, dir);
}

// The body in centimetres and in metres (body.obj, body_m.obj), skinned to cm.EXTENSION and,
// with --mesh-scale 100, to m.EXTENSION; both must succeed.
void skin_both_units(const fs::path& dir, const std::string& extension) {
  write_file(dir / "body.obj", body_obj(dir, as_is));
  write_file(dir / "body_m.obj", body_obj(dir, in_metres));
  ASSERT_EQ(skin(dir, (dir / "body.obj").string(), (dir / ("cm" + extension)).string()).exit_code,
            0);
  CliRun run = skin(dir, (dir / "body_m.obj").string(), (dir / ("m" + extension)).string(),
                    {"--mesh-scale", "100"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
}

// The min and max of the mesh's POSITION accessor, and the root joint's translation.
struct GlbPlaces {
  Point min, max, root;
};
GlbPlaces places(const fs::path& path) {
  json gltf = gltf_test::glb_json(path.string());
  const json& accessor =
      gltf.at("accessors")
          .at(gltf.at("meshes")[0].at("primitives")[0].at("attributes").at("POSITION").get<int>());
  const json& root = gltf.at("nodes").at(gltf.at("skins")[0].at("joints")[0].get<int>());
  return {accessor.at("min").get<Point>(), accessor.at("max").get<Point>(),
          root.value("translation", Point{0, 0, 0})};
}

void expect_near(const Point& a, const Point& b, double tolerance, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tolerance) << what << "[" << c << "]";
}

// Equal JSON, numbers within 1e-3.
void expect_same_weights(const json& a, const json& b, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-3) << where;
  } else if (a.is_object() || a.is_array()) {
    ASSERT_EQ(a.type(), b.type()) << where;
    ASSERT_EQ(a.size(), b.size()) << where;
    for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
      if (a.is_object()) {
        ASSERT_EQ(i.key(), j.key()) << where;
      }
      expect_same_weights(*i, *j, where + "/" + (a.is_object() ? i.key() : ""));
    }
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

TEST(MeshFit, AMeshThatFitsItsRigIsSkinnedAsBefore) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "body.obj", body_obj(dir, as_is));
  CliRun run = skin(dir, (dir / "body.obj").string(), (dir / "body.json").string());
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST(MeshFit, AMeshInMetresAgainstARigInCentimetresIsRefusedNamingBothBoxesAndTheFix) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "body_m.obj", body_obj(dir, in_metres));
  for (const char* command : {"skin", "rig"}) {
    CliRun run = std::string(command) == "skin"
                     ? skin(dir, (dir / "body_m.obj").string(), (dir / "out.glb").string())
                     : run_cli({"rig", biped(), "--guides", biped_guides(), "--mesh",
                                (dir / "body_m.obj").string(), "-o", (dir / "out.glb").string()},
                               dir);
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
    EXPECT_EQ(run.err.rfind("autorig: error: " + (dir / "body_m.obj").string() + ": ", 0), 0u)
        << run.err;
    for (const char* part : {"times smaller than its rig", "the mesh's box is [",
                             "its rig's joints span [", "--mesh-scale 100"})
      EXPECT_NE(run.err.find(part), std::string::npos) << part << " in " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
  }
}

TEST(MeshFit, MeshScaleSkinsTheMetreMeshAsTheCentimetreOne) {
  fs::path dir = fresh_test_dir();
  ASSERT_NO_FATAL_FAILURE(skin_both_units(dir, ".json"));
  // The same weights, but for the rounding of the metre file's 6 decimals (smooth shells).
  expect_same_weights(json::parse(read_file(dir / "m.json")),
                      json::parse(read_file(dir / "cm.json")), "");
}

TEST(MeshFit, AGlbKeepsTheMeshAsReadWithTheSkeletonInTheMeshsUnits) {
  fs::path dir = fresh_test_dir();
  ASSERT_NO_FATAL_FAILURE(skin_both_units(dir, ".glb"));
  GlbPlaces cm = places(dir / "cm.glb"), m = places(dir / "m.glb");
  expect_near(m.min, in_metres(cm.min), 1e-5, "mesh min");
  expect_near(m.max, in_metres(cm.max), 1e-5, "mesh max");
  expect_near(m.root, in_metres(cm.root), 1e-5, "root joint");
  CliRun valid = run_cli({"eval", (dir / "m.glb").string()}, dir);
  EXPECT_EQ(valid.exit_code, 0) << valid.err;
}

TEST(MeshFit, AZUpMeshIsRefusedAndMeshUpZTurnsItUp) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "body.obj", body_obj(dir, as_is));
  write_file(dir / "body_z.obj", body_obj(dir, z_up));
  CliRun refused = skin(dir, (dir / "body_z.obj").string(), (dir / "z.json").string());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  for (const char* part : {"body_z.obj: ", "lies along other axes than its rig",
                           "the mesh's box is [", "its rig's joints span [", "--mesh-up z"})
    EXPECT_NE(refused.err.find(part), std::string::npos) << part << " in " << refused.err;
  EXPECT_FALSE(fs::exists(dir / "z.json"));

  ASSERT_EQ(skin(dir, (dir / "body.obj").string(), (dir / "y.json").string()).exit_code, 0);
  CliRun run =
      skin(dir, (dir / "body_z.obj").string(), (dir / "z.json").string(), {"--mesh-up", "z"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_file(dir / "z.json"), read_file(dir / "y.json"));
  // The .glb keeps the Z-up mesh, and its skeleton is turned with it.
  ASSERT_EQ(skin(dir, (dir / "body.obj").string(), (dir / "y.glb").string()).exit_code, 0);
  ASSERT_EQ(skin(dir, (dir / "body_z.obj").string(), (dir / "z.glb").string(), {"--mesh-up", "z"})
                .exit_code,
            0);
  GlbPlaces y = places(dir / "y.glb"), z = places(dir / "z.glb");
  expect_near(z.root, z_up(y.root), 1e-4, "root joint");
  expect_near(z.max, {y.max[0], -y.min[2], y.max[1]}, 1e-4, "mesh max");
}

TEST(MeshFit, TheOptionsRefuseBadValuesAsUsageErrors) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "body.obj", body_obj(dir, as_is));
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"--mesh-scale", "0"},
                                             {"--mesh-scale", "-2"},
                                             {"--mesh-scale", "inf"},
                                             {"--mesh-up", "w"},
                                             {"--mesh-up", "zz"}}) {
    CliRun run = skin(dir, (dir / "body.obj").string(), (dir / "out.json").string(), bad);
    EXPECT_EQ(run.exit_code, 1) << bad[0] << " " << bad[1] << ": " << run.err;
    EXPECT_NE(run.err.find(bad[0]), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  CliRun help = run_cli({"rig", "--help"}, dir);
  for (const char* option : {"--mesh-scale", "--mesh-up"})
    EXPECT_NE(help.out.find(option), std::string::npos) << help.out;
}

}  // namespace
}  // namespace autorig::testing
