// A small glTF 2.0 writer for tests: the test fills the JSON, the builder lays out the binary
// buffer (4-byte aligned views) and writes .glb or .gltf (with a data URI). Also reads a GLB's
// JSON chunk back, so tests can compare documents without tinygltf.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gltf_test {

using json = nlohmann::json;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
              kUnsignedInt = 5125, kFloat = 5126;

inline std::string output_path(const std::string& name) {
  std::filesystem::path dir = std::filesystem::path(AUTORIG_BINARY_DIR) / "test_output" / "gltf";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT4") return 16;
  return 0;
}

class Builder {
 public:
  json doc;
  std::vector<unsigned char> bin;

  Builder() {
    doc["asset"] = {{"version", "2.0"}, {"generator", "autorig tests"}};
    doc["scene"] = 0;
    doc["scenes"] = json::array({json{{"nodes", json::array()}}});
    for (const char* key : {"nodes", "meshes", "skins", "accessors", "bufferViews"})
      doc[key] = json::array();
  }

  // A bufferView over `size` bytes appended (4-byte aligned).
  int view(const void* data, std::size_t size, int stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (stride) v["byteStride"] = stride;
    const auto* bytes = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), bytes, bytes + size);
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size() - 1);
  }

  int accessor_on(int view_index, std::size_t byte_offset, int component_type, std::size_t count,
                  const std::string& type, bool normalized = false) {
    json a = {{"bufferView", view_index},
              {"componentType", component_type},
              {"count", count},
              {"type", type}};
    if (byte_offset) a["byteOffset"] = byte_offset;
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size() - 1);
  }

  // An accessor over `values` in a view of its own (T matches component_type).
  template <class T>
  int accessor(const std::vector<T>& values, int component_type, const std::string& type,
               bool normalized = false) {
    int v = view(values.data(), values.size() * sizeof(T));
    std::size_t count = values.size() / static_cast<std::size_t>(components_of(type));
    int a = accessor_on(v, 0, component_type, count, type, normalized);
    if (type == "VEC3" && component_type == kFloat && count > 0) {  // POSITION needs min and max
      std::vector<double> low(3, 1e300), high(3, -1e300);
      for (std::size_t i = 0; i < count; ++i)
        for (std::size_t c = 0; c < 3; ++c) {
          low[c] = std::min(low[c], static_cast<double>(values[i * 3 + c]));
          high[c] = std::max(high[c], static_cast<double>(values[i * 3 + c]));
        }
      doc["accessors"][a]["min"] = low;
      doc["accessors"][a]["max"] = high;
    }
    return a;
  }

  int node(json n, bool in_scene = false) {
    doc["nodes"].push_back(std::move(n));
    int index = static_cast<int>(doc["nodes"].size() - 1);
    if (in_scene) doc["scenes"][0]["nodes"].push_back(index);
    return index;
  }

  int add(const char* array, json value) {
    doc[array].push_back(std::move(value));
    return static_cast<int>(doc[array].size() - 1);
  }

  std::string glb() const {
    json d = doc;
    d["buffers"] = json::array({json{{"byteLength", bin.size()}}});
    std::string text = d.dump();
    while (text.size() % 4) text += ' ';
    std::vector<unsigned char> padded = bin;
    while (padded.size() % 4) padded.push_back(0);
    std::string out;
    auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    out += "glTF";
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + padded.size()));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534Au);
    out += text;
    u32(static_cast<std::uint32_t>(padded.size()));
    u32(0x004E4942u);
    out.append(reinterpret_cast<const char*>(padded.data()), padded.size());
    return out;
  }

  std::string gltf_with_data_uri() const {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string b64;
    for (std::size_t i = 0; i < bin.size(); i += 3) {
      std::uint32_t n = static_cast<std::uint32_t>(bin[i]) << 16;
      if (i + 1 < bin.size()) n |= static_cast<std::uint32_t>(bin[i + 1]) << 8;
      if (i + 2 < bin.size()) n |= bin[i + 2];
      b64 += digits[(n >> 18) & 63];
      b64 += digits[(n >> 12) & 63];
      b64 += i + 1 < bin.size() ? digits[(n >> 6) & 63] : '=';
      b64 += i + 2 < bin.size() ? digits[n & 63] : '=';
    }
    json d = doc;
    d["buffers"] = json::array(
        {json{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + b64}}});
    return d.dump(1);
  }

  std::string write_glb(const std::string& name) const { return write(name, glb()); }

  static std::string write(const std::string& name, const std::string& bytes) {
    std::string path = output_path(name);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
  }
};

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

// The JSON chunk of a GLB file.
inline json glb_json(const std::string& path) {
  std::string bytes = read_bytes(path);
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return json();
  return json::parse(bytes.substr(20, le32(bytes, 12)));
}

// A skinned two-bone strip: joints "root" (at the origin) and "tip" (at y = 1), four vertices
// (0,0,0) (1,0,0) (0,1,0) (1,1,0) as two triangles, the lower two on root and the upper two on tip.
// The two joints of two_bones(), as nodes 0 and 1, and their skin (skin 0).
inline void add_two_bone_skin(Builder& b) {
  int root = b.node({{"name", "root"}, {"children", {1}}}, true);
  b.node({{"name", "tip"}, {"translation", {0, 1, 0}}});
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
  b.add("skins", {{"joints", {root, 1}}, {"inverseBindMatrices", b.accessor(ibm, kFloat, "MAT4")}});
}

inline Builder two_bones() {
  Builder b;
  add_two_bone_skin(b);
  std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  std::vector<std::uint16_t> indices = {0, 1, 2, 2, 1, 3};
  std::vector<std::uint8_t> joints = {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  json prim = {{"attributes",
                {{"POSITION", b.accessor(positions, kFloat, "VEC3")},
                 {"JOINTS_0", b.accessor(joints, kUnsignedByte, "VEC4")},
                 {"WEIGHTS_0", b.accessor(weights, kFloat, "VEC4")}}},
               {"indices", b.accessor(indices, kUnsignedShort, "SCALAR")}};
  b.add("meshes", {{"name", "strip"}, {"primitives", {prim}}});
  b.node({{"name", "body"}, {"mesh", 0}, {"skin", 0}}, true);
  return b;
}

// two_bones() and a second skin: skin 1 lists tip and a new joint "end" (child of tip, at y = 2),
// in a mesh space shifted by +10 in x (there tip's bind is at (10, 1, 0), so its IBM translates
// by (-10, -1, 0)); "end" is node 3. Its mesh "second" is a triangle (10,1,0) (11,1,0) (10,2,0),
// the first two vertices on tip and the third on end.
inline Builder two_bones_and_a_second_skin() {
  Builder b = two_bones();
  b.doc["nodes"][1]["children"] = {3};
  int end = b.node({{"name", "end"}, {"translation", {0, 1, 0}}});
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -10, -1, 0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -10, -2, 0, 1};
  b.add("skins", {{"joints", {1, end}}, {"inverseBindMatrices", b.accessor(ibm, kFloat, "MAT4")}});
  std::vector<float> positions = {10, 1, 0, 11, 1, 0, 10, 2, 0};
  std::vector<std::uint8_t> joints = {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0};
  std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  json prim = {{"attributes",
                {{"POSITION", b.accessor(positions, kFloat, "VEC3")},
                 {"JOINTS_0", b.accessor(joints, kUnsignedByte, "VEC4")},
                 {"WEIGHTS_0", b.accessor(weights, kFloat, "VEC4")}}}};
  b.add("meshes", {{"primitives", {prim}}});
  b.node({{"name", "second"}, {"mesh", 1}, {"skin", 1}}, true);
  return b;
}

}  // namespace gltf_test
