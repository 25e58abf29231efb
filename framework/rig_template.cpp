#include "framework/rig_template.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "framework/error.h"
#include "framework/registry.h"

namespace autorig {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string join_keys(const std::vector<std::string>& keys) {
  return fmt::format("{}", fmt::join(keys, ", "));
}

void reject_unknown_keys(const json& object, const std::vector<std::string>& known,
                         const std::string& file, const std::string& pointer,
                         const std::string& what) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string hint = closest(key, known);
    throw Error(
        file, pointer + "/" + key,
        fmt::format("unknown key '{}' in {}{}; expected one of: {}", key, what,
                    hint.empty() ? "" : " (did you mean '" + hint + "'?)", join_keys(known)));
  }
}

const std::string& expect_string(const json& v, const std::string& file, const std::string& pointer,
                                 const std::string& what) {
  if (!v.is_string())
    throw Error(file, pointer, fmt::format("expected {} (a string), got {}", what, v.dump()));
  return v.get_ref<const std::string&>();
}

void parse_naming(const json& v, const std::string& file, Naming& naming) {
  const std::string at = "/naming";
  if (!v.is_object())
    throw Error(file, at, "expected an object {\"pattern\", \"sides\", \"end\", \"padding\"}");
  reject_unknown_keys(v, {"pattern", "sides", "end", "padding"}, file, at, "naming");
  if (v.contains("pattern")) {
    std::string pattern = expect_string(v["pattern"], file, at + "/pattern", "a naming pattern");
    if (pattern.size() > max_name_bytes)
      throw Error(file, at + "/pattern",
                  fmt::format("the naming pattern is {} bytes long; a pattern is at most {}",
                              pattern.size(), max_name_bytes));
    // Each '{' with a '}' after it opens a field that runs to that '}' (a plain scan, linear in
    // the pattern's length: std::regex recursed once a character and overflowed on long ones).
    for (std::size_t open = pattern.find('{'); open != std::string::npos;) {
      const std::size_t close = pattern.find('}', open + 1);
      if (close == std::string::npos) break;
      std::string name = pattern.substr(open + 1, close - open - 1);
      open = pattern.find('{', close + 1);
      if (name != "name" && name != "side" && name != "index")
        throw Error(file, at + "/pattern",
                    fmt::format("unknown field '{{{}}}' in the naming pattern; the fields are "
                                "{{name}}, {{side}} and {{index}}",
                                name));
    }
    for (const char* needed : {"{name}", "{index}"})
      if (pattern.find(needed) == std::string::npos)
        throw Error(file, at + "/pattern",
                    fmt::format("the naming pattern '{}' lacks {}: without it joints of one module "
                                "would share a name",
                                pattern, needed));
    naming.pattern = pattern;
  }
  if (v.contains("sides")) {
    const json& sides = v["sides"];
    if (!sides.is_object())
      throw Error(file, at + "/sides", "expected {\"left\": ..., \"right\": ..., \"center\": ...}");
    reject_unknown_keys(sides, {"left", "right", "center"}, file, at + "/sides", "naming sides");
    const char* names[] = {"left", "right", "center"};
    for (int s = 0; s < 3; ++s)
      if (sides.contains(names[s]))
        naming.side_labels[s] =
            expect_string(sides[names[s]], file, at + "/sides/" + names[s], "a side label");
    if (naming.side_labels[0] == naming.side_labels[1])
      throw Error(file, at + "/sides",
                  "the left and right labels must differ, or mirrored joints would share names");
  }
  if (v.contains("end")) {
    naming.end_label = expect_string(v["end"], file, at + "/end", "the end joint's label");
    if (naming.end_label.empty()) throw Error(file, at + "/end", "expected a non-empty end label");
  }
  if (v.contains("padding")) {
    const json& p = v["padding"];
    if (!p.is_number_integer() || p.get<int>() < 0 || p.get<int>() > 6)
      throw Error(file, at + "/padding", "expected an integer from 0 to 6, got " + p.dump());
    naming.padding = p.get<int>();
  }
}

void parse_orientation(const json& v, const std::string& file, AxisConvention& axes,
                       const std::string& at = "/orientation") {
  if (!v.is_object()) throw Error(file, at, "expected an object {\"aim\", \"up\", \"up_vector\"}");
  reject_unknown_keys(v, {"aim", "up", "up_vector"}, file, at, "orientation");
  auto axis = [&](const char* key, int& a, bool& neg) {
    if (!v.contains(key)) return;
    std::string t = expect_string(v[key], file, at + "/" + key, "an axis");
    if (!AxisConvention::parse_axis(t, a, neg))
      throw Error(file, at + "/" + key, "expected one of x, y, z, -x, -y, -z, got \"" + t + "\"");
  };
  axis("aim", axes.aim, axes.aim_negative);
  axis("up", axes.up, axes.up_negative);
  if (axes.aim == axes.up) throw Error(file, at, "the aim and up axes must be different axes");
  if (v.contains("up_vector")) {
    Vec3 up = read_point(v["up_vector"], file, at + "/up_vector");
    if (up.norm() < 1e-12) throw Error(file, at + "/up_vector", "expected a non-zero direction");
    axes.up_vector = up.normalized();
  }
}

const std::vector<std::string> kModuleKeys = {
    "type", "name", "side", "parent", "mirror", "guides", "options", "orientation", "count"};

Side parse_side(const json& v, const std::string& file, const std::string& at) {
  std::string side = expect_string(v, file, at, "a side");
  if (side == "left") return Side::left;
  if (side == "right") return Side::right;
  if (side == "center") return Side::center;
  throw Error(file, at, "expected \"left\", \"right\" or \"center\", got \"" + side + "\"");
}

// "parent": a joint ID, "module.label", or {"module", "joint", "side"}.
void parse_parent(const json& v, const std::string& file, const std::string& at, ModuleSpec& spec) {
  if (v.is_string()) {
    spec.parent = v.get<std::string>();
    if (spec.parent.empty())
      throw Error(file, at, "expected a joint ID or \"module.joint\", got an empty string");
    return;
  }
  if (!v.is_object())
    throw Error(file, at,
                "expected a parent: a joint ID, \"module.joint\" or {\"module\": ..., \"joint\": "
                "...}, got " +
                    v.dump());
  reject_unknown_keys(v, {"module", "joint", "side"}, file, at, "a parent");
  if (!v.contains("module"))
    throw Error(file, at, "a parent object needs \"module\": the name of the module to hang from");
  spec.parent_ref.module = expect_string(v["module"], file, at + "/module", "a module name");
  if (spec.parent_ref.module.empty())
    throw Error(file, at + "/module", "expected a module name, got an empty string");
  if (v.contains("joint")) {
    spec.parent_ref.joint = expect_string(v["joint"], file, at + "/joint", "a joint label");
    if (spec.parent_ref.joint.empty())
      throw Error(file, at + "/joint", "expected a joint label, got an empty string");
  }
  if (v.contains("side")) spec.parent_ref.side = parse_side(v["side"], file, at + "/side");
}

// "count" and "guides" (a list of guides objects, one per copy, when there is a count).
void parse_count_and_guides(const json& m, const std::string& file, const std::string& at,
                            ModuleSpec& spec) {
  int count = 0;
  if (m.contains("count")) {
    const json& c = m["count"];
    if (!c.is_number_integer() || c.get<long long>() < 1 || c.get<long long>() > kMaxCopies)
      throw Error(
          file, at + "/count",
          fmt::format("expected a number of copies from 1 to {}, got {}", kMaxCopies, c.dump()));
    count = c.get<int>();
    spec.copy_count = count;  // expanded into copies by the caller
  }
  if (!m.contains("guides")) return;
  const json& g = m["guides"];
  if (g.is_array()) {
    if (count == 0)
      throw Error(file, at + "/guides",
                  "a list of guides objects is for a module with a \"count\" (one per copy); "
                  "give this module one guides object");
    if (static_cast<int>(g.size()) != count)
      throw Error(file, at + "/guides",
                  fmt::format("the module has \"count\": {} but {} guides objects; give one per "
                              "copy, or one object for all",
                              count, g.size()));
    for (std::size_t k = 0; k < g.size(); ++k)
      if (!g[k].is_object())
        throw Error(file, at + "/guides/" + std::to_string(k), "expected a guides object");
  } else if (!g.is_object()) {
    throw Error(file, at + "/guides", "expected a guides object");
  }
  spec.guides = g;
}

// A module written with "count": N becomes N modules NAME1 ... NAMEN, each with its own guides
// when the guides are a list.
std::vector<ModuleSpec> expand_copies(ModuleSpec spec) {
  if (spec.copy_count == 0) return {std::move(spec)};
  std::vector<ModuleSpec> out;
  for (int k = 1; k <= spec.copy_count; ++k) {
    ModuleSpec copy = spec;
    copy.group = spec.name;
    copy.copy = k;
    copy.name = spec.name + std::to_string(k);
    if (spec.guides.is_array()) {
      copy.guides = spec.guides[static_cast<std::size_t>(k - 1)];
      copy.guides_pointer = spec.pointer + "/guides/" + std::to_string(k - 1);
    }
    out.push_back(std::move(copy));
  }
  return out;
}

ModuleSpec parse_module(const json& m, const std::string& file, const std::string& at,
                        const AxisConvention& template_axes) {
  if (!m.is_object()) throw Error(file, at, "expected a module object with \"type\" and \"name\"");
  if (!m.contains("type"))
    throw Error(file, at, "a module needs a \"type\" (see `autorig modules`)");
  ModuleSpec spec;
  spec.file = file;
  spec.pointer = at;
  spec.type = expect_string(m["type"], file, at + "/type", "a module type");
  const ModuleType& type = ModuleRegistry::instance().get(spec.type, file, at + "/type");
  if (!m.contains("name")) throw Error(file, at, "a module needs a \"name\"");
  spec.name = expect_string(m["name"], file, at + "/name", "a module name");
  if (spec.name.size() > max_name_bytes)
    throw Error(file, at + "/name",
                fmt::format("the module name is {} bytes long; a name is at most {}",
                            spec.name.size(), max_name_bytes));
  // [A-Za-z][A-Za-z0-9_]*, ASCII only, scanned by hand (std::regex recursed once a character).
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  auto name_character = [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == '_'; };
  if (spec.name.empty() || !letter(spec.name[0]) ||
      !std::all_of(spec.name.begin(), spec.name.end(), name_character))
    throw Error(
        file, at + "/name",
        "expected a name of letters, digits and underscores starting with a letter, got \"" +
            spec.name + "\"");
  if (m.contains("side")) spec.side = parse_side(m["side"], file, at + "/side");
  if (m.contains("parent")) parse_parent(m["parent"], file, at + "/parent", spec);
  if (m.contains("mirror")) {
    if (!m["mirror"].is_boolean())
      throw Error(file, at + "/mirror", "expected true or false, got " + m["mirror"].dump());
    spec.mirror = m["mirror"].get<bool>();
  }
  parse_count_and_guides(m, file, at, spec);
  if (m.contains("orientation")) {
    AxisConvention axes = template_axes;
    parse_orientation(m["orientation"], file, axes, at + "/orientation");
    spec.axes = axes;
  }
  std::map<std::string, json> given;
  std::map<std::string, std::string> pointers;
  std::vector<std::string> known = kModuleKeys;
  for (const auto& o : type.options) known.push_back(o.name);
  for (const auto& [key, value] : m.items()) {
    if (std::find(kModuleKeys.begin(), kModuleKeys.end(), key) != kModuleKeys.end()) continue;
    const std::string& name = key;  // clang 14 cannot capture a structured binding in a lambda
    bool is_option = std::any_of(type.options.begin(), type.options.end(),
                                 [&](const OptionSpec& o) { return o.name == name; });
    if (!is_option) {
      std::string hint = closest(key, known);
      throw Error(file, at + "/" + key,
                  fmt::format("'{}' is neither a module key nor an option of module type '{}'{}; "
                              "expected one of: {}",
                              key, spec.type, hint.empty() ? "" : " (did you mean '" + hint + "'?)",
                              join_keys(known)));
    }
    given[key] = value;
    pointers[key] = at + "/" + key;
  }
  if (m.contains("options")) {
    const json& options = m["options"];
    if (!options.is_object())
      throw Error(file, at + "/options", "expected an object of option values");
    for (const auto& [key, value] : options.items()) {
      if (given.count(key))
        throw Error(file, at + "/options/" + key,
                    "option '" + key + "' is given twice, here and at " + pointers[key]);
      given[key] = value;
      pointers[key] = at + "/options/" + key;
    }
  }
  spec.options = parse_options(type.options, given, pointers, file, at, spec.type);
  return spec;
}

// The modules as written: a module with the name and side of an extended template's module
// replaces it where it stood (all its copies, for a module with a count); any other is added.
void add_modules(const json& modules, const std::string& file, RigTemplate& t) {
  auto key_of = [](const ModuleSpec& m) {
    return (m.group.empty() ? m.name : m.group) + "/" + side_name(m.side);
  };
  std::size_t inherited = t.modules.size();
  for (std::size_t i = 0; i < modules.size(); ++i) {
    std::vector<ModuleSpec> copies =
        expand_copies(parse_module(modules[i], file, "/modules/" + std::to_string(i), t.axes));
    const std::string key = key_of(copies.front());
    auto end = t.modules.begin() + static_cast<std::ptrdiff_t>(inherited);
    auto matches = [&](const ModuleSpec& m) { return key_of(m) == key; };
    auto same = std::find_if(t.modules.begin(), end, matches);
    if (same == end) {
      for (ModuleSpec& copy : copies) t.modules.push_back(std::move(copy));
      continue;
    }
    // Replaces the extended template's module (or all its copies) in place.
    auto at = same - t.modules.begin();
    auto kept = std::remove_if(same, end, matches);
    auto removed = end - kept;
    t.modules.erase(kept, end);
    t.modules.insert(t.modules.begin() + at, std::make_move_iterator(copies.begin()),
                     std::make_move_iterator(copies.end()));
    inherited = inherited - static_cast<std::size_t>(removed) + copies.size();
  }
}

RigTemplate load_template_impl(const json& j, const std::string& file,
                               std::vector<std::string>& stack) {
  if (!j.is_object())
    throw Error(file, "", "expected a rig template object {\"name\", \"modules\": [...]}");
  reject_unknown_keys(
      j,
      {"$schema", "name", "description", "extends", "remove", "naming", "orientation", "modules"},
      file, "", "a rig template");
  RigTemplate t;
  if (j.contains("extends")) {
    std::string base =
        expect_string(j["extends"], file, "/extends", "the path of the template to extend");
    fs::path path = fs::path(file).parent_path() / base;
    std::string resolved = path.lexically_normal().string();
    std::error_code ec;
    std::string canonical = fs::weakly_canonical(path, ec).string();
    if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
      std::vector<std::string> names;
      for (const std::string& s : stack) names.push_back(fs::path(s).filename().string());
      names.push_back(fs::path(canonical).filename().string());
      throw Error(file, "/extends", fmt::format("extends cycle: {}", fmt::join(names, " -> ")));
    }
    if (!fs::is_regular_file(path, ec))
      throw Error(
          file, "/extends",
          fmt::format("cannot read the extended template '{}' (looked for {})", base, resolved));
    stack.push_back(canonical);
    t = load_template_impl(read_json_file(resolved), resolved, stack);
    stack.pop_back();
  }
  t.file = file;
  if (j.contains("name")) t.name = expect_string(j["name"], file, "/name", "the rig's name");
  if (t.name.empty()) t.name = fs::path(file).stem().string();
  if (j.contains("naming")) parse_naming(j["naming"], file, t.naming);
  if (j.contains("orientation")) parse_orientation(j["orientation"], file, t.axes);

  if (j.contains("remove")) {
    if (!j.contains("extends"))
      throw Error(file, "/remove",
                  "\"remove\" drops modules of an extended template; this template extends none");
    const json& remove = j["remove"];
    if (!remove.is_array()) throw Error(file, "/remove", "expected a list of module names");
    for (std::size_t i = 0; i < remove.size(); ++i) {
      std::string name =
          expect_string(remove[i], file, "/remove/" + std::to_string(i), "a module name");
      auto before = t.modules.size();
      t.modules.erase(
          std::remove_if(t.modules.begin(), t.modules.end(),
                         [&](const ModuleSpec& m) { return m.name == name || m.group == name; }),
          t.modules.end());
      if (t.modules.size() == before)
        throw Error(file, "/remove/" + std::to_string(i),
                    "the extended template has no module named '" + name + "'");
    }
  }
  if (!j.contains("modules")) {
    if (!j.contains("extends")) throw Error(file, "", "a rig template needs \"modules\": [...]");
    return t;
  }
  const json& modules = j["modules"];
  if (!modules.is_array()) throw Error(file, "/modules", "expected a list of modules");
  add_modules(modules, file, t);
  return t;
}

}  // namespace

RigTemplate load_template_json(const json& j, const std::string& file) {
  std::error_code ec;
  std::vector<std::string> stack = {fs::weakly_canonical(fs::path(file), ec).string()};
  return load_template_impl(j, file, stack);
}

RigTemplate load_template(const std::string& path) {
  return load_template_json(read_json_file(path), path);
}

GuideFile load_guides_json(const json& j, const std::string& file) {
  if (!j.is_object())
    throw Error(file, "", "expected a guides object {\"joints\": {...}, \"modules\": {...}}");
  GuideFile g;
  g.file = file;
  bool structured = j.contains("joints") || j.contains("modules");
  if (!structured) {
    // The plain form: joint ID -> position.
    g.joints_pointer = "";
    for (const auto& [key, value] : j.items())
      if (key != "$schema") g.joints[key] = value;
    return g;
  }
  reject_unknown_keys(j, {"$schema", "name", "description", "joints", "modules"}, file, "",
                      "a guides file");
  if (j.contains("joints")) {
    if (!j["joints"].is_object())
      throw Error(file, "/joints", "expected an object of joint ID -> [x, y, z]");
    g.joints = j["joints"];
  }
  if (j.contains("modules")) {
    if (!j["modules"].is_object())
      throw Error(file, "/modules", "expected an object of module name -> guides");
    g.modules = j["modules"];
  }
  return g;
}

GuideFile load_guides(const std::string& path) {
  return load_guides_json(read_json_file(path), path);
}

}  // namespace autorig
