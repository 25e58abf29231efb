// The referee's deformation measure (see deform_check.h), step for step: the poses from numpy's
// generator, skinning with each set of weights, then per shell the two one-sided largest
// distances. The referee tests every sampled vertex against every triangle; here a vertex is
// tested against a bounding-volume hierarchy of the other surface's triangles, and only while it
// could still raise the shell's error (a vertex whose own other position, a corner of the other
// surface, is no farther than the error found so far cannot), which gives the same maximum.
// Vertices without truth drop out of their shell's sample and triangles after the sample is drawn,
// so that the shared sampler draws for every shell exactly what the referee's draws.
#include "skinning/deform_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "framework/error.h"
#include "skinning/pose_random.h"
#include "skinning/surface_samples.h"
#include "skinning/triangle_distance.h"

namespace autorig {
namespace {

// Per shell, its triangles in the shell's own vertex numbering (a vertex's place among the
// shell's members); a face of more than three corners is fanned from its first.
std::vector<std::vector<Triangle>> shell_triangles(const Mesh& mesh, const Shells& shells) {
  std::vector<std::uint32_t> local(mesh.vertex_count(), 0);
  for (std::size_t s = 0; s < shells.count(); ++s)
    for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k)
      local[shells.members[k]] = k - shells.start[s];
  std::vector<std::vector<Triangle>> out(shells.count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    if (e - b < 3) continue;
    const std::int32_t s = shells.shell_of[mesh.face_vertices[b]];
    if (s < 0) continue;
    for (std::uint32_t k = b + 1; k + 1 < e; ++k)
      out[static_cast<std::size_t>(s)].push_back({local[mesh.face_vertices[b]],
                                                  local[mesh.face_vertices[k]],
                                                  local[mesh.face_vertices[k + 1]]});
  }
  return out;
}

// A vertex's weights by joint, merged and divided by their sum (the referee's dense rows).
void normalised(const Weights& w, std::uint32_t v, std::vector<Influence>& out) {
  out.clear();
  double sum = 0;
  for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i) {
    const Influence& inf = w.influences[i];
    auto same = std::find_if(out.begin(), out.end(),
                             [&](const Influence& o) { return o.joint == inf.joint; });
    if (same == out.end())
      out.push_back(inf);
    else
      same->weight += inf.weight;
    sum += inf.weight;
  }
  for (Influence& inf : out) inf.weight = static_cast<float>(inf.weight / std::max(sum, 1e-12));
}

double weight_of(const std::vector<Influence>& list, int joint) {
  for (const Influence& inf : list)
    if (inf.joint == joint) return inf.weight;
  return 0;
}

// Whether the two skinnings agree on every vertex of shell s that has truth (`lacking`, per mesh
// vertex, is empty when all have).
bool same_weights(const Shells& shells, std::size_t s, const DeformPair& pair,
                  const std::vector<char>& lacking, double eps) {
  std::vector<Influence> a, b;
  for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
    const std::uint32_t v = shells.members[k];
    if (!lacking.empty() && lacking[v]) continue;
    normalised(pair.truth, v, a);
    normalised(pair.fresh, v, b);
    for (const Influence& inf : a)
      if (!(std::abs(inf.weight - weight_of(b, inf.joint)) < eps)) return false;
    for (const Influence& inf : b)
      if (!(std::abs(inf.weight - weight_of(a, inf.joint)) < eps)) return false;
  }
  return true;
}

// Linear blend skinning of vertex v at bind position p, scaled by `scale` (empty: 1); a vertex
// without weights goes to the origin, as the referee's skin() takes it.
Vec3 skin_vertex(const Weights& w, std::uint32_t v, const Vec3& p, const std::vector<double>& scale,
                 const std::vector<PoseMatrix>& pose) {
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i) {
    const PoseMatrix& m = pose[static_cast<std::size_t>(w.influences[i].joint)];
    sum += static_cast<double>(w.influences[i].weight) * (m.linear * p + m.translation);
  }
  return scale.empty() ? sum : sum * scale[v];
}

// Linear blend skinning of the shell's vertices, each scaled by `scale` (empty: 1).
std::vector<Vec3> skin_shell(const Mesh& mesh, const Shells& shells, std::size_t s,
                             const Weights& w, const std::vector<double>& scale,
                             const std::vector<PoseMatrix>& pose) {
  std::vector<Vec3> out;
  out.reserve(shells.size(s));
  for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
    const std::uint32_t v = shells.members[k];
    out.push_back(skin_vertex(w, v, mesh.positions[v].cast<double>(), scale, pose));
  }
  return out;
}

// Every pose's skinning matrices.
std::vector<std::vector<PoseMatrix>> all_poses(const PoseRig& rig, const DeformOptions& options) {
  std::vector<std::vector<PoseMatrix>> poses;
  for (int p = 0; p < options.poses; ++p)
    poses.push_back(pose_matrices(rig, p, options.max_degrees));
  return poses;
}

// Per vertex, the sum its weights are stored with: `sums` spread out, empty when there are none.
std::vector<double> stored_sums(const std::vector<std::pair<std::uint32_t, double>>* sums,
                                std::size_t vertices) {
  std::vector<double> scale;
  if (!sums || sums->empty()) return scale;
  scale.assign(vertices, 1.0);
  for (const auto& [v, sum] : *sums) scale[v] = sum;
  return scale;
}

void check_weights(const Mesh& mesh, const PoseRig& rig, const DeformPair& weights) {
  if (weights.truth.vertex_count() != mesh.vertex_count() ||
      weights.fresh.vertex_count() != mesh.vertex_count())
    throw Error(mesh.file, "", "the weights to compare do not have one list per vertex");
  for (const Weights* w : {&weights.truth, &weights.fresh})
    for (const Influence& inf : w->influences)
      if (inf.joint < 0 || static_cast<std::size_t>(inf.joint) >= rig.names.size())
        throw Error(mesh.file, "", "the weights to compare name a joint the rig lacks");
}

// max(worst, the largest distance from the sampled `points` to the surface's triangles).
double one_sided(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& sample,
                 const std::vector<Vec3>& surface, const std::vector<Triangle>& triangles,
                 double worst) {
  const TriangleTree tree(surface, triangles);
  for (std::uint32_t q : sample) {
    if ((points[q] - surface[q]).norm() <= worst) continue;  // its own corner is close enough
    worst = std::max(worst, tree.nearest(points[q], worst));
  }
  return worst;
}

// The referee's sample of a shell's vertices (local places, ascending): all of them, or
// max_points drawn without replacement by the shared sampler.
std::vector<std::uint32_t> sample_of(std::size_t count, std::size_t max_points,
                                     NumpyRandom& sampler) {
  std::vector<std::uint32_t> out;
  if (count <= max_points) {
    for (std::size_t i = 0; i < count; ++i) out.push_back(static_cast<std::uint32_t>(i));
    return out;
  }
  for (std::int64_t i : sampler.choice_without_replacement(static_cast<std::int64_t>(count),
                                                           static_cast<std::int64_t>(max_points)))
    out.push_back(static_cast<std::uint32_t>(i));
  std::sort(out.begin(), out.end());
  return out;
}

double bind_diagonal(const Mesh& mesh, const Shells& shells, std::size_t s) {
  Vec3 lo = mesh.positions[shells.members[shells.start[s]]].cast<double>(), hi = lo;
  for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
    const Vec3 p = mesh.positions[shells.members[k]].cast<double>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double d = (hi - lo).norm();
  return d == 0 ? 1.0 : d;
}

// Per mesh vertex, whether it has no truth; empty when every vertex has. Per shell, whether any of
// its vertices lacks truth.
struct Lacking {
  std::vector<char> vertex, shell;
  Lacking(const DeformPair& pair, const Shells& shells) : shell(shells.count(), 0) {
    if (!pair.no_truth || pair.no_truth->empty()) return;
    vertex.assign(shells.shell_of.size(), 0);
    for (std::uint32_t v : *pair.no_truth) {
      if (v >= vertex.size()) continue;
      vertex[v] = 1;
      if (shells.shell_of[v] >= 0) shell[static_cast<std::size_t>(shells.shell_of[v])] = 1;
    }
  }
};

// The shell's sample and triangles (local places) without the vertices that lack truth.
void drop_lacking(const Shells& shells, std::size_t s, const std::vector<char>& lacking,
                  std::vector<std::uint32_t>& sample, std::vector<Triangle>& triangles) {
  auto lacks = [&](std::uint32_t local) {
    return lacking[shells.members[shells.start[s] + local]];
  };
  std::erase_if(sample, lacks);
  std::erase_if(triangles,
                [&](const Triangle& t) { return lacks(t[0]) || lacks(t[1]) || lacks(t[2]); });
}

// What one shell's error is measured with.
struct ShellPoses {
  const Mesh& mesh;
  const Shells& shells;
  const DeformPair& weights;
  const std::vector<double>& scale;        // the truth's stored sums per vertex; empty: all 1
  const std::vector<double>& fresh_scale;  // the same for the new weights
  const std::vector<std::vector<PoseMatrix>>& poses;
};

double shell_error(const ShellPoses& in, std::size_t s, const std::vector<std::uint32_t>& sample,
                   const std::vector<Triangle>& triangles) {
  if (sample.empty() || triangles.empty()) return 0;
  double worst = 0;
  for (const std::vector<PoseMatrix>& pose : in.poses) {
    const std::vector<Vec3> a = skin_shell(in.mesh, in.shells, s, in.weights.truth, in.scale, pose);
    const std::vector<Vec3> b =
        skin_shell(in.mesh, in.shells, s, in.weights.fresh, in.fresh_scale, pose);
    worst = one_sided(b, sample, a, triangles, worst);
    worst = one_sided(a, sample, b, triangles, worst);
  }
  return worst / bind_diagonal(in.mesh, in.shells, s);
}

}  // namespace

PoseRig pose_rig(const Skeleton& skeleton) {
  PoseRig rig;
  for (const Joint& j : skeleton.joints()) {
    rig.names.push_back(j.id);
    rig.parents.push_back(j.parent);
    rig.pivots.push_back(j.position);
  }
  return rig;
}

Mat3 pose_rotation(const std::string& name, int pose, double max_degrees) {
  NumpyRandom rng({crc32(name), static_cast<std::uint64_t>(pose)});
  Vec3 axis;
  for (int k = 0; k < 3; ++k) axis[k] = rng.standard_normal();
  const double angle = rng.uniform(0, max_degrees) * (std::numbers::pi / 180);
  const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const double x = axis[0] / norm, y = axis[1] / norm, z = axis[2] / norm;
  const double c = std::cos(angle), s = std::sin(angle), C = 1 - std::cos(angle);
  Mat3 r;
  r << c + x * x * C, x * y * C - z * s, x * z * C + y * s,  //
      y * x * C + z * s, c + y * y * C, y * z * C - x * s,   //
      z * x * C - y * s, z * y * C + x * s, c + z * z * C;
  return r;
}

std::vector<PoseMatrix> pose_matrices(const PoseRig& rig, int pose, double max_degrees) {
  const std::size_t n = rig.names.size();
  std::vector<PoseMatrix> out(n);
  std::vector<char> done(n, 0);
  std::vector<int> chain;
  for (std::size_t j0 = 0; j0 < n; ++j0) {
    // Climb to the nearest posed ancestor, then pose the way back down.
    for (int j = static_cast<int>(j0); j >= 0 && !done[static_cast<std::size_t>(j)];
         j = rig.parents[static_cast<std::size_t>(j)])
      chain.push_back(j);
    for (; !chain.empty(); chain.pop_back()) {
      const auto j = static_cast<std::size_t>(chain.back());
      const Mat3 r = pose_rotation(rig.names[j], pose, max_degrees);
      PoseMatrix local{r, rig.pivots[j] - r * rig.pivots[j]};
      if (rig.parents[j] >= 0) {
        const PoseMatrix& p = out[static_cast<std::size_t>(rig.parents[j])];
        local = {p.linear * local.linear, p.linear * local.translation + p.translation};
      }
      out[j] = local;
      done[j] = 1;
    }
  }
  return out;
}

std::vector<double> shell_deform_errors(const Mesh& mesh, const Shells& shells,
                                        const std::vector<std::uint32_t>& referee_order,
                                        const PoseRig& rig, const DeformPair& weights,
                                        const DeformOptions& options) {
  check_weights(mesh, rig, weights);
  const std::vector<std::vector<PoseMatrix>> poses = all_poses(rig, options);
  const std::vector<double> scale = stored_sums(&weights.truth_sums, mesh.vertex_count());
  const std::vector<double> fresh_scale = stored_sums(weights.fresh_sums, mesh.vertex_count());
  const std::vector<std::vector<Triangle>> triangles = shell_triangles(mesh, shells);
  const Lacking lacking(weights, shells);
  const ShellPoses in{mesh, shells, weights, scale, fresh_scale, poses};
  std::vector<double> error(shells.count(), 0.0);
  NumpyRandom sampler({7});
  for (std::uint32_t s : referee_order) {
    // The referee poses every shell with a vertex lacking truth (NaN never compares equal), so
    // its sampler draws for them all.
    if (!lacking.shell[s] && same_weights(shells, s, weights, {}, options.same_weights)) continue;
    std::vector<std::uint32_t> sample = sample_of(shells.size(s), options.max_points, sampler);
    if (!lacking.shell[s]) {
      error[s] = shell_error(in, s, sample, triangles[s]);
      continue;
    }
    if (same_weights(shells, s, weights, lacking.vertex, options.same_weights)) continue;
    std::vector<Triangle> kept = triangles[s];
    drop_lacking(shells, s, lacking.vertex, sample, kept);
    error[s] = shell_error(in, s, sample, kept);
  }
  return error;
}

std::vector<double> shell_deform_errors(const SkinnedFile& file, const Shells& shells,
                                        const Weights& fresh, const DeformOptions& options) {
  const PoseRig rig = pose_rig(file.rig.skeleton);
  const DeformPair pair{file.answer_key, file.answer_key_sums, fresh,
                        &file.not_finite_weights.vertices};
  return shell_deform_errors(file.mesh, shells, referee_shell_order(file.mesh, shells), rig, pair,
                             options);
}

std::vector<double> vertex_deform_errors(const Mesh& mesh, const PoseRig& rig,
                                         const DeformPair& weights, const DeformOptions& options) {
  check_weights(mesh, rig, weights);
  const std::size_t n = mesh.vertex_count();
  std::vector<double> error(n, 0.0);
  if (n == 0) return error;
  const std::vector<std::vector<PoseMatrix>> poses = all_poses(rig, options);
  const std::vector<double> scale = stored_sums(&weights.truth_sums, n);
  const std::vector<double> fresh_scale = stored_sums(weights.fresh_sums, n);
  const double size = bone_fit::model_size(mesh);
  const double diagonal = size == 0 ? 1.0 : size;
  for (std::uint32_t v = 0; v < n; ++v) {
    const Vec3 p = mesh.positions[v].cast<double>();
    double worst = 0;
    for (const std::vector<PoseMatrix>& pose : poses) {
      const Vec3 a = skin_vertex(weights.truth, v, p, scale, pose);
      const Vec3 b = skin_vertex(weights.fresh, v, p, fresh_scale, pose);
      worst = std::max(worst, (a - b).norm());
    }
    error[v] = worst / diagonal;
  }
  if (weights.no_truth)
    for (std::uint32_t v : *weights.no_truth)
      if (v < n) error[v] = std::numeric_limits<double>::quiet_NaN();
  return error;
}

std::vector<double> vertex_deform_errors(const SkinnedFile& file, const Weights& fresh,
                                         const DeformOptions& options) {
  const DeformPair pair{file.answer_key, file.answer_key_sums, fresh,
                        &file.not_finite_weights.vertices};
  return vertex_deform_errors(file.mesh, pose_rig(file.rig.skeleton), pair, options);
}

double numpy_percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  // numpy: virtual index (n - 1) * quantile, the quantile being q / 100.
  const double at = static_cast<double>(values.size() - 1) * (q / 100);
  const double below = std::floor(at);
  const auto i = static_cast<std::size_t>(below);
  const std::size_t j = std::min(i + 1, values.size() - 1);
  const double t = at - below, a = values[i], b = values[j], diff = b - a;
  return t >= 0.5 ? b - diff * (1 - t) : a + diff * t;
}

VertexErrorSummary summarize_vertex_errors(const std::vector<double>& errors) {
  VertexErrorSummary out;
  std::vector<double> kept;
  kept.reserve(errors.size());
  for (double e : errors)
    if (std::isnan(e))
      ++out.left_out;
    else
      kept.push_back(e);
  out.vertices = kept.size();
  double sum = 0;
  for (double e : kept) sum += e;
  out.mean = kept.empty() ? std::numeric_limits<double>::quiet_NaN()
                          : sum / static_cast<double>(kept.size());
  out.p95 = numpy_percentile(std::move(kept), 95);
  return out;
}

ReskinnedWeights reskinned_weights(const SkinnedFile& original, const SkinnedFile& copy) {
  if (copy.mesh.vertex_count() != original.mesh.vertex_count())
    throw Error(copy.mesh.file, "",
                "refused: it has " + std::to_string(copy.mesh.vertex_count()) +
                    " skinned vertices, the original " +
                    std::to_string(original.mesh.vertex_count()));
  const Skeleton& theirs = copy.rig.skeleton;
  std::vector<int> joint_of(theirs.size(), -1);
  for (std::size_t j = 0; j < theirs.size(); ++j) {
    const std::optional<int> k = original.rig.skeleton.find(theirs[j].id);
    if (!k)
      throw Error(copy.mesh.file, "", "refused: joint " + theirs[j].id + " is not in the original");
    joint_of[j] = *k;
  }
  ReskinnedWeights out{copy.answer_key, copy.answer_key_sums, copy.not_finite_weights.vertices};
  for (Influence& inf : out.weights.influences)
    inf.joint = joint_of[static_cast<std::size_t>(inf.joint)];
  return out;
}

}  // namespace autorig
