// Whether a mesh is in its rig's space: the same units and the same up axis. A mesh in metres
// skinned to a rig in centimetres, or a Z-up mesh skinned to a Y-up rig, still gets every shell on
// some joint (the nearest, an ankle), so nothing else would notice. check_mesh_fits_rig compares
// the mesh's bounding box with the box of the skeleton's joints and refuses a clear mismatch;
// MeshPlacement takes a mesh into its rig's space (a uniform scale, then a turn that brings the
// mesh's up axis to +Y, the templates' up) and a rig back into the mesh's.
//
// The thresholds only catch what cannot be a character's own proportions: a skeleton has no joint
// at the top of the head or the tips of the toes (unless its chains end in end joints), and a mesh
// may be one part of its character, so the boxes of a mesh that fits differ too, but not by this.
#pragma once

#include <optional>
#include <string>

#include "framework/math.h"
#include "framework/rig.h"
#include "skinning/mesh.h"

namespace autorig {

// The mesh is this many times bigger than its rig, or smaller, or more (the diagonals of their
// boxes): a mesh in other units (centimetres against metres is 100 times bigger, metres against
// centimetres 100 times smaller). Smaller is allowed further, since a mesh may be one small part
// of its character (a prop, one piece) but is never ten times bigger than its whole skeleton.
constexpr double kMeshTooBigFactor = 10.0;
constexpr double kMeshTooSmallFactor = 50.0;
// The mesh lies along other axes than its rig: this share of its vertices or more is outside the
// box of the skeleton's joints widened on every side by kJointBoxMargin of its longest side (room
// for a head above the last neck joint, toes, a flat snake's thickness), and a turn to one of the
// other up axes halves that share at least.
constexpr double kMeshOutsideShare = 0.5;
constexpr double kJointBoxMargin = 0.25;

// How a mesh is taken into its rig's space: its positions are multiplied by `scale`, then turned so
// that its `up` axis points along +Y. `up` is one of x, y, z, -x, -y, -z (a leading + is allowed).
// "z" is the usual turn from a Z-up tool (Blender, 3ds Max): (x, y, z) -> (x, z, -y), so that a
// character facing -Y there faces +Z, as templates do.
struct MeshPlacement {
  double scale = 1.0;
  std::string up = "y";

  bool is_identity() const { return scale == 1.0 && turn().isIdentity(); }
  // The rotation taking the mesh's up to +Y; throws Error (pointer `up_option`) for a bad `up`.
  Mat3 turn(const std::string& up_option = "--mesh-up") const;
};

// True for x, y, z, -x, -y, -z, +x, +y, +z (any case): the values MeshPlacement::up takes.
bool is_mesh_up_axis(const std::string& up);

// The mesh with its positions taken into the rig's space; faces, objects and file unchanged.
Mesh mesh_in_rig_space(const Mesh& mesh, const MeshPlacement& placement);
// The rig with its joints taken into the mesh's space (the inverse of mesh_in_rig_space): a
// skinned file written with it and the mesh as read lines up with the mesh file.
Rig rig_in_mesh_space(const Rig& rig, const MeshPlacement& placement);

// Which checks check_mesh_fits_rig makes, and the options its messages name. A user who gave the
// scale (or the up axis) has said what it is, so that check is left out.
struct MeshFitCheck {
  bool scale = true, up = true;
  // The options named in the messages; one ending in = is a keyword (mesh_scale=100, mesh_up="z").
  std::string scale_option = "--mesh-scale", up_option = "--mesh-up";
};

// Throws Error naming the mesh's file, both boxes and the option that fixes it when the mesh (in
// the rig's space already) is kMeshTooBigFactor times bigger or kMeshTooSmallFactor times smaller
// than the box of the skeleton's joints,
// or lies along other axes (kMeshOutsideShare). A skeleton whose joints span no box (one joint)
// is not compared.
void check_mesh_fits_rig(const Mesh& mesh, const Skeleton& skeleton, const MeshFitCheck& check);

// The mesh as `rig`, `skin --rig` and the Python module skin it: taken into the rig's space by
// `placement` (nullopt where that is the identity: skin the mesh itself), then checked against the
// skeleton by check_mesh_fits_rig.
std::optional<Mesh> placed_and_checked(const Mesh& mesh, const Skeleton& skeleton,
                                       const MeshPlacement& placement, const MeshFitCheck& check);

}  // namespace autorig
