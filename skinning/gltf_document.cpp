// Loading a glTF document (gltf_document.h): the GLB container, the JSON, the buffers (the GLB's
// binary chunk in place, data URIs decoded, relative .bin files read), and the tables the reader
// needs, every index and range checked once here so that the rest can trust them.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>

#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/input_limits.h"
#include "framework/json_file.h"
#include "skinning/big_arrays.h"
#include "skinning/gltf_document.h"

namespace autorig::gltf_detail {

std::string pointer(const char* array, std::size_t index) {
  return std::string("/") + array + "/" + std::to_string(index);
}

FileBytes::FileBytes(const std::string& path) {
  require_regular_file(path);
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path, "", "cannot open the file for reading");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw Error(path, "", "cannot read the file");
  }
  size_ = st.st_size;
  if (size_ > 0) {
    // Mapped and populated in one go: no copy, and none of the page faults a read would cost.
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p != MAP_FAILED) {
      data_ = static_cast<const unsigned char*>(p);
      mapped_ = true;
    } else {
      copy_.resize(size_);
      std::size_t done = 0;
      while (done < size_) {
        ssize_t n = ::read(fd, copy_.data() + done, size_ - done);
        if (n <= 0) break;
        done += n;
      }
      if (done != size_) {
        ::close(fd);
        throw Error(path, "", "cannot read the whole file");
      }
      data_ = copy_.data();
    }
  }
  ::close(fd);
}

FileBytes::~FileBytes() {
  if (mapped_) ::munmap(const_cast<unsigned char*>(data_), size_);
}

namespace {

std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// Typed reads from the JSON, each failure an Error at its JSON pointer.
class Fields {
 public:
  explicit Fields(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw Error(path_, where, what);
  }

  const json& array(const json& parent, const char* key, const std::string& where) const {
    static const json empty = json::array();
    auto it = parent.find(key);
    if (it == parent.end()) return empty;
    if (!it->is_array()) fail(where + "/" + key, "expected an array");
    return *it;
  }

  const json& object(const json& value, const std::string& where) const {
    if (!value.is_object()) fail(where, "expected an object");
    return value;
  }

  // A non-negative integer; `fallback` when absent, unless the field is required (fallback < 0).
  std::size_t size(const json& parent, const char* key, const std::string& where,
                   long long fallback) const {
    auto it = parent.find(key);
    if (it == parent.end()) {
      if (fallback < 0) fail(where, std::string("'") + key + "' is required");
      return fallback;
    }
    return whole(*it, where + "/" + key);
  }

  // An index: -1 when absent.
  int index(const json& parent, const char* key, const std::string& where) const {
    auto it = parent.find(key);
    if (it == parent.end()) return -1;
    std::size_t v = whole(*it, where + "/" + key);
    if (v > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail(where + "/" + key, "index too large");
    return static_cast<int>(v);
  }

  int index_value(const json& value, const std::string& where) const {
    std::size_t v = whole(value, where);
    if (v > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail(where, "index too large");
    return static_cast<int>(v);
  }

  std::string string(const json& parent, const char* key, const std::string& where) const {
    auto it = parent.find(key);
    if (it == parent.end()) return {};
    if (!it->is_string()) fail(where + "/" + key, "expected a string");
    return it->get<std::string>();
  }

  // `count` finite numbers at parent[key], or `fallback` when absent.
  std::vector<double> numbers(const json& parent, const char* key, const std::string& where,
                              std::size_t count, std::vector<double> fallback) const {
    auto it = parent.find(key);
    if (it == parent.end()) return fallback;
    const std::string at = where + "/" + key;
    if (!it->is_array() || it->size() != count)
      fail(at, "expected an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const json& v : *it) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        fail(at, "expected an array of " + std::to_string(count) + " finite numbers");
      out.push_back(v.get<double>());
    }
    return out;
  }

  bool boolean(const json& parent, const char* key, const std::string& where) const {
    auto it = parent.find(key);
    if (it == parent.end()) return false;
    if (!it->is_boolean()) fail(where + "/" + key, "expected true or false");
    return it->get<bool>();
  }

 private:
  std::size_t whole(const json& value, const std::string& where) const {
    if (value.is_number_unsigned()) return value.get<std::size_t>();
    if (value.is_number_integer() && value.get<long long>() >= 0) return value.get<long long>();
    if (value.is_number_float()) {
      double d = value.get<double>();
      if (d >= 0 && d < 9.0e15 && d == static_cast<double>(static_cast<long long>(d)))
        return static_cast<std::size_t>(d);
    }
    fail(where, "expected a non-negative integer");
  }
  const std::string& path_;
};

// A node's local transform: its "matrix" (column-major), or translation * rotation * scale. A
// rotation that is not of unit length is normalised; a zero one is an Error.
Mat4 local_transform(const Fields& f, const json& node, const std::string& where) {
  Mat4 out = Mat4::Identity();
  if (node.contains("matrix")) {
    std::vector<double> m = f.numbers(node, "matrix", where, 16, {});
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) out(r, c) = m[c * 4 + r];
    return out;
  }
  std::vector<double> t = f.numbers(node, "translation", where, 3, {0, 0, 0});
  std::vector<double> q = f.numbers(node, "rotation", where, 4, {0, 0, 0, 1});
  std::vector<double> s = f.numbers(node, "scale", where, 3, {1, 1, 1});
  Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);  // glTF stores x, y, z, w
  if (!(rotation.norm() > 1e-12)) f.fail(where + "/rotation", "the rotation quaternion is zero");
  rotation.normalize();
  out.topLeftCorner<3, 3>() =
      rotation.toRotationMatrix() * Eigen::Vector3d(s[0], s[1], s[2]).asDiagonal();
  out.block<3, 1>(0, 3) = Eigen::Vector3d(t[0], t[1], t[2]);
  return out;
}

int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

bool valid_component_type(int t) {
  return t == kByte || t == kUnsignedByte || t == kShort || t == kUnsignedShort ||
         t == kUnsignedInt || t == kFloat;
}

std::vector<unsigned char> decode_base64(std::string_view text, bool& ok) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  ok = true;
  for (char c : text) {
    if (c == '=') break;
    int v = value(c);
    if (v < 0) {
      ok = false;
      return out;
    }
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

std::string percent_decode(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// Where the JSON and the binary chunk are: the whole file for a .gltf; for a GLB, its JSON chunk
// and its first BIN chunk (none: bin.data is null), every length checked against the file.
struct Container {
  bool glb = false;
  std::string_view json_text;
  Bytes bin;
};

Container read_container(const Fields& f, Bytes file) {
  Container c;
  c.glb = file.size >= 4 && std::memcmp(file.data, "glTF", 4) == 0;
  if (!c.glb) {
    c.json_text = std::string_view(reinterpret_cast<const char*>(file.data), file.size);
    return c;
  }
  if (file.size < 20) f.fail("", "truncated GLB: shorter than its 20-byte header");
  std::uint32_t version = le32(file.data + 4), length = le32(file.data + 8);
  if (version != 2) f.fail("", "GLB version " + std::to_string(version) + " (expected 2)");
  if (length > file.size)
    f.fail("", "truncated GLB: its header says " + std::to_string(length) +
                   " bytes, the file has " + std::to_string(file.size));
  std::uint64_t json_length = le32(file.data + 12);
  if (le32(file.data + 16) != 0x4E4F534Au) f.fail("", "the first GLB chunk is not JSON");
  if (20 + json_length > length)
    f.fail("", "truncated GLB: the JSON chunk runs past the end of the file");
  c.json_text = std::string_view(reinterpret_cast<const char*>(file.data) + 20, json_length);
  for (std::uint64_t at = 20 + json_length; at < length;) {
    if (at + 8 > length) f.fail("", "truncated GLB: a chunk header runs past the end of the file");
    std::uint64_t chunk = le32(file.data + at);
    if (at + 8 + chunk > length) f.fail("", "truncated GLB: a chunk runs past the end of the file");
    if (le32(file.data + at + 4) == 0x004E4942u && !c.bin.data) c.bin = {file.data + at + 8, chunk};
    at += 8 + chunk;
  }
  return c;
}

// The JSON, which must be an object of asset version 2.x. Tolerated though off-spec: a UTF-8
// byte order mark, and a JSON chunk padded with NULs.
json parse_json(const std::string& path, const Fields& f, std::string_view json_text, bool glb) {
  if (json_text.substr(0, 3) == "\xEF\xBB\xBF") json_text.remove_prefix(3);
  while (!json_text.empty() && (json_text.back() == '\0' || json_text.back() == ' '))
    json_text.remove_suffix(1);
  check_json_depth(json_text, path);  // extras nested 10^5 deep would overflow a copy's stack
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    int line = 0, column = 0;
    line_column(std::string(json_text), e.byte > 0 ? e.byte - 1 : 0, line, column);
    throw Error(path, "",
                std::string("not a valid glTF file: ") +
                    (glb ? "its JSON chunk is broken: " : "broken JSON: ") + e.what(),
                line, column);
  } catch (const json::out_of_range& e) {
    throw number_too_large(e, json_text, path, "not a valid glTF file");
  }
  if (!doc.is_object()) f.fail("", "not a valid glTF file: the JSON is not an object");
  const json& asset = doc.contains("asset") ? f.object(doc["asset"], "/asset") : json::object();
  std::string version = f.string(asset, "version", "/asset");
  if (version.substr(0, 2) != "2.")
    f.fail("/asset/version", "not a valid glTF 2.0 file (asset.version is '" + version + "')");
  return doc;
}

// The file a buffer's relative URI names, resolved (links too) inside `dir`, the asset's folder:
// a URI that is not a relative path, or whose file lies outside that folder, is refused, so no
// byte from elsewhere on the machine can reach an output.
std::filesystem::path buffer_file(const Fields& f, const std::string& uri, const std::string& where,
                                  const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string at = where + "/uri";
  const std::string decoded = percent_decode(uri);
  const std::size_t first_slash = decoded.find('/');
  if (decoded.front() == '/' || decoded.find(':') < first_slash ||
      decoded.find('\0') != std::string::npos)
    f.fail(at, "only a relative path inside the asset's folder is read, not '" + uri + "'");
  if (decoded.size() > max_path_bytes)
    f.fail(at, "the URI is " + std::to_string(decoded.size()) + " bytes long; a path is at most " +
                   std::to_string(max_path_bytes));
  for (const fs::path& part : fs::path(decoded))
    if (part.native().size() > max_path_component_bytes)
      f.fail(at, "a name in the URI is " + std::to_string(part.native().size()) +
                     " bytes long; a file or folder name is at most " +
                     std::to_string(max_path_component_bytes));
  std::error_code ec;
  const fs::path folder = fs::canonical(dir.empty() ? fs::path(".") : fs::path(dir), ec);
  if (ec) f.fail(at, "cannot resolve the asset's folder " + dir + ": " + ec.message());
  const fs::path file = fs::canonical(folder / decoded, ec);
  if (ec) f.fail(at, "cannot open the buffer file " + uri + ": " + ec.message());
  const auto [inside, rest] = std::mismatch(folder.begin(), folder.end(), file.begin(), file.end());
  if (inside != folder.end())
    f.fail(at, "the buffer file " + uri + " is outside the asset's folder (it is " + file.string() +
                   "); only files inside it are read");
  return file;
}

// `length` bytes of the regular file at `file` (never a device, a pipe or a folder; and never
// more than the buffer's byteLength, however large the file).
std::vector<unsigned char> read_buffer_file(const Fields& f, const std::filesystem::path& file,
                                            const std::string& uri, const std::string& where,
                                            std::size_t length) {
  const std::string at = where + "/uri";
  // O_NONBLOCK: opening a pipe does not wait for a writer; O_NOFOLLOW: no link put in since.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOFOLLOW);
  if (fd < 0) f.fail(at, "cannot open the buffer file " + uri);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    f.fail(at, "the buffer file " + uri + " is not a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) < length) {
    ::close(fd);
    f.fail(where, "the buffer has " + std::to_string(st.st_size) + " bytes, its byteLength says " +
                      std::to_string(length));
  }
  std::vector<unsigned char> data(length);
  std::size_t done = 0;
  while (done < length) {
    const ssize_t n = ::read(fd, data.data() + done, length - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (done != length) f.fail(at, "cannot read the whole buffer file " + uri);
  return data;
}

// The bytes of a buffer's uri: a base64 data URI, or `length` bytes of a file inside the glTF's
// folder `dir`.
std::vector<unsigned char> uri_bytes(const Fields& f, const std::string& uri,
                                     const std::string& where, const std::string& dir,
                                     std::size_t length) {
  if (uri.rfind("data:", 0) == 0) {
    std::size_t comma = uri.find(',');
    if (comma == std::string::npos || comma < 12 || uri.compare(comma - 7, 7, ";base64") != 0)
      f.fail(where + "/uri", "a data URI must be base64");
    bool ok = false;
    std::vector<unsigned char> data = decode_base64(std::string_view(uri).substr(comma + 1), ok);
    if (!ok) f.fail(where + "/uri", "the data URI is not valid base64");
    return data;
  }
  return read_buffer_file(f, buffer_file(f, uri, where, dir), uri, where, length);
}

// Every buffer's bytes: the GLB's binary chunk in place, data URIs decoded, .bin files read.
void load_buffers(Document& d, const Fields& f, const Container& c) {
  const std::string dir = std::filesystem::path(d.path).parent_path().string();
  const json& buffers = f.array(d.doc, "buffers", "");
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const std::string where = pointer("buffers", i);
    const json& b = f.object(buffers[i], where);
    std::size_t length = f.size(b, "byteLength", where, -1);
    std::string uri = f.string(b, "uri", where);
    Bytes bytes;
    if (uri.empty()) {
      if (!c.glb || i != 0 || !c.bin.data)
        f.fail(where, "a buffer without uri needs the GLB's binary chunk");
      if (length > c.bin.size)
        f.fail(where, "byteLength " + std::to_string(length) + " is more than the binary chunk's " +
                          std::to_string(c.bin.size));
      bytes = {c.bin.data, length};
    } else {
      std::vector<unsigned char> data = uri_bytes(f, uri, where, dir, length);
      if (data.size() < length)
        f.fail(where, "the buffer has " + std::to_string(data.size()) +
                          " bytes, its byteLength says " + std::to_string(length));
      d.loaded.push_back(std::move(data));
      bytes = {d.loaded.back().data(), length};
    }
    d.buffers.push_back(bytes);
    d.buffer_has_uri.push_back(!uri.empty());
  }
}

// Buffer views, inside their buffers.
void load_buffer_views(Document& d, const Fields& f) {
  const json& views = f.array(d.doc, "bufferViews", "");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string where = pointer("bufferViews", i);
    const json& v = f.object(views[i], where);
    BufferView view;
    view.buffer = f.index(v, "buffer", where);
    view.byte_offset = f.size(v, "byteOffset", where, 0);
    view.byte_length = f.size(v, "byteLength", where, -1);
    view.byte_stride = f.size(v, "byteStride", where, 0);
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= d.buffers.size())
      f.fail(where + "/buffer", "buffer " + std::to_string(view.buffer) + " does not exist");
    std::size_t size = d.buffers[view.buffer].size;
    if (view.byte_offset > size || view.byte_length > size - view.byte_offset)
      f.fail(where, "the bufferView reaches past the end of its buffer (" + std::to_string(size) +
                        " bytes)");
    d.buffer_views.push_back(view);
  }
}

void check_view(const Document& d, const Fields& f, int view, const std::string& where) {
  if (view >= 0 && static_cast<std::size_t>(view) >= d.buffer_views.size())
    f.fail(where, "bufferView " + std::to_string(view) + " does not exist");
}

// An accessor's "sparse" object `s`, at `sw`.
void parse_sparse(const Document& d, const Fields& f, const json& s, const std::string& sw,
                  Accessor& acc) {
  acc.sparse = true;
  acc.sparse_count = f.size(s, "count", sw, -1);
  if (!s.contains("indices") || !s.contains("values"))
    f.fail(sw, "'indices' and 'values' are required");
  const json& si = f.object(s["indices"], sw + "/indices");
  const json& sv = f.object(s["values"], sw + "/values");
  acc.sparse_indices_view = f.index(si, "bufferView", sw + "/indices");
  acc.sparse_indices_offset = f.size(si, "byteOffset", sw + "/indices", 0);
  acc.sparse_indices_type = static_cast<int>(f.size(si, "componentType", sw + "/indices", -1));
  acc.sparse_values_view = f.index(sv, "bufferView", sw + "/values");
  acc.sparse_values_offset = f.size(sv, "byteOffset", sw + "/values", 0);
  if (acc.sparse_indices_view < 0 || acc.sparse_values_view < 0)
    f.fail(sw, "sparse data needs bufferViews");
  check_view(d, f, acc.sparse_indices_view, sw + "/indices/bufferView");
  check_view(d, f, acc.sparse_values_view, sw + "/values/bufferView");
}

// The elements an accessor declares must lie in the bytes of its bufferView, checked before
// anything is allocated for them: a count of 2^31 in a small file is an Error here, not a 24 GB
// allocation later. An accessor without a bufferView holds no bytes at all: its count is checked
// once the meshes are read (check_counts_without_data).
void check_declared_count(const Document& d, const Fields& f, const Accessor& acc,
                          const std::string& where) {
  if (acc.count == 0 || acc.buffer_view < 0) return;
  const BufferView& view = d.buffer_views[acc.buffer_view];
  const std::size_t element = acc.components * component_size(acc.component_type);
  const std::size_t stride = std::max(view.byte_stride ? view.byte_stride : element, element);
  const std::string misfit = misfit_in_view(acc.buffer_view, view.byte_length, acc.byte_offset,
                                            acc.count, element, stride);
  if (!misfit.empty()) f.fail(where + "/count", misfit);
}

Accessor parse_accessor(const Document& d, const Fields& f, const json& a,
                        const std::string& where) {
  Accessor acc;
  acc.buffer_view = f.index(a, "bufferView", where);
  check_view(d, f, acc.buffer_view, where + "/bufferView");
  acc.byte_offset = f.size(a, "byteOffset", where, 0);
  acc.count = f.size(a, "count", where, -1);
  acc.component_type = static_cast<int>(f.size(a, "componentType", where, -1));
  if (!valid_component_type(acc.component_type))
    f.fail(where + "/componentType", "unknown componentType " + std::to_string(acc.component_type));
  if (!a.contains("type") || !a["type"].is_string()) f.fail(where, "'type' is required");
  acc.components = components_of(a["type"].get<std::string>());
  if (acc.components == 0)
    f.fail(where + "/type", "unknown accessor type '" + a["type"].get<std::string>() + "'");
  acc.normalized = f.boolean(a, "normalized", where);
  if (a.contains("sparse")) {
    const std::string sw = where + "/sparse";
    parse_sparse(d, f, f.object(a["sparse"], sw), sw, acc);
    if (acc.sparse_count > acc.count)
      f.fail(sw + "/count", "sparse count " + std::to_string(acc.sparse_count) +
                                " is more than the accessor's count " + std::to_string(acc.count));
  }
  check_declared_count(d, f, acc, where);
  return acc;
}

void load_accessors(Document& d, const Fields& f) {
  const json& accessors = f.array(d.doc, "accessors", "");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const std::string where = pointer("accessors", i);
    d.accessors.push_back(parse_accessor(d, f, f.object(accessors[i], where), where));
  }
}

void check_accessor(const Document& d, const Fields& f, int index, const std::string& where) {
  if (index >= 0 && static_cast<std::size_t>(index) >= d.accessors.size())
    f.fail(where, "accessor " + std::to_string(index) + " does not exist");
}

Primitive parse_primitive(const Document& d, const Fields& f, const json& prim,
                          const std::string& pw) {
  Primitive primitive;
  if (!prim.contains("attributes")) f.fail(pw, "'attributes' is required");
  for (const auto& [key, value] : f.object(prim["attributes"], pw + "/attributes").items()) {
    int index = f.index_value(value, pw + "/attributes/" + key);
    check_accessor(d, f, index, pw + "/attributes/" + key);
    primitive.attributes.emplace_back(key, index);
  }
  primitive.indices = f.index(prim, "indices", pw);
  check_accessor(d, f, primitive.indices, pw + "/indices");
  primitive.mode = static_cast<int>(f.size(prim, "mode", pw, kTriangles));
  primitive.compressed = prim.contains("extensions") && prim["extensions"].is_object() &&
                         prim["extensions"].contains("KHR_draco_mesh_compression");
  return primitive;
}

void load_meshes(Document& d, const Fields& f) {
  const json& meshes = f.array(d.doc, "meshes", "");
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::string where = pointer("meshes", m);
    const json& mesh = f.object(meshes[m], where);
    const json& prims = f.array(mesh, "primitives", where);
    std::vector<Primitive> out;
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const std::string pw = where + "/primitives/" + std::to_string(p);
      out.push_back(parse_primitive(d, f, f.object(prims[p], pw), pw));
    }
    d.meshes.push_back(std::move(out));
  }
}

// The node indices at parent[key] (an array), each below `node_count`.
std::vector<int> node_list(const Fields& f, const json& parent, const char* key,
                           const std::string& where, std::size_t node_count) {
  std::vector<int> out;
  const json& list = f.array(parent, key, where);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = where + "/" + key + "/" + std::to_string(k);
    int n = f.index_value(list[k], at);
    if (static_cast<std::size_t>(n) >= node_count)
      f.fail(at, "node " + std::to_string(n) + " does not exist");
    out.push_back(n);
  }
  return out;
}

// An accessor without a bufferView is zeros, then its sparse values, and nothing in the file bounds
// what its count would cost: at most max_elements_without_data. The accessors of a Draco
// primitive have no bufferView either, but their elements are the stream's, and decoding checks
// their counts against it: they have no such limit, so long as nothing else reads them (another
// primitive or a skin would read the zeros).
void check_counts_without_data(const Document& d, const Fields& f) {
  // Per accessor: 1 where a Draco primitive fills it, 2 where something else reads it (it wins).
  // The indices were checked to exist (check_accessor); -1 is none.
  std::vector<char> use(d.accessors.size(), 0);
  auto mark = [&](int index, char how) {
    if (index >= 0) use[index] = std::max(use[index], how);
  };
  for (const auto& primitives : d.meshes)
    for (const Primitive& p : primitives) {
      const char how = p.compressed ? 1 : 2;
      for (const auto& attribute : p.attributes) mark(attribute.second, how);
      mark(p.indices, how);
    }
  for (const Skin& skin : d.skins) mark(skin.inverse_bind_matrices, 2);
  for (std::size_t i = 0; i < d.accessors.size(); ++i) {
    const Accessor& acc = d.accessors[i];
    if (acc.buffer_view >= 0 || use[i] == 1 || acc.count <= max_elements_without_data) continue;
    f.fail(pointer("accessors", i) + "/count",
           "an accessor without a bufferView may have at most " +
               std::to_string(max_elements_without_data) + " elements, not " +
               std::to_string(acc.count));
  }
}

void load_skins(Document& d, const Fields& f, std::size_t node_count) {
  const json& skins = f.array(d.doc, "skins", "");
  for (std::size_t s = 0; s < skins.size(); ++s) {
    const std::string where = pointer("skins", s);
    const json& skin = f.object(skins[s], where);
    Skin out;
    out.name = f.string(skin, "name", where);
    out.inverse_bind_matrices = f.index(skin, "inverseBindMatrices", where);
    check_accessor(d, f, out.inverse_bind_matrices, where + "/inverseBindMatrices");
    out.joints = node_list(f, skin, "joints", where, node_count);
    d.skins.push_back(std::move(out));
  }
}

void load_nodes(Document& d, const Fields& f, const json& nodes) {
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const std::string where = pointer("nodes", n);
    const json& node = f.object(nodes[n], where);
    Node out;
    out.name = f.string(node, "name", where);
    out.mesh = f.index(node, "mesh", where);
    out.skin = f.index(node, "skin", where);
    if (out.mesh >= 0 && static_cast<std::size_t>(out.mesh) >= d.meshes.size())
      f.fail(where + "/mesh", "mesh " + std::to_string(out.mesh) + " does not exist");
    if (out.skin >= 0 && static_cast<std::size_t>(out.skin) >= d.skins.size())
      f.fail(where + "/skin", "skin " + std::to_string(out.skin) + " does not exist");
    out.children = node_list(f, node, "children", where, nodes.size());
    out.local = local_transform(f, node, where);
    d.nodes.push_back(std::move(out));
  }
}

}  // namespace

std::vector<std::vector<char>> skinned_triangle_flags(const Document& doc) {
  std::vector<std::vector<char>> read(doc.meshes.size());
  for (std::size_t m = 0; m < doc.meshes.size(); ++m) read[m].assign(doc.meshes[m].size(), 0);
  for (const Node& node : doc.nodes)
    for (std::size_t p = 0; node.mesh >= 0 && p < doc.meshes[node.mesh].size(); ++p)
      if (skinned_triangles(node, doc.meshes[node.mesh][p])) read[node.mesh][p] = 1;
  return read;
}

std::unique_ptr<Document> load_document(const std::string& path) {
  auto owner = std::make_unique<Document>();
  Document& d = *owner;
  d.path = path;
  d.file = std::make_unique<FileBytes>(path);
  const Fields f(path);
  const Container container = read_container(f, d.file->bytes());
  d.doc = parse_json(path, f, container.json_text, container.glb);
  load_buffers(d, f, container);
  load_buffer_views(d, f);
  load_accessors(d, f);
  load_meshes(d, f);
  // The nodes array is checked before the skins, which name nodes, are read.
  const json& nodes = f.array(d.doc, "nodes", "");
  load_skins(d, f, nodes.size());
  check_counts_without_data(d, f);
  load_nodes(d, f, nodes);
  return owner;
}

}  // namespace autorig::gltf_detail
