// Smooth weights: for a shell whose skin bends at its joints (a body, a limb's sleeve, a tail),
// every vertex gets a blend of the joints near it, falling off smoothly along the surface.
//
// The method is bone heat (Baran and Popovic, "Automatic rigging and animation of 3D characters",
// SIGGRAPH 2007): joint j's weight w_j is the equilibrium of heat diffusing over the surface, the
// surface at each vertex being warmed by its nearest bone, (-Delta + H) w_j = H p_j, where
// p_j(v) = 1 when j's bone is the one nearest v (shared among equally near bones) and
// H(v) = c / d(v)^2, d the distance to that bone. Robust where Blender's bone heat is not:
// - every vertex takes heat from its nearest bone whether or not the bone is "visible", so the
//   system is positive definite on every connected piece and always has its solution (Blender
//   leaves a piece with no visible bone unsolved, which is its "failed to find solution");
// - the Laplacian is built triangle by triangle, so holes, non-manifold edges, several pieces and
//   self-intersections are all just triangles; cotangent weights are clamped at 0 (a maximum
//   principle: every weight stays in [0, 1]) and degenerate triangles add nothing;
// - all quantities are ratios of lengths (cotangents, area / distance^2), so the weights are the
//   same at any scale.
// Weights are computed on the welded surface (the shells' weld), so the two sides of a UV seam get
// identical weights; each vertex keeps its strongest `max_influences`, renormalised.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "skinning/overrides.h"
#include "skinning/rigid.h"
#include "skinning/weights.h"

namespace autorig {

struct SmoothOptions {
  std::size_t max_influences = 4;  // glTF's JOINTS_0 holds four
  double min_weight = 0.01;        // an influence under this is dropped before renormalising
};

// Which shells get smooth weights (smooth_weights.h) rather than going whole to one joint.
enum class SkinMode {
  automatic,  // decided per shell: smooth where its skin bends at a joint (see skin_modes)
  rigid,      // every shell whole to one joint
  smooth,     // every shell smooth
};
// The modes by the names --mode and the Python keyword mode take: "auto", "rigid", "smooth".
constexpr std::array<std::pair<const char*, SkinMode>, 3> kSkinModeNames{
    {{"auto", SkinMode::automatic}, {"rigid", SkinMode::rigid}, {"smooth", SkinMode::smooth}}};
// Its name in kSkinModeNames.
const char* skin_mode_name(SkinMode mode);

// How one shell was skinned, and why.
struct ShellTreatment {
  bool smooth = false;
  std::string reason;
  // For a shell that got smooth weights: the joint with the largest share of them (the shell's
  // label, as the referee reads a skinned file's shells). For a rigid piece seated in smooth skin
  // (see skin_modes): the joint bone heat gives it, which it goes to whole. -1 elsewhere.
  int strongest = -1;
  double share = 0;  // the share of bone heat's weight on `strongest`, where that is set
};

// One vertex's smooth influences, strongest first; unused entries have joint -1.
using SmoothInfluences = std::array<Influence, 4>;

// Smooth weights for the vertices of the shells listed in `which` (indices into input.shells).
// Only joints with Joint::deform get weight; a joint without a bone of its own (an end marker)
// gets none. Returns one entry per input vertex: filled for the vertices of those shells, all -1
// elsewhere. With no deforming joint that has a bone, every entry is left empty.
std::vector<SmoothInfluences> smooth_weights(const RigidInput& input,
                                             const std::vector<std::uint32_t>& which,
                                             const SmoothOptions& options = {});

// The smooth influences of the vertices of some shells, looked up by input vertex: a table of one
// index a vertex into the influences of those vertices alone, so that a mesh of 10^6 vertices with
// a few smooth shells carries a few of them, not 10^6.
class VertexInfluences {
 public:
  VertexInfluences() = default;
  explicit VertexInfluences(std::size_t vertices) : slot_(vertices, -1) {}
  std::size_t size() const { return slot_.size(); }  // the mesh's vertex count, or 0
  bool empty() const { return slot_.empty(); }
  // Vertex v's influences; every joint -1 where it has none.
  const SmoothInfluences& operator[](std::size_t v) const;
  void set(std::size_t v, const SmoothInfluences& influences);

 private:
  std::vector<std::int32_t> slot_;  // per input vertex: its entry in pool_, or -1
  std::vector<SmoothInfluences> pool_;
};

// The modes of every shell and the smooth weights of those that are smooth.
struct SkinModes {
  std::vector<ShellTreatment> treatments;  // one per shell
  // Per input vertex: its influences where its shell is smooth, joint -1 elsewhere; empty when no
  // shell is smooth.
  VertexInfluences smooth;
};

// Per shell, rigid or smooth under `mode`, and why. `automatic`: a shell is smooth when its skin
// bends at a joint: a deforming joint lies inside its box, its own smooth weights put less than
// kRigidShare of it on any one joint (the referee's test of a rigid shell, asked of bone heat), and
// the rigid strategy doubts that one joint moves it (ShellAssignment::blended at least
// kBlendedFrom; a strategy that does not say: bone heat puts under half of it on one joint, with
// two or more joints inside). Else it moves as one, on the rigid strategy's joint. kBlendedFrom is
// the lowest of 0.3, 0.5, 0.7, 0.9 at which no rigid shell of the rigid corpus stops moving right
// (docs/smooth-skinning.md).
//
// A rigid piece seated in smooth skin (an eye, a tooth, a button: the centre of its box inside the
// box of a smooth shell whose diagonal is kSeatedRatio times its own or more) goes whole to the
// joint bone heat gives it, not the rigid strategy's: it then follows the same bones as the skin
// around it, where the rigid strategy was fitted on characters made of rigid parts alone.
constexpr double kRigidShare = 0.95;
constexpr double kBlendedFrom = 0.7;
constexpr double kSeatedRatio = 5;
// `forced` (empty, or one per shell: overrides.h) wins over `mode` shell by shell.
SkinModes skin_modes(const RigidInput& input, const std::vector<ShellAssignment>& assignments,
                     SkinMode mode, const std::vector<ForcedTreatment>& forced = {},
                     const SmoothOptions& options = {});

}  // namespace autorig
