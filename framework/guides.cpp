#include "framework/guides.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "framework/error.h"
#include "framework/naming.h"
#include "framework/options.h"

namespace autorig {

using nlohmann::json;

std::vector<Vec3> spread_along(const std::vector<Vec3>& polyline, std::size_t count) {
  std::vector<Vec3> out;
  if (count == 0 || polyline.empty()) return out;
  if (polyline.size() == count) return polyline;
  if (count == 1) return {polyline.front()};
  std::vector<double> cumulative(polyline.size(), 0.0);
  for (std::size_t i = 1; i < polyline.size(); ++i)
    cumulative[i] = cumulative[i - 1] + (polyline[i] - polyline[i - 1]).norm();
  double total = cumulative.back();
  out.reserve(count);
  std::size_t segment = 1;
  for (std::size_t k = 0; k < count; ++k) {
    double t = static_cast<double>(k) / static_cast<double>(count - 1);
    if (total <= 0.0 || polyline.size() == 1) {
      // A degenerate line: fall back to spreading by point index.
      double f = t * static_cast<double>(polyline.size() - 1);
      auto i = std::min(static_cast<std::size_t>(f), polyline.size() - 1);
      out.push_back(polyline[i]);
      continue;
    }
    double s = t * total;
    while (segment + 1 < polyline.size() && cumulative[segment] < s) ++segment;
    double length = cumulative[segment] - cumulative[segment - 1];
    double u = length > 0 ? (s - cumulative[segment - 1]) / length : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    if (k + 1 == count) u = 1.0;
    out.push_back(polyline[segment - 1] + u * (polyline[segment] - polyline[segment - 1]));
  }
  return out;
}

// JSON has no NaN: a script's NaN arrives as null (or a too-large literal fails to parse), and
// read_point rejects anything but three finite numbers.
Vec3 read_point(const json& value, const std::string& file, const std::string& pointer) {
  auto fail = [&](const std::string& got) {
    throw Error(file, pointer, "expected a position [x, y, z] of three finite numbers, got " + got);
  };
  if (!value.is_array() || value.size() != 3) fail(value.dump());
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    const json& c = value[i];
    if (!c.is_number()) fail(value.dump());
    p[i] = c.get<double>();
    if (!std::isfinite(p[i])) fail(value.dump());
  }
  return p;
}

namespace {

bool is_point(const json& v) {
  return v.is_array() && v.size() == 3 && !v[0].is_array();
}

GuideLine read_line(const json& v, const std::string& file, const std::string& pointer) {
  GuideLine line;
  line.place = {file, pointer};
  bool has_points = v.contains("points"), has_start = v.contains("start"),
       has_end = v.contains("end");
  if (has_points && (has_start || has_end))
    throw Error(file, pointer, "give either \"points\" or \"start\" and \"end\", not both");
  if (has_points) {
    const json& pts = v["points"];
    if (!pts.is_array() || pts.size() < 2)
      throw Error(file, pointer + "/points", "expected a list of at least two positions");
    for (std::size_t i = 0; i < pts.size(); ++i)
      line.points.push_back(read_point(pts[i], file, pointer + "/points/" + std::to_string(i)));
  } else if (has_start || has_end) {
    if (!has_start) throw Error(file, pointer, "\"end\" is given but \"start\" is missing");
    if (!has_end) throw Error(file, pointer, "\"start\" is given but \"end\" is missing");
    line.points.push_back(read_point(v["start"], file, pointer + "/start"));
    line.points.push_back(read_point(v["end"], file, pointer + "/end"));
  }
  return line;
}

}  // namespace

std::optional<Vec3> ModuleGuides::joint(const std::string& id) const {
  auto it = joints.find(id);
  if (it == joints.end()) return std::nullopt;
  return it->second;
}

std::optional<Vec3> ModuleGuides::point(const std::string& key) const {
  auto it = points.find(key);
  if (it == points.end()) return std::nullopt;
  return it->second;
}

const GuideLine* ModuleGuides::line(const std::string& key) const {
  auto it = lines.find(key);
  if (it == lines.end() || it->second.points.empty()) return nullptr;
  return &it->second;
}

std::vector<Vec3> ModuleGuides::chain(const std::string& key,
                                      const std::vector<std::string>& ids) const {
  std::vector<Vec3> out(ids.size(), Vec3::Zero());
  std::vector<Vec3> spread;
  if (const GuideLine* l = line(key)) spread = spread_along(l->points, ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (auto p = joint(ids[i])) {
      out[i] = *p;
    } else if (!spread.empty()) {
      out[i] = spread[i];
    } else {
      nothing_places(
          ids[i], key.empty()
                      ? std::string("guides \"start\" and \"end\" (or \"points\")")
                      : fmt::format("guides \"{}\": {{\"start\", \"end\"}} (or \"points\")", key));
    }
  }
  return out;
}

void ModuleGuides::nothing_places(const std::string& id, const std::string& expected) const {
  throw Error(file, pointer,
              fmt::format("nothing places joint '{}': expected {} or a position for the joint "
                          "under \"joints\"",
                          id, expected));
}

void parse_guides(const json& guides, const std::string& file, const std::string& pointer,
                  const std::map<std::string, std::string>& label_to_id, ModuleGuides& out) {
  if (guides.is_null()) return;
  if (!guides.is_object())
    throw Error(file, pointer,
                "expected a guides object ({\"start\", \"end\"}, \"points\" or \"joints\")");
  out.file = file;
  out.pointer = pointer;
  GuideLine main = read_line(guides, file, pointer);
  if (!main.points.empty()) out.lines[""] = main;
  for (const auto& [key, value] : guides.items()) {
    std::string where = pointer + "/" + key;
    if (key == "start" || key == "end" || key == "points") continue;
    if (key == "joints") {
      if (!value.is_object()) throw Error(file, where, "expected an object of joint -> [x, y, z]");
      for (const auto& [name, pos] : value.items()) {
        std::string jp = where + "/" + name;
        Vec3 p = read_point(pos, file, jp);
        auto it = label_to_id.find(name);
        std::string id;
        if (it != label_to_id.end()) {
          id = it->second;
        } else {
          for (const auto& [label, full] : label_to_id)
            if (full == name || same_index_label(label, name)) id = full;
        }
        if (id.empty()) {
          std::vector<std::string> keys, known;
          for (const auto& [label, full] : label_to_id) {
            keys.push_back(label);
            if (label == full) known.push_back(full);
          }
          std::string hint = closest(name, keys);
          throw Error(file, jp,
                      fmt::format("guide for an unknown joint '{}'{}; this module's joints are: {}",
                                  name, hint.empty() ? "" : " (did you mean '" + hint + "'?)",
                                  fmt::join(known, ", ")));
        }
        out.joints[id] = p;
        out.joint_pointers[id] = jp;
      }
      continue;
    }
    if (is_point(value)) {
      out.points[key] = read_point(value, file, where);
      out.point_places[key] = {file, where};
    } else if (value.is_object()) {
      GuideLine l = read_line(value, file, where);
      if (l.points.empty())
        throw Error(file, where,
                    "expected {\"start\", \"end\"} or {\"points\"} for guide '" + key + "'");
      out.lines[key] = l;
    } else {
      throw Error(
          file, where,
          "expected a position [x, y, z] or a line {\"start\", \"end\"} for guide '" + key + "'");
    }
  }
}

}  // namespace autorig
