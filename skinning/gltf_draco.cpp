// Decoding KHR_draco_mesh_compression primitives into plain accessors (gltf_draco.h).
#include "skinning/gltf_draco.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <draco/compression/decode.h>

#include "framework/error.h"
#include "skinning/gltf_compact.h"

namespace autorig::gltf_detail {

namespace {

constexpr const char* kDraco = "KHR_draco_mesh_compression";

// One accessor's decoded data: where it lies in the new buffer, and its components' range.
struct DecodedAccessor {
  int accessor = -1;
  std::size_t offset = 0, length = 0, stride = 0;  // stride 0: tightly packed
  int target = 0;
  std::vector<double> min, max;
};

// What the decoding adds to the document: one buffer of decoded bytes and a view per accessor.
struct Decoded {
  std::vector<unsigned char> bytes;
  std::vector<DecodedAccessor> accessors;
  std::vector<char> taken;  // per accessor of the document: decoded already
  std::vector<std::size_t> unhooked;

  // `length` zero bytes at a 4-byte boundary; returns where they start.
  std::size_t room(std::size_t length) {
    bytes.resize((bytes.size() + 3) & ~std::size_t{3});
    const std::size_t at = bytes.size();
    bytes.resize(at + length, 0);
    return at;
  }
};

// A primitive's extension: its stream's bufferView and the Draco id of each attribute.
struct Extension {
  std::string where;
  std::size_t view = 0;
  std::vector<std::pair<std::string, std::uint32_t>> attributes;
};

Extension read_extension(const Document& doc, const json& primitive, const std::string& where) {
  Extension e;
  e.where = where + "/extensions/" + kDraco;
  const json& ext = primitive.at("extensions").at(kDraco);
  if (!ext.is_object()) throw Error(doc.path, e.where, "expected an object");
  auto view = ext.find("bufferView");
  if (view == ext.end()) throw Error(doc.path, e.where, "'bufferView' is required");
  if (!index_of(*view, e.view) || e.view >= doc.buffer_views.size())
    throw Error(doc.path, e.where + "/bufferView",
                "expected the index of a bufferView (the file has " +
                    std::to_string(doc.buffer_views.size()) + ")");
  auto attributes = ext.find("attributes");
  if (attributes == ext.end() || !attributes->is_object())
    throw Error(doc.path, e.where + "/attributes",
                "expected an object of attribute names and Draco ids");
  for (auto it = attributes->begin(); it != attributes->end(); ++it) {
    std::size_t id = 0;
    if (!index_of(it.value(), id) || id > std::numeric_limits<std::uint32_t>::max())
      throw Error(doc.path, e.where + "/attributes/" + it.key(), "expected a Draco attribute id");
    e.attributes.emplace_back(it.key(), static_cast<std::uint32_t>(id));
  }
  return e;
}

// The triangle mesh in the extension's bufferView.
std::unique_ptr<draco::Mesh> decode_stream(const Document& doc, const Extension& e) {
  const BufferView& bv = doc.buffer_views[e.view];
  const std::string stream = "the Draco stream in bufferView " + std::to_string(e.view);
  const char* data = reinterpret_cast<const char*>(doc.buffers[bv.buffer].data + bv.byte_offset);
  try {
    draco::DecoderBuffer buffer;
    buffer.Init(data, bv.byte_length);
    auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
    if (!type.ok())
      throw Error(doc.path, e.where, stream + " is not Draco: " + type.status().error_msg_string());
    if (type.value() != draco::TRIANGULAR_MESH)
      throw Error(doc.path, e.where, stream + " holds no triangle mesh (a point cloud?)");
    buffer.Init(data, bv.byte_length);
    draco::Decoder decoder;
    auto mesh = decoder.DecodeMeshFromBuffer(&buffer);
    if (!mesh.ok())
      throw Error(doc.path, e.where, stream + " is broken: " + mesh.status().error_msg_string());
    return std::move(mesh).value();
  } catch (const std::bad_alloc&) {
    throw Error(doc.path, e.where, stream + " is broken: it declares more data than it holds");
  } catch (const std::length_error&) {
    throw Error(doc.path, e.where, stream + " is broken: it declares more data than it holds");
  }
}

draco::PointAttribute* attribute_by_id(draco::Mesh& mesh, std::uint32_t id) {
  for (int k = 0; k < mesh.num_attributes(); ++k)
    if (mesh.attribute(k)->unique_id() == id) return mesh.attribute(k);
  return nullptr;
}

// Every point's value of `att` as `components` values of T, `stride` bytes apart from `out`;
// false when one does not convert (out of T's range).
template <class T>
bool convert_points(const draco::PointAttribute& att, std::size_t points, int components,
                    unsigned char* out, std::size_t stride, DecodedAccessor& range) {
  std::vector<T> value(components);
  range.min.assign(components, std::numeric_limits<double>::infinity());
  range.max.assign(components, -std::numeric_limits<double>::infinity());
  for (std::uint32_t i = 0; i < points; ++i) {
    const draco::AttributeValueIndex at = att.mapped_index(draco::PointIndex(i));
    if (!att.ConvertValue<T>(at, static_cast<std::int8_t>(components), value.data())) return false;
    std::memcpy(out + i * stride, value.data(), components * sizeof(T));
    for (int c = 0; c < components; ++c) {
      range.min[c] = std::min(range.min[c], static_cast<double>(value[c]));
      range.max[c] = std::max(range.max[c], static_cast<double>(value[c]));
    }
  }
  return true;
}

bool convert_points(const draco::PointAttribute& att, std::size_t points, const Accessor& a,
                    unsigned char* out, std::size_t stride, DecodedAccessor& range) {
  switch (a.component_type) {
    case kFloat:
      return convert_points<float>(att, points, a.components, out, stride, range);
    case kUnsignedByte:
      return convert_points<std::uint8_t>(att, points, a.components, out, stride, range);
    case kByte:
      return convert_points<std::int8_t>(att, points, a.components, out, stride, range);
    case kUnsignedShort:
      return convert_points<std::uint16_t>(att, points, a.components, out, stride, range);
    case kShort:
      return convert_points<std::int16_t>(att, points, a.components, out, stride, range);
    case kUnsignedInt:
      return convert_points<std::uint32_t>(att, points, a.components, out, stride, range);
    default:
      return false;
  }
}

// Claims accessor `index` (load_document checked that it exists) for decoded data: it must not be
// decoded already.
const Accessor& claim(const Document& doc, int index, Decoded& out, const std::string& where) {
  if (out.taken[index])
    throw Error(doc.path, where,
                "accessor " + std::to_string(index) + " is the data of two Draco primitives");
  out.taken[index] = 1;
  const Accessor& a = doc.accessors[index];
  if (a.buffer_view >= 0) out.unhooked.push_back(a.buffer_view);  // an uncompressed fallback
  return a;
}

// The attribute `name` (Draco id `id`) of `mesh` as the data of accessor `index`.
void decode_attribute(const Document& doc, draco::Mesh& mesh, const std::string& name,
                      std::uint32_t id, int index, Decoded& out, const Extension& e) {
  const std::string where = e.where + "/attributes/" + name;
  const Accessor& a = claim(doc, index, out, where);
  draco::PointAttribute* att = attribute_by_id(mesh, id);
  const std::string accessor_name = "accessor " + std::to_string(index) + " (" + name + ")";
  if (!att) throw Error(doc.path, where, "the Draco stream has no attribute " + std::to_string(id));
  if (a.count != mesh.num_points())
    throw Error(doc.path, where,
                "the Draco stream has " + std::to_string(mesh.num_points()) + " vertices, " +
                    accessor_name + " " + std::to_string(a.count));
  if (a.components != att->num_components())
    throw Error(doc.path, where,
                "the Draco attribute has " + std::to_string(att->num_components()) +
                    " components, " + accessor_name + " " + std::to_string(a.components));
  // A float decoded into integers is scaled to their range when the accessor is normalised.
  const bool float_data =
      att->data_type() == draco::DT_FLOAT32 || att->data_type() == draco::DT_FLOAT64;
  if (float_data && a.component_type != kFloat) att->set_normalized(a.normalized);
  DecodedAccessor d;
  d.accessor = index;
  d.target = kArrayBuffer;
  const std::size_t element = a.components * component_size(a.component_type);
  const std::size_t stride = (element + 3) & ~std::size_t{3};  // vertex elements 4-byte aligned
  d.stride = stride == element ? 0 : stride;
  d.length = a.count == 0 ? 0 : (a.count - 1) * stride + element;
  d.offset = out.room(d.length);
  if (!convert_points(*att, a.count, a, out.bytes.data() + d.offset, stride, d))
    throw Error(doc.path, where,
                "the Draco attribute's values do not fit " + accessor_name + "'s componentType " +
                    std::to_string(a.component_type));
  out.accessors.push_back(std::move(d));
}

// The mesh's triangles as the data of the indices accessor `index`; without one, the triangles
// must be the points in order.
void decode_indices(const Document& doc, const draco::Mesh& mesh, int index, Decoded& out,
                    const std::string& where) {
  const std::size_t faces = mesh.num_faces(), points = mesh.num_points();
  if (index < 0) {
    for (std::uint32_t f = 0; f < faces; ++f)
      for (std::uint32_t c = 0; c < 3; ++c)
        if (mesh.face(draco::FaceIndex(f))[c].value() != std::size_t{3} * f + c)
          throw Error(doc.path, where,
                      "the Draco mesh's triangles share vertices, and the primitive has no "
                      "'indices' for them");
    return;
  }
  const Accessor& a = claim(doc, index, out, where + "/indices");
  const std::string name = "accessor " + std::to_string(index) + " (indices)";
  if (a.components != 1 || a.count != 3 * faces)
    throw Error(doc.path, where + "/indices",
                "the Draco stream has " + std::to_string(faces) + " triangles, " + name +
                    " should be " + std::to_string(3 * faces) + " SCALAR elements");
  if (a.component_type != kUnsignedInt && a.component_type != kUnsignedShort &&
      a.component_type != kUnsignedByte)
    throw Error(doc.path, where + "/indices", name + " must be unsigned integers");
  const int size = component_size(a.component_type);
  const std::uint64_t largest = size == 4 ? 0xFFFFFFFFull : (1ull << (8 * size)) - 1;
  DecodedAccessor d;
  d.accessor = index;
  d.target = kElementArrayBuffer;
  d.length = a.count * size;
  d.offset = out.room(d.length);
  d.min.assign(1, 0);
  d.max.assign(1, 0);
  for (std::uint32_t f = 0; f < faces; ++f)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::uint64_t v = mesh.face(draco::FaceIndex(f))[c].value();
      if (v >= points || v > largest)
        throw Error(doc.path, where,
                    "the Draco stream's triangle " + std::to_string(f) + " names vertex " +
                        std::to_string(v) + " of " + std::to_string(points));
      std::memcpy(out.bytes.data() + d.offset + (std::size_t{3} * f + c) * size, &v,
                  size);  // little-endian
      d.max[0] = std::max(d.max[0], static_cast<double>(v));
      d.min[0] = f + c == 0 ? static_cast<double>(v) : std::min(d.min[0], static_cast<double>(v));
    }
  out.accessors.push_back(std::move(d));
}

void decode_primitive(const Document& doc, std::size_t m, std::size_t p, Decoded& out) {
  const std::string where = pointer("meshes", m) + "/primitives/" + std::to_string(p);
  const json& primitive = doc.doc.at("meshes").at(m).at("primitives").at(p);
  const Extension e = read_extension(doc, primitive, where);
  std::unique_ptr<draco::Mesh> mesh = decode_stream(doc, e);
  const Primitive& prim = doc.meshes[m][p];
  for (const auto& [name, id] : e.attributes) {
    const int index = prim.attribute(name);
    if (index < 0)
      throw Error(doc.path, e.where + "/attributes/" + name,
                  "the primitive has no attribute " + name + " for the Draco data");
    decode_attribute(doc, *mesh, name, id, index, out, e);
  }
  decode_indices(doc, *mesh, prim.indices, out, where);
  out.unhooked.push_back(e.view);
}

// The decoded bytes become a buffer of the document, each decoded accessor's data a bufferView
// of it.
void hook_decoded(Document& doc, Decoded& decoded) {
  json& root = doc.doc;
  for (const char* key : {"buffers", "bufferViews"})
    if (!root.contains(key)) root[key] = json::array();
  const int buffer = static_cast<int>(doc.buffers.size());
  doc.loaded.push_back(std::move(decoded.bytes));
  doc.buffers.push_back({doc.loaded.back().data(), doc.loaded.back().size()});
  doc.buffer_has_uri.push_back(true);
  root["buffers"].push_back({{"byteLength", doc.loaded.back().size()}});
  for (const DecodedAccessor& d : decoded.accessors) {
    const int view = static_cast<int>(doc.buffer_views.size());
    doc.buffer_views.push_back({buffer, d.offset, d.length, d.stride});
    json v = {{"buffer", buffer}, {"byteOffset", d.offset}, {"byteLength", d.length}};
    if (d.stride) v["byteStride"] = d.stride;
    v["target"] = d.target;
    root["bufferViews"].push_back(std::move(v));
    doc.accessors[d.accessor].buffer_view = view;
    doc.accessors[d.accessor].byte_offset = 0;
    json& a = root["accessors"][d.accessor];
    a["bufferView"] = view;
    a.erase("byteOffset");
    if (a.contains("min") || a.contains("max")) {
      a["min"] = d.min;
      a["max"] = d.max;
    }
  }
  doc.unhooked_views.insert(doc.unhooked_views.end(), decoded.unhooked.begin(),
                            decoded.unhooked.end());
}

// Drops the extension from a decoded primitive, and from the file's lists once none uses it.
void drop_extension(Document& doc, const std::vector<std::pair<std::size_t, std::size_t>>& done) {
  for (const auto& [m, p] : done) {
    json& primitive = doc.doc["meshes"][m]["primitives"][p];
    primitive["extensions"].erase(kDraco);
    if (primitive["extensions"].empty()) primitive.erase("extensions");
    doc.meshes[m][p].compressed = false;
  }
  for (const auto& primitives : doc.meshes)
    for (const Primitive& prim : primitives)
      if (prim.compressed) return;
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    auto it = doc.doc.find(key);
    if (it == doc.doc.end() || !it->is_array()) continue;
    json kept = json::array();
    for (const json& name : *it)
      if (name != kDraco) kept.push_back(name);
    if (kept.empty())
      doc.doc.erase(key);
    else
      *it = std::move(kept);
  }
}

}  // namespace

void decode_draco_primitives(Document& doc) {
  const std::vector<std::vector<char>> read = skinned_triangle_flags(doc);
  Decoded decoded;
  decoded.taken.assign(doc.accessors.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> done;
  for (std::size_t m = 0; m < doc.meshes.size(); ++m)
    for (std::size_t p = 0; p < doc.meshes[m].size(); ++p)
      if (read[m][p] && doc.meshes[m][p].compressed) {
        decode_primitive(doc, m, p, decoded);
        done.emplace_back(m, p);
      }
  if (done.empty()) return;
  hook_decoded(doc, decoded);
  drop_extension(doc, done);
}

}  // namespace autorig::gltf_detail
