// Internal to skinning/: appending data to a glTF JSON being written (both writers). New
// bufferViews are added to the JSON at once, their bytes kept aside in NewViews until the binary
// chunk is laid out (place_new_views puts them after whatever the chunk already holds, each at
// a kViewAlignment boundary); accessors and the skin attributes refer to them by index.
#pragma once

#include <cstddef>
#include <vector>

#include "skinning/glb_container.h"
#include "skinning/gltf_document.h"
#include "skinning/gltf_weights_encode.h"

namespace autorig::gltf_detail {

// The bytes of the bufferViews added to a document (the last bytes.size() of doc["bufferViews"]),
// placed in the binary chunk at the end, after the views the document keeps.
struct NewViews {
  std::vector<std::vector<unsigned char>> bytes;
};

// Appends a bufferView of `bytes` (`target` 0: none) to doc["bufferViews"]; returns its index.
int add_view(json& doc, NewViews& added, std::vector<unsigned char> bytes, int target);

// Appends the added views' bytes to `bin` and sets their byteOffsets.
void place_new_views(json& doc, NewViews& added, BinaryChunk& bin);

// Appends an accessor of `count` elements of `type` on `view`; returns its index.
int add_accessor(json& doc, int view, int component_type, std::size_t count, const char* type);

// Replaces the JOINTS_n/WEIGHTS_n of `attributes` by `data` (`count` vertices, in new views); the
// accessors they named are added to `replaced`.
void set_skin_attributes(json& doc, NewViews& added, json& attributes, SkinAttributes data,
                         std::size_t count, std::vector<std::size_t>& replaced);

// Appends `m` as 16 column-major floats, as inverseBindMatrices hold them.
void append_matrix(std::vector<unsigned char>& out, const Mat4& m);

}  // namespace autorig::gltf_detail
