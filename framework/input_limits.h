// The limits on what autorig reads (docs/architecture.md, "Input limits"), and the checks and
// repairs that every reader shares. Going past a limit is an Error (exit code 2), never a crash,
// a stall or an allocation the input does not warrant.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace autorig {

// Arrays and objects nested in a JSON input (a template, guides, overrides, a glTF): the formats
// need 6 levels or so, glTF extras a few more.
constexpr int max_json_depth = 128;
// Bytes in a name: a module's, a joint's, a bone's or a glTF node's that becomes a joint, and a
// naming pattern. NAME_MAX, so a joint's name can always be a file's.
constexpr std::size_t max_name_bytes = 255;
// Bytes in a file path, and in one of its folder or file names (PATH_MAX - 1 and NAME_MAX).
constexpr std::size_t max_path_bytes = 4095;
constexpr std::size_t max_path_component_bytes = 255;
// Vertices and triangles of a skinned glTF's or FBX's meshes, all their pieces together (a mesh
// drawn by several nodes counts each time): far beyond any character, and a bound on the memory
// a small file that draws one mesh many times can ask for.
constexpr std::size_t max_mesh_vertices = std::size_t{1} << 26;
constexpr std::size_t max_mesh_triangles = std::size_t{1} << 26;

// Joints of a rig built from a template: a hundred times a detailed character's (a face rig has a
// few hundred), and a bound on what a small template asks for (a count of 64 copies of a chain of
// 1,000 joints takes 64,000 joints, from a few lines).
constexpr std::size_t max_rig_joints = 100000;

// Throws an Error naming `path` when it is longer than max_path_bytes or one of its folder or
// file names is longer than max_path_component_bytes (the system would refuse it with a less
// clear "File name too long", or a "does not exist").
void check_path_length(const std::string& path);

// `path` as an error names it: whole, or when it is longer than max_path_bytes its first 60 bytes
// (made valid UTF-8) and "...".
std::string shortened_path(const std::string& path);

// `text` with each byte that is not part of a well-formed UTF-8 sequence (a stray byte, a
// truncated or overlong sequence, a surrogate) replaced by U+FFFD, so that a name read from a
// binary format can go into JSON and glTF outputs. Valid text comes back unchanged.
std::string valid_utf8(std::string_view text);

}  // namespace autorig
