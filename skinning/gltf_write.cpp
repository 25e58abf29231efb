// The glTF writers: write_reskinned_glb (the input document with new weights) and
// write_skinned_glb (a new file for a Mesh and a Rig). Both write GLB through a StagedFile
// (framework/file_io.h), so a failure leaves no file, and stream the binary chunk from where the
// bytes already are (the input's buffers are not copied).
//
// Re-skinning edits the input's JSON as it was written (gltf_document.h): each skinned triangle
// primitive gets new JOINTS_0/WEIGHTS_0 accessors (and JOINTS_1/WEIGHTS_1 ... only when a vertex
// has more than 4 influences) in new bufferViews; its old JOINTS_n/WEIGHTS_n are dropped from the
// primitive. A joint that a primitive's skin lacks is appended to that skin, with a new
// inverseBindMatrices accessor holding the old matrices and one in that skin's mesh space per new
// joint. A skin the input left without inverseBindMatrices gets the ones the reader took as its
// bind pose (the joints' world transforms, gltf_read.cpp), so the output displays as skinned.
//
// The output never depends on the input's weights (a file whose weights were wiped or scrambled
// re-skins to the same bytes): the accessors replaced above that nothing else references any more
// are removed, with the bufferViews that only they used, and every accessor and bufferView index
// is renumbered (primitives' attributes, indices and morph targets, skins, animation samplers,
// EXT_mesh_gpu_instancing; accessors' and sparse bufferViews, images, and any "bufferView" inside
// an extension, such as KHR_draco_mesh_compression's). The binary chunk is rebuilt from the kept
// views in order, then the new ones, each at a 4-byte boundary: the largest component size, which
// is all the spec asks of an accessor's offset (16 would only add padding); bytes that no kept view
// covers are dropped. Kept views are borrowed from the input, not copied, except one that also held
// a removed accessor (interleaved attributes): it is copied with that accessor's elements zeroed.
// Everything else stays as it was, including accessors and views the input itself left unused
// (they may belong to an extension we do not know). Accessor indices inside extensions other than
// EXT_mesh_gpu_instancing cannot be known, so they are not renumbered. Input buffers other than the
// GLB's own (a .gltf's .bin files or data URIs) are merged into the one GLB buffer, whose
// byteLength is the padded chunk length; images referenced by a relative URI stay references,
// valid next to the input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "framework/error.h"
#include "framework/file_io.h"
#include "skinning/big_arrays.h"
#include "skinning/gltf_document.h"
#include "skinning/gltf_io.h"
#include "skinning/gltf_source.h"

namespace autorig {

using gltf_detail::Document;
using gltf_detail::json;
using gltf_detail::kArrayBuffer;
using gltf_detail::kElementArrayBuffer;
using gltf_detail::kFloat;
using gltf_detail::kUnsignedByte;
using gltf_detail::kUnsignedInt;
using gltf_detail::kUnsignedShort;
using gltf_detail::Mat4;

namespace {

// Where each bufferView starts in the binary chunk: a multiple of the largest component size.
constexpr std::size_t kViewAlignment = 4;

// The GLB binary chunk under construction: pieces at kViewAlignment offsets, either borrowed
// (bytes that outlive the write) or owned.
class BinaryChunk {
 public:
  std::size_t borrow(const unsigned char* data, std::size_t size) { return add({data, size, -1}); }
  std::size_t own(std::vector<unsigned char> bytes) {
    owned_.push_back(std::move(bytes));
    return add({nullptr, owned_.back().size(), static_cast<int>(owned_.size() - 1)});
  }
  std::size_t size() const { return size_; }
  std::size_t padded_size() const { return (size_ + 3) & ~std::size_t{3}; }  // as in the GLB

  // Writes every piece with its padding.
  void write(StagedFile& out) const {
    static const unsigned char zeros[kViewAlignment] = {};
    std::size_t at = 0;
    for (const Piece& piece : pieces_) {
      if (piece.offset > at) out.write(zeros, piece.offset - at);
      const unsigned char* data = piece.owned >= 0 ? owned_[piece.owned].data() : piece.data;
      out.write(data, piece.size);
      at = piece.offset + piece.size;
    }
    out.write(zeros, ((at + 3) & ~std::size_t{3}) - at);
  }

 private:
  struct Piece {
    const unsigned char* data;
    std::size_t size;
    int owned;
    std::size_t offset = 0;
  };
  std::size_t add(Piece piece) {
    piece.offset = (size_ + kViewAlignment - 1) / kViewAlignment * kViewAlignment;
    size_ = piece.offset + piece.size;
    pieces_.push_back(piece);
    return piece.offset;
  }
  std::vector<Piece> pieces_;
  std::vector<std::vector<unsigned char>> owned_;
  std::size_t size_ = 0;
};

void put_u32(unsigned char* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<unsigned char>(v >> (8 * i));
}

// Writes a GLB: the header, the JSON chunk padded with spaces, the BIN chunk padded with zeros.
void write_glb(StagedFile& file, const json& document, const BinaryChunk& bin) {
  std::string text = document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  text.append((4 - text.size() % 4) % 4, ' ');
  const std::uint64_t bin_padded = (static_cast<std::uint64_t>(bin.size()) + 3) & ~std::uint64_t{3};
  const std::uint64_t total = 12 + 8 + text.size() + (bin.size() ? 8 + bin_padded : 0);
  if (total > 0xFFFFFFFFull)
    throw OutputError(file.path(), "", "the GLB would be larger than 4 GB");
  unsigned char header[20];
  std::memcpy(header, "glTF", 4);
  put_u32(header + 4, 2);
  put_u32(header + 8, static_cast<std::uint32_t>(total));
  put_u32(header + 12, static_cast<std::uint32_t>(text.size()));
  put_u32(header + 16, 0x4E4F534Au);  // "JSON"
  file.write(header, sizeof header);
  file.write(text);
  if (bin.size()) {
    unsigned char chunk[8];
    put_u32(chunk, static_cast<std::uint32_t>(bin_padded));
    put_u32(chunk + 4, 0x004E4942u);  // "BIN\0"
    file.write(chunk, sizeof chunk);
    bin.write(file);
  }
  file.close();
}

// Checks that `weights` has one valid entry list per vertex.
void check_weights(const Weights& weights, std::size_t vertex_count, std::size_t joint_count,
                   const std::string& path) {
  if (weights.vertex_count() != vertex_count || weights.start.front() != 0 ||
      weights.start.back() != weights.influences.size())
    throw Error(path, "",
                "the weights cover " + std::to_string(weights.vertex_count()) +
                    " vertices, the mesh has " + std::to_string(vertex_count));
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (weights.start[v + 1] < weights.start[v])
      throw Error(path, "vertex " + std::to_string(v), "broken weight list");
    if (weights.start[v + 1] == weights.start[v])
      throw Error(path, "vertex " + std::to_string(v),
                  "the vertex has no joint (every vertex needs one)");
    for (std::uint32_t i = weights.start[v]; i < weights.start[v + 1]; ++i) {
      const Influence& inf = weights.influences[i];
      if (inf.joint < 0 || static_cast<std::size_t>(inf.joint) >= joint_count)
        throw Error(path, "vertex " + std::to_string(v),
                    "joint " + std::to_string(inf.joint) + " is not in the skeleton");
      if (!std::isfinite(inf.weight) || !(inf.weight > 0))
        throw Error(path, "vertex " + std::to_string(v), "a weight must be a positive number");
    }
  }
}

std::size_t max_influences(const Weights& weights, std::size_t first, std::size_t count) {
  std::size_t most = 1;
  for (std::size_t v = first; v < first + count; ++v)
    most = std::max<std::size_t>(most, weights.start[v + 1] - weights.start[v]);
  return most;
}

// The JOINTS_k / WEIGHTS_k data of vertices [first, first + count): joints as `local[joint]`
// (skin-local indices), one byte or two per index; weights as floats summing to 1.
struct SkinAttributes {
  std::vector<std::vector<unsigned char>> joints, weights;
  int joint_type = kUnsignedByte;
};

SkinAttributes encode(const Weights& weights, std::size_t first, std::size_t count,
                      const std::vector<int>& local, bool bytes) {
  SkinAttributes out;
  out.joint_type = bytes ? kUnsignedByte : kUnsignedShort;
  const std::size_t sets = (max_influences(weights, first, count) + 3) / 4;
  const std::size_t index_size = bytes ? 1 : 2;
  out.joints.resize(sets);
  out.weights.resize(sets);
  for (std::size_t k = 0; k < sets; ++k) {
    reserve_big(out.joints[k], count * 4 * index_size);
    out.joints[k].resize(count * 4 * index_size, 0);
    reserve_big(out.weights[k], count * 16);
    out.weights[k].resize(count * 16, 0);
  }
  std::vector<std::pair<std::uint32_t, double>>
      merged;  // (skin-local joint, weight), one entry per joint
  for (std::size_t v = 0; v < count; ++v) {
    merged.clear();
    double sum = 0;
    for (std::uint32_t i = weights.start[first + v]; i < weights.start[first + v + 1]; ++i) {
      const Influence& inf = weights.influences[i];
      auto index = static_cast<std::uint32_t>(local[inf.joint]);
      auto same = std::find_if(merged.begin(), merged.end(),
                               [&](const auto& m) { return m.first == index; });
      if (same != merged.end())
        same->second += inf.weight;  // a joint twice is invalid glTF: add them up
      else
        merged.emplace_back(index, inf.weight);
      sum += inf.weight;
    }
    float written = 0, largest = -1;
    std::size_t largest_slot = 0;
    for (std::size_t slot = 0; slot < merged.size(); ++slot) {
      const std::size_t set = slot / 4, lane = slot % 4;
      const std::uint32_t index = merged[slot].first;
      unsigned char* j = out.joints[set].data() + (v * 4 + lane) * index_size;
      j[0] = static_cast<unsigned char>(index & 0xFF);
      if (!bytes) j[1] = static_cast<unsigned char>(index >> 8);
      const float w = static_cast<float>(merged[slot].second / sum);
      std::memcpy(out.weights[set].data() + (v * 4 + lane) * 4, &w, 4);
      written += w;
      if (w > largest) {
        largest = w;
        largest_slot = slot;
      }
    }
    if (written != 1.0f) {  // put the rounding on the largest weight, so the floats sum to 1
      const float w = largest + (1.0f - written);
      std::memcpy(out.weights[largest_slot / 4].data() + (v * 4 + largest_slot % 4) * 4, &w, 4);
    }
  }
  return out;
}

// The bytes of the bufferViews added to a document (the last bytes.size() of doc["bufferViews"]),
// placed in the binary chunk at the end, after the views the document keeps.
struct NewViews {
  std::vector<std::vector<unsigned char>> bytes;
};

int add_view(json& doc, NewViews& added, std::vector<unsigned char> bytes, int target) {
  json view = {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", bytes.size()}};
  if (target) view["target"] = target;
  added.bytes.push_back(std::move(bytes));
  doc["bufferViews"].push_back(std::move(view));
  return static_cast<int>(doc["bufferViews"].size() - 1);
}

// Appends the added views' bytes to `bin` and sets their byteOffsets.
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

// ---- Removing what re-skinning replaced, and renumbering

// A JSON value used as an index: a non-negative whole number (the reader accepts 3.0 too).
bool index_of(const json& value, std::size_t& index) {
  if (value.is_number_unsigned()) {
    index = value.get<std::size_t>();
    return true;
  }
  if (value.is_number_integer() && value.get<long long>() >= 0) {
    index = static_cast<std::size_t>(value.get<long long>());
    return true;
  }
  if (value.is_number_float()) {
    const double d = value.get<double>();
    if (d >= 0 && d < 9.0e15 && d == std::floor(d)) {
      index = static_cast<std::size_t>(d);
      return true;
    }
  }
  return false;
}

json* member(json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

template <class Visit>
void each_element(json* array, Visit&& visit) {
  if (array && array->is_array())
    for (json& element : *array) visit(element);
}

template <class Visit>
void each_member_value(json* object, Visit&& visit) {
  if (object && object->is_object())
    for (json& value : *object) visit(value);
}

// Calls visit(value) at every accessor index of the document: primitives' attributes, indices and
// morph targets, skins' inverseBindMatrices, animation samplers' input and output, and
// EXT_mesh_gpu_instancing's node attributes (the one extension of the registry that names
// accessors; KHR_draco_mesh_compression's attributes are Draco ids, not accessors).
template <class Visit>
void for_each_accessor_reference(json& doc, Visit&& visit) {
  each_element(member(doc, "meshes"), [&](json& mesh) {
    each_element(member(mesh, "primitives"), [&](json& primitive) {
      each_member_value(member(primitive, "attributes"), visit);
      if (json* indices = member(primitive, "indices")) visit(*indices);
      each_element(member(primitive, "targets"),
                   [&](json& target) { each_member_value(&target, visit); });
    });
  });
  each_element(member(doc, "skins"), [&](json& skin) {
    if (json* matrices = member(skin, "inverseBindMatrices")) visit(*matrices);
  });
  each_element(member(doc, "animations"), [&](json& animation) {
    each_element(member(animation, "samplers"), [&](json& sampler) {
      for (const char* key : {"input", "output"})
        if (json* index = member(sampler, key)) visit(*index);
    });
  });
  each_element(member(doc, "nodes"), [&](json& node) {
    json* extensions = member(node, "extensions");
    json* instancing = extensions ? member(*extensions, "EXT_mesh_gpu_instancing") : nullptr;
    each_member_value(instancing ? member(*instancing, "attributes") : nullptr, visit);
  });
}

// Calls visit(value) at every "bufferView" key inside an "extensions" object below `value`;
// extras are the application's and never read.
template <class Visit>
void visit_extension_views(json& value, bool in_extension, Visit& visit) {
  if (value.is_array()) {
    for (json& element : value) visit_extension_views(element, in_extension, visit);
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (it.key() == "extras") continue;
      if (in_extension && it.key() == "bufferView")
        visit(it.value());
      else
        visit_extension_views(it.value(), in_extension || it.key() == "extensions", visit);
    }
  }
}

// Calls visit(value) at every bufferView index: accessors' and their sparse indices' and values',
// images', and any "bufferView" in an extension.
template <class Visit>
void for_each_view_reference(json& doc, Visit&& visit) {
  each_element(member(doc, "accessors"), [&](json& accessor) {
    if (json* view = member(accessor, "bufferView")) visit(*view);
    if (json* sparse = member(accessor, "sparse"))
      for (const char* part : {"indices", "values"})
        if (json* of = member(*sparse, part))
          if (json* view = member(*of, "bufferView")) visit(*view);
  });
  each_element(member(doc, "images"), [&](json& image) {
    if (json* view = member(image, "bufferView")) visit(*view);
  });
  visit_extension_views(doc, false, visit);
}

// How many references each of `count` indices has.
template <class ForEach>
std::vector<std::size_t> reference_counts(json& doc, std::size_t count, ForEach for_each) {
  std::vector<std::size_t> refs(count, 0);
  for_each(doc, [&](json& value) {
    std::size_t i = 0;
    if (index_of(value, i) && i < count) ++refs[i];
  });
  return refs;
}

// Removes the entries of doc[key] marked in `removed` and renumbers the references to the others.
// An index that was out of range stays as it was (and out of range).
template <class ForEach>
void remove_and_renumber(json& doc, const char* key, const std::vector<bool>& removed,
                         ForEach for_each) {
  std::vector<std::size_t> renumbered(removed.size());
  json kept = json::array();
  json& array = doc[key];
  for (std::size_t i = 0; i < removed.size(); ++i) {
    renumbered[i] = kept.size();
    if (!removed[i]) kept.push_back(std::move(array[i]));
  }
  array = std::move(kept);
  for_each(doc, [&](json& value) {
    std::size_t i = 0;
    if (index_of(value, i) && i < removed.size()) value = renumbered[i];
  });
}

std::size_t component_size(int component_type) {
  switch (component_type) {
    case gltf_detail::kByte:
    case kUnsignedByte:
      return 1;
    case gltf_detail::kShort:
    case kUnsignedShort:
      return 2;
    default:
      return 4;
  }
}

// Replaces the JOINTS_n/WEIGHTS_n of `attributes` by `data`; the accessors they named are added to
// `replaced`.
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

Mat4 rigid_inverse(const Transform& t) {
  Mat4 m = Mat4::Identity();
  Eigen::Matrix3d r = t.rotation.normalized().toRotationMatrix().transpose();
  m.topLeftCorner<3, 3>() = r;
  m.block<3, 1>(0, 3) = -(r * t.translation);
  return m;
}

// Bytes of one element of accessor `a`, matrix columns padded to 4 bytes as the spec lays them out.
std::size_t element_size(const Document& doc, std::size_t a) {
  const gltf_detail::Accessor& accessor = doc.accessors[a];
  const std::size_t size = component_size(accessor.component_type);
  const json& type = doc.doc.at("accessors").at(a).at("type");
  const int rows = type == "MAT2" ? 2 : type == "MAT3" ? 3 : type == "MAT4" ? 4 : 0;
  if (rows == 0) return static_cast<std::size_t>(accessor.components) * size;
  const auto r = static_cast<std::size_t>(rows);
  return r * ((r * size + 3) & ~std::size_t{3});
}

// Bytes of a bufferView that an accessor uses: `count` elements of `size` bytes, `stride` apart.
struct Elements {
  std::size_t offset, stride, size, count;
};

// What accessor `a` of the input uses of its bufferView `view`: its elements, sparse indices and
// sparse values, each in the view.
std::vector<Elements> elements_in_view(const Document& doc, std::size_t a, int view) {
  const gltf_detail::Accessor& accessor = doc.accessors[a];
  std::vector<Elements> out;
  const std::size_t element = element_size(doc, a);
  if (accessor.buffer_view == view) {
    const std::size_t stride = doc.buffer_views[view].byte_stride;
    out.push_back({accessor.byte_offset, stride ? stride : element, element, accessor.count});
  }
  if (accessor.sparse && accessor.sparse_indices_view == view) {
    const std::size_t size = component_size(accessor.sparse_indices_type);
    out.push_back({accessor.sparse_indices_offset, size, size, accessor.sparse_count});
  }
  if (accessor.sparse && accessor.sparse_values_view == view)
    out.push_back({accessor.sparse_values_offset, element, element, accessor.sparse_count});
  return out;
}

// Calls copy(at, size) for each element of `elements`, clipped to a view of `length` bytes.
template <class Copy>
void each_element_range(const Elements& elements, std::size_t length, Copy&& copy) {
  for (std::size_t i = 0; i < elements.count; ++i) {
    const std::size_t at = elements.offset + i * elements.stride;
    if (at >= length) break;
    copy(at, std::min(elements.size, length - at));
  }
}

// Removes the `replaced` accessors of the input that nothing in `out` references any more, and the
// bufferViews that only they used; renumbers every reference; then lays out `bin`: the input's
// kept views in order (borrowed, or copied with the removed accessors' elements zeroed where a view
// holds other data too), then the new views.
void remove_replaced_and_lay_out(const Document& doc, json& out,
                                 const std::vector<std::size_t>& replaced, NewViews& added,
                                 BinaryChunk& bin, const std::string& path) {
  // A view whose bytes an extension keeps elsewhere in a buffer (EXT_meshopt_compression) would
  // lose them: only the views' own bytes are laid out.
  for (std::size_t v = 0; v < doc.buffer_views.size(); ++v) {
    json* extensions = member(out["bufferViews"][v], "extensions");
    if (extensions && extensions->is_object())
      for (auto it = extensions->begin(); it != extensions->end(); ++it)
        if (member(it.value(), "buffer"))
          throw Error(
              path, gltf_detail::pointer("bufferViews", v) + "/extensions/" + it.key(),
              "re-skinning a file with " + it.key() + " is not supported; export without it");
  }
  const std::size_t input_accessors = doc.accessors.size();
  std::vector<std::size_t> accessor_refs =
      reference_counts(out, out["accessors"].size(),
                       [](json& d, auto&& visit) { for_each_accessor_reference(d, visit); });
  std::vector<bool> removed_accessor(out["accessors"].size(), false);
  for (std::size_t a : replaced)
    if (a < input_accessors && accessor_refs[a] == 0) removed_accessor[a] = true;

  // The input accessors on each input view, and how many of them are kept.
  const std::size_t input_views = doc.buffer_views.size();
  std::vector<std::vector<std::size_t>> accessors_on(input_views);
  std::vector<bool> used_by_removed(out["bufferViews"].size(), false);
  std::vector<std::size_t> kept_accessor_refs(out["bufferViews"].size(), 0);
  for (std::size_t a = 0; a < input_accessors; ++a) {
    const gltf_detail::Accessor& accessor = doc.accessors[a];
    for (int view : {accessor.buffer_view, accessor.sparse ? accessor.sparse_indices_view : -1,
                     accessor.sparse ? accessor.sparse_values_view : -1}) {
      if (view < 0) continue;
      const auto v = static_cast<std::size_t>(view);
      if (accessors_on[v].empty() || accessors_on[v].back() != a) accessors_on[v].push_back(a);
      if (removed_accessor[a])
        used_by_removed[v] = true;
      else
        ++kept_accessor_refs[v];
    }
  }
  remove_and_renumber(out, "accessors", removed_accessor,
                      [](json& d, auto&& visit) { for_each_accessor_reference(d, visit); });
  auto each_view_reference = [](json& d, auto&& visit) { for_each_view_reference(d, visit); };
  std::vector<std::size_t> view_refs =
      reference_counts(out, out["bufferViews"].size(), each_view_reference);
  std::vector<bool> removed_view(out["bufferViews"].size(), false);
  std::vector<bool> scrubbed(input_views, false);  // kept, with a removed accessor's bytes zeroed
  for (std::size_t v = 0; v < input_views; ++v) {
    if (!used_by_removed[v]) continue;
    if (view_refs[v] == 0)
      removed_view[v] = true;
    else if (view_refs[v] == kept_accessor_refs[v])  // else an image or an extension has it all
      scrubbed[v] = true;
  }

  // The kept input views, then the new ones.
  std::vector<std::vector<unsigned char>> copies(input_views);
  for (std::size_t v = 0; v < input_views; ++v) {
    if (!scrubbed[v]) continue;
    const gltf_detail::BufferView& view = doc.buffer_views[v];
    const unsigned char* source = doc.buffers[view.buffer].data + view.byte_offset;
    std::vector<unsigned char>& copy = copies[v];
    reserve_big(copy, view.byte_length);
    copy.assign(source, source + view.byte_length);
    // Zero what the removed accessors used, then restore what the kept ones use (they may alias).
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t a : accessors_on[v]) {
        if (removed_accessor[a] != (pass == 0)) continue;
        for (const Elements& elements : elements_in_view(doc, a, static_cast<int>(v)))
          each_element_range(elements, view.byte_length, [&](std::size_t at, std::size_t size) {
            if (pass == 0)
              std::memset(copy.data() + at, 0, size);
            else
              std::memcpy(copy.data() + at, source + at, size);
          });
      }
  }
  json& views = out["bufferViews"];
  for (std::size_t v = 0; v < input_views; ++v) {
    if (removed_view[v]) continue;
    const gltf_detail::BufferView& view = doc.buffer_views[v];
    views[v]["buffer"] = 0;
    views[v]["byteOffset"] =
        scrubbed[v]
            ? bin.own(std::move(copies[v]))
            : bin.borrow(doc.buffers[view.buffer].data + view.byte_offset, view.byte_length);
  }
  remove_and_renumber(out, "bufferViews", removed_view, each_view_reference);
  place_new_views(out, added, bin);
}

}  // namespace

void write_reskinned_glb(const SkinnedFile& file, const Weights& weights, StagedFile& output) {
  const std::string& path = output.path();
  if (!file.document)
    throw Error(path, "",
                "the skinned file has no document to rewrite (it was not read from glTF)");
  const Document& doc = *file.document->document;
  const gltf_detail::ReskinState& state = file.document->state;
  const std::size_t joint_count = file.rig.skeleton.size();
  check_weights(weights, file.mesh.vertex_count(), joint_count, path);

  json out = doc.doc;
  NewViews added;
  std::vector<std::size_t> replaced;  // input accessors the edit stops using
  if (!out.contains("accessors")) out["accessors"] = json::array();
  if (!out.contains("bufferViews")) out["bufferViews"] = json::array();

  // Skin-local index of every skeleton joint, per skin; joints a skin lacks are appended to it.
  const std::size_t skin_count = doc.skins.size();
  std::vector<std::vector<int>> local(skin_count, std::vector<int>(joint_count, -1));
  std::vector<std::vector<int>> appended(skin_count);
  for (std::size_t s = 0; s < skin_count; ++s)
    for (std::size_t k = 0; k < doc.skins[s].joints.size(); ++k) {
      int j = state.skeleton_of_node[doc.skins[s].joints[k]];
      if (local[s][j] < 0) local[s][j] = static_cast<int>(k);
    }
  for (const SkinnedPrimitive& prim : file.primitives) {
    auto s = static_cast<std::size_t>(prim.skin);
    for (std::uint32_t i = weights.start[prim.first_vertex];
         i < weights.start[prim.first_vertex + prim.vertex_count]; ++i) {
      auto j = static_cast<std::size_t>(weights.influences[i].joint);
      if (local[s][j] >= 0) continue;
      local[s][j] = static_cast<int>(doc.skins[s].joints.size() + appended[s].size());
      appended[s].push_back(static_cast<int>(j));
    }
  }
  for (std::size_t s = 0; s < skin_count; ++s) {
    const std::size_t total = doc.skins[s].joints.size() + appended[s].size();
    if (total > 65536)
      throw Error(path, gltf_detail::pointer("skins", s), "more than 65536 joints in one skin");
    // A skin without inverseBindMatrices gets the ones the reader took (gltf_read.cpp).
    static const std::vector<float> none;
    const std::vector<float>& repaired =
        s < state.repaired_ibm.size() ? state.repaired_ibm[s] : none;
    if (appended[s].empty() && repaired.empty()) continue;
    std::vector<unsigned char> matrices;
    matrices.reserve(total * 64);
    const gltf_detail::Skin& skin = doc.skins[s];
    if (skin.inverse_bind_matrices >= 0) {
      std::vector<float> old(skin.joints.size() * 16);
      gltf_detail::decode_floats(doc, skin.inverse_bind_matrices, 16, old.data(), 0,
                                 skin.joints.size());
      const auto* b = reinterpret_cast<const unsigned char*>(old.data());
      matrices.insert(matrices.end(), b, b + skin.joints.size() * 64);
    } else if (repaired.size() == skin.joints.size() * 16) {
      const auto* b = reinterpret_cast<const unsigned char*>(repaired.data());
      matrices.insert(matrices.end(), b, b + repaired.size() * 4);
    } else {
      for (std::size_t k = 0; k < skin.joints.size(); ++k)
        append_matrix(matrices, Mat4::Identity());
    }
    json& joints = out["skins"][s]["joints"];
    for (int j : appended[s]) {
      // The joint's bind matrix in this skin's mesh space is inverse(to_ref) * bind; its inverse:
      append_matrix(matrices, state.joint_bind[j].inverse() * state.to_ref[s]);
      joints.push_back(file.joint_node[j]);
    }
    if (skin.inverse_bind_matrices >= 0)
      replaced.push_back(static_cast<std::size_t>(skin.inverse_bind_matrices));
    int view = add_view(out, added, std::move(matrices), 0);
    out["skins"][s]["inverseBindMatrices"] = add_accessor(out, view, kFloat, total, "MAT4");
  }

  // New weights per primitive. A mesh used by a second skinned node is copied for that node, so
  // each node keeps weights of its own.
  std::vector<int> mesh_owner(doc.meshes.size(), -1);  // the node whose weights the mesh carries
  std::vector<int> mesh_of_node(doc.nodes.size(), -1);
  for (const SkinnedPrimitive& prim : file.primitives) {
    auto node = static_cast<std::size_t>(prim.node);
    auto& owner = mesh_owner[prim.mesh];
    if (mesh_of_node[node] < 0) {
      if (owner < 0 || owner == prim.node) {
        owner = prim.node;
        mesh_of_node[node] = prim.mesh;
      } else {
        out["meshes"].push_back(doc.doc.at("meshes").at(static_cast<std::size_t>(prim.mesh)));
        mesh_of_node[node] = static_cast<int>(out["meshes"].size() - 1);
        out["nodes"][node]["mesh"] = mesh_of_node[node];
      }
    }
    auto s = static_cast<std::size_t>(prim.skin);
    bool bytes = doc.skins[s].joints.size() + appended[s].size() <= 256;
    json& attributes =
        out["meshes"][mesh_of_node[node]]["primitives"][prim.primitive]["attributes"];
    set_skin_attributes(out, added, attributes,
                        encode(weights, prim.first_vertex, prim.vertex_count, local[s], bytes),
                        prim.vertex_count, replaced);
  }

  // The input's buffers become the one GLB buffer, without what the old weights used.
  BinaryChunk bin;
  remove_replaced_and_lay_out(doc, out, replaced, added, bin, path);
  json buffer = out.contains("buffers") && out["buffers"].is_array() && !out["buffers"].empty()
                    ? out["buffers"][0]
                    : json::object();
  buffer.erase("uri");
  buffer["byteLength"] = bin.padded_size();
  out["buffers"] = json::array({buffer});
  write_glb(output, out, bin);
}

void write_skinned_glb(const Mesh& mesh, const Rig& rig, const Weights& weights,
                       StagedFile& output) {
  const std::string& path = output.path();
  const Skeleton& skeleton = rig.skeleton;
  const std::size_t joint_count = skeleton.size(), vertex_count = mesh.vertex_count();
  if (joint_count == 0) throw Error(path, "", "the rig has no joints to write");
  if (joint_count > 65536) throw Error(path, "", "more than 65536 joints in one skin");
  if (vertex_count == 0) throw Error(path, "", "the mesh has no vertices to write");
  check_weights(weights, vertex_count, joint_count, path);

  json out = json::object();
  out["asset"] = {{"version", "2.0"}, {"generator", "autorig"}};
  out["bufferViews"] = json::array();
  out["accessors"] = json::array();
  NewViews added;

  // Joints as nodes, with their bind transforms relative to the parent.
  json nodes = json::array();
  std::vector<std::vector<int>> children(joint_count);
  std::vector<int> roots;
  for (std::size_t j = 0; j < joint_count; ++j) {
    if (skeleton[j].parent >= 0)
      children[skeleton[j].parent].push_back(static_cast<int>(j));
    else
      roots.push_back(static_cast<int>(j));
  }
  std::vector<unsigned char> matrices;
  matrices.reserve(joint_count * 64);
  for (std::size_t j = 0; j < joint_count; ++j) {
    Transform local = skeleton.local(static_cast<int>(j));
    Quat q = local.rotation.normalized();
    json node = {
        {"name", skeleton[j].id},
        {"translation", {local.translation.x(), local.translation.y(), local.translation.z()}},
        {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
    if (!children[j].empty()) node["children"] = children[j];
    nodes.push_back(std::move(node));
    append_matrix(matrices, rigid_inverse(skeleton.world(static_cast<int>(j))));
  }
  const int mesh_node = static_cast<int>(joint_count);
  std::string mesh_name = std::filesystem::path(mesh.file).stem().string();
  nodes.push_back({{"name", mesh_name.empty() ? "mesh" : mesh_name}, {"mesh", 0}, {"skin", 0}});
  out["nodes"] = std::move(nodes);
  std::vector<int> scene_nodes = roots;
  scene_nodes.push_back(mesh_node);
  out["scenes"] = json::array({{{"nodes", scene_nodes}}});
  out["scene"] = 0;

  const int ibm_view = add_view(out, added, std::move(matrices), 0);
  json skin = {{"joints", json::array()},
               {"inverseBindMatrices", add_accessor(out, ibm_view, kFloat, joint_count, "MAT4")}};
  for (std::size_t j = 0; j < joint_count; ++j) skin["joints"].push_back(j);
  if (roots.size() == 1) skin["skeleton"] = roots[0];
  out["skins"] = json::array({skin});

  // Positions, with the min and max the spec requires.
  std::vector<unsigned char> positions;
  reserve_big(positions, vertex_count * 12);
  positions.resize(vertex_count * 12);
  std::memcpy(positions.data(), mesh.positions.data()->data(), positions.size());
  Vec3f low = mesh.positions[0], high = mesh.positions[0];
  for (const Vec3f& p : mesh.positions) {
    if (!p.allFinite()) throw Error(path, "", "a vertex position is not finite");
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const int position_view = add_view(out, added, std::move(positions), kArrayBuffer);
  const int position_accessor = add_accessor(out, position_view, kFloat, vertex_count, "VEC3");
  out["accessors"][position_accessor]["min"] = {low.x(), low.y(), low.z()};
  out["accessors"][position_accessor]["max"] = {high.x(), high.y(), high.z()};

  // Faces as triangle fans; 16-bit indices while they fit (65535 itself is reserved).
  std::size_t corners = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    std::size_t size = mesh.face_start[f + 1] - mesh.face_start[f];
    if (size >= 3) corners += 3 * (size - 2);
  }
  if (corners == 0) throw Error(path, "", "the mesh has no faces to write");
  const bool short_indices = vertex_count <= 65535;
  std::vector<unsigned char> indices;
  reserve_big(indices, corners * (short_indices ? 2 : 4));
  indices.resize(corners * (short_indices ? 2 : 4));
  std::size_t at = 0;
  auto put = [&](std::uint32_t v) {
    if (v >= vertex_count)
      throw Error(path, "", "a face uses vertex " + std::to_string(v) + ", out of range");
    if (short_indices) {
      auto s = static_cast<std::uint16_t>(v);
      std::memcpy(indices.data() + at, &s, 2);
      at += 2;
    } else {
      std::memcpy(indices.data() + at, &v, 4);
      at += 4;
    }
  };
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t* face = mesh.face_vertices.data() + mesh.face_start[f];
    const std::size_t size = mesh.face_start[f + 1] - mesh.face_start[f];
    for (std::size_t i = 1; i + 1 < size; ++i) {
      put(face[0]);
      put(face[i]);
      put(face[i + 1]);
    }
  }
  const int index_view = add_view(out, added, std::move(indices), kElementArrayBuffer);
  const int index_accessor = add_accessor(
      out, index_view, short_indices ? kUnsignedShort : kUnsignedInt, corners, "SCALAR");

  json attributes = {{"POSITION", position_accessor}};
  std::vector<int> identity(joint_count);
  for (std::size_t j = 0; j < joint_count; ++j) identity[j] = static_cast<int>(j);
  std::vector<std::size_t> replaced;  // none: the attributes are new
  set_skin_attributes(out, added, attributes,
                      encode(weights, 0, vertex_count, identity, joint_count <= 256), vertex_count,
                      replaced);
  out["meshes"] = json::array(
      {{{"name", mesh_name.empty() ? "mesh" : mesh_name},
        {"primitives",
         json::array({{{"attributes", attributes}, {"indices", index_accessor}, {"mode", 4}}})}}});
  BinaryChunk bin;
  place_new_views(out, added, bin);
  out["buffers"] = json::array({{{"byteLength", bin.padded_size()}}});
  write_glb(output, out, bin);
}

void write_reskinned_glb(const SkinnedFile& file, const Weights& weights, const std::string& path) {
  StagedFile output(path);
  write_reskinned_glb(file, weights, output);
  output.commit();
}

void write_skinned_glb(const Mesh& mesh, const Rig& rig, const Weights& weights,
                       const std::string& path) {
  StagedFile output(path);
  write_skinned_glb(mesh, rig, weights, output);
  output.commit();
}

}  // namespace autorig
