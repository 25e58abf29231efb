// Writes the generated part of the seed corpus (corpus/README.md says which files): the binary PLY
// and STL of the pieces fixture, the biped skinned onto it as .glb and as .gltf with a data URI,
// and the tests' ASCII FBX leg. Run once by hand; its output is committed.
//
//   fuzz_make_seeds CORPUS_DIR
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "../skinning/fbx_test_files.h"
#include "../skinning/gltf_test_builder.h"
#include "framework/builder.h"
#include "skinning/gltf_io.h"
#include "skinning/pipeline.h"

namespace {

namespace fs = std::filesystem;
using autorig::Mesh;

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
  std::cout << path.string() << ": " << bytes.size() << " bytes\n";
}

template <class T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

std::string binary_ply(const Mesh& mesh) {
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(mesh.vertex_count()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(mesh.face_count()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : mesh.positions)
    for (int c = 0; c < 3; ++c) put(out, p[c]);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    put(out, static_cast<std::uint8_t>(mesh.face_start[f + 1] - mesh.face_start[f]));
    for (std::uint32_t i = mesh.face_start[f]; i < mesh.face_start[f + 1]; ++i)
      put(out, static_cast<std::int32_t>(mesh.face_vertices[i]));
  }
  return out;
}

// The mesh's faces fanned into triangles, one facet each.
std::string binary_stl(const Mesh& mesh) {
  std::string out(80, ' ');
  std::memcpy(out.data(), "binary pieces", 13);
  std::vector<std::uint32_t> corners;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (std::uint32_t i = mesh.face_start[f] + 1; i + 1 < mesh.face_start[f + 1]; ++i)
      corners.insert(corners.end(), {mesh.face_vertices[mesh.face_start[f]], mesh.face_vertices[i],
                                     mesh.face_vertices[i + 1]});
  put(out, static_cast<std::uint32_t>(corners.size() / 3));
  for (std::size_t t = 0; t < corners.size(); t += 3) {
    for (int c = 0; c < 3; ++c) put(out, 0.0f);
    for (std::size_t k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) put(out, mesh.positions[corners[t + k]][c]);
    put(out, std::uint16_t{0});
  }
  return out;
}

// The GLB's JSON and binary chunks again, as one .gltf with the buffer in a data URI.
std::string gltf_of(const std::string& glb) {
  gltf_test::Builder builder;
  const std::uint32_t json_length = gltf_test::le32(glb, 12);
  builder.doc = nlohmann::json::parse(glb.substr(20, json_length));
  builder.doc.erase("buffers");
  const std::size_t bin_at = 20 + json_length;
  const std::uint32_t bin_length = gltf_test::le32(glb, bin_at);
  const std::string bin = glb.substr(bin_at + 8, bin_length);
  builder.bin.assign(bin.begin(), bin.end());
  return builder.gltf_with_data_uri();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds CORPUS_DIR\n";
    return 1;
  }
  const fs::path corpus = argv[1];
  const std::string source = AUTORIG_SOURCE_DIR;
  std::vector<std::string> warnings;
  const Mesh pieces = autorig::read_input_mesh(source + "/tests/data/meshes/pieces.obj", warnings);
  write(corpus / "ply" / "pieces_binary.ply", binary_ply(pieces));
  write(corpus / "stl" / "pieces_binary.stl", binary_stl(pieces));

  const autorig::Rig biped =
      autorig::load_rig(source + "/configs/biped.json", source + "/configs/biped.guides.json");
  autorig::RigidSkinOptions options;
  options.strategy = "nearest_center";
  const autorig::Weights weights = autorig::rigid_skin(pieces, biped, options).weights;
  const fs::path glb_path = corpus / "glb" / "pieces_biped.glb";
  fs::create_directories(glb_path.parent_path());
  autorig::write_skinned_glb(pieces, biped, weights, glb_path.string());
  const std::string glb = gltf_test::read_bytes(glb_path.string());
  std::cout << glb_path.string() << ": " << glb.size() << " bytes\n";
  write(corpus / "gltf" / "pieces_biped.gltf", gltf_of(glb));

  write(corpus / "fbx" / "leg.fbx", fbx_test::leg_fbx());
  fbx_test::LegOptions no_cap;
  no_cap.cap = false;
  write(corpus / "fbx" / "leg_no_cap.fbx", fbx_test::leg_fbx(no_cap));
  return 0;
}
