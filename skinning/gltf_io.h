// Skinned glTF 2.0 (.gltf, .glb), in bind space: the vertices as stored, the
// joints at their bind positions (the inverse of their inverse bind matrices; for a skin without
// them, the joints' world transforms, see gltf_read.cpp). Where several skins
// share joints, each skin's meshes are brought into the first skin's space through a shared joint.
// The skeleton is the union of the skins' joints, with their node hierarchy and names; its chains
// come from the hierarchy (framework/chain.h). The file's own weights are kept only as an answer
// key for evaluation: nothing that re-skins reads them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/file_io.h"
#include "framework/rig.h"
#include "skinning/mesh.h"
#include "skinning/weights.h"

namespace autorig {

namespace gltf_detail {
struct GltfSource;  // gltf_source.h
}

struct SkinnedPrimitive {
  int node = -1, mesh = -1, primitive = -1, skin = -1;
  std::uint32_t first_vertex = 0, vertex_count = 0;  // its range in SkinnedFile::mesh
};

// Vertices of the answer key whose weights in the file could not be taken as they are.
struct BadWeights {
  std::vector<std::uint32_t> vertices;  // ascending
  std::string places;  // where they are: "accessor 4 (WEIGHTS_0 of /meshes/0/primitives/0)", ...
};

struct SkinnedFile {
  Mesh mesh;  // every skinned triangle primitive, node by node, in the file's order
  Rig rig;    // the skeleton (parents first) and its chains from the hierarchy
  std::vector<int> joint_node;  // glTF node of each skeleton joint
  Weights answer_key;           // the file's own weights by skeleton joint (for `eval` only)
  // The answer key's vertices whose weights did not sum to 1 in the file, with the sum they had:
  // the referee skins with the weights as stored, so `eval`'s deform measure scales by it.
  std::vector<std::pair<std::uint32_t, double>> answer_key_sums;
  // Vertices with a weight that is not a finite number (NaN, infinity): they have no truth, their
  // lists in answer_key are empty, and `eval` leaves them out; re-skinning replaces their weights
  // like any other. Nothing about them is in `warnings`: what to say depends on the command.
  BadWeights not_finite_weights;
  // Vertices with a negative weight, taken as 0 in answer_key (`warnings` counts them).
  BadWeights negative_weights;
  std::vector<SkinnedPrimitive> primitives;
  std::vector<std::string> warnings;  // repaired problems, one per kind, with count and place
  // The parsed glTF and what the reader computed from it, kept for re-writing it; null for an FBX.
  std::shared_ptr<const gltf_detail::GltfSource> document;
};

SkinnedFile read_skinned_gltf(const std::string& path);

// Skinned FBX (.fbx) through Assimp, into the same SkinnedFile in the same bind space (the first
// skinned mesh's space): every skinned mesh and every unskinned mesh hung under a bone (rigidly
// bound to that bone in the answer key), the bones with their node hierarchy and names, joints at
// their bind positions (the inverse of the offset matrices). `document` stays empty: an FBX is
// never re-written, its re-skinned copy is a new glTF (write_skinned_glb).
SkinnedFile read_skinned_fbx(const std::string& path);

// Writes `file` back as .glb with new weights (one entry list per vertex of file.mesh) and every
// other thing as it was: vertices, materials, textures, animations, morph targets, node names and
// unskinned nodes.
void write_reskinned_glb(const SkinnedFile& file, const Weights& weights, const std::string& path);
// The same into an output the caller commits (several outputs placed together).
void write_reskinned_glb(const SkinnedFile& file, const Weights& weights, StagedFile& output);

// Writes a new skinned .glb: the mesh as one skinned node, the rig's skeleton as nodes with
// inverse bind matrices, JOINTS_0/WEIGHTS_0 from `weights`.
void write_skinned_glb(const Mesh& mesh, const Rig& rig, const Weights& weights,
                       const std::string& path);
// The same into an output the caller commits.
void write_skinned_glb(const Mesh& mesh, const Rig& rig, const Weights& weights,
                       StagedFile& output);

}  // namespace autorig
