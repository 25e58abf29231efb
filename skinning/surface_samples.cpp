// Sampling a shell's surface for bone_fit (surface_samples.h).
#include "skinning/surface_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "skinning/big_arrays.h"
#include "skinning/rigid_detail.h"

namespace autorig::bone_fit {
namespace {

using rigid_detail::position;

constexpr int kMaxSplit = 8;  // a triangle is split into at most 8 x 8 samples

// Triangle (pa, pb, pc) split into k x k similar triangles, one sample at each one's centroid;
// returns its area.
double sample_triangle(const Vec3& pa, const Vec3& pb, const Vec3& pc, double spacing,
                       SurfaceSamples& out) {
  const Vec3 ab = pb - pa, ac = pc - pa;
  const double area = 0.5 * ab.cross(ac).norm();
  const double longest =
      std::sqrt(std::max({ab.squaredNorm(), (pc - pb).squaredNorm(), ac.squaredNorm()}));
  int k = 1;
  if (spacing > 0 && longest > spacing)
    k = static_cast<int>(
        std::clamp(std::ceil(longest / spacing), 1.0, static_cast<double>(kMaxSplit)));
  if (k == 1) {
    out.points.push_back(pa + ab * (1.0 / 3) + ac * (1.0 / 3));
    out.weights.push_back(area);
    return area;
  }
  const double w = area / (k * k);
  for (int u = 0; u < k; ++u)
    for (int v = 0; v < k - u; ++v) {
      out.points.push_back(pa + ab * ((u + 1.0 / 3) / k) + ac * ((v + 1.0 / 3) / k));
      out.weights.push_back(w);
      if (u + v < k - 1) {
        out.points.push_back(pa + ab * ((u + 2.0 / 3) / k) + ac * ((v + 2.0 / 3) / k));
        out.weights.push_back(w);
      }
    }
  return area;
}

void weigh_samples(SurfaceSamples& out) {
  out.total_weight = 0;
  out.centroid = Vec3::Zero();
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    out.total_weight += out.weights[i];
    out.centroid += out.weights[i] * out.points[i];
  }
  out.centroid /= out.total_weight;
  out.spread = 0;
  for (std::size_t i = 0; i < out.points.size(); ++i)
    out.spread += out.weights[i] * (out.points[i] - out.centroid).norm();
  out.spread /= out.total_weight;
}

}  // namespace

double model_size(const Mesh& mesh) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    lo = lo.cwiseMin(position(mesh, static_cast<std::uint32_t>(v)));
    hi = hi.cwiseMax(position(mesh, static_cast<std::uint32_t>(v)));
  }
  return mesh.vertex_count() ? (hi - lo).norm() : 0.0;
}

ShellFaces group_faces(const Mesh& mesh, const Shells& shells) {
  ShellFaces g;
  g.start.assign(shells.count() + 1, 0);
  auto shell_of_face = [&](std::size_t f) -> std::int32_t {
    if (mesh.face_start[f] == mesh.face_start[f + 1]) return -1;
    return shells.shell_of[mesh.face_vertices[mesh.face_start[f]]];
  };
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::int32_t s = shell_of_face(f);
    if (s >= 0) ++g.start[s + 1];
  }
  for (std::size_t s = 0; s < shells.count(); ++s) g.start[s + 1] += g.start[s];
  reserve_big(g.faces, g.start.back());
  g.faces.resize(g.start.back());
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::int32_t s = shell_of_face(f);
    if (s >= 0) g.faces[fill[s]++] = static_cast<std::uint32_t>(f);
  }
  return g;
}

Box shell_box(const Mesh& mesh, const Shells& shells, std::size_t shell) {
  Box box{Vec3::Constant(std::numeric_limits<double>::infinity()), Vec3::Zero()};
  box.hi = -box.lo;
  for (std::uint32_t k = shells.start[shell]; k < shells.start[shell + 1]; ++k) {
    box.lo = box.lo.cwiseMin(position(mesh, shells.members[k]));
    box.hi = box.hi.cwiseMax(position(mesh, shells.members[k]));
  }
  return box;
}

void sample_surface(const Mesh& mesh, const Shells& shells, const ShellFaces& faces,
                    std::size_t shell, double spacing, SurfaceSamples& out) {
  out.points.clear();
  out.weights.clear();
  double area = 0;
  for (std::uint32_t i = faces.start[shell]; i < faces.start[shell + 1]; ++i) {
    const std::uint32_t f = faces.faces[i];
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    for (std::uint32_t t = b + 1; t + 1 < e; ++t)
      area += sample_triangle(position(mesh, mesh.face_vertices[b]),
                              position(mesh, mesh.face_vertices[t]),
                              position(mesh, mesh.face_vertices[t + 1]), spacing, out);
  }
  if (!(area > 0)) {
    out.points.clear();
    out.weights.clear();
    for (std::uint32_t k = shells.start[shell]; k < shells.start[shell + 1]; ++k) {
      out.points.push_back(position(mesh, shells.members[k]));
      out.weights.push_back(1.0);
    }
  }
  weigh_samples(out);
}

}  // namespace autorig::bone_fit
