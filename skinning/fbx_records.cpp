#include "skinning/fbx_records.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <utility>
#include <vector>

#include "framework/error.h"
#include "framework/input_limits.h"

namespace autorig::fbx_detail {

namespace {

std::uint64_t read_u64(std::string_view b, std::size_t at, std::size_t size) {
  std::uint64_t v = 0;
  if (at + size <= b.size()) std::memcpy(&v, b.data() + at, size);  // little-endian, as FBX is
  return v;
}

// A binary FBX's array properties (fdlib) declare their element count before their data, and
// Assimp allocates that many before it inflates or checks them: a 200 KB file declaring 2^32
// doubles took 4 GB. The records are walked first (walk_binary_fbx) and an array whose count
// its bytes cannot hold is refused: stored, count * size must not pass their length; deflated,
// 1032 times it (zlib's greatest ratio). A file whose records do not parse is left to Assimp,
// which says why.
class BinaryFbxArrays {
 public:
  BinaryFbxArrays(std::string_view bytes, const std::string& path) : b_(bytes), path_(path) {}

  void check() const {
    walk_binary_fbx(b_, [this](const BinaryRecord& r) {
      return properties(r.properties, r.properties_end, r.name);
    });
  }

 private:
  // Walks the properties in [at, end); false where they do not parse.
  bool properties(std::size_t at, std::size_t end, std::string_view node) const {
    while (at < end) {
      const char type = b_[at++];
      std::size_t size = 0;
      switch (type) {
        case 'C':
          size = 1;
          break;
        case 'Y':
          size = 2;
          break;
        case 'I':
        case 'F':
          size = 4;
          break;
        case 'D':
        case 'L':
          size = 8;
          break;
        case 'S':
        case 'R':
          size = 4 + read_u64(b_, at, 4);
          break;
        case 'b':
        case 'f':
        case 'i':
        case 'd':
        case 'l':
          size = 12 + read_u64(b_, at + 8, 4);
          if (at + size <= end) check_array(type, at, node);
          break;
        default:
          return false;
      }
      if (size > end - at) return false;
      at += size;
    }
    return true;
  }

  void check_array(char type, std::size_t at, std::string_view node) const {
    const std::uint64_t count = read_u64(b_, at, 4), encoding = read_u64(b_, at + 4, 4),
                        stored = read_u64(b_, at + 8, 4);
    const std::uint64_t element = type == 'b' ? 1 : type == 'f' || type == 'i' ? 4 : 8;
    const std::uint64_t bytes = count * element;
    const bool fits = encoding == 0 ? bytes <= stored : bytes <= 1032 * stored + 64;
    if (!fits)
      throw Error(path_, "byte " + std::to_string(at - 1),
                  "the FBX cannot be read: its array '" + valid_utf8(node) + "' declares " +
                      std::to_string(count) + " elements (" + std::to_string(bytes) +
                      " bytes) in " + std::to_string(stored) + (encoding == 0 ? "" : " deflated") +
                      " bytes, which cannot hold them");
  }

  std::string_view b_;
  const std::string& path_;
};

// The 1-based column of byte `at` on its line.
int column_at(std::string_view text, std::size_t at) {
  const std::size_t line_start = at == 0 ? 0 : text.rfind('\n', at - 1);
  return static_cast<int>(line_start == std::string_view::npos ? at + 1 : at - line_start);
}

// An ASCII FBX array ("Vertices: *18 { a: ... }") declares its element count, and Assimp reserves
// that many before it reads them: 12 bytes declaring *1800000000 took gigabytes. Each element takes
// a byte of the text at least, so a count beyond the bytes after it is refused (strings and ';'
// comments are skipped, as the text inside them is no count).
void check_ascii_array_counts(std::string_view text, const std::string& path) {
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '"' || c == ';') {
      const std::size_t end = text.find(c == '"' ? '"' : '\n', i + 1);
      if (end == std::string_view::npos) return;
      i = c == '"' ? end : end - 1;  // a comment's line end is counted by the next turn
    } else if (c == '*') {
      std::size_t j = i + 1;
      std::uint64_t count = 0;  // stops growing past the file's size (no overflow)
      for (; j < text.size() && text[j] >= '0' && text[j] <= '9'; ++j)
        if (count <= text.size()) count = count * 10 + static_cast<std::uint64_t>(text[j] - '0');
      if (j == i + 1 || count <= text.size() - j) continue;
      throw Error(path, "",
                  "the FBX cannot be read: an array declares more elements (" +
                      std::string(text.substr(i, std::min<std::size_t>(j - i, 24))) +
                      ") than the rest of the file can hold",
                  line, column_at(text, i));
    }
  }
}

// The models of a file (id -> name) and its connections between two objects (child, parent).
struct Hierarchy {
  std::unordered_map<std::int64_t, std::string> models;
  std::vector<std::int64_t> order;  // the models' ids in file order
  std::vector<std::pair<std::int64_t, std::int64_t>> links;
};

std::string_view skip_blanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

// Reads an integer at the start of `s` (after blanks) and removes it and a following comma.
bool take_id(std::string_view& s, std::int64_t& id) {
  s = skip_blanks(s);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
  if (ec != std::errc()) return false;
  s.remove_prefix(static_cast<std::size_t>(end - s.data()));
  s = skip_blanks(s);
  if (!s.empty() && s.front() == ',') s.remove_prefix(1);
  return true;
}

// `Model: 300, "Model::hip", "LimbNode" {` and `C: "OO",310,300`, one a line; quoted text and
// comments elsewhere hold neither at a line's start.
Hierarchy ascii_hierarchy(std::string_view text) {
  Hierarchy h;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = skip_blanks(text.substr(at, end - at));
    at = end + 1;
    std::int64_t a = 0, b = 0;
    if (line.substr(0, 6) == "Model:") {
      line.remove_prefix(6);
      if (!take_id(line, a)) continue;
      line = skip_blanks(line);
      const std::size_t close = line.find('"', 1);
      std::string_view name =
          line.size() > 1 && line.front() == '"' && close != std::string_view::npos
              ? line.substr(1, close - 1)
              : std::string_view();
      if (name.substr(0, 7) == "Model::") name.remove_prefix(7);
      if (!h.models.contains(a)) h.order.push_back(a);
      h.models[a] = name.empty() ? std::to_string(a) : valid_utf8(name);
    } else if (line.substr(0, 2) == "C:") {
      line = skip_blanks(line.substr(2));
      if (line.substr(0, 5) != "\"OO\"," && line.substr(0, 5) != "\"OP\",") continue;
      line.remove_prefix(5);
      if (take_id(line, a) && take_id(line, b)) h.links.emplace_back(a, b);
    }
  }
  return h;
}

// A binary record's first properties: an 'L' id, or an 'S' string.
bool binary_id(std::string_view b, std::size_t& at, std::size_t end, std::int64_t& id) {
  if (at + 9 > end || b[at] != 'L') return false;
  id = static_cast<std::int64_t>(read_u64(b, at + 1, 8));
  at += 9;
  return true;
}
bool binary_string(std::string_view b, std::size_t& at, std::size_t end, std::string_view& s) {
  if (at + 5 > end || b[at] != 'S') return false;
  const std::size_t size = read_u64(b, at + 1, 4);
  if (size > end - at - 5) return false;
  s = b.substr(at + 5, size);
  at += 5 + size;
  return true;
}

Hierarchy binary_hierarchy(std::string_view bytes) {
  Hierarchy h;
  walk_binary_fbx(bytes, [&](const BinaryRecord& r) {
    std::size_t at = r.properties;
    std::int64_t a = 0, b = 0;
    std::string_view s;
    if (r.name == "Model" && r.parent == "Objects" && binary_id(bytes, at, r.properties_end, a)) {
      // "hip\0\1Model": the name, then the class after a \0\1 separator
      const bool named = binary_string(bytes, at, r.properties_end, s);
      if (!h.models.contains(a)) h.order.push_back(a);
      h.models[a] = named ? valid_utf8(s.substr(0, s.find('\0'))) : std::to_string(a);
    } else if (r.name == "C" && r.parent == "Connections" &&
               binary_string(bytes, at, r.properties_end, s) && (s == "OO" || s == "OP") &&
               binary_id(bytes, at, r.properties_end, a) &&
               binary_id(bytes, at, r.properties_end, b)) {
      h.links.emplace_back(a, b);
    }
    return true;
  });
  return h;
}

// The models of a cycle of Model-to-Model connections, each under the next and the last under the
// first, or none: a depth-first walk up from each model (in file order) through its parents,
// without recursion (a hierarchy can be as deep as the file is long).
std::vector<std::int64_t> model_cycle(const Hierarchy& h) {
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> parents;
  for (const auto& [child, parent] : h.links)
    if (h.models.contains(child) && h.models.contains(parent)) parents[child].push_back(parent);
  enum : char { unseen, on_path, done };
  std::unordered_map<std::int64_t, char> state;
  for (const std::int64_t start : h.order) {
    if (state[start] != unseen) continue;
    std::vector<std::pair<std::int64_t, std::size_t>> path{{start, 0}};
    state[start] = on_path;
    while (!path.empty()) {
      auto& [node, next] = path.back();
      const std::vector<std::int64_t>& up = parents[node];
      if (next == up.size()) {
        state[node] = done;
        path.pop_back();
        continue;
      }
      const std::int64_t parent = up[next++];
      if (state[parent] == on_path) {
        std::vector<std::int64_t> cycle;
        std::size_t i = path.size();
        while (i-- > 0 && path[i].first != parent) cycle.push_back(path[i].first);
        cycle.push_back(parent);
        return {cycle.rbegin(), cycle.rend()};
      }
      if (state[parent] == unseen) {
        state[parent] = on_path;
        path.emplace_back(parent, 0);
      }
    }
  }
  return {};
}

}  // namespace

void walk_binary_fbx(std::string_view b, const std::function<bool(const BinaryRecord&)>& visit) {
  const bool wide = read_u64(b, 23, 4) >= 7500;  // FBX 7.5 has 64-bit record headers
  const std::size_t header = wide ? 25 : 13, field = wide ? 8 : 4;
  std::vector<std::pair<std::uint64_t, std::string_view>> open;  // end offsets and names
  for (std::size_t at = 27; at + header <= b.size();) {
    const std::uint64_t end = read_u64(b, at, field);
    const std::uint64_t list = read_u64(b, at + 2 * field, field);
    if (end == 0) {  // a null record closes the innermost record's children, or the file
      if (open.empty()) return;
      open.pop_back();
      at += header;
      continue;
    }
    const std::size_t name = static_cast<unsigned char>(b[at + header - 1]);
    const std::size_t first = at + header + name;
    if (end > b.size() || end <= at || first > end || list > end - first) return;
    const BinaryRecord record{b.substr(at + header, name),
                              open.empty() ? std::string_view() : open.back().second, first,
                              first + list};
    if (!visit(record)) return;
    if (end > first + list) open.emplace_back(end, record.name);
    at = first + list;
  }
}

void refuse_oversized_arrays(std::string_view bytes, bool binary, const std::string& path) {
  if (binary)
    BinaryFbxArrays(bytes, path).check();
  else
    check_ascii_array_counts(bytes, path);
}

void refuse_model_cycles(std::string_view bytes, bool binary, const std::string& path) {
  const Hierarchy h = binary ? binary_hierarchy(bytes) : ascii_hierarchy(bytes);
  const std::vector<std::int64_t> cycle = model_cycle(h);
  if (cycle.empty()) return;
  std::string list;
  for (std::int64_t id : cycle)
    list += (list.empty() ? "'" : ", '") + h.models.at(id) + "' (" + std::to_string(id) + ")";
  throw Error(path, "Connections",
              "the FBX cannot be read: its models are connected in a cycle, each under the next "
              "and the last under the first (" +
                  list + "): a model cannot be under its own child");
}

}  // namespace autorig::fbx_detail
