// Draco-compressed glTF fixtures (KHR_draco_mesh_compression) for the tests, made here with the
// Draco encoder library from a small skinned mesh, and the same mesh uncompressed to compare with.
// The mesh: a 3 x 6 grid of vertices in the x-y plane (10 triangle pairs; other sizes on request),
// skinned to the two_bones() joints "root" (at the origin) and "tip" (at y = 1) of
// gltf_test_builder.h: the rows below y = 1 on root, the rows above on tip, the rows at y = 0.8
// and 1.2 blended.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "gltf_test_builder.h"

namespace gltf_test {

struct GridMesh {
  std::vector<float> positions, normals, uvs, weights;
  std::vector<std::uint8_t> joints;
  std::vector<std::uint32_t> indices;
  std::size_t vertices() const { return positions.size() / 3; }
};

inline GridMesh grid_mesh(int columns = 3, int rows = 6) {
  GridMesh g;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const float y = 0.4f * static_cast<float>(r);
      g.positions.insert(g.positions.end(),
                         {0.5f * static_cast<float>(c), y, 0.1f * static_cast<float>(c * c)});
      g.normals.insert(g.normals.end(), {0, 0, 1});
      g.uvs.insert(g.uvs.end(), {0.5f * static_cast<float>(c), 0.2f * static_cast<float>(r)});
      const bool blended = r == 2 || r == 3;
      const std::uint8_t bone = y < 1 ? 0 : 1;
      g.joints.insert(g.joints.end(), {bone, static_cast<std::uint8_t>(1 - bone), 0, 0});
      const float main = blended ? 0.75f : 1.0f;
      g.weights.insert(g.weights.end(), {main, 1 - main, 0, 0});
    }
  for (int r = 0; r + 1 < rows; ++r)
    for (int c = 0; c + 1 < columns; ++c) {
      const auto v = static_cast<std::uint32_t>(r * columns + c);
      const auto up = v + static_cast<std::uint32_t>(columns);
      g.indices.insert(g.indices.end(), {v, v + 1, up, up, v + 1, up + 1});
    }
  return g;
}

struct DracoOptions {
  bool edgebreaker = false;  // else sequential: the vertices keep their order
  int position_bits = 0;     // quantisation of POSITION; 0: lossless
  bool required = true;      // in extensionsRequired, or only in extensionsUsed
  bool fallback = false;     // the accessors hold the data uncompressed too (extensionsUsed only)
};

// The Draco stream of `g`; `ids` gets each attribute's Draco id, in the order POSITION, NORMAL,
// TEXCOORD_0, JOINTS_0, WEIGHTS_0.
inline std::string draco_stream(const GridMesh& g, const DracoOptions& options,
                                std::vector<int>& ids) {
  draco::Mesh mesh;
  const std::size_t n = g.vertices();
  mesh.set_num_points(static_cast<std::uint32_t>(n));
  for (std::size_t f = 0; f < g.indices.size() / 3; ++f)
    mesh.AddFace({draco::PointIndex(g.indices[3 * f]), draco::PointIndex(g.indices[3 * f + 1]),
                  draco::PointIndex(g.indices[3 * f + 2])});
  auto add = [&](draco::GeometryAttribute::Type type, int components, draco::DataType data_type,
                 const void* values, std::size_t value_size) {
    draco::GeometryAttribute a;
    a.Init(type, nullptr, static_cast<std::uint8_t>(components), data_type, false,
           static_cast<std::int64_t>(value_size), 0);
    const int id = mesh.AddAttribute(a, true, static_cast<std::uint32_t>(n));
    for (std::size_t v = 0; v < n; ++v)
      mesh.attribute(id)->SetAttributeValue(
          draco::AttributeValueIndex(static_cast<std::uint32_t>(v)),
          static_cast<const char*>(values) + v * value_size);
    ids.push_back(static_cast<int>(mesh.attribute(id)->unique_id()));
  };
  add(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, g.positions.data(), 12);
  add(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, g.normals.data(), 12);
  add(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32, g.uvs.data(), 8);
  add(draco::GeometryAttribute::GENERIC, 4, draco::DT_UINT8, g.joints.data(), 4);
  add(draco::GeometryAttribute::GENERIC, 4, draco::DT_FLOAT32, g.weights.data(), 16);
  draco::Encoder encoder;
  encoder.SetEncodingMethod(options.edgebreaker ? draco::MESH_EDGEBREAKER_ENCODING
                                                : draco::MESH_SEQUENTIAL_ENCODING);
  if (options.position_bits)
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, options.position_bits);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) return {};
  return std::string(buffer.data(), buffer.size());
}

// two_bones()'s skeleton with `g` as its skinned mesh; Draco-compressed with `options`, or
// uncompressed (`compressed` false). `stream` replaces the Draco bytes when not empty (a
// truncated or corrupted stream).
inline Builder grid_glb(const GridMesh& g, bool compressed, const DracoOptions& options = {},
                        const std::string& stream = "") {
  Builder b;
  add_two_bone_skin(b);
  const std::size_t n = g.vertices();
  json attributes;
  int indices = -1;
  if (!compressed || options.fallback) {  // the data in bufferViews
    attributes = {{"POSITION", b.accessor(g.positions, kFloat, "VEC3")},
                  {"NORMAL", b.accessor(g.normals, kFloat, "VEC3")},
                  {"TEXCOORD_0", b.accessor(g.uvs, kFloat, "VEC2")},
                  {"JOINTS_0", b.accessor(g.joints, kUnsignedByte, "VEC4")},
                  {"WEIGHTS_0", b.accessor(g.weights, kFloat, "VEC4")}};
    indices = b.accessor(g.indices, kUnsignedInt, "SCALAR");
  } else {  // accessors without data, as the extension wants them
    auto plain = [&](int type, std::size_t count, const char* shape) {
      return b.add("accessors", {{"componentType", type}, {"count", count}, {"type", shape}});
    };
    const int position = plain(kFloat, n, "VEC3");
    // The bounds of the stored values, as an exporter writes them (before quantisation).
    std::vector<double> low(3, 1e300), high(3, -1e300);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < 3; ++c) {
        low[c] = std::min(low[c], static_cast<double>(g.positions[i * 3 + c]));
        high[c] = std::max(high[c], static_cast<double>(g.positions[i * 3 + c]));
      }
    b.doc["accessors"][position]["min"] = low;
    b.doc["accessors"][position]["max"] = high;
    attributes = {{"POSITION", position},
                  {"NORMAL", plain(kFloat, n, "VEC3")},
                  {"TEXCOORD_0", plain(kFloat, n, "VEC2")},
                  {"JOINTS_0", plain(kUnsignedByte, n, "VEC4")},
                  {"WEIGHTS_0", plain(kFloat, n, "VEC4")}};
    indices = plain(kUnsignedInt, g.indices.size(), "SCALAR");
  }
  json prim = {{"attributes", attributes}, {"indices", indices}};
  if (compressed) {
    std::vector<int> ids;
    std::string bytes = draco_stream(g, options, ids);
    if (!stream.empty()) bytes = stream;
    const int view = b.view(bytes.data(), bytes.size());
    const char* names[] = {"POSITION", "NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0"};
    json draco_attributes = json::object();
    for (std::size_t k = 0; k < ids.size(); ++k) draco_attributes[names[k]] = ids[k];
    prim["extensions"] = {
        {"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", draco_attributes}}}};
    b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    if (options.required && !options.fallback)
      b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  }
  b.add("meshes", {{"name", "grid"}, {"primitives", {prim}}});
  b.node({{"name", "body"}, {"mesh", 0}, {"skin", 0}}, true);
  return b;
}

}  // namespace gltf_test
