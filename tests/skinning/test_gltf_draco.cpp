// Draco-compressed glTF (KHR_draco_mesh_compression, skinning/gltf_draco.h): read as the same
// mesh, skeleton and weights as the file uncompressed; a broken stream is one Error; the
// re-skinned file is uncompressed and keeps nothing of the extension.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "draco_test_files.h"
#include "framework/error.h"
#include "gltf_test_builder.h"
#include "skinning/gltf_io.h"

using autorig::Error;
using autorig::read_skinned_gltf;
using autorig::SkinnedFile;
using autorig::Weights;
using namespace gltf_test;

namespace {

const std::string kDracoPlace = "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression";

std::string write(const std::string& name, const Builder& b) {
  return b.write_glb(name);
}

// Every triangle as its corners' positions and weights, in a canonical order: what a file says
// whatever order its vertices are stored in.
using Corner = std::tuple<float, float, float, std::vector<std::pair<int, float>>>;
std::vector<std::array<Corner, 3>> triangles_of(const SkinnedFile& f) {
  std::vector<std::array<Corner, 3>> out;
  const auto& corners = f.mesh.face_vertices;
  for (std::size_t t = 0; t + 2 < corners.size(); t += 3) {
    std::array<Corner, 3> tri;
    for (std::size_t c = 0; c < 3; ++c) {
      const std::uint32_t v = corners[t + c];
      std::vector<std::pair<int, float>> weights;
      for (std::uint32_t i = f.answer_key.start[v]; i < f.answer_key.start[v + 1]; ++i)
        weights.emplace_back(f.answer_key.influences[i].joint, f.answer_key.influences[i].weight);
      const auto& p = f.mesh.positions[v];
      tri[c] = Corner{p.x(), p.y(), p.z(), weights};
    }
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    out.push_back(tri);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_same_skeleton(const SkinnedFile& a, const SkinnedFile& b) {
  ASSERT_EQ(a.rig.skeleton.size(), b.rig.skeleton.size());
  for (std::size_t j = 0; j < a.rig.skeleton.size(); ++j) {
    EXPECT_EQ(a.rig.skeleton[j].id, b.rig.skeleton[j].id);
    EXPECT_EQ(a.rig.skeleton[j].parent, b.rig.skeleton[j].parent);
  }
}

// read_skinned_gltf's Error for `path`, or a failure when it reads the file.
Error read_error(const std::string& path) {
  try {
    read_skinned_gltf(path);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << path << " was read without an error";
  return Error(path, "", "");
}

}  // namespace

TEST(GltfDraco, ASequentialStreamReadsAsTheSameVerticesFacesAndWeights) {
  const GridMesh g = grid_mesh();
  const SkinnedFile plain = read_skinned_gltf(write("grid_plain.glb", grid_glb(g, false)));
  const SkinnedFile draco = read_skinned_gltf(write("grid_draco.glb", grid_glb(g, true)));
  EXPECT_EQ(draco.mesh.positions, plain.mesh.positions);
  EXPECT_EQ(draco.mesh.face_vertices, plain.mesh.face_vertices);
  EXPECT_EQ(draco.answer_key.start, plain.answer_key.start);
  ASSERT_EQ(draco.answer_key.influences.size(), plain.answer_key.influences.size());
  for (std::size_t i = 0; i < plain.answer_key.influences.size(); ++i) {
    EXPECT_EQ(draco.answer_key.influences[i].joint, plain.answer_key.influences[i].joint) << i;
    EXPECT_EQ(draco.answer_key.influences[i].weight, plain.answer_key.influences[i].weight) << i;
  }
  expect_same_skeleton(draco, plain);
  EXPECT_EQ(draco.warnings, plain.warnings);
  EXPECT_EQ(draco.mesh.vertex_count(), g.vertices());
}

TEST(GltfDraco, AnEdgebreakerStreamKeepsEveryTriangleWithItsWeights) {
  const GridMesh g = grid_mesh();
  DracoOptions edgebreaker;
  edgebreaker.edgebreaker = true;
  const SkinnedFile plain = read_skinned_gltf(write("grid_plain_eb.glb", grid_glb(g, false)));
  const SkinnedFile draco =
      read_skinned_gltf(write("grid_edgebreaker.glb", grid_glb(g, true, edgebreaker)));
  EXPECT_EQ(draco.mesh.vertex_count(), plain.mesh.vertex_count());
  EXPECT_EQ(triangles_of(draco), triangles_of(plain));
  expect_same_skeleton(draco, plain);
}

TEST(GltfDraco, QuantisedPositionsStayWithinTheirStepAndOnlyInExtensionsUsedToo) {
  const GridMesh g = grid_mesh();
  DracoOptions quantised;
  quantised.position_bits = 10;
  quantised.required = false;
  const SkinnedFile draco =
      read_skinned_gltf(write("grid_quantised.glb", grid_glb(g, true, quantised)));
  ASSERT_EQ(draco.mesh.vertex_count(), g.vertices());
  const float step = 2.0f / 1023;  // the grid spans 2 units
  for (std::size_t v = 0; v < g.vertices(); ++v)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(draco.mesh.positions[v][c], g.positions[v * 3 + c], step) << v;
}

TEST(GltfDraco, ATruncatedOrCorruptStreamIsAnErrorAtTheExtension) {
  const GridMesh g = grid_mesh();
  std::vector<int> ids;
  const std::string stream = draco_stream(g, {}, ids);
  ASSERT_GT(stream.size(), 40u);
  const std::vector<std::string> broken = {stream.substr(0, stream.size() / 2), stream.substr(0, 5),
                                           "not a Draco stream at all",
                                           std::string("DRACO") + std::string(40, '\xff')};
  for (std::size_t k = 0; k < broken.size(); ++k) {
    const std::string path =
        write("broken_draco_" + std::to_string(k) + ".glb", grid_glb(g, true, {}, broken[k]));
    const Error e = read_error(path);
    EXPECT_EQ(e.pointer(), kDracoPlace) << k << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find("Draco stream in bufferView"), std::string::npos)
        << e.what();
  }
  // Every truncation and many one-byte changes: an Error or a read, never a crash.
  for (std::size_t cut = 0; cut < stream.size(); cut += 3) {
    std::string mangled = stream;
    mangled[cut] = static_cast<char>(mangled[cut] ^ 0x5A);
    for (const std::string& s : {stream.substr(0, cut), mangled}) {
      if (s.empty()) continue;
      try {
        read_skinned_gltf(write("mangled_draco.glb", grid_glb(g, true, {}, s)));
      } catch (const Error&) {
      }
    }
  }
}

TEST(GltfDraco, AStreamThatDoesNotMatchItsAccessorsIsAnError) {
  const GridMesh g = grid_mesh();
  Builder b = grid_glb(g, true);
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  b.doc["accessors"][attributes["NORMAL"].get<int>()]["count"] = g.vertices() + 1;
  Error e = read_error(write("draco_count.glb", b));
  EXPECT_EQ(e.pointer(), kDracoPlace + "/attributes/NORMAL");
  EXPECT_NE(std::string(e.what()).find("the Draco stream has 18 vertices"), std::string::npos)
      << e.what();

  b = grid_glb(g, true);
  b.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]
       ["WEIGHTS_0"] = 77;
  e = read_error(write("draco_id.glb", b));
  EXPECT_EQ(e.pointer(), kDracoPlace + "/attributes/WEIGHTS_0");
  EXPECT_NE(std::string(e.what()).find("no attribute 77"), std::string::npos) << e.what();
}

TEST(GltfDraco, AccessorsTheStreamFillsHaveNoLimitOfAccessorsWithoutData) {
  // A Draco primitive's accessors have no bufferView (the stream holds their data), so the limit
  // of accessors that stay zeros (2^20 elements) is not theirs: 600 x 600 vertices make 2,152,806
  // indices, and they read.
  const GridMesh g = grid_mesh(600, 600);
  ASSERT_GT(g.indices.size(), std::size_t{1} << 20);
  const SkinnedFile draco = read_skinned_gltf(write("big_grid_draco.glb", grid_glb(g, true)));
  EXPECT_EQ(draco.mesh.positions.size(), g.vertices());
  EXPECT_EQ(draco.mesh.face_vertices.size(), g.indices.size());
  EXPECT_EQ(draco.mesh.positions.back(),
            autorig::Vec3f(g.positions[g.positions.size() - 3], g.positions[g.positions.size() - 2],
                           g.positions.back()));

  // Their counts are checked against the stream's instead.
  const GridMesh small = grid_mesh();
  Builder b = grid_glb(small, true);
  json& attributes = b.doc["meshes"][0]["primitives"][0]["attributes"];
  b.doc["accessors"][attributes["NORMAL"].get<int>()]["count"] = (1u << 20) + 1;
  const Error e = read_error(write("draco_huge_count.glb", b));
  EXPECT_EQ(e.pointer(), kDracoPlace + "/attributes/NORMAL");
  EXPECT_NE(std::string(e.what()).find("the Draco stream has 18 vertices, accessor"),
            std::string::npos)
      << e.what();

  // An accessor the stream fills that an uncompressed primitive also reads would be zeros there:
  // it keeps the limit.
  const int normal = attributes["NORMAL"].get<int>();
  json plain = b.doc["meshes"][0]["primitives"][0];
  plain.erase("extensions");
  b.doc["meshes"][0]["primitives"].push_back(plain);
  const Error shared = read_error(write("draco_shared_huge_count.glb", b));
  EXPECT_EQ(shared.pointer(), "/accessors/" + std::to_string(normal) + "/count") << shared.what();
  EXPECT_NE(std::string(shared.what()).find("may have at most 1048576 elements"), std::string::npos)
      << shared.what();
}

TEST(GltfDraco, TheReskinnedFileIsUncompressedAndReadsBackAsTheInput) {
  const GridMesh g = grid_mesh();
  DracoOptions quantised;
  quantised.position_bits = 10;
  quantised.edgebreaker = true;
  const std::string in = write("reskin_draco.glb", grid_glb(g, true, quantised));
  const SkinnedFile f = read_skinned_gltf(in);
  std::vector<int> rigid(f.mesh.vertex_count(), 0);
  for (std::size_t v = 0; v < rigid.size(); ++v) rigid[v] = f.mesh.positions[v].y() < 1 ? 0 : 1;
  const std::string out = output_path("reskin_draco_out.glb");
  autorig::write_reskinned_glb(f, Weights::rigid(rigid), out);

  const json doc = glb_json(out);
  const std::string text = doc.dump();
  EXPECT_EQ(text.find("draco"), std::string::npos) << text;
  EXPECT_FALSE(doc.contains("extensionsUsed"));
  EXPECT_FALSE(doc.contains("extensionsRequired"));
  // Every bufferView is used, so the stream's bytes are gone; every accessor has data, and
  // POSITION's bounds are those of the decoded (quantised) positions.
  std::vector<int> used(doc["bufferViews"].size(), 0);
  for (const json& a : doc["accessors"]) {
    ASSERT_TRUE(a.contains("bufferView")) << a;
    used[a["bufferView"].get<std::size_t>()] = 1;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << doc["bufferViews"];
  const json& position =
      doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  for (int c = 0; c < 3; ++c) {
    float low = 1e30f, high = -1e30f;
    for (const auto& p : f.mesh.positions) {
      low = std::min(low, p[c]);
      high = std::max(high, p[c]);
    }
    EXPECT_EQ(position["min"][c].get<double>(), static_cast<double>(low));
    EXPECT_EQ(position["max"][c].get<double>(), static_cast<double>(high));
  }

  const SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
  EXPECT_EQ(back.mesh.face_vertices, f.mesh.face_vertices);
  for (std::size_t v = 0; v < rigid.size(); ++v) {
    ASSERT_EQ(back.answer_key.start[v + 1] - back.answer_key.start[v], 1u) << v;
    EXPECT_EQ(back.answer_key.influences[back.answer_key.start[v]].joint, rigid[v]) << v;
  }
}

TEST(GltfDraco, AnUncompressedFallbackIsReplacedByTheDecodedDataAndLeavesTheOutput) {
  const GridMesh g = grid_mesh();
  DracoOptions fallback;
  fallback.edgebreaker = true;  // the stream's vertex order differs from the fallback's
  fallback.fallback = true;
  const std::string in = write("fallback_draco.glb", grid_glb(g, true, fallback));
  const SkinnedFile f = read_skinned_gltf(in);
  DracoOptions edgebreaker;
  edgebreaker.edgebreaker = true;
  const SkinnedFile only_draco =
      read_skinned_gltf(write("fallback_none.glb", grid_glb(g, true, edgebreaker)));
  EXPECT_EQ(f.mesh.positions, only_draco.mesh.positions);
  EXPECT_EQ(f.mesh.face_vertices, only_draco.mesh.face_vertices);

  const std::string out = output_path("fallback_draco_out.glb");
  autorig::write_reskinned_glb(f, Weights::rigid(std::vector<int>(f.mesh.vertex_count(), 0)), out);
  const json doc = glb_json(out);
  EXPECT_EQ(doc.dump().find("KHR_draco"), std::string::npos);
  // The views: the matrices, the five decoded attributes but the weights (JOINTS_0/WEIGHTS_0 are
  // new), the indices, and the new JOINTS_0 and WEIGHTS_0; no fallback, no stream.
  EXPECT_EQ(doc["bufferViews"].size(), 1u + 3u + 1u + 2u) << doc["bufferViews"];
  const SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
}
