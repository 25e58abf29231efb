// Small meshes and skeletons made by the tests of shells, strategies, overrides and evaluation:
// boxes (with or without seam-split corners), spheres, chains of joints, and a way to run a
// strategy on them in one call.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "framework/chain.h"
#include "framework/skeleton.h"
#include "skinning/mesh.h"
#include "skinning/rigid.h"
#include "skinning/shells.h"

namespace rigid_test {

using autorig::Mesh;
using autorig::Vec3;
using autorig::Vec3f;

inline std::uint32_t add_vertex(Mesh& mesh, const Vec3& p, std::uint32_t object = 0) {
  mesh.positions.push_back(p.cast<float>());
  if (!mesh.object.empty() || object != 0) {
    mesh.object.resize(mesh.positions.size() - 1, 0);
    mesh.object.push_back(object);
  }
  return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

// An axis-aligned box as 8 shared corners and 12 triangles.
inline void add_box(Mesh& mesh, const Vec3& lo, const Vec3& hi, std::uint32_t object = 0) {
  std::uint32_t v[8];
  for (int i = 0; i < 8; ++i)
    v[i] = add_vertex(
        mesh, Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()),
        object);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.add_face({v[q[0]], v[q[1]], v[q[2]]});
    mesh.add_face({v[q[0]], v[q[2]], v[q[3]]});
  }
}

// The same box as an exporter writes it with split normals: 4 corners of its own per side (24
// vertices, each corner position three times).
inline void add_split_box(Mesh& mesh, const Vec3& lo, const Vec3& hi, std::uint32_t object = 0) {
  auto corner = [&](int i) {
    return Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    std::uint32_t a = add_vertex(mesh, corner(q[0]), object),
                  b = add_vertex(mesh, corner(q[1]), object),
                  c = add_vertex(mesh, corner(q[2]), object),
                  d = add_vertex(mesh, corner(q[3]), object);
    mesh.add_face({a, b, c, d});
  }
}

// A UV sphere: `rings` x `segments` quads, poles as single vertices.
inline void add_sphere(Mesh& mesh, const Vec3& centre, double radius, int rings = 8,
                       int segments = 12) {
  const double pi = 3.14159265358979323846;
  const std::uint32_t top = add_vertex(mesh, centre + Vec3(0, radius, 0));
  std::vector<std::uint32_t> ring;
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double th = pi * r / rings, ph = 2 * pi * s / segments;
      ring.push_back(
          add_vertex(mesh, centre + radius * Vec3(std::sin(th) * std::cos(ph), std::cos(th),
                                                  std::sin(th) * std::sin(ph))));
    }
  const std::uint32_t bottom = add_vertex(mesh, centre - Vec3(0, radius, 0));
  auto at = [&](int r, int s) { return ring[(r - 1) * segments + (s % segments)]; };
  for (int s = 0; s < segments; ++s) mesh.add_face({top, at(1, s + 1), at(1, s)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      mesh.add_face({at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
  for (int s = 0; s < segments; ++s)
    mesh.add_face({bottom, at(rings - 1, s), at(rings - 1, s + 1)});
}

// A flat grid of n x n small triangles pairs on the plane y = `y`, x and z in [lo, hi]: many
// vertices on little area.
inline void add_dense_cap(Mesh& mesh, double y, double lo, double hi, int n) {
  std::vector<std::uint32_t> v;
  for (int i = 0; i <= n; ++i)
    for (int k = 0; k <= n; ++k)
      v.push_back(add_vertex(mesh, Vec3(lo + (hi - lo) * i / n, y, lo + (hi - lo) * k / n)));
  auto at = [&](int i, int k) { return v[i * (n + 1) + k]; };
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      mesh.add_face({at(i, k), at(i + 1, k), at(i + 1, k + 1)});
      mesh.add_face({at(i, k), at(i + 1, k + 1), at(i, k + 1)});
    }
}

struct JointSpec {
  std::string id;
  std::string parent;  // empty for a root
  Vec3 position;
  std::string module = {};  // non-empty: made by a template module
};

// A skeleton from a list (parents first). Orientations stay identity.
inline autorig::Skeleton skeleton(std::initializer_list<JointSpec> joints) {
  autorig::Skeleton sk;
  for (const JointSpec& j : joints) {
    autorig::Joint joint;
    joint.id = j.id;
    joint.parent = j.parent.empty() ? -1 : sk.index(j.parent);
    joint.position = j.position;
    joint.module = j.module;
    sk.add(joint);
  }
  return sk;
}

// The skeleton's chains as an imported file gets them (from the hierarchy).
inline autorig::ChainSet hierarchy_chains(const autorig::Skeleton& sk) {
  return autorig::ChainSet(sk, autorig::chains_from_hierarchy(sk));
}

// Runs a strategy on a mesh and a skeleton; keeps the shells for the caller.
struct StrategyRun {
  autorig::Shells shells;
  std::vector<autorig::ShellAssignment> shell;
  const autorig::Skeleton* skeleton = nullptr;
  std::string joint(std::size_t s) const {
    const int j = shell.at(s).joint;
    return j < 0 ? "(none)" : (*skeleton)[j].id;
  }
  std::string candidate(std::size_t s, std::size_t k) const {
    return (*skeleton)[shell.at(s).candidates.at(k)].id;
  }
};

inline StrategyRun run(autorig::RigidStrategy strategy, const Mesh& mesh,
                       const autorig::Skeleton& sk, const autorig::ChainSet& chains,
                       double review_threshold = 0.5) {
  StrategyRun r;
  r.skeleton = &sk;
  r.shells = autorig::find_shells(mesh);
  const autorig::RigidInput input{mesh, r.shells, sk, chains};
  autorig::RigidOptions options;
  options.review_threshold = review_threshold;
  r.shell = strategy(input, options);
  return r;
}

// The shell holding input vertex v.
inline std::size_t shell_at(const StrategyRun& r, std::uint32_t v) {
  return r.shells.shell_of.at(v);
}

inline std::string shared_models() {
  return std::string(AUTORIG_SHARED_DIR) + "/models";
}
inline bool shared_models_present() {
  return std::filesystem::is_directory(shared_models());
}

inline std::string temp_file(const std::string& name, const std::string& text) {
  std::filesystem::path dir = std::filesystem::path(AUTORIG_BINARY_DIR) / "test_output" / "rigid";
  std::filesystem::create_directories(dir);
  std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace rigid_test
