// Step 2 of bone_fit, the fit: which joints to measure, the area-weighted mean distance of the
// surface to their bones, their ranking, and the shares of the surface nearer one bone than
// another; and the decision the fit alone makes.
#include <algorithm>
#include <limits>

#include "skinning/bone_fit.h"

namespace autorig::bone_fit {
namespace {

constexpr std::size_t kKeptDistances = std::size_t{1} << 22;  // per-sample distances kept (32 MB)
constexpr double kInf = std::numeric_limits<double>::infinity();

// The joints that could rank in the best three allowed, or be the nearest of all candidates:
// every bone's mean distance lies within its distance from the centroid +- the samples' spread.
std::vector<int> joints_to_measure(const BoneModel& bones, const SurfaceSamples& samples,
                                   const std::vector<char>& allowed) {
  const std::size_t n = bones.candidate.size();
  std::vector<double> lower(n, kInf);
  double third_allowed[3] = {kInf, kInf, kInf}, first_candidate = kInf;
  for (int j = 0; j < static_cast<int>(n); ++j) {
    if (!bones.candidate[j] || bones.segments_of[j].empty()) continue;
    const double dc = bone_distance(bones, j, samples.centroid);
    lower[j] = std::max(0.0, dc - samples.spread);
    double upper = dc + samples.spread;
    first_candidate = std::min(first_candidate, upper);
    if (allowed[j])
      for (double& t : third_allowed)
        if (upper < t) std::swap(upper, t);
  }
  const double limit = std::max(third_allowed[2], first_candidate);
  std::vector<int> measure;
  for (int j = 0; j < static_cast<int>(n); ++j)
    if (bones.candidate[j] && lower[j] <= limit) measure.push_back(j);
  return measure;
}

double sample_distance(const BoneModel& bones, const SurfaceSamples& samples,
                       const BoneDistances& distances, std::size_t i, std::size_t q) {
  return distances.kept ? distances.per_sample[i * distances.measured.size() + q]
                        : bone_distance(bones, distances.measured[q], samples.points[i]);
}

std::size_t slot(const BoneDistances& distances, int joint) {
  const std::vector<int>& m = distances.measured;
  return std::find(m.begin(), m.end(), joint) - m.begin();
}

}  // namespace

std::vector<char> allowed_joints(const Skeleton& skeleton, const BoneModel& bones, const Box& box) {
  std::vector<char> allowed(skeleton.size());
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    allowed[j] = bones.candidate[j] && (!bones.side_leaf[j] || contains(box, skeleton[j].position));
  return allowed;
}

void measure_bone_distances(const BoneModel& bones, const SurfaceSamples& samples,
                            const std::vector<char>& allowed, BoneDistances& out) {
  out.measured = joints_to_measure(bones, samples, allowed);
  const std::size_t ns = samples.points.size(), nm = out.measured.size();
  std::vector<double> sum(bones.candidate.size(), 0.0);
  out.kept = ns * nm <= kKeptDistances;
  if (out.kept) out.per_sample.resize(ns * nm);
  for (std::size_t i = 0; i < ns; ++i) {
    const Vec3& p = samples.points[i];
    const double w = samples.weights[i];
    for (std::size_t q = 0; q < nm; ++q) {
      const double best = bone_distance(bones, out.measured[q], p);
      sum[out.measured[q]] += w * best;
      if (out.kept) out.per_sample[i * nm + q] = best;
    }
  }
  out.mean.assign(bones.candidate.size(), kInf);
  for (int j : out.measured) out.mean[j] = sum[j] / samples.total_weight;
}

Ranking rank_bones(const BoneDistances& distances, const std::vector<char>& allowed) {
  const std::vector<double>& md = distances.mean;
  auto better = [&](int x, int y) {
    const double a = md[x], b = md[y];
    return a < b || (a == b && x < y);
  };
  Ranking r;
  for (int j : distances.measured) {
    if (allowed[j]) r.order.push_back(j);
    if (r.nearest < 0 || better(j, r.nearest)) r.nearest = j;
  }
  std::sort(r.order.begin(), r.order.end(), better);
  if (r.order.size() > 3) r.order.resize(3);
  for (int j : r.order) r.scores.push_back(md[j]);
  if (r.nearest >= 0) r.nearest_score = md[r.nearest];
  return r;
}

double share_nearer(const BoneModel& bones, const SurfaceSamples& samples,
                    const BoneDistances& distances, int a, int b, bool ties_count_half) {
  const std::size_t qa = slot(distances, a), qb = slot(distances, b);
  double near_a = 0;
  for (std::size_t i = 0; i < samples.points.size(); ++i) {
    const double da = sample_distance(bones, samples, distances, i, qa);
    const double db = sample_distance(bones, samples, distances, i, qb);
    if (da < db)
      near_a += samples.weights[i];
    else if (ties_count_half && da == db)
      near_a += 0.5 * samples.weights[i];
  }
  return near_a / samples.total_weight;
}

Decision decide_by_fit(const Ranking& ranking, double share) {
  Decision d;
  d.order = ranking.order;
  d.scores = ranking.scores;
  d.passed_over_score = ranking.nearest_score;
  d.joint = d.order[0];
  d.second = d.order.size() > 1 ? d.order[1] : -1;
  if (d.second < 0) {
    d.share = 1;
    d.confidence = confidence::sole_bone();
  } else {
    d.share = share;
    d.confidence = confidence::fit(share, d.scores[0], d.scores[1]);
  }
  if (ranking.nearest != d.joint) {
    d.kind = Kind::side;
    d.passed_over = ranking.nearest;  // capped later if nothing else goes to that side joint
  }
  return d;
}

Decision decide_by_position(const Skeleton& skeleton, const Vec3& centre) {
  Decision d;
  d.joint = rigid_detail::nearest_deforming_joint(skeleton, centre);
  d.order = {d.joint};
  d.scores = {(centre - skeleton[d.joint].position).norm()};
  d.confidence = confidence::no_bone();
  return d;
}

Decision decide_only_joint() {
  Decision d;
  d.joint = 0;
  d.kind = Kind::only_joint;
  d.confidence = confidence::only_joint();
  d.order = {0};
  d.scores = {0.0};
  return d;
}

}  // namespace autorig::bone_fit
