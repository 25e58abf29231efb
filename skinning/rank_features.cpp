// The features of bone_rank (rank_features.h). Per shell: surface samples (surface_samples.h),
// then for the joints that could be among the nearest few by mean bone distance, one pass over the
// samples measuring, per sample, the nearest point of each joint's bone and where on the bone it
// lies; then the features of the nearest few.
#include "skinning/rank_features.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "skinning/bone_fit.h"
#include "skinning/bone_model.h"
#include "skinning/parallel.h"
#include "skinning/surface_samples.h"

namespace autorig::bone_rank {
namespace {

using bone_fit::BoneModel;
using bone_fit::Segment;
using bone_fit::SurfaceSamples;

constexpr double kSampleSpacing = 0.01;  // x model size, as bone_fit samples
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCap = 4;  // distances over the shell size are capped here
// The samples a shell's features are measured on, at most (a shell's share of the surface near
// each bone is then known to within a few percent; the cost is samples x nearby joints).
constexpr std::size_t kMaxSamples = 96;

enum class Region { behind, along, beyond, leaf };

// The nearest point of a joint's bone to p: its distance and where it lies.
struct Nearest {
  double distance = kInf;
  Region region = Region::along;
};

Nearest nearest_on_segment(const Vec3& p, const Segment& s, bool leaf) {
  const double t = s.l2 > 0 ? (p - s.a).dot(s.ab) / s.l2 : 0.0;
  if (t <= 0) return {(p - s.a).norm(), Region::behind};
  if (t >= 1) return {(p - s.b).norm(), leaf ? Region::leaf : Region::beyond};
  return {(p - (s.a + t * s.ab)).norm(), leaf ? Region::leaf : Region::along};
}

// Per joint: the segments of its bone (bone_fit's), or its position alone when it has none.
struct JointBones {
  const BoneModel& model;
  const Skeleton& skeleton;
  const rigid_detail::Neighbours& chain;
  std::vector<int> takers;  // the joints that may take a shell
  // Per joint: a leaf's own segment where bone_fit's model gives it none (an end marker, a leaf
  // where other chains carry on, a side leaf): its parent bone's length on along the chain.
  std::vector<Segment> leaf_segment;
  std::vector<char> shares_place;  // per joint: another joint stands at the same place
  std::vector<double> log_subtree;

  Nearest nearest(int j, const Vec3& p) const {
    const std::vector<std::size_t>& segs = model.segments_of[j];
    if (segs.empty()) {
      const Segment& s = leaf_segment[j];
      if (s.l2 <= 0) return {(p - skeleton[j].position).norm(), Region::behind};
      return nearest_on_segment(p, s, true);
    }
    const bool leaf = chain.children(j).empty();
    Nearest best;
    for (std::size_t g : segs) {
      const Nearest n = nearest_on_segment(p, model.segments[g], leaf);
      if (n.distance < best.distance) best = n;
    }
    return best;
  }
};

// What JointBones adds to bone_fit's model: leaf segments, shared places, subtree sizes.
void complete_bones(JointBones& b, double model_size) {
  const Skeleton& sk = b.skeleton;
  const std::size_t n = sk.size();
  b.leaf_segment.assign(n, Segment{-1, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0});
  b.shares_place.assign(n, 0);
  const std::vector<int> subtree = bone_fit::subtree_sizes(sk);
  b.log_subtree.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    b.log_subtree[j] = std::log(static_cast<double>(subtree[j]) / static_cast<double>(n));
    for (std::size_t k = 0; k < n; ++k)
      if (k != j && (sk[k].position - sk[j].position).norm() <= 1e-4 * model_size)
        b.shares_place[j] = 1;
    const int jj = static_cast<int>(j), prev = b.chain.previous(jj);
    if (!b.model.segments_of[j].empty() || !b.chain.children(jj).empty() || prev == jj) continue;
    const Vec3 d = sk[j].position - sk[prev].position;
    if (d.norm() <= 1e-9 * model_size) continue;
    const Vec3 a = sk[j].position, e = a + d;
    b.leaf_segment[j] = Segment{jj, a, e, e - a, (e - a).squaredNorm()};
  }
}

std::vector<int> shell_takers(const Skeleton& skeleton) {
  std::vector<int> out;
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (skeleton[j].deform) out.push_back(static_cast<int>(j));
  if (out.empty())
    for (std::size_t j = 0; j < skeleton.size(); ++j) out.push_back(static_cast<int>(j));
  return out;
}

// The joints that could be among the nearest kMaxCandidates by mean distance: a bone's mean
// distance lies within its distance from the centroid +- the samples' spread.
std::vector<int> joints_to_measure(const JointBones& bones, const SurfaceSamples& samples) {
  std::vector<double> lower, upper;
  for (int j : bones.takers) {
    const double dc = bones.nearest(j, samples.centroid).distance;
    lower.push_back(std::max(0.0, dc - samples.spread));
    upper.push_back(dc + samples.spread);
  }
  std::vector<double> sorted = upper;
  const std::size_t k = std::min(kMaxCandidates, sorted.size()) - 1;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  const double limit = sorted[k];
  std::vector<int> out;
  for (std::size_t q = 0; q < bones.takers.size(); ++q)
    if (lower[q] <= limit) out.push_back(bones.takers[q]);
  return out;
}

// What one pass over the samples gathers for each measured joint.
struct Tally {
  double distance = 0, point = 0, behind = 0, beyond = 0, leaf = 0, nearest = 0;
  double point_min = kInf, point_max = 0;
};

// `tie`: distances within this of the least count as equally near (the surface of a ball centred
// on a joint is as near the bone ending there as the one starting there, up to rounding).
std::vector<Tally> tally_samples(const JointBones& bones, const SurfaceSamples& samples,
                                 const std::vector<int>& measured, double tie) {
  std::vector<Tally> t(measured.size());
  std::vector<double> d(measured.size());
  for (std::size_t i = 0; i < samples.points.size(); ++i) {
    const Vec3& p = samples.points[i];
    const double w = samples.weights[i];
    double best = kInf;
    for (std::size_t q = 0; q < measured.size(); ++q) {
      const Nearest n = bones.nearest(measured[q], p);
      d[q] = n.distance;
      best = std::min(best, n.distance);
      Tally& x = t[q];
      x.distance += w * n.distance;
      x.behind += n.region == Region::behind ? w : 0;
      x.beyond += n.region == Region::beyond ? w : 0;
      x.leaf += n.region == Region::leaf ? w : 0;
      const double r = (p - bones.skeleton[measured[q]].position).norm();
      x.point += w * r;
      x.point_min = std::min(x.point_min, r);
      x.point_max = std::max(x.point_max, r);
    }
    std::size_t ties = 0;
    for (double v : d) ties += v <= best + tie;
    for (std::size_t q = 0; q < measured.size(); ++q)
      if (d[q] <= best + tie) t[q].nearest += w / static_cast<double>(ties);
  }
  for (Tally& x : t) {
    for (double* v : {&x.distance, &x.point, &x.behind, &x.beyond, &x.leaf, &x.nearest})
      *v /= samples.total_weight;
  }
  return t;
}

double clamp_log(double x, double lo, double hi) {
  return std::clamp(std::log(std::max(x, 1e-12)), lo, hi);
}

std::array<double, kCandidateFeatures> candidate_features(const JointBones& bones, int j,
                                                          const Tally& t, const Tally& best,
                                                          double least_point, int best_joint,
                                                          const Box& box, double size) {
  const Skeleton& sk = bones.skeleton;
  const std::vector<int>& kids = bones.chain.children(j);
  std::array<double, kCandidateFeatures> f{};
  const double eps = 1e-3 * size;
  f[log_distance_ratio] = clamp_log((t.distance + eps) / (best.distance + eps), 0, 5);
  f[distance] = std::min(kCap, t.distance / size);
  f[nearest_share] = t.nearest;
  f[behind_share] = t.behind;
  f[beyond_share] = t.beyond;
  f[leaf_share] = t.leaf;
  f[point_distance] = std::min(kCap, t.point / size);
  f[log_point_ratio] = clamp_log((t.point + eps) / (least_point + eps), 0, 5);
  f[joint_inside] = contains(box, sk[j].position);
  for (int c : bones.model.reaches[j])
    f[child_inside] = f[child_inside] || contains(box, sk[c].position);
  f[is_leaf] = kids.empty();
  f[is_branching] = kids.size() >= 2;
  f[is_root] = sk[j].parent < 0;
  f[not_bone_taker] = !bones.model.candidate[j] || bones.model.side_leaf[j];
  f[parent_of_best] = j != best_joint && sk[best_joint].parent == j;
  f[child_of_best] = j != best_joint && sk[j].parent == best_joint;
  f[log_bone_length] = clamp_log(bones.model.bone_length[j] / size, -3, 3);
  f[is_best] = j == best_joint;
  f[shares_place] = bones.shares_place[j];
  f[log_subtree] = bones.log_subtree[j];
  return f;
}

// At most kMaxSamples of the samples, evenly through them (they run triangle by triangle, so a
// stride spreads over the whole surface), each with its own area; the centroid and spread stay
// those of all of them, so the bounds of joints_to_measure still hold.
void thin_samples(const SurfaceSamples& all, SurfaceSamples& out) {
  const std::size_t n = all.points.size();
  out.points.clear();
  out.weights.clear();
  out.total_weight = 0;
  for (std::size_t k = 0; k < std::min(n, kMaxSamples); ++k) {
    const std::size_t i = n <= kMaxSamples ? k : k * n / kMaxSamples;
    out.points.push_back(all.points[i]);
    out.weights.push_back(all.weights[i]);
    out.total_weight += all.weights[i];
  }
  out.centroid = all.centroid;
  out.spread = all.spread;
}

ShellCandidates shell_features(const JointBones& bones, const SurfaceSamples& all, const Box& box,
                               double model_size, SurfaceSamples& samples) {
  ShellCandidates out;
  thin_samples(all, samples);
  out.size = std::max((box.hi - box.lo).norm(), 1e-9 * std::max(model_size, 1e-12));
  std::vector<int> measured = joints_to_measure(bones, samples);
  const std::vector<Tally> tally = tally_samples(bones, samples, measured, 1e-6 * out.size);
  std::vector<std::size_t> order(measured.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  // Ranked by mean distance on a grid of a millionth of the shell's size, so that two bones
  // equally near (up to rounding) rank by joint index at any scale.
  std::vector<double> key(measured.size());
  for (std::size_t q = 0; q < key.size(); ++q)
    key[q] = std::round(tally[q].distance / (1e-6 * out.size));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return key[a] < key[b] || (key[a] == key[b] && measured[a] < measured[b]);
  });
  if (order.size() > kMaxCandidates) order.resize(kMaxCandidates);
  double least_point = kInf;
  for (std::size_t q : order) least_point = std::min(least_point, tally[q].point);
  const Tally& best = tally[order[0]];
  for (std::size_t q : order) {
    const Tally& t = tally[q];
    out.joints.push_back(measured[q]);
    out.mean_distances.push_back(t.distance);
    out.features.push_back(candidate_features(bones, measured[q], t, best, least_point,
                                              measured[order[0]], box, out.size));
    out.sphere_error.push_back(std::max(t.point_max - t.point, t.point - t.point_min) / out.size);
  }
  std::array<double, kShellFeatures>& g = out.shell;
  g[bias] = 1;
  g[best_margin] = order.size() > 1 ? clamp_log((tally[order[1]].distance + 1e-3 * out.size) /
                                                    (best.distance + 1e-3 * out.size),
                                                0, 3)
                                    : 3;
  g[best_share] = out.features[0][nearest_share];
  g[best_distance] = out.features[0][distance];
  g[log_size] = clamp_log(out.size / std::max(model_size, 1e-12), -12, 0);
  double inside_count = 0;
  for (int j : bones.takers) inside_count += contains(box, bones.skeleton[j].position);
  g[joints_inside] = std::log1p(inside_count);
  g[second_share] = out.features.size() > 1 ? out.features[1][nearest_share] : 0.0;
  for (const auto& f : out.features) g[split_bones] += f[nearest_share] >= 0.2;
  return out;
}

// container_best: for each shell inside a piece at least half again its size (half its box or
// more within that piece's box), the largest such piece's nearest joint.
void mark_containers(std::vector<Box> boxes, double model_size,
                     std::vector<ShellCandidates>& shells) {
  const bone_fit::PieceBoxes pieces(std::move(boxes), model_size);
  for (std::size_t s = 0; s < shells.size(); ++s) {
    std::size_t holder = s;
    for (std::size_t t : pieces.meeting(s)) {
      if (shells[t].size < 1.5 * shells[s].size) continue;
      if (pieces.share_inside(s, t) < 0.5) continue;
      if (holder == s || shells[t].size > shells[holder].size) holder = t;
    }
    if (holder == s) continue;
    const int joint = shells[holder].joints.front();
    for (std::size_t k = 0; k < shells[s].joints.size(); ++k)
      shells[s].features[k][container_best] = shells[s].joints[k] == joint;
  }
}

}  // namespace

std::string_view candidate_feature_name(std::size_t f) {
  static constexpr std::string_view names[kCandidateFeatures] = {"log_distance_ratio",
                                                                 "distance",
                                                                 "nearest_share",
                                                                 "behind_share",
                                                                 "beyond_share",
                                                                 "leaf_share",
                                                                 "point_distance",
                                                                 "log_point_ratio",
                                                                 "joint_inside",
                                                                 "child_inside",
                                                                 "is_leaf",
                                                                 "is_branching",
                                                                 "is_root",
                                                                 "not_bone_taker",
                                                                 "parent_of_best",
                                                                 "child_of_best",
                                                                 "log_bone_length",
                                                                 "is_best",
                                                                 "shares_place",
                                                                 "log_subtree",
                                                                 "container_best"};
  return names[f];
}

std::string_view shell_feature_name(std::size_t f) {
  static constexpr std::string_view names[kShellFeatures] = {
      "bias",     "best_margin",   "best_share",   "best_distance",
      "log_size", "joints_inside", "second_share", "split_bones"};
  return names[f];
}

std::vector<ShellCandidates> shell_candidates(const RigidInput& input) {
  const std::size_t n = input.shells.count();
  std::vector<ShellCandidates> out(n);
  if (input.skeleton.size() == 0) return out;
  const double model_size = bone_fit::model_size(input.mesh);
  const rigid_detail::Neighbours chain(input.skeleton, input.chains);
  const BoneModel model = bone_fit::build_bone_model(input.skeleton, chain, model_size);
  JointBones bones{model, input.skeleton, chain, shell_takers(input.skeleton), {}, {}, {}};
  complete_bones(bones, model_size);
  const bone_fit::ShellFaces faces = bone_fit::group_faces(input.mesh, input.shells);
  std::vector<Box> boxes(n);
  parallel_ranges(n, [&](std::size_t begin, std::size_t end) {
    SurfaceSamples samples, thinned;
    for (std::size_t s = begin; s < end; ++s) {
      bone_fit::sample_surface(input.mesh, input.shells, faces, s, kSampleSpacing * model_size,
                               samples);
      boxes[s] = bone_fit::shell_box(input.mesh, input.shells, s);
      out[s] = shell_features(bones, samples, boxes[s], model_size, thinned);
    }
  });
  mark_containers(std::move(boxes), model_size, out);
  return out;
}

}  // namespace autorig::bone_rank
