// Internal to skinning/: a parsed glTF 2.0 file (.glb or .gltf) as the reader and the writer need
// it, and accessor decoding. SkinnedFile::document keeps one alive for re-writing the file.
//
// Why not tinygltf (Debian libtinygltf-dev 2.7): it copies every buffer into a std::vector of its
// own, which at 1,000,000 vertices (a 76 MB GLB) cost 240-280 ms of page faults on our machines
// and 76 MB more memory, before any of our work; it computes pointers into buffers for
// image bufferViews before checking their range; and it writes its own normalised model back,
// not the file. Here the GLB is mapped read-only and every accessor reads straight from it; the
// JSON is kept exactly as written (nlohmann::ordered_json, so key order, unknown extensions and
// extras survive a rewrite), and the few tables the reader needs are parsed from it with every
// index and byte range checked, so that a broken file is one Error naming the JSON pointer.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace autorig::gltf_detail {

using Mat4 = Eigen::Matrix4d;
using json = nlohmann::ordered_json;

// glTF component types and buffer targets.
constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
              kUnsignedInt = 5125, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

struct Bytes {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

// A file's bytes, mapped read-only (or read, where mapping is not possible).
class FileBytes {
 public:
  FileBytes() = default;
  explicit FileBytes(const std::string& path);  // throws Error
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  Bytes bytes() const { return {data_, size_}; }

 private:
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::vector<unsigned char> copy_;
};

struct BufferView {
  int buffer = -1;
  std::size_t byte_offset = 0, byte_length = 0, byte_stride = 0;
};

struct Accessor {
  int buffer_view = -1;  // -1: all zeros (then sparse values, if any)
  std::size_t byte_offset = 0, count = 0;
  int component_type = 0;
  int components = 0;  // 1 (SCALAR) .. 16 (MAT4)
  bool normalized = false;
  bool sparse = false;
  std::size_t sparse_count = 0;
  int sparse_indices_view = -1, sparse_indices_type = 0, sparse_values_view = -1;
  std::size_t sparse_indices_offset = 0, sparse_values_offset = 0;
};

struct Primitive {
  std::vector<std::pair<std::string, int>> attributes;
  int indices = -1;
  int mode = kTriangles;
  bool compressed = false;  // KHR_draco_mesh_compression
  int attribute(const std::string& name) const {
    for (const auto& [key, index] : attributes)
      if (key == name) return index;
    return -1;
  }
};

struct Node {
  std::string name;
  int mesh = -1, skin = -1;
  std::vector<int> children;
  Mat4 local = Mat4::Identity();  // "matrix", or translation * rotation * scale
};

struct Skin {
  std::string name;
  std::vector<int> joints;
  int inverse_bind_matrices = -1;
};

struct Document {
  std::string path;
  json doc;  // the JSON exactly as written
  std::vector<Node> nodes;
  std::vector<std::vector<Primitive>> meshes;
  std::vector<Skin> skins;
  std::vector<Accessor> accessors;
  std::vector<BufferView> buffer_views;
  std::vector<Bytes> buffers;        // each buffer's bytes (byteLength of them)
  std::vector<bool> buffer_has_uri;  // a .bin file or data URI, not the GLB's own chunk
  // bufferViews that decoding compressed geometry stopped using (gltf_draco.h): the writer drops
  // the ones nothing else uses.
  std::vector<std::size_t> unhooked_views;

  std::unique_ptr<FileBytes> file;
  std::vector<std::vector<unsigned char>> loaded;  // decoded data URIs and external buffers
};

// The primitives autorig reads (read_skinned_gltf) and decodes (decode_draco_primitives): of mode
// 4 (triangles), in the mesh of a node with both "mesh" and "skin".
inline bool skinned_triangles(const Node& node, const Primitive& primitive) {
  return node.mesh >= 0 && node.skin >= 0 && primitive.mode == kTriangles;
}
// Per mesh and primitive: 1 where some node reads it (skinned_triangles).
std::vector<std::vector<char>> skinned_triangle_flags(const Document& doc);

// The most elements an accessor without a bufferView may declare: it holds no bytes (its
// elements are zeros, then sparse values), so nothing in the file bounds what it would cost
// (docs/architecture.md, "Input limits"). Not the accessors only a Draco primitive fills: their
// counts are checked against its stream.
constexpr std::size_t max_elements_without_data = std::size_t{1} << 20;

// Reads and checks a .glb or .gltf file: the container, the JSON, and the tables above (indices
// in range, bufferViews inside their buffers, accessors inside their bufferViews, external
// buffers inside the file's folder). Throws Error naming the file and the JSON pointer.
std::unique_ptr<Document> load_document(const std::string& path);

// "/accessors/7" and the like, for messages.
std::string pointer(const char* array, std::size_t index);

// Decodes elements [first, first + count) of accessor `index` into out[0 .. count * components):
// any component type, normalised integers scaled to [0, 1] or [-1, 1], byteStride and sparse
// substitution honoured, every byte range checked. Throws Error when the accessor is malformed,
// has another number of components than `components`, or has fewer elements.
void decode_floats(const Document& doc, int index, int components, float* out, std::size_t first,
                   std::size_t count);
// The same for unsigned integer accessors (indices, joints); other component types are an Error.
void decode_uints(const Document& doc, int index, int components, std::uint32_t* out,
                  std::size_t first, std::size_t count);
// Bytes of one component of a glTF component type; 0 for an unknown type.
int component_size(int type);
// "" when `count` elements of `element_size` bytes, `stride` apart, from byte `offset` lie in
// bufferView `view` (`length` bytes), else the message that says they do not fit.
std::string misfit_in_view(int view, std::size_t length, std::size_t offset, std::size_t count,
                           std::size_t element_size, std::size_t stride);
// The accessor, checked to exist.
const Accessor& accessor(const Document& doc, int index);

}  // namespace autorig::gltf_detail
