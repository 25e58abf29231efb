// Appending bufferViews, accessors and skin attributes to a glTF JSON (gltf_append.h).
#include "skinning/gltf_append.h"

#include <string>
#include <utility>

#include "skinning/gltf_compact.h"

namespace autorig::gltf_detail {

int add_view(json& doc, NewViews& added, std::vector<unsigned char> bytes, int target) {
  json view = {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", bytes.size()}};
  if (target) view["target"] = target;
  added.bytes.push_back(std::move(bytes));
  doc["bufferViews"].push_back(std::move(view));
  return static_cast<int>(doc["bufferViews"].size() - 1);
}

void place_new_views(json& doc, NewViews& added, BinaryChunk& bin) {
  json& views = doc["bufferViews"];
  const std::size_t first = views.size() - added.bytes.size();
  for (std::size_t k = 0; k < added.bytes.size(); ++k)
    views[first + k]["byteOffset"] = bin.own(std::move(added.bytes[k]));
  added.bytes.clear();
}

int add_accessor(json& doc, int view, int component_type, std::size_t count, const char* type) {
  doc["accessors"].push_back(
      {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}});
  return static_cast<int>(doc["accessors"].size() - 1);
}

void set_skin_attributes(json& doc, NewViews& added, json& attributes, SkinAttributes data,
                         std::size_t count, std::vector<std::size_t>& replaced) {
  for (auto it = attributes.begin(); it != attributes.end();) {
    const std::string& key = it.key();
    if (key.rfind("JOINTS_", 0) == 0 || key.rfind("WEIGHTS_", 0) == 0) {
      std::size_t index = 0;
      if (index_of(*it, index)) replaced.push_back(index);
      it = attributes.erase(it);
    } else {
      ++it;
    }
  }
  for (std::size_t k = 0; k < data.joints.size(); ++k) {
    int jv = add_view(doc, added, std::move(data.joints[k]), kArrayBuffer);
    attributes["JOINTS_" + std::to_string(k)] =
        add_accessor(doc, jv, data.joint_type, count, "VEC4");
    int wv = add_view(doc, added, std::move(data.weights[k]), kArrayBuffer);
    attributes["WEIGHTS_" + std::to_string(k)] = add_accessor(doc, wv, kFloat, count, "VEC4");
  }
}

void append_matrix(std::vector<unsigned char>& out, const Mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      float f = static_cast<float>(m(r, c));
      const auto* b = reinterpret_cast<const unsigned char*>(&f);
      out.insert(out.end(), b, b + 4);
    }
}

}  // namespace autorig::gltf_detail
