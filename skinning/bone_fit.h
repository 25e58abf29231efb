// Internal to the bone_fit strategy (rigid_bone_fit.cpp, whose header comment describes the
// method): the decision each shell gets and the steps that make and revise it. Each step is a
// function of plain data: the bone model (bone_model.h), the surface samples
// (surface_samples.h), the shells' boxes, and the decisions so far.
//   bone_fit_measure.cpp    - step 2, the fit: candidate pruning, mean distances, the shares
//   bone_fit_hubs.cpp       - step 3, shells centred on a joint
//   bone_fit_pieces.cpp     - steps 4 and 5, pieces fastened to or nested in a larger one
//   bone_fit_questions.cpp  - step 6 and the other caps: bridges, branching roots, side joints
//   bone_fit_confidence.cpp - how sure each kind of decision is
//   bone_fit_reasons.cpp    - the candidates and the line a rigger reads
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "framework/math.h"
#include "framework/skeleton.h"
#include "skinning/bone_model.h"
#include "skinning/rigid.h"
#include "skinning/rigid_detail.h"
#include "skinning/spatial_grid.h"
#include "skinning/surface_samples.h"

namespace autorig::bone_fit {

enum class Kind {
  fit,          // the bone that fits best
  side,         // the best fit, with a nearer side joint passed over
  hub_side,     // straddles a joint, clearly more on one side
  hub_pair,     // one of two or more pieces centred on a joint
  hub_mate,     // centred on a joint, beside a piece clearly on one side
  hub_housing,  // the lone piece centred on a joint
  fastened,     // a near tie that follows the larger piece it sits in
  nested,       // an innermost piece given to an idle side joint
  only_joint    // the skeleton has one joint
};

struct Decision {
  int joint = -1, second = -1, passed_over = -1, hub = -1, fastened_to = -1, bridge = -1;
  double confidence = 0, share = 0;  // share: phi of the fit, or the hub's share on the parent side
  Kind kind = Kind::fit;
  std::vector<int> order;      // the best allowed joints (up to three), best first
  std::vector<double> scores;  // their area-weighted mean distances
  double passed_over_score = 0, bridge_score = 0;
  bool root_capped = false;
};

// ---- Step 2: the fit (bone_fit_measure.cpp) ----

// Per joint: whether it may take the shell whose vertex box is `box` (a side leaf only when the
// box holds it).
std::vector<char> allowed_joints(const Skeleton& skeleton, const BoneModel& bones, const Box& box);

// The area-weighted mean distance from the samples to each measured joint's bone. Only the joints
// that could rank in the best three allowed, or be the nearest of all candidates, are measured.
struct BoneDistances {
  std::vector<int> measured;  // ascending
  std::vector<double> mean;   // per joint; infinite where not measured
  // Sample i's distance to measured[q] at [i * measured.size() + q], while that fits a modest
  // buffer (kept); otherwise measured again when asked.
  std::vector<double> per_sample;
  bool kept = false;
};
void measure_bone_distances(const BoneModel& bones, const SurfaceSamples& samples,
                            const std::vector<char>& allowed, BoneDistances& out);

// The measured joints ranked by mean distance (lower index first on a tie).
struct Ranking {
  std::vector<int> order;      // the best allowed joints, up to three, best first
  std::vector<double> scores;  // their mean distances
  int nearest = -1;            // the best of all measured joints, allowed or not
  double nearest_score = 0;
};
Ranking rank_bones(const BoneDistances& distances, const std::vector<char>& allowed);

// The share of the surface nearer joint a's bone than joint b's (both measured); a sample equally
// near both counts half when `ties_count_half`, else not at all.
double share_nearer(const BoneModel& bones, const SurfaceSamples& samples,
                    const BoneDistances& distances, int a, int b, bool ties_count_half);

// The decision of the fit alone: the best bone, and the side joint it passed over, if any.
Decision decide_by_fit(const Ranking& ranking, double share);
// Where nothing allowed has a bone: the nearest deforming joint to the centre, unsure.
Decision decide_by_position(const Skeleton& skeleton, const Vec3& centre);
// A skeleton of one joint: it takes every shell.
Decision decide_only_joint();

// ---- Step 3: hubs (bone_fit_hubs.cpp) ----

// A joint C that the shell is centred on: among the best three joints, one that sits inside the
// shell's box, ends a bone P -> C of the best three, and is no shorter than the shell along it;
// the nearest such to the centre. joint = -1 for none.
struct Hub {
  int joint = -1, parent = -1;
};
Hub find_hub(const Mesh& mesh, const Shells& shells, std::size_t shell, const Box& box,
             const Vec3& centre, const std::vector<int>& order, const Skeleton& skeleton,
             const rigid_detail::Neighbours& chain, const BoneModel& bones);

// A shell that passed the hub test, with the share of its surface on the parent's side.
struct HubCandidate {
  std::size_t shell;
  double parent_share;
};
using HubCandidates = std::map<int, std::vector<HubCandidate>>;  // by hub joint, in joint order

// Adds the shell to its hub's list when it has enough of its surface on each side.
void add_hub_candidate(HubCandidates& hubs, int hub, std::size_t shell, double parent_share);
// Decides the shells of every hub, hub by hub, by how they sit on its two sides.
void decide_hubs(const HubCandidates& hubs, const rigid_detail::Neighbours& chain,
                 std::vector<Decision>& decisions);

// ---- Steps 4 and 5: pieces in larger pieces (bone_fit_pieces.cpp) ----

// How the shells' boxes sit in one another.
class PieceBoxes {
 public:
  PieceBoxes(std::vector<Box> boxes, double model_size);
  const Box& box(std::size_t s) const { return grid_.box(s); }
  double diagonal(std::size_t s) const { return (box(s).hi - box(s).lo).norm(); }
  // The share of a's box inside b's (0 when they are apart).
  double share_inside(std::size_t a, std::size_t b) const;
  // Whether a's box lies within b's.
  bool within(std::size_t a, std::size_t b) const;
  // Every other shell whose box meets s's, in increasing order.
  std::vector<std::size_t> meeting(std::size_t s) const { return grid_.meeting(s); }
  double tolerance() const { return tolerance_; }

 private:
  double tolerance_;
  BoxGrid grid_;
};

// Step 4: a fit that is a near tie follows the larger, sure piece it sits in.
void fasten_pieces(const PieceBoxes& boxes, double review_threshold,
                   std::vector<Decision>& decisions);
// Step 5: an innermost piece nested in a larger piece of its joint goes to a side joint of that
// joint that moves nothing (`moves`, per joint) and is nearer than the joint's bone.
void nest_pieces(const Skeleton& skeleton, const BoneModel& bones, const PieceBoxes& boxes,
                 const std::vector<Vec3>& centres, const std::vector<char>& moves,
                 std::vector<Decision>& decisions);
// Marks the joint of every decision in `moves` (per joint).
void mark_moving_joints(const std::vector<Decision>& decisions, std::vector<char>& moves);

// ---- Questions (bone_fit_questions.cpp): caps that flag a shell for review ----

// A shell given to a branching root, when the fit had a second choice.
void cap_branching_roots(const BoneModel& bones, std::vector<Decision>& decisions);
// A shell whose nearer side joint was passed over, when that joint moves nothing.
void cap_passed_over_side_joints(const std::vector<char>& moves, std::vector<Decision>& decisions);
// Step 6: a piece that bridges larger pieces of two joints.
void question_bridges(const Skeleton& skeleton, const BoneModel& bones, const PieceBoxes& boxes,
                      const std::vector<Vec3>& centres, std::vector<Decision>& decisions);

// ---- Confidence (bone_fit_confidence.cpp) ----

namespace confidence {
// A fit with a runner-up: 2*phi - 1 + (1 - d1/d2), clamped to 0..1.
double fit(double share, double best_mean, double second_mean);
double sole_bone();   // a fit without a runner-up
double no_bone();     // nothing allowed had a bone
double only_joint();  // the skeleton's only joint
double hub_side(double parent_share);
double hub_pair(double gap);  // gap: between the two shares reaching furthest toward the parent
double hub_mate();
double hub_housing();
double fastened(double before);  // before: the confidence the piece had
double nested();
double branching_root_cap(double c);
double passed_over_cap(double c);
double bridge_cap(double c);
}  // namespace confidence

// ---- Reasons (bone_fit_reasons.cpp) ----

// Joint, confidence, candidates (the decision's two, then the rest by distance) and reason of
// every shell.
std::vector<ShellAssignment> assignments(const std::vector<Decision>& decisions,
                                         const Skeleton& skeleton, const BoneModel& bones);

}  // namespace autorig::bone_fit
