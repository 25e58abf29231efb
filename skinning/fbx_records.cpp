#include "skinning/fbx_records.h"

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
