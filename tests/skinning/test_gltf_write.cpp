// The glTF writers: re-skinning changes the weights and nothing else (read back, the geometry,
// the skeleton and every other part of the document are as they were, and the weights are what
// was written), and nothing of the input's weights is left in the file (whatever they were, the
// output is the same bytes); a new skinned file reads back as the mesh, rig and weights it was
// made from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "framework/error.h"
#include "gltf_test_builder.h"
#include "skinning/gltf_io.h"

namespace fs = std::filesystem;
using autorig::Error;
using autorig::Influence;
using autorig::Mesh;
using autorig::read_skinned_gltf;
using autorig::SkinnedFile;
using autorig::Vec3;
using autorig::Vec3f;
using autorig::Weights;
using autorig::write_reskinned_glb;
using autorig::write_skinned_glb;
using namespace gltf_test;

namespace {

const std::string models = std::string(AUTORIG_SHARED_DIR) + "/models";

// A GLB file's JSON and binary chunk.
struct Glb {
  json doc;
  std::string bin;
};

Glb read_glb(const std::string& path) {
  const std::string bytes = read_bytes(path);
  Glb out;
  const std::uint32_t json_length = le32(bytes, 12);
  out.doc = json::parse(bytes.substr(20, json_length));
  const std::size_t at = 20 + json_length;
  if (at + 8 <= bytes.size()) out.bin = bytes.substr(at + 8, le32(bytes, at));
  return out;
}

// A short name for some bytes: their length and FNV-1a hash.
std::string fingerprint(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char text[40];
  std::snprintf(text, sizeof text, "%zu:%016llx", bytes.size(), static_cast<unsigned long long>(h));
  return text;
}

std::size_t component_bytes(int type) {
  return type == kByte || type == kUnsignedByte     ? 1
         : type == kShort || type == kUnsignedShort ? 2
                                                    : 4;
}

std::string view_bytes(const Glb& g, std::size_t v) {
  const json& view = g.doc["bufferViews"][v];
  return g.bin.substr(view.value("byteOffset", std::size_t{0}),
                      view["byteLength"].get<std::size_t>());
}

// The bytes accessor `a` reads: each element (its view's byteStride followed), then its sparse
// indices and values.
std::string accessor_bytes(const Glb& g, std::size_t a) {
  const json& acc = g.doc["accessors"][a];
  const std::size_t element = component_bytes(acc["componentType"].get<int>()) *
                              static_cast<std::size_t>(components_of(acc["type"]));
  const std::size_t count = acc["count"].get<std::size_t>();
  std::string out;
  if (acc.contains("bufferView")) {
    const std::size_t v = acc["bufferView"].get<std::size_t>();
    const std::string view = view_bytes(g, v);
    const std::size_t stride = g.doc["bufferViews"][v].value("byteStride", element);
    for (std::size_t i = 0; i < count; ++i)
      out += view.substr(acc.value("byteOffset", std::size_t{0}) + i * stride, element);
  }
  if (acc.contains("sparse")) {
    const json& sparse = acc["sparse"];
    const std::size_t n = sparse["count"].get<std::size_t>();
    const json& indices = sparse["indices"];
    out += view_bytes(g, indices["bufferView"].get<std::size_t>())
               .substr(indices.value("byteOffset", std::size_t{0}),
                       n * component_bytes(indices["componentType"].get<int>()));
    const json& values = sparse["values"];
    out += view_bytes(g, values["bufferView"].get<std::size_t>())
               .substr(values.value("byteOffset", std::size_t{0}), n * element);
  }
  return out;
}

// Calls visit(value) at every accessor index of a document (the places glTF 2.0 and
// EXT_mesh_gpu_instancing have them).
void each_accessor_reference(json& doc, const std::function<void(json&)>& visit) {
  auto values = [&](json& object) {
    for (auto& value : object) visit(value);
  };
  if (doc.contains("meshes"))
    for (auto& mesh : doc["meshes"])
      for (auto& prim : mesh["primitives"]) {
        values(prim["attributes"]);
        if (prim.contains("indices")) visit(prim["indices"]);
        if (prim.contains("targets"))
          for (auto& target : prim["targets"]) values(target);
      }
  if (doc.contains("skins"))
    for (auto& skin : doc["skins"])
      if (skin.contains("inverseBindMatrices")) visit(skin["inverseBindMatrices"]);
  if (doc.contains("animations"))
    for (auto& animation : doc["animations"])
      for (auto& sampler : animation["samplers"]) {
        visit(sampler["input"]);
        visit(sampler["output"]);
      }
  if (doc.contains("nodes"))
    for (auto& node : doc["nodes"])
      if (node.contains("extensions") && node["extensions"].contains("EXT_mesh_gpu_instancing"))
        values(node["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]);
}

// Calls visit(value) at every "bufferView" inside an "extensions" object.
void each_extension_view(json& value, bool in_extension, const std::function<void(json&)>& visit) {
  if (value.is_array())
    for (auto& element : value) each_extension_view(element, in_extension, visit);
  if (!value.is_object()) return;
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (it.key() == "extras") continue;
    if (in_extension && it.key() == "bufferView")
      visit(it.value());
    else
      each_extension_view(it.value(), in_extension || it.key() == "extensions", visit);
  }
}

// The document with every reference into the binary data replaced by what it names (an accessor
// by its definition less its place in the buffer, plus the bytes it reads; an image's or an
// extension's bufferView by its bytes), and the accessor, bufferView and buffer tables removed.
// Two files whose resolved documents are equal hold the same data behind the same references,
// however their tables are numbered.
json resolved(const Glb& g) {
  json doc = g.doc;
  each_accessor_reference(doc, [&](json& value) {
    const std::size_t a = value.get<std::size_t>();
    json what = g.doc["accessors"][a];
    for (const char* key : {"bufferView", "byteOffset", "sparse"}) what.erase(key);
    what["data"] = fingerprint(accessor_bytes(g, a));
    value = what;
  });
  if (doc.contains("images"))
    for (auto& image : doc["images"])
      if (image.contains("bufferView"))
        image["bufferView"] = fingerprint(view_bytes(g, image["bufferView"].get<std::size_t>()));
  each_extension_view(doc, false, [&](json& value) {
    value = fingerprint(view_bytes(g, value.get<std::size_t>()));
  });
  for (const char* key : {"accessors", "bufferViews", "buffers"}) doc.erase(key);
  return doc;
}

// A resolved document without what re-skinning may change: the weight attributes, and the skins'
// inverse bind matrices and joint lists.
json without_weights(json doc) {
  for (auto& mesh : doc["meshes"])
    for (auto& prim : mesh["primitives"])
      for (auto it = prim["attributes"].begin(); it != prim["attributes"].end();) {
        if (it.key().rfind("JOINTS_", 0) == 0 || it.key().rfind("WEIGHTS_", 0) == 0)
          it = prim["attributes"].erase(it);
        else
          ++it;
      }
  if (doc.contains("skins"))
    for (auto& skin : doc["skins"]) {
      skin.erase("inverseBindMatrices");
      skin.erase("joints");
    }
  return doc;
}

// The accessors and bufferViews of a document that nothing references.
struct Unused {
  std::vector<std::size_t> accessors, views;
};

Unused unused(json doc) {
  std::vector<int> accessor_refs(doc.value("accessors", json::array()).size(), 0);
  std::vector<int> view_refs(doc.value("bufferViews", json::array()).size(), 0);
  each_accessor_reference(doc, [&](json& value) { ++accessor_refs.at(value.get<std::size_t>()); });
  auto count_view = [&](json& value) { ++view_refs.at(value.get<std::size_t>()); };
  if (doc.contains("accessors"))
    for (auto& acc : doc["accessors"]) {
      if (acc.contains("bufferView")) count_view(acc["bufferView"]);
      if (acc.contains("sparse")) {
        count_view(acc["sparse"]["indices"]["bufferView"]);
        count_view(acc["sparse"]["values"]["bufferView"]);
      }
    }
  if (doc.contains("images"))
    for (auto& image : doc["images"])
      if (image.contains("bufferView")) count_view(image["bufferView"]);
  each_extension_view(doc, false, count_view);
  Unused out;
  for (std::size_t a = 0; a < accessor_refs.size(); ++a)
    if (!accessor_refs[a]) out.accessors.push_back(a);
  for (std::size_t v = 0; v < view_refs.size(); ++v)
    if (!view_refs[v]) out.views.push_back(v);
  return out;
}

// The bufferViews behind the weight attributes and the inverse bind matrices.
std::vector<std::size_t> weight_views(const json& doc) {
  std::vector<std::size_t> out;
  auto add = [&](const json& accessor) {
    std::size_t v = doc["accessors"][accessor.get<std::size_t>()]["bufferView"].get<std::size_t>();
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  };
  for (const auto& mesh : doc["meshes"])
    for (const auto& prim : mesh["primitives"])
      for (auto it = prim["attributes"].begin(); it != prim["attributes"].end(); ++it)
        if (it.key().rfind("JOINTS_", 0) == 0 || it.key().rfind("WEIGHTS_", 0) == 0) add(*it);
  for (const auto& skin : doc["skins"])
    if (skin.contains("inverseBindMatrices")) add(skin["inverseBindMatrices"]);
  return out;
}

std::size_t padded4(std::size_t n) {
  return (n + 3) / 4 * 4;
}

// The binary data that is not weights or bind matrices can only shrink: the output's chunk is no
// larger than the input's less its weight views plus the new weight views (4-byte aligned).
void expect_no_larger_than_new_weights_allow(const Glb& before, const Glb& after) {
  std::size_t old_weights = 0, new_weights = 0;
  for (std::size_t v : weight_views(before.doc))
    old_weights += before.doc["bufferViews"][v]["byteLength"].get<std::size_t>();
  for (std::size_t v : weight_views(after.doc))
    new_weights += padded4(after.doc["bufferViews"][v]["byteLength"].get<std::size_t>());
  EXPECT_LE(after.bin.size(), padded4(before.bin.size()) - old_weights + new_weights);
}

std::vector<int> joints_of(const Weights& w) {
  std::vector<int> out;
  for (std::size_t v = 0; v < w.vertex_count(); ++v) out.push_back(w.influences[w.start[v]].joint);
  return out;
}

void expect_same_weights(const Weights& a, const Weights& b) {
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    ASSERT_EQ(a.start[v + 1] - a.start[v], b.start[v + 1] - b.start[v]) << "vertex " << v;
    for (std::uint32_t i = a.start[v], k = b.start[v]; i < a.start[v + 1]; ++i, ++k) {
      EXPECT_EQ(a.influences[i].joint, b.influences[k].joint) << "vertex " << v;
      EXPECT_NEAR(a.influences[i].weight, b.influences[k].weight, 1e-6) << "vertex " << v;
    }
  }
}

void expect_weights_sum_to_one(const Weights& w) {
  for (std::size_t v = 0; v < w.vertex_count(); ++v) {
    double sum = 0;
    for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i) sum += w.influences[i].weight;
    ASSERT_NEAR(sum, 1.0, 1e-6) << "vertex " << v;
  }
}

// The GLB framing the spec asks for: magic, version 2, total length, 4-byte aligned chunks.
void expect_well_formed_glb(const std::string& path) {
  std::string bytes = read_bytes(path);
  ASSERT_GE(bytes.size(), 28u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(le32(bytes, 4), 2u);
  EXPECT_EQ(le32(bytes, 8), bytes.size());
  std::uint32_t json_length = le32(bytes, 12);
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(le32(bytes, 16), 0x4E4F534Au);
  std::size_t bin = 20 + json_length;
  ASSERT_LE(bin + 8, bytes.size());
  EXPECT_EQ(le32(bytes, bin) % 4, 0u);
  EXPECT_EQ(le32(bytes, bin + 4), 0x004E4942u);
  EXPECT_EQ(bin + 8 + le32(bytes, bin), bytes.size());
  json doc = glb_json(path);
  ASSERT_EQ(doc["buffers"].size(), 1u);
  EXPECT_EQ(doc["buffers"][0]["byteLength"].get<std::size_t>(), le32(bytes, bin));
  for (const auto& view : doc["bufferViews"]) {
    EXPECT_EQ(view["buffer"], 0);
    EXPECT_EQ(view["byteOffset"].get<std::size_t>() % 4, 0u);
    EXPECT_LE(view["byteOffset"].get<std::size_t>() + view["byteLength"].get<std::size_t>(),
              doc["buffers"][0]["byteLength"].get<std::size_t>());
  }
  for (const auto& acc : doc["accessors"]) {  // offsets multiples of the component size
    if (!acc.contains("bufferView")) continue;
    const std::size_t size = component_bytes(acc["componentType"].get<int>());
    const std::size_t offset = acc.value("byteOffset", std::size_t{0});
    EXPECT_EQ(offset % size, 0u);
    EXPECT_EQ((offset + doc["bufferViews"][acc["bufferView"].get<std::size_t>()]["byteOffset"]
                            .get<std::size_t>()) %
                  size,
              0u);
  }
}

// The skeleton joint the answer key weighs most at each vertex (0 where it has none).
std::vector<int> dominant_joints(const SkinnedFile& f) {
  std::vector<int> out(f.mesh.vertex_count(), 0);
  for (std::size_t v = 0; v < out.size(); ++v) {
    float best = -1;
    for (std::uint32_t i = f.answer_key.start[v]; i < f.answer_key.start[v + 1]; ++i)
      if (f.answer_key.influences[i].weight > best) {
        best = f.answer_key.influences[i].weight;
        out[v] = f.answer_key.influences[i].joint;
      }
  }
  return out;
}

// The Khronos glTF Validator (tools/validator/validate.mjs) on `output`, which autorig wrote from
// `input` ("" for none): every error it has must be one the input already had (the fixtures here
// carry some on purpose: a fake image, a texture without TEXCOORD_0), so that what autorig adds
// is never an error. Without Node or the validator, says so and checks nothing (the CLI's
// validator tests skip then).
void expect_validator_adds_no_error(const std::string& input, const std::string& output) {
  const std::string node = AUTORIG_NODE;
  if (node.empty() || node.find("NOTFOUND") != std::string::npos ||
      !fs::exists(fs::path(AUTORIG_VALIDATOR).parent_path() / "node_modules" / "gltf-validator")) {
    std::cout << "glTF validator or node absent: " << output << " not validated\n";
    return;
  }
  auto quote = [](const std::string& s) { return "'" + s + "'"; };
  const std::string log = output + ".validator.txt";
  std::string command = quote(node) + " " + quote(AUTORIG_VALIDATOR) + " " + quote(output);
  if (!input.empty()) command += " " + quote(input);
  const int status = std::system((command + " >" + quote(log) + " 2>&1").c_str());
  ASSERT_NE(status, -1) << command;
  std::map<std::string, std::set<std::string>> codes;  // per file, its error codes
  std::map<std::string, std::string> counts;
  std::istringstream lines(read_bytes(log));
  std::string current;
  for (std::string line; std::getline(lines, line);) {
    for (const std::string& file : {output, input})
      if (!file.empty() && line.rfind(file + ": ", 0) == 0) {
        current = file;
        counts[file] = line;
      }
    if (line.rfind("  error ", 0) == 0)
      codes[current].insert(line.substr(8, line.find(' ', 8) - 8));
  }
  ASSERT_TRUE(counts.count(output)) << read_bytes(log);
  std::cout << counts[output] << "\n";
  for (const std::string& code : codes[output])
    EXPECT_TRUE(codes[input].count(code))
        << output << ": the validator reports " << code << ", which the input did not have:\n"
        << read_bytes(log);
}
}  // namespace

TEST(GltfReskin, SharedModelsKeepEverythingButTheWeights) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  int seen = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    if (entry.path().extension() != ".glb") continue;
    ++seen;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    SkinnedFile original = read_skinned_gltf(entry.path().string());
    // Rigid weights that use every joint of the skeleton, not only the ones each skin lists.
    std::vector<int> joints(original.mesh.vertex_count());
    for (std::size_t v = 0; v < joints.size(); ++v)
      joints[v] = static_cast<int>((v * 7) % original.rig.skeleton.size());
    Weights weights = Weights::rigid(joints);
    std::string out = output_path("reskinned_" + name);
    write_reskinned_glb(original, weights, out);
    expect_well_formed_glb(out);

    SkinnedFile back = read_skinned_gltf(out);
    ASSERT_EQ(back.mesh.vertex_count(), original.mesh.vertex_count());
    for (std::size_t v = 0; v < back.mesh.vertex_count(); ++v)
      ASSERT_LT((back.mesh.positions[v] - original.mesh.positions[v]).norm(), 1e-5f)
          << "vertex " << v;
    EXPECT_EQ(back.mesh.face_vertices, original.mesh.face_vertices);
    EXPECT_EQ(back.mesh.object, original.mesh.object);
    ASSERT_EQ(back.rig.skeleton.size(), original.rig.skeleton.size());
    for (std::size_t j = 0; j < back.rig.skeleton.size(); ++j) {
      EXPECT_EQ(back.rig.skeleton[j].id, original.rig.skeleton[j].id);
      EXPECT_LT((back.rig.skeleton[j].position - original.rig.skeleton[j].position).norm(), 1e-5);
    }
    expect_same_weights(back.answer_key, weights);
    expect_weights_sum_to_one(back.answer_key);

    Glb input = read_glb(entry.path().string()), output = read_glb(out);
    const json& before = input.doc;
    const json& after = output.doc;
    // Nodes, animations, materials, morph targets ..., and the data they point at.
    EXPECT_EQ(without_weights(resolved(input)), without_weights(resolved(output)));
    EXPECT_EQ(before["nodes"].size(), after["nodes"].size());
    EXPECT_EQ(before.value("animations", json::array()).size(),
              after.value("animations", json::array()).size());
    EXPECT_EQ(before.value("materials", json::array()).size(),
              after.value("materials", json::array()).size());
    EXPECT_EQ(before.value("images", json::array()).size(),
              after.value("images", json::array()).size());
    for (std::size_t s = 0; s < before["skins"].size();
         ++s) {  // a skin's joints only grow at the end
      const json& old_joints = before["skins"][s]["joints"];
      const json& new_joints = after["skins"][s]["joints"];
      ASSERT_GE(new_joints.size(), old_joints.size());
      EXPECT_TRUE(std::equal(old_joints.begin(), old_joints.end(), new_joints.begin()));
    }
  }
  EXPECT_GT(seen, 0) << models << " holds no .glb model";
}

TEST(GltfReskin, SharedModelsLoseTheOldWeightsAndNothingElse) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  int seen = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    if (entry.path().extension() != ".glb") continue;
    ++seen;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    SkinnedFile original = read_skinned_gltf(entry.path().string());
    std::string out = output_path("reskinned_lean_" + name);
    write_reskinned_glb(original, Weights::rigid(dominant_joints(original)), out);
    Glb before = read_glb(entry.path().string()), after = read_glb(out);
    // Nothing left unused but what the input itself left unused.
    Unused unused_before = unused(before.doc), unused_after = unused(after.doc);
    EXPECT_EQ(unused_after.accessors.size(), unused_before.accessors.size());
    EXPECT_EQ(unused_after.views.size(), unused_before.views.size());
    expect_no_larger_than_new_weights_allow(before, after);
    // Every other accessor is still there with the same data.
    EXPECT_EQ(without_weights(resolved(before)), without_weights(resolved(after)));
  }
  EXPECT_GT(seen, 0) << models << " holds no .glb model";
}

TEST(GltfReskin, TwoBonesRoundTripGivesTheWeightsThatWereWritten) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("rt_two_bones.glb"));
  Weights w;
  w.start = {0, 1, 3, 4, 5};
  w.influences = {{1, 1}, {0, 0.25f}, {1, 0.75f}, {0, 1}, {0, 1}};
  std::string out = output_path("rt_two_bones_out.glb");
  write_reskinned_glb(f, w, out);
  expect_validator_adds_no_error(output_path("rt_two_bones.glb"), out);
  SkinnedFile back = read_skinned_gltf(out);
  expect_same_weights(back.answer_key, w);
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
  json doc = glb_json(out);
  const json& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
  EXPECT_EQ(doc["accessors"][attributes["JOINTS_0"].get<std::size_t>()]["componentType"],
            kUnsignedByte);
  EXPECT_EQ(doc["accessors"][attributes["WEIGHTS_0"].get<std::size_t>()]["componentType"], kFloat);
  EXPECT_FALSE(attributes.contains("JOINTS_1"));
}

TEST(GltfReskin, WeightsAreScaledToSumToOne) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("scale_two_bones.glb"));
  Weights w;
  w.start = {0, 2, 3, 4, 5};
  w.influences = {{0, 3}, {1, 1}, {0, 0.5f}, {1, 1}, {1, 1}};
  std::string out = output_path("scale_two_bones_out.glb");
  write_reskinned_glb(f, w, out);
  SkinnedFile back = read_skinned_gltf(out);
  expect_weights_sum_to_one(back.answer_key);
  EXPECT_FLOAT_EQ(back.answer_key.influences[0].weight, 0.75f);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings[0];  // nothing to renormalise on reading
}

TEST(GltfReskin, AJointRepeatedInOneVertexIsWrittenOnce) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("repeat_two_bones.glb"));
  Weights w;
  w.start = {0, 3, 4, 5, 6};
  w.influences = {{1, 0.25f}, {0, 0.5f}, {1, 0.25f}, {0, 1}, {1, 1}, {1, 1}};
  std::string out = output_path("repeat_two_bones_out.glb");
  write_reskinned_glb(f, w, out);
  SkinnedFile back = read_skinned_gltf(out);
  ASSERT_EQ(back.answer_key.start[1], 2u);
  EXPECT_EQ(back.answer_key.influences[0].joint, 1);
  EXPECT_FLOAT_EQ(back.answer_key.influences[0].weight, 0.5f);
  EXPECT_FLOAT_EQ(back.answer_key.influences[1].weight, 0.5f);
}

TEST(GltfReskin, MoreThanFourInfluencesGoToJointsAndWeightsOne) {
  Builder b = two_bones();
  for (const char* name : {"a", "b", "c", "d"}) {
    int n = b.node({{"name", name}});  // first: it grows the node array
    b.doc["nodes"][1]["children"].push_back(n);
  }
  b.doc["skins"][0]["joints"] = {0, 1, 3, 4, 5, 6};
  std::vector<float> ibm;
  for (int k = 0; k < 6; ++k)
    ibm.insert(ibm.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  b.doc["skins"][0]["inverseBindMatrices"] = b.accessor(ibm, kFloat, "MAT4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("six.glb"));
  ASSERT_EQ(f.rig.skeleton.size(), 6u);
  Weights w;
  w.start = {0, 6, 7, 8, 9};
  w.influences = {{0, 0.1f}, {1, 0.1f}, {2, 0.2f}, {3, 0.2f}, {4, 0.2f},
                  {5, 0.2f}, {1, 1},    {2, 1},    {3, 1}};
  std::string out = output_path("six_out.glb");
  write_reskinned_glb(f, w, out);
  expect_validator_adds_no_error(output_path("six.glb"), out);  // JOINTS_1/WEIGHTS_1
  json doc = glb_json(out);
  EXPECT_TRUE(doc["meshes"][0]["primitives"][0]["attributes"].contains("JOINTS_1"));
  SkinnedFile back = read_skinned_gltf(out);
  expect_same_weights(back.answer_key, w);
}

TEST(GltfReskin, AJointMissingFromASkinIsAppendedWithItsInverseBindMatrix) {
  // Skin 1 (mesh "second", in a space shifted by +10 in x) lists only tip and end; re-skinning
  // its vertices to root must add root to skin 1, bound where root is, in skin 1's space.
  Builder b = two_bones_and_a_second_skin();
  const int end = 3;  // the node of joint "end"
  SkinnedFile f = read_skinned_gltf(b.write_glb("append.glb"));
  ASSERT_EQ(f.rig.skeleton.size(), 3u);
  std::vector<int> rigid = {0, 0, 1, 1, 0, 0, 0};  // "second" entirely on root
  std::string out = output_path("append_out.glb");
  write_reskinned_glb(f, Weights::rigid(rigid), out);
  expect_validator_adds_no_error(output_path("append.glb"), out);
  json doc = glb_json(out);
  EXPECT_EQ(doc["skins"][1]["joints"], json({1, end, 0}));
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(joints_of(back.answer_key), rigid);
  for (std::size_t v = 0; v < f.mesh.vertex_count(); ++v)
    EXPECT_LT((back.mesh.positions[v] - f.mesh.positions[v]).norm(), 1e-6f) << "vertex " << v;
  for (std::size_t j = 0; j < 3; ++j)
    EXPECT_LT((back.rig.skeleton[j].position - f.rig.skeleton[j].position).norm(), 1e-6)
        << "joint " << j;
  // Posed by skin 1 at the bind pose, root's new matrix leaves "second" where it was bound.
  const json& acc = doc["accessors"][doc["skins"][1]["inverseBindMatrices"].get<std::size_t>()];
  EXPECT_EQ(acc["count"], 3);
  // Skin 1's old matrices are gone with its old weights; skin 0 keeps its own.
  Unused left = unused(doc);
  EXPECT_TRUE(left.accessors.empty());
  EXPECT_TRUE(left.views.empty());
}

TEST(GltfReskin, ASkinWithoutInverseBindMatricesGetsTheOnesItWasReadWith) {
  // The reader takes the joints' world transforms as the bind pose; the output says so with
  // inverseBindMatrices, and reads back with the same skeleton and no warning about them.
  Builder b = two_bones();
  b.doc["skins"][0].erase("inverseBindMatrices");
  b.doc["nodes"][0]["translation"] = {0, 0, 3};
  SkinnedFile f = read_skinned_gltf(b.write_glb("no_ibm_in.glb"));
  ASSERT_EQ(f.rig.skeleton.size(), 2u);
  EXPECT_LT((f.rig.skeleton[1].position - Vec3(0, 1, 3)).norm(), 1e-12);
  std::string out = output_path("no_ibm_out.glb");
  write_reskinned_glb(f, Weights::rigid({0, 0, 1, 1}), out);
  expect_validator_adds_no_error(output_path("no_ibm_in.glb"), out);
  json doc = glb_json(out);
  ASSERT_TRUE(doc["skins"][0].contains("inverseBindMatrices"));
  EXPECT_EQ(doc["accessors"][doc["skins"][0]["inverseBindMatrices"].get<std::size_t>()]["count"],
            2);
  SkinnedFile back = read_skinned_gltf(out);
  for (const std::string& w : back.warnings)
    EXPECT_EQ(w.find("inverseBindMatrices"), std::string::npos) << w;
  for (std::size_t j = 0; j < 2; ++j)
    EXPECT_LT((back.rig.skeleton[j].position - f.rig.skeleton[j].position).norm(), 1e-6) << j;
  EXPECT_EQ(joints_of(back.answer_key), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
}

TEST(GltfReskin, AMeshSharedByTwoSkinnedNodesIsCopiedSoEachKeepsItsWeights) {
  Builder b = two_bones();
  b.node({{"name", "twin"}, {"mesh", 0}, {"skin", 0}}, true);
  SkinnedFile f = read_skinned_gltf(b.write_glb("twins.glb"));
  ASSERT_EQ(f.mesh.vertex_count(), 8u);
  std::vector<int> rigid = {0, 0, 0, 0, 1, 1, 1, 1};
  std::string out = output_path("twins_out.glb");
  write_reskinned_glb(f, Weights::rigid(rigid), out);
  json doc = glb_json(out);
  EXPECT_EQ(doc["meshes"].size(), 2u);
  EXPECT_EQ(doc["nodes"][3]["mesh"], 1);
  EXPECT_EQ(doc["meshes"][1]["name"], "strip");
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(joints_of(back.answer_key), rigid);
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
}

TEST(GltfReskin, MoreThan256JointsAreWrittenAsShorts) {
  Builder b = two_bones();
  std::vector<int> all = {0, 1};
  std::vector<float> ibm(16 * 300, 0);
  for (int k = 0; k < 300; ++k)
    for (int d = 0; d < 4; ++d) ibm[k * 16 + d * 5] = 1;
  for (int k = 2; k < 300; ++k) {
    int n = b.node({{"name", "extra" + std::to_string(k)}});
    b.doc["nodes"][0]["children"].push_back(n);
    all.push_back(n);
  }
  b.doc["skins"][0]["joints"] = all;
  b.doc["skins"][0]["inverseBindMatrices"] = b.accessor(ibm, kFloat, "MAT4");
  SkinnedFile f = read_skinned_gltf(b.write_glb("many_joints.glb"));
  ASSERT_EQ(f.rig.skeleton.size(), 300u);
  std::vector<int> rigid = {0, 1, 299, 150};
  std::string out = output_path("many_joints_out.glb");
  write_reskinned_glb(f, Weights::rigid(rigid), out);
  expect_validator_adds_no_error(output_path("many_joints.glb"), out);
  json doc = glb_json(out);
  const json& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
  EXPECT_EQ(doc["accessors"][attributes["JOINTS_0"].get<std::size_t>()]["componentType"],
            kUnsignedShort);
  EXPECT_EQ(joints_of(read_skinned_gltf(out).answer_key), rigid);
}

// ---- Nothing of the input's weights survives re-skinning

namespace {

// One JOINTS_k/WEIGHTS_k pair of an input, four lanes a vertex.
struct WeightSet {
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  bool shorts = false;  // joints as UNSIGNED_SHORT, else UNSIGNED_BYTE
};

// The weights two_bones() has: the lower vertices on root, the upper on tip.
std::vector<WeightSet> true_sets() {
  return {{{0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
           {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}}};
}

// Weights unlike any true ones, in two sets of 16-bit joints; each weight is a float found
// nowhere else in the file.
std::vector<WeightSet> scrambled_sets() {
  return {{{1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1},
           {0.3712f, 0.2141f, 0.1013f, 0.0634f, 0.4417f, 0.1731f, 0.0219f, 0.0903f, 0.2671f,
            0.1187f, 0.0893f, 0.1342f, 0.3119f, 0.1429f, 0.0771f, 0.0493f},
           true},
          {{1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1},
           {0.1111f, 0.0989f, 0.0007f, 0.1031f, 0.1223f, 0.0817f, 0.0111f, 0.0071f, 0.2213f,
            0.0319f, 0.0211f, 0.1157f, 0.2101f, 0.0623f, 0.0417f, 0.1049f},
           true}};
}

std::vector<WeightSet> zero_sets() {
  return {{std::vector<std::uint16_t>(16, 0), std::vector<float>(16, 0.0f)}};
}

void add_weight_sets(Builder& b, json& attributes, const std::vector<WeightSet>& sets) {
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const WeightSet& set = sets[k];
    const std::string suffix = std::to_string(k);
    if (set.shorts) {
      attributes["JOINTS_" + suffix] = b.accessor(set.joints, kUnsignedShort, "VEC4");
    } else {
      std::vector<std::uint8_t> bytes(set.joints.begin(), set.joints.end());
      attributes["JOINTS_" + suffix] = b.accessor(bytes, kUnsignedByte, "VEC4");
    }
    attributes["WEIGHTS_" + suffix] = b.accessor(set.weights, kFloat, "VEC4");
  }
}

const std::vector<float> kAnimationTimes = {0, 1}, kAnimationMoves = {0, 1, 0, 0, 2, 0};
const std::vector<std::uint8_t> kMorphedVertices = {1, 3};
const std::vector<float> kMorphOffsets = {0, 0, 0.5f, 0, 0, -0.5f};
const std::vector<float> kInstancePlaces = {5, 0, 0, 6, 0, 0};
const std::string kImageBytes = "\x89PNG\r\n\x1a\n (a stand-in for an image)";
const std::string kDracoBytes = "DRACO (a stand-in for compressed geometry)";

// The two-bone strip of two_bones() with `sets` as its weights (none: no JOINTS/WEIGHTS at all),
// and, after them in every table so that their indices move, what re-skinning must keep pointing
// at the same data: a sparse morph target, an animation, an embedded image used by a material, an
// unskinned mesh with a KHR_draco_mesh_compression bufferView, instanced with
// EXT_mesh_gpu_instancing; and names and extras.
Builder strip_with(const std::vector<WeightSet>& sets) {
  Builder b;
  int root = b.node({{"name", "root"}, {"children", {1}}}, true);
  b.node({{"name", "tip"}, {"translation", {0, 1, 0}}, {"extras", {{"rig", "keep me"}}}});
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
  b.add("skins", {{"name", "arm"},
                  {"joints", {root, 1}},
                  {"inverseBindMatrices", b.accessor(ibm, kFloat, "MAT4")}});
  std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  json attributes = {{"POSITION", b.accessor(positions, kFloat, "VEC3")}};
  add_weight_sets(b, attributes, sets);
  std::vector<std::uint16_t> indices = {0, 1, 2, 2, 1, 3};
  int index_accessor = b.accessor(indices, kUnsignedShort, "SCALAR");
  int moved_view = b.view(kMorphedVertices.data(), kMorphedVertices.size());
  int offsets_view = b.view(kMorphOffsets.data(), kMorphOffsets.size() * 4);
  int target = b.add("accessors",
                     {{"componentType", kFloat},
                      {"count", 4},
                      {"type", "VEC3"},
                      {"min", {0, 0, -0.5}},
                      {"max", {0, 0, 0.5}},
                      {"sparse",
                       {{"count", 2},
                        {"indices", {{"bufferView", moved_view}, {"componentType", kUnsignedByte}}},
                        {"values", {{"bufferView", offsets_view}}}}}});
  json prim = {{"attributes", attributes},
               {"indices", index_accessor},
               {"targets", {{{"POSITION", target}}}},
               {"material", 0}};
  b.add("meshes", {{"name", "strip"},
                   {"primitives", {prim}},
                   {"weights", {0.25}},
                   {"extras", {{"from", "test"}}}});
  b.node({{"name", "body"}, {"mesh", 0}, {"skin", 0}}, true);

  int input = b.accessor(kAnimationTimes, kFloat, "SCALAR");
  b.doc["accessors"][input]["min"] = {0};
  b.doc["accessors"][input]["max"] = {1};
  int output = b.accessor(kAnimationMoves, kFloat, "VEC3");
  b.add("animations",
        {{"name", "stretch"},
         {"samplers", {{{"input", input}, {"output", output}, {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}}}}});

  int image_view = b.view(kImageBytes.data(), kImageBytes.size());
  b.add("images", {{"bufferView", image_view}, {"mimeType", "image/png"}, {"name", "paint"}});
  b.add("textures", {{"source", 0}});
  b.add("materials",
        {{"name", "painted"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});

  int draco_view = b.view(kDracoBytes.data(), kDracoBytes.size());
  int prop_positions = b.add("accessors", {{"componentType", kFloat},
                                           {"count", 3},
                                           {"type", "VEC3"},
                                           {"min", {0, 0, 0}},
                                           {"max", {1, 1, 0}}});
  json draco = {{"bufferView", draco_view}, {"attributes", {{"POSITION", 0}}}};
  b.add("meshes", {{"name", "prop"},
                   {"primitives",
                    {{{"attributes", {{"POSITION", prop_positions}}},
                      {"extensions", {{"KHR_draco_mesh_compression", draco}}}}}}});
  int places = b.accessor(kInstancePlaces, kFloat, "VEC3");
  b.node(
      {{"name", "props"},
       {"mesh", 1},
       {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", places}}}}}}}},
      true);
  b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_mesh_gpu_instancing"};
  return b;
}

// The strip with POSITION, JOINTS_0 and WEIGHTS_0 interleaved in one bufferView (32 bytes a
// vertex: 12 of position, 4 of joints, 16 of weights). With `alias`, an unskinned mesh also reads
// the weights' bytes, through an accessor of its own.
Builder interleaved_strip(const WeightSet& set, bool alias = false) {
  Builder b;
  int root = b.node({{"name", "root"}, {"children", {1}}}, true);
  b.node({{"name", "tip"}, {"translation", {0, 1, 0}}});
  std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
  b.add("skins", {{"joints", {root, 1}}, {"inverseBindMatrices", b.accessor(ibm, kFloat, "MAT4")}});
  const float positions[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  std::vector<unsigned char> vertices(4 * 32);
  for (std::size_t v = 0; v < 4; ++v) {
    std::memcpy(vertices.data() + v * 32, positions[v], 12);
    for (std::size_t lane = 0; lane < 4; ++lane)
      vertices[v * 32 + 12 + lane] = static_cast<unsigned char>(set.joints[v * 4 + lane]);
    std::memcpy(vertices.data() + v * 32 + 16, set.weights.data() + v * 4, 16);
  }
  int view = b.view(vertices.data(), vertices.size(), 32);
  b.doc["bufferViews"][view]["target"] = 34962;
  int position = b.accessor_on(view, 0, kFloat, 4, "VEC3");
  b.doc["accessors"][position]["min"] = {0, 0, 0};
  b.doc["accessors"][position]["max"] = {1, 1, 0};
  json attributes = {{"POSITION", position},
                     {"JOINTS_0", b.accessor_on(view, 12, kUnsignedByte, 4, "VEC4")},
                     {"WEIGHTS_0", b.accessor_on(view, 16, kFloat, 4, "VEC4")}};
  std::vector<std::uint16_t> indices = {0, 1, 2, 2, 1, 3};
  json prim = {{"attributes", attributes},
               {"indices", b.accessor(indices, kUnsignedShort, "SCALAR")}};
  b.add("meshes", {{"name", "strip"}, {"primitives", {prim}}});
  b.node({{"name", "body"}, {"mesh", 0}, {"skin", 0}}, true);
  if (alias) {
    json copy = {{"attributes",
                  {{"POSITION", position}, {"_OLD", b.accessor_on(view, 16, kFloat, 4, "VEC4")}}},
                 {"mode", 0}};
    b.add("meshes", {{"name", "points"}, {"primitives", {copy}}});
    b.node({{"name", "cloud"}, {"mesh", 1}}, true);
  }
  return b;
}

std::vector<float> floats_of(const Glb& g, const json& accessor) {
  std::string bytes = accessor_bytes(g, accessor.get<std::size_t>());
  std::vector<float> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(), out.size() * 4);
  return out;
}

std::string bytes_of(const void* data, std::size_t size) {
  return std::string(static_cast<const char*>(data), size);
}

// Re-skins `input` with `weights` and returns the output file's bytes.
std::string reskinned_bytes(const std::string& input, const Weights& weights) {
  SkinnedFile f = read_skinned_gltf(input);
  std::string out = fs::path(input).replace_extension(".out.glb").string();
  write_reskinned_glb(f, weights, out);
  expect_well_formed_glb(out);
  return read_bytes(out);
}

}  // namespace

TEST(GltfReskin, GivesTheSameBytesWhateverWeightsTheInputHad) {
  const Weights weights = Weights::rigid({1, 1, 0, 0});  // unlike the true ones
  const std::vector<std::pair<const char*, std::vector<WeightSet>>> inputs = {
      {"true", true_sets()}, {"scrambled", scrambled_sets()}, {"zero", zero_sets()}, {"none", {}}};
  std::vector<std::string> outputs;
  for (const auto& [name, sets] : inputs)
    outputs.push_back(reskinned_bytes(
        strip_with(sets).write_glb(std::string("whatever_") + name + ".glb"), weights));
  for (std::size_t k = 1; k < outputs.size(); ++k)
    EXPECT_TRUE(outputs[k] == outputs[0]) << inputs[k].first << " weights give another file";
}

TEST(GltfReskin, LeavesNoUnusedAccessorOrBufferViewAndNoByteOfTheOldWeights) {
  const std::string in = strip_with(scrambled_sets()).write_glb("lean.glb");
  SkinnedFile f = read_skinned_gltf(in);
  const std::string out = output_path("lean_out.glb");
  write_reskinned_glb(f, Weights::rigid({0, 0, 1, 1}), out);
  expect_well_formed_glb(out);
  Glb before = read_glb(in), after = read_glb(out);
  Unused left = unused(after.doc);
  EXPECT_TRUE(left.accessors.empty()) << "accessor " << left.accessors[0] << " is unused";
  EXPECT_TRUE(left.views.empty()) << "bufferView " << left.views[0] << " is unused";
  // Two pairs of JOINTS/WEIGHTS replaced by one.
  EXPECT_EQ(after.doc["accessors"].size(), before.doc["accessors"].size() - 2);
  EXPECT_EQ(after.doc["bufferViews"].size(), before.doc["bufferViews"].size() - 2);
  expect_no_larger_than_new_weights_allow(before, after);
  for (const WeightSet& set : scrambled_sets())
    for (float w : set.weights)
      EXPECT_EQ(after.bin.find(bytes_of(&w, 4)), std::string::npos) << "the old weight " << w;
}

TEST(GltfReskin, AnimationsMorphTargetsImagesAndExtensionsPointAtTheSameData) {
  const std::string in = strip_with(true_sets()).write_glb("kept.glb");
  SkinnedFile f = read_skinned_gltf(in);
  const std::string out = output_path("kept_out.glb");
  write_reskinned_glb(f, Weights::rigid({1, 1, 0, 0}), out);
  expect_validator_adds_no_error(in, out);
  Glb before = read_glb(in), after = read_glb(out);
  EXPECT_EQ(without_weights(resolved(before)), without_weights(resolved(after)));

  // The same, each reference followed by hand.
  const json& doc = after.doc;
  const json& sampler = doc["animations"][0]["samplers"][0];
  EXPECT_EQ(floats_of(after, sampler["input"]), kAnimationTimes);
  EXPECT_EQ(floats_of(after, sampler["output"]), kAnimationMoves);
  const json& strip = doc["meshes"][0]["primitives"][0];
  EXPECT_EQ(accessor_bytes(after, strip["targets"][0]["POSITION"].get<std::size_t>()),
            bytes_of(kMorphedVertices.data(), 2) + bytes_of(kMorphOffsets.data(), 24));
  EXPECT_EQ(accessor_bytes(after, strip["indices"].get<std::size_t>()),
            accessor_bytes(before, before.doc["meshes"][0]["primitives"][0]["indices"]));
  EXPECT_EQ(view_bytes(after, doc["images"][0]["bufferView"].get<std::size_t>()), kImageBytes);
  const json& prop = doc["meshes"][1]["primitives"][0];
  EXPECT_EQ(
      view_bytes(after,
                 prop["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<std::size_t>()),
      kDracoBytes);
  EXPECT_FALSE(
      doc["accessors"][prop["attributes"]["POSITION"].get<std::size_t>()].contains("bufferView"));
  EXPECT_EQ(
      floats_of(
          after,
          doc["nodes"][3]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"]),
      kInstancePlaces);
  EXPECT_EQ(doc["nodes"][1]["extras"], before.doc["nodes"][1]["extras"]);
  EXPECT_EQ(doc["meshes"][0]["extras"], before.doc["meshes"][0]["extras"]);
  EXPECT_EQ(doc["extensionsUsed"], before.doc["extensionsUsed"]);
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
  EXPECT_EQ(joints_of(back.answer_key), (std::vector<int>{1, 1, 0, 0}));
}

TEST(GltfReskin, AnInterleavedViewKeepsItsPositionsAndLosesTheOldWeights) {
  const Weights weights = Weights::rigid({0, 1, 0, 1});
  std::string from_true =
      reskinned_bytes(interleaved_strip(true_sets()[0]).write_glb("interleaved_true.glb"), weights);
  const WeightSet scrambled = scrambled_sets()[0];
  const std::string in = interleaved_strip(scrambled).write_glb("interleaved_scrambled.glb");
  EXPECT_TRUE(reskinned_bytes(in, weights) == from_true);

  const std::string out = fs::path(in).replace_extension(".out.glb").string();
  Glb before = read_glb(in), after = read_glb(out);
  EXPECT_TRUE(unused(after.doc).accessors.empty());
  const json& position =
      after.doc["accessors"][after.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
                                 .get<std::size_t>()];
  const std::string view = view_bytes(after, position["bufferView"].get<std::size_t>());
  ASSERT_EQ(view.size(), 128u);  // the view is kept whole, its weights and joints zeroed
  for (std::size_t v = 0; v < 4; ++v)
    EXPECT_EQ(view.substr(v * 32 + 12, 20), std::string(20, '\0')) << "vertex " << v;
  EXPECT_EQ(floats_of(after, after.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]),
            floats_of(before, before.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]));
  for (float w : scrambled.weights)
    EXPECT_EQ(after.bin.find(bytes_of(&w, 4)), std::string::npos) << "the old weight " << w;
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(joints_of(back.answer_key), (std::vector<int>{0, 1, 0, 1}));
}

TEST(GltfReskin, OldWeightsThatSomethingElseReadsAreKept) {
  // A points primitive of the skinned mesh (not re-skinned) shares the triangles' weights.
  Builder b = strip_with(true_sets());
  json points = b.doc["meshes"][0]["primitives"][0];
  points.erase("indices");
  points.erase("targets");
  points["mode"] = 0;
  b.doc["meshes"][0]["primitives"].push_back(points);
  const std::string in = b.write_glb("shared_weights.glb");
  SkinnedFile f = read_skinned_gltf(in);
  const std::string out = output_path("shared_weights_out.glb");
  write_reskinned_glb(f, Weights::rigid({1, 1, 0, 0}), out);
  Glb before = read_glb(in), after = read_glb(out);
  const json& old = before.doc["meshes"][0]["primitives"][1]["attributes"];
  const json& kept = after.doc["meshes"][0]["primitives"][1]["attributes"];
  const json& fresh = after.doc["meshes"][0]["primitives"][0]["attributes"];
  for (const char* name : {"JOINTS_0", "WEIGHTS_0"}) {
    EXPECT_EQ(accessor_bytes(after, kept[name].get<std::size_t>()),
              accessor_bytes(before, old[name].get<std::size_t>()))
        << name;
    EXPECT_NE(kept[name], fresh[name]) << name;
  }
  EXPECT_TRUE(unused(after.doc).accessors.empty());
  EXPECT_TRUE(unused(after.doc).views.empty());

  // An unskinned mesh reads the bytes of interleaved weights through an accessor of its own: the
  // view is copied, and those bytes stay.
  const WeightSet scrambled = scrambled_sets()[0];
  const std::string in2 = interleaved_strip(scrambled, true).write_glb("aliased_weights.glb");
  const std::string out2 = output_path("aliased_weights_out.glb");
  write_reskinned_glb(read_skinned_gltf(in2), Weights::rigid({0, 1, 0, 1}), out2);
  Glb aliased = read_glb(out2);
  EXPECT_EQ(floats_of(aliased, aliased.doc["meshes"][1]["primitives"][0]["attributes"]["_OLD"]),
            scrambled.weights);
  EXPECT_EQ(read_skinned_gltf(out2).mesh.positions, read_skinned_gltf(in2).mesh.positions);
}

TEST(GltfReskin, BadWeightsGiveAnErrorAndNoFile) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("bad_weights.glb"));
  std::string out = output_path("bad_weights_out.glb");
  fs::remove(out);
  EXPECT_THROW(write_reskinned_glb(f, Weights::rigid({0, 1, 0}), out), Error);  // 3 vertices, not 4
  EXPECT_THROW(write_reskinned_glb(f, Weights::rigid({0, 1, 0, 7}), out), Error);  // no joint 7
  EXPECT_THROW(write_reskinned_glb(f, Weights::rigid({0, 1, -1, 0}), out),
               Error);  // a vertex with no joint
  EXPECT_FALSE(fs::exists(out));
}

TEST(GltfReskin, AnUnwritablePathGivesAnOutputErrorAndNoFile) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("unwritable.glb"));
  std::string blocker = Builder::write("a_file", "x");
  EXPECT_THROW(write_reskinned_glb(f, Weights::rigid({0, 0, 1, 1}), blocker + "/out.glb"),
               autorig::OutputError);
  EXPECT_THROW(write_skinned_glb(f.mesh, f.rig, Weights::rigid({0, 0, 1, 1}), blocker + "/out.glb"),
               autorig::OutputError);
  EXPECT_TRUE(fs::is_regular_file(blocker));
  EXPECT_EQ(read_bytes(blocker), "x");
  // A folder where the file should go: everything is written, then the rename fails.
  std::string folder = output_path("a_folder.glb");
  fs::create_directories(folder);
  EXPECT_THROW(write_reskinned_glb(f, Weights::rigid({0, 0, 1, 1}), folder), autorig::OutputError);
  EXPECT_TRUE(fs::is_directory(folder));
  for (const auto& entry : fs::directory_iterator(fs::path(folder).parent_path()))
    EXPECT_EQ(entry.path().filename().string().rfind("a_folder.glb.tmp", 0), std::string::npos)
        << entry.path();
}

TEST(GltfWrite, ANewSkinnedFileReadsBackAsItsMeshRigAndWeights) {
  SkinnedFile f = read_skinned_gltf(two_bones().write_glb("new_source.glb"));
  Weights w;
  w.start = {0, 1, 3, 4, 5};
  w.influences = {{0, 1}, {0, 0.5f}, {1, 0.5f}, {1, 1}, {1, 1}};
  std::string out = output_path("new_two_bones.glb");
  write_skinned_glb(f.mesh, f.rig, w, out);
  expect_validator_adds_no_error("", out);
  expect_well_formed_glb(out);
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(back.mesh.positions, f.mesh.positions);
  EXPECT_EQ(back.mesh.face_vertices, f.mesh.face_vertices);
  ASSERT_EQ(back.rig.skeleton.size(), f.rig.skeleton.size());
  for (std::size_t j = 0; j < f.rig.skeleton.size(); ++j) {
    EXPECT_EQ(back.rig.skeleton[j].id, f.rig.skeleton[j].id);
    EXPECT_EQ(back.rig.skeleton[j].parent, f.rig.skeleton[j].parent);
    EXPECT_LT((back.rig.skeleton[j].position - f.rig.skeleton[j].position).norm(), 1e-6);
  }
  expect_same_weights(back.answer_key, w);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings[0];
}

TEST(GltfWrite, ANewFileKeepsJointOrientationsAndPlacesJointNodesAtTheirBind) {
  autorig::Rig rig;
  autorig::Joint root;
  root.id = "hips";
  root.position = Vec3(0, 1, 0);
  root.orientation = autorig::Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  rig.skeleton.add(root);
  autorig::Joint arm;
  arm.id = "arm";
  arm.parent = 0;
  arm.position = Vec3(0.5, 1.5, 0.2);
  arm.orientation = autorig::Quat(Eigen::AngleAxisd(-1.1, Vec3(0, 1, 0)));
  rig.skeleton.add(arm);
  Mesh mesh;
  mesh.file = "pentagon.obj";
  mesh.positions = {Vec3f(0, 0, 0),       Vec3f(1, 0, 0),     Vec3f(1.5f, 1, 0),
                    Vec3f(0.5f, 1.5f, 0), Vec3f(-0.5f, 1, 0), Vec3f(9, 9, 9)};
  mesh.add_face({0, 1, 2, 3, 4});
  std::string out = output_path("pentagon.glb");
  write_skinned_glb(mesh, rig, Weights::rigid({0, 0, 1, 1, 1, 0}), out);
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(back.mesh.vertex_count(), 6u);  // the unused vertex too
  EXPECT_EQ(back.mesh.face_vertices,
            (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));  // a fan
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_LT((back.rig.skeleton[j].position - rig.skeleton[j].position).norm(), 1e-6);
    EXPECT_LT(back.rig.skeleton[j].orientation.angularDistance(rig.skeleton[j].orientation), 1e-6);
  }
  json doc = glb_json(out);
  // Node transforms are the local bind: the arm node's translation is relative to hips.
  autorig::Transform local = rig.skeleton.local(1);
  EXPECT_NEAR(doc["nodes"][1]["translation"][0].get<double>(), local.translation.x(), 1e-12);
  const json& position =
      doc["accessors"]
         [doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<std::size_t>()];
  EXPECT_EQ(position["min"], json({-0.5, 0.0, 0.0}));
  EXPECT_EQ(position["max"], json({9.0, 9.0, 9.0}));
  EXPECT_EQ(doc["nodes"][2]["name"], "pentagon");
}

TEST(GltfWrite, LargeMeshesGet32BitIndices) {
  Mesh mesh;
  const std::uint32_t n = 70000;
  for (std::uint32_t i = 0; i < n; ++i)
    mesh.positions.emplace_back(static_cast<float>(i), static_cast<float>(i % 7), 0.0f);
  for (std::uint32_t i = 0; i + 2 < n; i += 3) mesh.add_face({i, i + 1, i + 2});
  autorig::Rig rig;
  autorig::Joint j;
  j.id = "only";
  rig.skeleton.add(j);
  std::string out = output_path("large.glb");
  write_skinned_glb(mesh, rig, Weights::rigid(std::vector<int>(n, 0)), out);
  json doc = glb_json(out);
  EXPECT_EQ(doc["accessors"][doc["meshes"][0]["primitives"][0]["indices"].get<std::size_t>()]
               ["componentType"],
            kUnsignedInt);
  SkinnedFile back = read_skinned_gltf(out);
  EXPECT_EQ(back.mesh.vertex_count(), n);
  EXPECT_EQ(back.mesh.face_vertices, mesh.face_vertices);
}

TEST(GltfWrite, SharedModelsRoundTripAsNewFiles) {
  if (!fs::is_directory(models))
    GTEST_SKIP() << models << " is absent: no real models to check against";
  for (const char* name : {"godot_3DGodotRobot.glb", "RobotExpressive.glb"}) {
    SCOPED_TRACE(name);
    SkinnedFile f = read_skinned_gltf(models + "/" + name);
    Weights w = Weights::rigid(dominant_joints(f));
    std::string out = output_path(std::string("new_") + name);
    write_skinned_glb(f.mesh, f.rig, w, out);
    expect_well_formed_glb(out);
    SkinnedFile back = read_skinned_gltf(out);
    EXPECT_EQ(back.mesh.positions, f.mesh.positions);
    EXPECT_EQ(back.mesh.face_vertices, f.mesh.face_vertices);
    ASSERT_EQ(back.rig.skeleton.size(), f.rig.skeleton.size());
    for (std::size_t j = 0; j < f.rig.skeleton.size(); ++j) {
      EXPECT_EQ(back.rig.skeleton[j].id, f.rig.skeleton[j].id);
      EXPECT_LT((back.rig.skeleton[j].position - f.rig.skeleton[j].position).norm(), 1e-5);
    }
    expect_same_weights(back.answer_key, w);
  }
}
