// The generated test creature shared by make_example and bench_skin: rigid pieces (tubes, prisms,
// capsules, armour plates, bolts) laid along the bones of a rig, each piece belonging, whole, to
// the joint its bone starts at. The true joint of every vertex is known by construction, so a
// skinned file written from it is an answer key for `autorig eval` and the referee. Deterministic:
// the same rig gives the same mesh, vertex for vertex, on every run (a fixed-seed std::mt19937,
// whose sequence the standard fixes, and no distribution classes, whose output it does not).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/builder.h"
#include "skinning/mesh.h"

namespace autorig::tools {

struct CreaturePiece {
  std::string name;  // "<joint>_tube", "<joint>_plate", "<joint>_bolt_2" ...
  int joint = -1;    // the true joint (skeleton index)
  std::uint32_t first_vertex = 0, vertex_count = 0;
};

struct CreatureMesh {
  Mesh mesh;                             // one object, pieces in order, seams split
  std::vector<std::array<float, 2>> uv;  // per vertex (the seams are where uv jumps)
  std::vector<int> joint_of_vertex;      // per vertex: its piece's true joint
  std::vector<CreaturePiece> pieces;
};

// The joints that start a bone: a next joint along the chain at a non-zero distance. The rig's
// root (a joint without parent) is left out: its bone runs from the floor to the hips.
std::vector<int> bone_joints(const Rig& rig);

// The bundled example: one main piece per bone (tube, hard-edged prism or capsule, 6 to 64 sides,
// 1 to 20 rings), armour plates on the longer bones, bolts near either end of a piece.
CreatureMesh make_example_creature(const Rig& rig);

// For benchmarks: about `target_vertices` vertices in many small pieces (segments and bolts of
// about 160 vertices together), spread over the bones.
CreatureMesh make_benchmark_creature(const Rig& rig, std::size_t target_vertices);

// The mesh as OBJ text (one object, a group per piece, v/vt per vertex), the same bytes every run.
std::string creature_obj_text(const CreatureMesh& creature, const std::string& title);

// Builds configs/brachur.json with configs/brachur.guides.json from `configs_dir`.
Rig build_brachur_rig(const std::string& configs_dir);

}  // namespace autorig::tools
