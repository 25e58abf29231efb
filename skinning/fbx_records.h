// Internal to skinning/ (fbx_read.cpp): what is checked in an FBX's bytes before Assimp reads
// them, where Assimp would crash or allocate past what the file warrants.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace autorig::fbx_detail {

// One record (node) of a binary FBX: its name, its parent record's name ("" at the top) and the
// byte range of its properties.
struct BinaryRecord {
  std::string_view name;
  std::string_view parent;
  std::size_t properties = 0;
  std::size_t properties_end = 0;
};

// Calls `visit` on every record of a binary FBX (`bytes` starts with its magic), parents before
// their children, in file order (the layout Blender and Assimp document: each record's end offset,
// property count and length, name, properties, then its children ended by a null record; 64-bit
// offsets from version 7500). Stops where a record does not parse, or where `visit` returns
// false: a file whose records do not parse is left to Assimp, which says why.
void walk_binary_fbx(std::string_view bytes, const std::function<bool(const BinaryRecord&)>& visit);

// Assimp allocates the element count an FBX array declares before it reads the elements: a small
// file declaring billions took gigabytes. Each array's count is checked here against the bytes
// that could hold it (binary: its stored or deflated bytes; ASCII: the rest of the text), and an
// array that cannot hold its count is refused with an Error naming `path`. `binary`: the file
// opens with the binary FBX magic.
void refuse_oversized_arrays(std::string_view bytes, bool binary, const std::string& path);

// Assimp's FBX converter walks the model hierarchy recursively, through every "OO" connection of
// a Model to a Model: a Model connected under itself, directly or through its own children,
// recurses until the stack overflows. The Models and their connections are read here first
// (ASCII `Model: ID, ...` and `C: "OO",CHILD,PARENT`; binary the same records under Objects and
// Connections) and a cycle is refused with an Error naming `path` and the models in it.
void refuse_model_cycles(std::string_view bytes, bool binary, const std::string& path);

}  // namespace autorig::fbx_detail
