// Guides: where joints go. Two forms, in a template's module or in a separate guides file:
// - one position per joint ("joints": {"<label or ID>": [x, y, z]});
// - for a chain of any length, "start" and "end", or a polyline "points", that the chain's joints
//   are spread along by arc length (the first joint at the start, the last at the end).
// A per-joint position always wins over a spread one.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/math.h"

namespace autorig {

// Where a guide was given: a file (the template or the guides file) and a JSON pointer in it.
struct GuidePlace {
  std::string file, pointer;
};

// A line to spread a chain along: two or more points.
struct GuideLine {
  std::vector<Vec3> points;
  GuidePlace place;  // where it was given, for errors
};

// Spreads `count` joints along a polyline by arc length: joint 0 at the first point, joint
// count-1 at the last. With as many points as joints, the points are returned as given.
std::vector<Vec3> spread_along(const std::vector<Vec3>& polyline, std::size_t count);

// Reads [x, y, z] at `pointer`; throws Error unless it is three finite numbers.
Vec3 read_point(const nlohmann::json& value, const std::string& file, const std::string& pointer);

// The guides of one module instance, gathered from the template and the guides file.
struct ModuleGuides {
  // For errors about the module's guides as a whole: the last file that gave it guides (the
  // guides file's entry wins over the template's), and the module's guides object in it.
  std::string file;
  std::string pointer;
  std::map<std::string, GuideLine> lines;  // key "" = the main chain; else a chain or part key
  std::map<std::string, Vec3> points;      // single-point guides by key ("eye", "cog", ...)
  std::map<std::string, GuidePlace> point_places;     // where each single-point guide came from
  std::map<std::string, Vec3> joints;                 // per-joint positions by joint ID
  std::map<std::string, std::string> joint_pointers;  // where each per-joint position came from

  std::optional<Vec3> joint(const std::string& id) const;
  std::optional<Vec3> point(const std::string& key) const;
  const GuideLine* line(const std::string& key) const;

  // Positions of a chain's joints `ids`: per-joint guides win, the rest are spread along the line
  // of `key`. Throws Error naming the first joint that nothing places.
  std::vector<Vec3> chain(const std::string& key, const std::vector<std::string>& ids) const;
  // Throws the Error for a joint that nothing places: "expected `expected` or a position for the
  // joint under "joints"".
  [[noreturn]] void nothing_places(const std::string& id, const std::string& expected) const;
};

// Parses one guides object: {"start", "end"} | {"points"} for the main chain, "joints" (by label
// or ID; `label_to_id` maps each usable label, and each ID, to the joint's ID), and any other key
// holding a line object or a point. Adds into `out`; later calls override earlier ones, and a call
// with guides makes `file` and `pointer` the place that errors about the module's guides name.
void parse_guides(const nlohmann::json& guides, const std::string& file, const std::string& pointer,
                  const std::map<std::string, std::string>& label_to_id, ModuleGuides& out);

}  // namespace autorig
