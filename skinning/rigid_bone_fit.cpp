// bone_fit, the default rigid strategy: a shell goes to the joint whose bone best explains its
// surface. docs/rigid-skinning.md gives the reasoning and the figures; in short (bone_fit.h lists
// the file of each step):
//
// 1. Bones. Every joint owns segments: to the joints its bone reaches, and a leaf one along its
//    aim direction; not every joint may take a shell (bone_model.h says which and why).
// 2. Fit. Surface samples (triangles split to ~1% of the model size, each sample weighted by its
//    area, so vertex density does not vote) measure their distance to every bone; the shell goes to
//    the joint with the least area-weighted mean distance. Only joints that could be among the best
//    three are measured (every bone's mean distance is within its distance from the samples'
//    centroid +- their mean distance from it), so the work is about samples x a few joints.
// 3. Hubs. A shell centred on a joint C that its bone P -> C ends at (a ball, a housing, a fork) is
//    split by the surface it has on each side. One clearly on a side goes there. Shells centred on
//    C go to the other side than a piece that is clearly on one side (mating parts of one hinge);
//    two or more centred ones are split, the one reaching furthest toward P to P, the rest to C; a
//    lone centred one is the housing at the end of P's bone and goes to P.
// 4. Fastened pieces. A fit that is a near tie between two bones (second distance within 15% of
//    the first: a jaw between the neck's bone and the head's, an ear beside the top of the head,
//    a bolt on a plate near the next bone) follows the larger piece whose box holds most of its
//    own (at least a quarter), when that piece goes to one of the two joints and is itself sure.
// 5. Nested pieces. A side joint that would move nothing (a look-at joint between the eyes) takes
//    the innermost pieces nested in a larger piece of its parent joint (an eye disc in its
//    socket) when it is nearer to them than its parent's bone. A nearer side joint passed over
//    that still moves nothing caps the shell's confidence at 0.45: it may have been meant for it.
// 6. Questions. A piece that bridges two larger pieces of different joints (its box reaching into
//    each, at places apart: a collar between body and head, a tube between two housings) and a
//    piece given to a branching root (a hips joint: whether the root carries the pelvis is the
//    rig's convention) are capped at 0.45, so flagged at the default threshold.
// Confidence: for a fit, 2*phi - 1 + (1 - d1/d2), clamped to 0..1, where phi is the share of the
//    surface nearer the winner's bone than the runner-up's (a sample equally near both counts
//    half) and d1, d2 their mean distances; hubs, fastened and nested pieces get fixed levels by
//    kind (docs/rigid-skinning.md).
#include "skinning/bone_fit.h"
#include "skinning/rigid.h"
#include "skinning/rigid_detail.h"

namespace autorig {
namespace {

using namespace bone_fit;

constexpr double kSampleSpacing = 0.01;  // x model size

// What every shell's fit reads.
struct FitModel {
  const RigidInput& input;
  double model_size;
  rigid_detail::Neighbours chain;
  BoneModel bones;
  ShellFaces faces;
  std::vector<Box> boxes;  // per shell

  explicit FitModel(const RigidInput& in)
      : input(in),
        model_size(bone_fit::model_size(in.mesh)),
        chain(in.skeleton, in.chains),
        bones(build_bone_model(in.skeleton, chain, model_size)),
        faces(group_faces(in.mesh, in.shells)) {
    boxes.reserve(in.shells.count());
    for (std::size_t s = 0; s < in.shells.count(); ++s)
      boxes.push_back(shell_box(in.mesh, in.shells, s));
  }
};

// Buffers reused from shell to shell.
struct FitScratch {
  SurfaceSamples samples;
  BoneDistances distances;
};

// Steps 2 and the hub test of step 3 for one shell: its decision by the fit, and its hub, if any,
// added to `hubs`. `centre` is the samples' centroid.
Decision fit_shell(const FitModel& m, std::size_t s, FitScratch& scratch, Vec3& centre,
                   HubCandidates& hubs) {
  const RigidInput& in = m.input;
  if (in.skeleton.size() == 1) return decide_only_joint();
  SurfaceSamples& samples = scratch.samples;
  sample_surface(in.mesh, in.shells, m.faces, s, kSampleSpacing * m.model_size, samples);
  centre = samples.centroid;
  const std::vector<char> allowed = allowed_joints(in.skeleton, m.bones, m.boxes[s]);
  measure_bone_distances(m.bones, samples, allowed, scratch.distances);
  const Ranking ranking = rank_bones(scratch.distances, allowed);
  if (ranking.order.empty()) return decide_by_position(in.skeleton, centre);
  const Hub hub = find_hub(in.mesh, in.shells, s, m.boxes[s], centre, ranking.order, in.skeleton,
                           m.chain, m.bones);
  if (hub.joint >= 0)
    add_hub_candidate(hubs, hub.joint, s,
                      share_nearer(m.bones, samples, scratch.distances, hub.parent, hub.joint,
                                   /*ties_count_half=*/false));
  const double share = ranking.order.size() > 1 ? share_nearer(m.bones, samples, scratch.distances,
                                                               ranking.order[0], ranking.order[1],
                                                               /*ties_count_half=*/true)
                                                : 1.0;
  return decide_by_fit(ranking, share);
}

}  // namespace

std::vector<ShellAssignment> rigid_bone_fit(const RigidInput& input, const RigidOptions& options) {
  const Skeleton& skeleton = input.skeleton;
  if (skeleton.size() == 0) return rigid_detail::no_joints(input.shells.count(), options);
  const FitModel m(input);

  std::vector<Decision> decisions(input.shells.count());
  std::vector<Vec3> centres(input.shells.count(), Vec3::Zero());
  HubCandidates hubs;
  FitScratch scratch;
  for (std::size_t s = 0; s < decisions.size(); ++s)
    decisions[s] = fit_shell(m, s, scratch, centres[s], hubs);
  // In this order: a hub's level replaces a capped fit's confidence, and step 4 follows only
  // pieces that are sure after the hubs.
  cap_branching_roots(m.bones, decisions);
  decide_hubs(hubs, m.chain, decisions);

  const PieceBoxes boxes(m.boxes, m.model_size);
  fasten_pieces(boxes, options.review_threshold, decisions);
  std::vector<char> moves(skeleton.size(), 0);
  mark_moving_joints(decisions, moves);
  nest_pieces(skeleton, m.bones, boxes, centres, moves, decisions);
  mark_moving_joints(decisions, moves);  // a joint whose shell went to a nested piece still counts
  cap_passed_over_side_joints(moves, decisions);
  question_bridges(skeleton, m.bones, boxes, centres, decisions);

  std::vector<ShellAssignment> out = assignments(decisions, skeleton, m.bones);
  rigid_detail::apply_threshold(out, options);
  return out;
}

}  // namespace autorig
