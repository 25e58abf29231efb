// Smooth weights (skinning/smooth_weights.h) on small meshes made here: tubes and capsules around
// joint chains, straight and bent over a middle joint. What every smooth shell's weights must be
// (each vertex covered, at most the influences asked for, summing to 1, each in (0, 1]), the two
// sides of a UV seam alike, ends on their own bone and the bend blended with no jump between
// neighbours, the same weights at any scale, broken meshes (holes, non-manifold edges, pieces,
// degenerate triangles, unused vertices) weighted without a throw, joints that do not deform left
// without weight, and skin_modes' choice of rigid or smooth under each mode and override.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "framework/rig.h"
#include "rigid_test_helpers.h"
#include "skinning/pipeline.h"
#include "skinning/smooth_weights.h"

using namespace rigid_test;
using autorig::ForcedTreatment;
using autorig::Influence;
using autorig::Quat;
using autorig::RigidInput;
using autorig::ShellAssignment;
using autorig::SkinMode;
using autorig::SmoothInfluences;
using autorig::SmoothOptions;

namespace {

constexpr double kPi = 3.14159265358979323846;

// One ring of a tube: its vertices at centre + radius (cos a * u + sin a * v).
struct Ring {
  Vec3 centre, u, v;
  double radius;
};

// A tube through `rings`, each of `segments` vertices joined to the next ring by quads. With
// `seam`, each ring's first vertex is repeated at its end (a UV seam: two vertices at one place,
// the quads on either side using one each). `poles`: a cap vertex before the first ring and after
// the last (a closed surface), else the ends stay open. Returns each ring's vertices.
std::vector<std::vector<std::uint32_t>> add_tube(Mesh& mesh, const std::vector<Ring>& rings,
                                                 int segments, bool seam,
                                                 const std::vector<Vec3>& poles = {}) {
  std::vector<std::vector<std::uint32_t>> out;
  for (const Ring& r : rings) {
    std::vector<std::uint32_t> ring;
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      ring.push_back(
          add_vertex(mesh, r.centre + r.radius * (std::cos(a) * r.u + std::sin(a) * r.v)));
    }
    if (seam) ring.push_back(add_vertex(mesh, Vec3(mesh.positions[ring[0]].cast<double>())));
    out.push_back(ring);
  }
  const int width = seam ? segments + 1 : segments;
  auto at = [&](std::size_t r, int s) { return out[r][seam ? s : s % segments]; };
  for (std::size_t r = 0; r + 1 < out.size(); ++r)
    for (int s = 0; s < (seam ? width - 1 : segments); ++s)
      mesh.add_face({at(r, s), at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
  if (poles.size() == 2) {
    const std::uint32_t first = add_vertex(mesh, poles[0]), last = add_vertex(mesh, poles[1]);
    const std::size_t end = out.size() - 1;
    for (int s = 0; s < (seam ? width - 1 : segments); ++s) {
      mesh.add_face({first, at(0, s + 1), at(0, s)});
      mesh.add_face({last, at(end, s), at(end, s + 1)});
    }
  }
  return out;
}

// A straight capsule along +y from y0 to y1 (hemispherical ends of `radius`), split at a UV seam.
std::vector<std::vector<std::uint32_t>> add_capsule(Mesh& mesh, double y0, double y1, double radius,
                                                    double step = 0.1) {
  std::vector<Ring> rings;
  const Vec3 x(1, 0, 0), z(0, 0, 1);
  const int cap_rings = 4;
  for (int k = 1; k <= cap_rings; ++k) {  // the lower hemisphere, from the pole out
    const double th = kPi / 2 * k / cap_rings;
    rings.push_back({Vec3(0, y0 + radius - radius * std::cos(th), 0), x, z, radius * std::sin(th)});
  }
  for (double y = y0 + radius + step; y < y1 - radius - step / 2; y += step)
    rings.push_back({Vec3(0, y, 0), x, z, radius});
  for (int k = cap_rings; k >= 1; --k) {
    const double th = kPi / 2 * k / cap_rings;
    rings.push_back({Vec3(0, y1 - radius + radius * std::cos(th), 0), x, z, radius * std::sin(th)});
  }
  return add_tube(mesh, rings, 12, true, {Vec3(0, y0, 0), Vec3(0, y1, 0)});
}

// A tube of radius 0.2 up the y axis from the origin to y = 1.6, a quarter circle of radius 0.4
// round the bend (which the knee at (0, 2, 0) lies inside), then along +x from x = 0.4 to 1.6:
// rings 0.05 apart on the straight parts, 2.5 degrees apart on the bend (bone heat turns from one
// bone to the other within a few of them on its outer side). Open ends, no seam.
constexpr int kBendSteps = 36;
constexpr int kBendRing = 32 + kBendSteps / 2;  // the ring half way round the bend
std::vector<std::vector<std::uint32_t>> add_bent_tube(Mesh& mesh) {
  std::vector<Ring> rings;
  const Vec3 z(0, 0, 1);
  for (int k = 0; k <= 32; ++k) rings.push_back({Vec3(0, 0.05 * k, 0), Vec3(1, 0, 0), z, 0.2});
  for (int k = 1; k < kBendSteps; ++k) {
    const double th = kPi - kPi / 2 * k / kBendSteps;
    const Vec3 out(std::cos(th), std::sin(th), 0);
    rings.push_back({Vec3(0.4, 1.6, 0) + 0.4 * out, -out, z, 0.2});
  }
  for (int k = 0; k <= 24; ++k)
    rings.push_back({Vec3(0.4 + 0.05 * k, 2, 0), Vec3(0, -1, 0), z, 0.2});
  return add_tube(mesh, rings, 12, false);
}

// The bent tube's chain: hip (origin) -> knee (the bend) -> foot (x = 2, past the tube's end),
// each joint's local +y aimed down its bone as an imported rig's are.
autorig::Skeleton bent_chain(double scale = 1) {
  autorig::Skeleton sk = skeleton({{"hip", "", scale * Vec3(0, 0, 0)},
                                   {"knee", "hip", scale * Vec3(0, 2, 0)},
                                   {"foot", "knee", scale * Vec3(2, 2, 0)}});
  const Quat to_x(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitZ()));  // local +y to world +x
  sk[1].orientation = to_x;
  sk[2].orientation = to_x;
  return sk;
}

// A straight chain up +y: j0 at the origin, j1 at y = 1, j2 at y = 2 (so a capsule from 0 to 2
// holds two bones; j2's own bone starts at its end).
autorig::Skeleton straight_chain() {
  return skeleton(
      {{"j0", "", Vec3(0, 0, 0)}, {"j1", "j0", Vec3(0, 1, 0)}, {"j2", "j1", Vec3(0, 2, 0)}});
}

// A mesh, its shells and a skeleton kept together, so a RigidInput can point at them.
struct Scene {
  Mesh mesh;
  autorig::Skeleton skeleton;
  autorig::Shells shells;
  autorig::ChainSet chains;
  void finish() {
    shells = autorig::find_shells(mesh);
    chains = hierarchy_chains(skeleton);
  }
  RigidInput input() const { return {mesh, shells, skeleton, chains}; }
  std::vector<std::uint32_t> all_shells() const {
    std::vector<std::uint32_t> out(shells.count());
    for (std::uint32_t s = 0; s < out.size(); ++s) out[s] = s;
    return out;
  }
  std::vector<SmoothInfluences> weights(const SmoothOptions& options = {}) const {
    return autorig::smooth_weights(input(), all_shells(), options);
  }
};

Scene bent_tube_scene(double scale = 1) {
  Scene s;
  add_bent_tube(s.mesh);
  for (auto& p : s.mesh.positions) p *= static_cast<float>(scale);
  s.skeleton = bent_chain(scale);
  s.finish();
  return s;
}

double weight_on(const SmoothInfluences& w, int joint) {
  for (const Influence& i : w)
    if (i.joint == joint) return i.weight;
  return 0;
}

// The mesh's vertex nearest q (the first of equally near ones).
std::size_t nearest_vertex(const Mesh& mesh, const Vec3& q) {
  std::size_t best = 0;
  for (std::size_t v = 1; v < mesh.vertex_count(); ++v)
    if ((mesh.positions[v].cast<double>() - q).norm() <
        (mesh.positions[best].cast<double>() - q).norm())
      best = v;
  return best;
}

std::size_t influence_count(const SmoothInfluences& w) {
  return static_cast<std::size_t>(
      std::count_if(w.begin(), w.end(), [](const Influence& i) { return i.joint >= 0; }));
}

// Every vertex of a shell has 1 .. max_influences distinct joints of the skeleton, strongest first,
// finite weights in (0, 1] summing to 1, the unused entries at the end; a vertex in no shell has
// none.
void expect_valid(const Scene& s, const std::vector<SmoothInfluences>& w, std::size_t max = 4) {
  ASSERT_EQ(w.size(), s.mesh.vertex_count());
  for (std::size_t v = 0; v < w.size(); ++v) {
    const std::size_t n = influence_count(w[v]);
    if (s.shells.shell_of[v] < 0) {
      EXPECT_EQ(n, 0u) << "vertex " << v << " is in no shell";
      continue;
    }
    ASSERT_GE(n, 1u) << "vertex " << v;
    EXPECT_LE(n, max) << "vertex " << v;
    double sum = 0;
    for (std::size_t k = 0; k < w[v].size(); ++k) {
      const Influence& i = w[v][k];
      if (k >= n) {
        EXPECT_EQ(i.joint, -1) << "vertex " << v << ": a gap before entry " << k;
        continue;
      }
      EXPECT_LT(i.joint, static_cast<int>(s.skeleton.size())) << "vertex " << v;
      EXPECT_TRUE(std::isfinite(i.weight)) << "vertex " << v;
      EXPECT_GT(i.weight, 0.0f) << "vertex " << v;
      EXPECT_LE(i.weight, 1.0f) << "vertex " << v;
      if (k > 0) {
        EXPECT_GE(w[v][k - 1].weight, i.weight) << "vertex " << v << ": strongest first";
      }
      for (std::size_t q = 0; q < k; ++q) EXPECT_NE(w[v][q].joint, i.joint) << "vertex " << v;
      sum += i.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-5) << "vertex " << v;
  }
}

// The largest difference in any joint's weight across an edge of the mesh's faces.
double largest_step(const Mesh& mesh, const std::vector<SmoothInfluences>& w, int joints) {
  double worst = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t first = mesh.face_start[f], n = mesh.face_start[f + 1] - first;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t a = mesh.face_vertices[first + k],
                          b = mesh.face_vertices[first + (k + 1) % n];
      for (int j = 0; j < joints; ++j)
        worst = std::max(worst, std::abs(weight_on(w[a], j) - weight_on(w[b], j)));
    }
  }
  return worst;
}

}  // namespace

// ---- what every smooth shell's weights are
// --------------------------------------------------------

TEST(SmoothWeights, CoverEveryVertexOfACapsuleWithAtMostFourWeightsSummingToOne) {
  Scene s;
  add_capsule(s.mesh, -0.1, 2.1, 0.3);
  s.skeleton = straight_chain();
  s.finish();
  ASSERT_EQ(s.shells.count(), 1u);
  const auto w = s.weights();
  expect_valid(s, w);
  // Bone heat blends: the capsule holds two bones, so some vertices have several influences.
  std::size_t blended = 0;
  for (const auto& v : w) blended += influence_count(v) > 1;
  EXPECT_GT(blended, 0u);
}

TEST(SmoothWeights, KeepTheInfluencesAskedForAndDropTheFaintOnes) {
  // Eight short bones in one long tube: a vertex feels more than two of them.
  Scene s;
  add_capsule(s.mesh, -0.1, 4.1, 0.6);
  s.skeleton = skeleton({{"b0", "", Vec3(0, 0, 0)},
                         {"b1", "b0", Vec3(0, 0.5, 0)},
                         {"b2", "b1", Vec3(0, 1.0, 0)},
                         {"b3", "b2", Vec3(0, 1.5, 0)},
                         {"b4", "b3", Vec3(0, 2.0, 0)},
                         {"b5", "b4", Vec3(0, 2.5, 0)},
                         {"b6", "b5", Vec3(0, 3.0, 0)},
                         {"b7", "b6", Vec3(0, 3.5, 0)},
                         {"b8", "b7", Vec3(0, 4.0, 0)}});
  s.finish();
  const auto four = s.weights();
  expect_valid(s, four, 4);
  std::size_t more_than_two = 0;
  for (const auto& v : four) more_than_two += influence_count(v) > 2;
  EXPECT_GT(more_than_two, 0u) << "the test needs vertices with more than two influences";
  SmoothOptions two;
  two.max_influences = 2;
  expect_valid(s, s.weights(two), 2);
  // Every influence after the strongest is at least min_weight (renormalising only raises it).
  for (const auto& v : four)
    for (std::size_t k = 1; k < influence_count(v); ++k) EXPECT_GE(v[k].weight, 0.01f - 1e-6f);
}

TEST(SmoothWeights, TheTwoSidesOfAUvSeamGetIdenticalWeights) {
  Scene s;
  const auto rings = add_capsule(s.mesh, -0.1, 2.1, 0.3);
  s.skeleton = straight_chain();
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  std::size_t seams = 0;
  for (const auto& ring : rings) {
    const std::uint32_t a = ring.front(), b = ring.back();
    ASSERT_NE(a, b);
    ASSERT_EQ(s.mesh.positions[a], s.mesh.positions[b]) << "a seam is two vertices at one place";
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(w[a][k].joint, w[b][k].joint) << "ring vertex " << a;
      EXPECT_EQ(w[a][k].weight, w[b][k].weight) << "ring vertex " << a;
    }
    ++seams;
  }
  EXPECT_GT(seams, 10u);
}

TEST(SmoothWeights, ABentTubeIsOnItsOwnBoneAtTheEndsAndBlendedAtTheBend) {
  Scene s;
  const auto rings = add_bent_tube(s.mesh);
  s.skeleton = bent_chain();
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  const int hip = 0, knee = 1, foot = 2;
  for (std::uint32_t v : rings.front()) EXPECT_GE(weight_on(w[v], hip), 0.95) << "vertex " << v;
  for (std::uint32_t v : rings.back()) EXPECT_GE(weight_on(w[v], knee), 0.95) << "vertex " << v;
  // The foot's bone starts past the tube's end: it takes little.
  for (const auto& v : w) EXPECT_LT(weight_on(v, foot), 0.2);
  // Half way round the bend, every vertex is a blend of the two bones meeting there.
  for (std::uint32_t v : rings[kBendRing]) {
    EXPECT_GE(weight_on(w[v], hip), 0.15) << "vertex " << v;
    EXPECT_GE(weight_on(w[v], knee), 0.15) << "vertex " << v;
  }
  // The hip's share falls ring by ring along the tube (the mean of each ring), from all to none.
  double previous = 1.0;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    double mean = 0;
    for (std::uint32_t v : rings[r])
      mean += weight_on(w[v], hip) / static_cast<double>(rings[r].size());
    EXPECT_LE(mean, previous + 1e-3) << "ring " << r;
    previous = mean;
  }
  EXPECT_LT(previous, 0.05);
  // No jump between neighbours: rigid weights jump by 1 at the bend; bone heat's steepest step is
  // on its outer side, where the far side of the knee is shared by both bones (about 0.22).
  EXPECT_LT(largest_step(s.mesh, w, 3), 0.3);
}

TEST(SmoothWeights, AreTheSameAtAnyScale) {
  const Scene unit = bent_tube_scene(1);
  const auto expected = unit.weights();
  for (double scale : {1000.0, 0.001}) {
    const Scene scaled = bent_tube_scene(scale);
    const auto w = scaled.weights();
    expect_valid(scaled, w);
    ASSERT_EQ(w.size(), expected.size());
    double worst = 0;
    for (std::size_t v = 0; v < w.size(); ++v)
      for (int j = 0; j < 3; ++j)
        worst = std::max(worst, std::abs(weight_on(w[v], j) - weight_on(expected[v], j)));
    EXPECT_LT(worst, 1e-4) << "scale " << scale;
  }
}

// ---- broken meshes
// ---------------------------------------------------------------------------------

namespace {

// The straight capsule and chain, then `damage` done to the mesh.
template <class Damage>
Scene damaged_capsule(Damage damage) {
  Scene s;
  const auto rings = add_capsule(s.mesh, -0.1, 2.1, 0.3);
  damage(s.mesh, rings);
  s.skeleton = straight_chain();
  s.finish();
  return s;
}

// Every vertex of the mesh skinned (through the pipeline, --mode smooth): one list summing to 1.
void expect_every_vertex_weighted(const Scene& s) {
  autorig::Rig rig;
  rig.skeleton = s.skeleton;
  rig.chains = s.chains;
  autorig::RigidSkinOptions options;
  options.mode = SkinMode::smooth;
  autorig::RigidSkinResult result;
  ASSERT_NO_THROW(result = autorig::rigid_skin(s.mesh, rig, options));
  ASSERT_EQ(result.weights.vertex_count(), s.mesh.vertex_count());
  for (std::size_t v = 0; v < s.mesh.vertex_count(); ++v) {
    double sum = 0;
    for (std::uint32_t k = result.weights.start[v]; k < result.weights.start[v + 1]; ++k) {
      EXPECT_TRUE(std::isfinite(result.weights.influences[k].weight)) << "vertex " << v;
      sum += result.weights.influences[k].weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-5) << "vertex " << v;
  }
}

void expect_robust(const Scene& s) {
  std::vector<SmoothInfluences> w;
  ASSERT_NO_THROW(w = s.weights());
  expect_valid(s, w);
  expect_every_vertex_weighted(s);
}

using Rings = std::vector<std::vector<std::uint32_t>>;

}  // namespace

TEST(SmoothWeightsOnBrokenMeshes, AHole) {
  const Scene s = damaged_capsule([](Mesh& mesh, const Rings&) {
    // Three neighbouring quads of the middle removed.
    Mesh holed = mesh;
    holed.face_start = {0};
    holed.face_vertices.clear();
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      if (f < 120 || f > 122)
        holed.add_face(mesh.face_vertices.data() + mesh.face_start[f],
                       mesh.face_start[f + 1] - mesh.face_start[f]);
    mesh = holed;
  });
  ASSERT_EQ(s.shells.count(), 1u);
  expect_robust(s);
}

TEST(SmoothWeightsOnBrokenMeshes, ANonManifoldEdge) {
  const Scene s = damaged_capsule([](Mesh& mesh, const Rings& rings) {
    // A fin on the edge between two ring vertices: three faces on that edge.
    const std::uint32_t a = rings[8][3], b = rings[9][3];
    const std::uint32_t tip = add_vertex(mesh, Vec3(1.0, 1.0, 0.5));
    mesh.add_face({a, b, tip});
  });
  expect_robust(s);
}

TEST(SmoothWeightsOnBrokenMeshes, SeveralPieces) {
  const Scene s = damaged_capsule([](Mesh& mesh, const Rings&) {
    add_box(mesh, Vec3(0.5, 0.2, -0.1), Vec3(0.7, 0.4, 0.1));
    add_sphere(mesh, Vec3(0, 1.5, 0.8), 0.1);
    add_split_box(mesh, Vec3(-3, 5, -3), Vec3(-2.9, 5.1, -2.9));  // far from every bone
  });
  ASSERT_EQ(s.shells.count(), 4u);
  expect_robust(s);
}

TEST(SmoothWeightsOnBrokenMeshes, DegenerateTrianglesAndAnUnusedVertex) {
  const Scene s = damaged_capsule([](Mesh& mesh, const Rings& rings) {
    const std::uint32_t a = rings[10][0], b = rings[10][6];
    // Zero area: a vertex half way between two others, and a triangle with a corner twice.
    const Vec3 middle = 0.5 * (mesh.positions[a] + mesh.positions[b]).cast<double>();
    mesh.add_face({a, b, add_vertex(mesh, middle)});
    mesh.add_face({a, a, b});
    add_vertex(mesh, Vec3(0.1, 1.0, 0.1));  // used by no face
  });
  ASSERT_EQ(s.shells.shell_of.back(), -1);
  expect_robust(s);
}

TEST(SmoothWeightsOnBrokenMeshes, AMeshOfDegenerateTrianglesOnly) {
  Scene s;
  for (int k = 0; k < 5; ++k) {
    const std::uint32_t a = add_vertex(s.mesh, Vec3(0.1, 0.3 * k, 0));
    const std::uint32_t b = add_vertex(s.mesh, Vec3(0.1, 0.3 * k + 0.2, 0));
    const std::uint32_t c = add_vertex(s.mesh, Vec3(0.1, 0.3 * k + 0.1, 0));
    s.mesh.add_face({a, b, c});
  }
  s.skeleton = straight_chain();
  s.finish();
  expect_robust(s);
}

// ---- which joints take weight
// ----------------------------------------------------------------------

TEST(SmoothWeights, AJointThatDoesNotDeformGetsNoWeight) {
  Scene s;
  add_capsule(s.mesh, -0.1, 2.1, 0.3);
  s.skeleton = straight_chain();
  s.skeleton[1].deform = false;
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  for (std::size_t v = 0; v < w.size(); ++v) EXPECT_EQ(weight_on(w[v], 1), 0.0) << "vertex " << v;
  // And with no joint that deforms, nothing at all.
  for (std::size_t j = 0; j < s.skeleton.size(); ++j) s.skeleton[j].deform = false;
  for (const auto& v : s.weights()) EXPECT_EQ(influence_count(v), 0u);
}

// ---- skin_modes
// ------------------------------------------------------------------------------------

namespace {

// The bent tube (shell 0) and a small plate just below the hip (shell 1): the plate holds the hip
// joint, but every bit of it is nearest the hip's bone.
Scene tube_and_plate() {
  Scene s;
  add_bent_tube(s.mesh);
  add_box(s.mesh, Vec3(-0.3, -0.08, -0.3), Vec3(0.3, 0.02, 0.3));
  s.skeleton = bent_chain();
  s.finish();
  return s;
}

// Assignments as a strategy that doubts every shell (probability `blended` that no one joint
// moves it) would give them, each on the hip.
std::vector<ShellAssignment> doubted(std::size_t shells, double blended) {
  std::vector<ShellAssignment> out(shells);
  for (ShellAssignment& a : out) {
    a.joint = 0;
    a.blended = blended;
  }
  return out;
}

}  // namespace

TEST(SkinModes, RigidModeMakesNothingSmooth) {
  const Scene s = tube_and_plate();
  ASSERT_EQ(s.shells.count(), 2u);
  const auto modes = autorig::skin_modes(s.input(), doubted(2, 0.99), SkinMode::rigid);
  ASSERT_EQ(modes.treatments.size(), 2u);
  for (const auto& t : modes.treatments) {
    EXPECT_FALSE(t.smooth) << t.reason;
    EXPECT_EQ(t.reason, "rigid (--mode rigid)");
  }
  EXPECT_TRUE(modes.smooth.empty());
}

TEST(SkinModes, SmoothModeMakesEverythingSmooth) {
  const Scene s = tube_and_plate();
  const auto modes = autorig::skin_modes(s.input(), doubted(2, 0.0), SkinMode::smooth);
  ASSERT_EQ(modes.treatments.size(), 2u);
  for (const auto& t : modes.treatments) {
    EXPECT_TRUE(t.smooth) << t.reason;
    EXPECT_EQ(t.reason.rfind("smooth (--mode smooth)", 0), 0u) << t.reason;
    EXPECT_GE(t.strongest, 0);
  }
  ASSERT_EQ(modes.smooth.size(), s.mesh.vertex_count());
  for (std::size_t v = 0; v < s.mesh.vertex_count(); ++v)
    EXPECT_GE(modes.smooth[v][0].joint, 0) << "vertex " << v;
  EXPECT_EQ(modes.treatments[1].strongest, 0) << "the plate is the hip's";
}

TEST(SkinModes, ForcedTreatmentsWinOverTheMode) {
  const Scene s = tube_and_plate();
  const std::vector<ForcedTreatment> tube_rigid{ForcedTreatment::rigid, ForcedTreatment::none};
  auto modes = autorig::skin_modes(s.input(), doubted(2, 0.99), SkinMode::smooth, tube_rigid);
  EXPECT_FALSE(modes.treatments[0].smooth);
  EXPECT_EQ(modes.treatments[0].reason, "rigid: an override says so");
  EXPECT_TRUE(modes.treatments[1].smooth);
  const std::vector<ForcedTreatment> plate_smooth{ForcedTreatment::none, ForcedTreatment::smooth};
  modes = autorig::skin_modes(s.input(), doubted(2, 0.0), SkinMode::rigid, plate_smooth);
  EXPECT_FALSE(modes.treatments[0].smooth);
  EXPECT_TRUE(modes.treatments[1].smooth);
  EXPECT_EQ(modes.treatments[1].reason.rfind("smooth: an override says so", 0), 0u)
      << modes.treatments[1].reason;
  ASSERT_EQ(modes.smooth.size(), s.mesh.vertex_count());
  EXPECT_GE(modes.smooth[s.shells.members[s.shells.start[1]]][0].joint, 0);
}

TEST(SkinModes, AutomaticBlendsTheBendAndKeepsAPlateOnAJointRigid) {
  const Scene s = tube_and_plate();
  const auto modes = autorig::skin_modes(s.input(), doubted(2, 0.99), SkinMode::automatic);
  ASSERT_EQ(modes.treatments.size(), 2u);
  EXPECT_TRUE(modes.treatments[0].smooth) << modes.treatments[0].reason;
  EXPECT_EQ(modes.treatments[0].reason.rfind("smooth: its skin bends at the", 0), 0u)
      << modes.treatments[0].reason;
  EXPECT_FALSE(modes.treatments[1].smooth) << modes.treatments[1].reason;
  EXPECT_EQ(modes.treatments[1].reason.rfind("rigid: bone heat puts 100% on hip", 0), 0u)
      << modes.treatments[1].reason;
  // The same tube, when the strategy is sure one joint moves it, stays rigid too.
  const auto sure = autorig::skin_modes(s.input(), doubted(2, 0.05), SkinMode::automatic);
  EXPECT_FALSE(sure.treatments[0].smooth) << sure.treatments[0].reason;
}

TEST(SkinModes, AutomaticKeepsAPlateBesideABoneRigid) {
  // A plate beside the hip's bone, holding no joint: nothing bends it, bone heat is not asked.
  Scene s;
  add_bent_tube(s.mesh);
  add_box(s.mesh, Vec3(0.3, 0.8, -0.05), Vec3(0.5, 1.2, 0.05));
  s.skeleton = bent_chain();
  s.finish();
  ASSERT_EQ(s.shells.count(), 2u);
  const auto modes = autorig::skin_modes(s.input(), doubted(2, 0.99), SkinMode::automatic);
  EXPECT_FALSE(modes.treatments[1].smooth);
  EXPECT_EQ(modes.treatments[1].reason, "rigid: no joint lies inside it, so none bends it");
  // Through the pipeline, with the default strategy: the plate is whole on the hip.
  autorig::Rig rig;
  rig.skeleton = s.skeleton;
  rig.chains = s.chains;
  const auto result = autorig::rigid_skin(s.mesh, rig, {});
  ASSERT_EQ(result.treatments.size(), 2u);
  EXPECT_FALSE(result.treatments[1].smooth);
  for (std::uint32_t k = s.shells.start[1]; k < s.shells.start[2]; ++k) {
    const std::uint32_t v = s.shells.members[k];
    ASSERT_EQ(result.weights.start[v + 1] - result.weights.start[v], 1u) << "vertex " << v;
    EXPECT_EQ(result.weights.influences[result.weights.start[v]].joint, 0) << "vertex " << v;
  }
}

namespace {

// The bent tube (shell 0), which its strategy doubts, and a small box inside it around the knee's
// bone (shell 1, an eye in its socket), which the strategy is sure of, on the hip.
struct SeatedScene {
  Scene scene;
  std::vector<ShellAssignment> assignments;
};

SeatedScene tube_and_seated_box() {
  SeatedScene out;
  Scene& s = out.scene;
  add_bent_tube(s.mesh);
  add_box(s.mesh, Vec3(1.1, 1.85, -0.05), Vec3(1.3, 1.95, 0.05));
  s.skeleton = bent_chain();
  s.finish();
  out.assignments = doubted(2, 0.99);
  out.assignments[1].blended = 0.05;
  out.assignments[1].confidence = 0.8;
  return out;
}

}  // namespace

TEST(SkinModes, APieceSeatedInSmoothSkinTakesTheJointBoneHeatGivesIt) {
  SeatedScene seated = tube_and_seated_box();
  const Scene& s = seated.scene;
  ASSERT_EQ(s.shells.count(), 2u);
  auto modes = autorig::skin_modes(s.input(), seated.assignments, SkinMode::automatic);
  ASSERT_TRUE(modes.treatments[0].smooth) << modes.treatments[0].reason;
  const autorig::ShellTreatment& piece = modes.treatments[1];
  EXPECT_FALSE(piece.smooth) << "it still moves as one";
  EXPECT_EQ(piece.strongest, 1) << piece.reason;
  EXPECT_GT(piece.share, 0.95);
  EXPECT_EQ(piece.reason.rfind("rigid: a piece seated in smooth skin", 0), 0u) << piece.reason;
  EXPECT_NE(piece.reason.find("the rigid strategy chose hip"), std::string::npos) << piece.reason;
  // Where the strategy already chose that joint, the piece keeps its treatment and reason.
  seated.assignments[1].joint = 1;
  modes = autorig::skin_modes(s.input(), seated.assignments, SkinMode::automatic);
  EXPECT_EQ(modes.treatments[1].strongest, -1);
  EXPECT_EQ(modes.treatments[1].reason, "rigid: no joint lies inside it, so none bends it");
}

TEST(SkinModes, OverridesKeepASeatedPieceWhereTheyPutIt) {
  SeatedScene seated = tube_and_seated_box();
  const Scene& s = seated.scene;
  const std::vector<ForcedTreatment> piece_rigid{ForcedTreatment::none, ForcedTreatment::rigid};
  auto modes = autorig::skin_modes(s.input(), seated.assignments, SkinMode::automatic, piece_rigid);
  EXPECT_EQ(modes.treatments[1].strongest, -1);
  EXPECT_EQ(modes.treatments[1].reason, "rigid: an override says so");
  seated.assignments[1].overridden = true;  // an override named the hip
  modes = autorig::skin_modes(s.input(), seated.assignments, SkinMode::automatic);
  EXPECT_EQ(modes.treatments[1].strongest, -1) << modes.treatments[1].reason;
  // Under --mode rigid nothing is smooth, so nothing is seated.
  seated.assignments[1].overridden = false;
  modes = autorig::skin_modes(s.input(), seated.assignments, SkinMode::rigid);
  EXPECT_EQ(modes.treatments[1].strongest, -1);
}

// ---- visibility
// ------------------------------------------------------------------------------------

namespace {

// Turns each of `joints` so that its local +y (the aim axis of an imported rig) points along
// `axis`.
void aim_along(autorig::Skeleton& sk, std::initializer_list<int> joints, const Vec3& axis) {
  for (int j : joints) sk[j].orientation = Quat::FromTwoVectors(Vec3::UnitY(), axis);
}

// A flat closed tube along z: elliptic rings of x in [-0.5, 0.5] and y in [0, 0.2] from z = -1 to
// 1, closed by a pole at each end (z = -1.05 and 1.05). The rings have an odd number of vertices,
// so that no segment a test draws through the middle passes exactly through an edge or a vertex.
void add_flat_tube(Mesh& mesh) {
  std::vector<Ring> rings;
  for (int k = 0; k <= 20; ++k)
    rings.push_back({Vec3(0, 0.1, -1 + 0.1 * k), Vec3(0.5, 0, 0), Vec3(0, 0.1, 0), 1.0});
  add_tube(mesh, rings, 15, false, {Vec3(0, 0.1, -1.05), Vec3(0, 0.1, 1.05)});
}

// A capsule (add_capsule) from y0 to y1 around `sk`.
Scene capsule_scene(double y0, double y1, double radius, autorig::Skeleton sk) {
  Scene s;
  add_capsule(s.mesh, y0, y1, radius);
  s.skeleton = std::move(sk);
  s.finish();
  return s;
}

// A capsule (add_capsule) along +x from x0 to x1, its axis at height y: add_capsule's, turned from
// +y to +x.
void add_capsule_along_x(Mesh& mesh, double x0, double x1, double radius, double y) {
  const std::size_t first = mesh.vertex_count();
  add_capsule(mesh, x0, x1, radius);
  for (std::size_t v = first; v < mesh.vertex_count(); ++v) {
    auto& p = mesh.positions[v];
    p = autorig::Vec3f(p.y(), static_cast<float>(y) - p.x(), p.z());
  }
}

// Every vertex's weight on `joint` is 0.
void expect_no_weight_on(const std::vector<SmoothInfluences>& w, int joint) {
  for (std::size_t v = 0; v < w.size(); ++v)
    EXPECT_EQ(weight_on(w[v], joint), 0.0) << "vertex " << v;
}

}  // namespace

TEST(SmoothWeights, ABoneBehindTheSurfaceGivesNoHeat) {
  // A flat closed tube (add_flat_tube: x in [-0.5, 0.5], y in [0, 0.2]) around joint a's bone,
  // which runs inside it at x = 0.3; joint c's bone lies just above its top, across the middle. The
  // middle of the bottom face is nearer c's bone (0.25) than a's (0.32), but a wall of skin stands
  // between: the bottom is a's.
  // c's bone lies off the rings, so that no segment tested passes exactly through an edge. Both
  // hang from the rig's root, inside the tube, which places the rig and has no bone (a root
  // outside the skin would be a placement control, and have none either).
  Scene s;
  add_flat_tube(s.mesh);
  s.skeleton = skeleton({{"root", "", Vec3(0, 0.1, -0.5)},
                         {"a", "root", Vec3(0.3, 0.1, -0.9)},
                         {"b", "a", Vec3(0.3, 0.1, 0.9)},
                         {"c", "root", Vec3(-0.4, 0.25, 0.03)},
                         {"d", "c", Vec3(0.4, 0.25, 0.03)}});
  aim_along(s.skeleton, {1, 2}, Vec3::UnitZ());
  aim_along(s.skeleton, {3, 4}, Vec3::UnitX());
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  const std::size_t bottom = nearest_vertex(s.mesh, Vec3(0, 0, 0)),
                    top = nearest_vertex(s.mesh, Vec3(0, 0.2, 0));
  ASSERT_NE(bottom, top);
  EXPECT_GT(weight_on(w[bottom], 1), 0.5) << "the bottom's middle sees only a's bone";
  EXPECT_GT(weight_on(w[top], 3), 0.5) << "the top's middle sees c's bone, just above it";
}

TEST(SmoothWeights, SkinThatSeesNoBoneSharesItsHeatAmongTheBonesAsNearAsItsNearest) {
  // A flat closed tube (add_flat_tube: x in [-0.5, 0.5], y in [0, 0.2]) over three bones that
  // run along z below it, at y = -0.1: p's at x = -0.05, q's at x = 0.12 and r's at x = 0.45. The
  // top's middle sees none of them: the tube's bottom stands between. It is 0.30 from p's bone,
  // 0.35 from q's (within a quarter of the nearest: without a line of sight the two say about the
  // same) and 0.58 from r's. So p and q share its heat and r gives it none. The bottom's middle
  // sees p's bone, 0.1 below it, and is p's. The three hang from the rig's root, inside the tube,
  // which places the rig and has no bone.
  Scene s;
  add_flat_tube(s.mesh);
  s.skeleton = skeleton({{"root", "", Vec3(0, 0.1, -0.5)},
                         {"p", "root", Vec3(-0.05, -0.1, -0.9)},
                         {"p_end", "p", Vec3(-0.05, -0.1, 0.9)},
                         {"q", "root", Vec3(0.12, -0.1, -0.9)},
                         {"q_end", "q", Vec3(0.12, -0.1, 0.9)},
                         {"r", "root", Vec3(0.45, -0.1, -0.9)},
                         {"r_end", "r", Vec3(0.45, -0.1, 0.9)}});
  aim_along(s.skeleton, {1, 2, 3, 4, 5, 6}, Vec3::UnitZ());
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  const std::size_t top = nearest_vertex(s.mesh, Vec3(0, 0.2, 0)),
                    bottom = nearest_vertex(s.mesh, Vec3(0, 0, 0));
  ASSERT_NE(bottom, top);
  EXPECT_GT(weight_on(w[top], 1), 0.3) << "p's bone is the nearest to the top's middle";
  EXPECT_GT(weight_on(w[top], 3), 0.3) << "q's bone is as near, within a quarter";
  EXPECT_LT(weight_on(w[top], 5), 0.1) << "r's bone is twice as far";
  EXPECT_GT(weight_on(w[bottom], 1), 0.6) << "the bottom's middle sees p's bone";
}

TEST(SmoothWeights, ALeafsBoneRunsToWhereItsSkinEnds) {
  // A capsule from y = 0 to 3 around a short chain: j0 at the bottom, the leaf j1 at y = 0.2 (a
  // jaw, a head: its parent says its bone is 0.2 long, its skin says 3). Beside the capsule's top,
  // outside it, runs the bone of another joint, q. The top's skin is j1's: its bone runs up the
  // capsule to the skin's end, not 0.2 past the joint.
  const Scene s = capsule_scene(0, 3, 0.3,
                                skeleton({{"j0", "", Vec3(0, 0, 0)},
                                          {"j1", "j0", Vec3(0, 0.2, 0)},
                                          {"q", "", Vec3(0.8, 2.0, 0)},
                                          {"q_end", "q", Vec3(0.8, 3.0, 0)}}));
  const auto w = s.weights();
  expect_valid(s, w);
  const std::size_t top_side = nearest_vertex(s.mesh, Vec3(0.3, 2.8, 0));
  EXPECT_GT(weight_on(w[top_side], 1), 0.5) << "the top of j1's skin";
  EXPECT_LT(weight_on(w[top_side], 2), 0.5);
}

TEST(SmoothWeights, AHubOutsideTheSkinGetsNoBone) {
  // A capsule from y = 0 to 2 around two chains up +y (a, a2, a3 at y = 0.2, 0.8, 1.4; b, b2 at
  // 1.8, 2.1), a and b children of a handle just above the capsule's top (z = 0.5; the top is at
  // z = 0.3). Every joint's local +y is world +y (the chain's aim axis), so the handle's children
  // are both off its axis. (The handle sits under a root, which places the rig.)
  // A bone for the handle would run in the air just over the top, nearer the top's skin than the
  // bones inside: the handle gets none.
  const Scene s = capsule_scene(0, 2, 0.3,
                                skeleton({{"root", "", Vec3(0, 0, 0)},
                                          {"handle", "root", Vec3(0, 1, 0.5)},
                                          {"a", "handle", Vec3(0, 0.2, 0)},
                                          {"a2", "a", Vec3(0, 0.8, 0)},
                                          {"a3", "a2", Vec3(0, 1.4, 0)},
                                          {"b", "handle", Vec3(0, 1.8, 0)},
                                          {"b2", "b", Vec3(0, 2.1, 0)}}));
  const auto w = s.weights();
  expect_valid(s, w);
  expect_no_weight_on(w, 1);
}

TEST(SmoothWeights, ARootOutsideTheSkinGetsNoBone) {
  // A capsule from y = 0 to 3 around a chain up +y (hips, spine, head at y = 0.5, 1.5, 2.5), under
  // a root on the ground below it (y = -1): a walking man's `Root`, a mannequin's root between its
  // feet. The root's bone would run up through the air into the capsule's bottom and take it; the
  // root is a placement control, and gets none.
  const Scene s = capsule_scene(0, 3, 0.3,
                                skeleton({{"root", "", Vec3(0, -1, 0)},
                                          {"hips", "root", Vec3(0, 0.5, 0)},
                                          {"spine", "hips", Vec3(0, 1.5, 0)},
                                          {"head", "spine", Vec3(0, 2.5, 0)}}));
  const auto w = s.weights();
  expect_valid(s, w);
  expect_no_weight_on(w, 0);
  EXPECT_GT(weight_on(w[nearest_vertex(s.mesh, Vec3(0, 0, 0))], 1), 0.9)
      << "the bottom is the hips'";
}

TEST(SmoothWeights, SkinBehindTheStartOfABranchingBoneIsThePartsItBranchesOff) {
  // A trunk: a capsule of radius 0.6 from y = 0 to 4 around a chain up +y (pelvis, chest, neck at
  // y = 0.7, 2, 3.3). An arm branches off the chest at (0.45, 2, 0), inside the trunk, and runs
  // along +x to x = 2, its skin a capsule from x = 0.55 to 2.2. The trunk's skin at 60 degrees
  // round from the arm, (0.3, 2, 0.52), lies behind the arm's start: 0.54 from it, 0.6 from the
  // chain's bones. By distance alone it would be the arm's (0.6 of it, and 0.4 the trunk's); it is
  // the trunk's. The trunk's skin at 30 degrees, (0.52, 2, 0.3), lies beside the arm's bone, 0.3
  // from it: the arm's.
  Scene s;
  add_capsule(s.mesh, 0, 4, 0.6);
  const std::size_t trunk_vertices = s.mesh.vertex_count();
  add_capsule_along_x(s.mesh, 0.55, 2.2, 0.3, 2);
  s.skeleton = skeleton({{"pelvis", "", Vec3(0, 0.7, 0)},
                         {"chest", "pelvis", Vec3(0, 2, 0)},
                         {"neck", "chest", Vec3(0, 3.3, 0)},
                         {"arm", "chest", Vec3(0.45, 2, 0)},
                         {"hand", "arm", Vec3(2, 2, 0)}});
  aim_along(s.skeleton, {3, 4}, Vec3::UnitX());
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  const std::size_t behind = nearest_vertex(s.mesh, Vec3(0.3, 2, 0.52)),
                    beside = nearest_vertex(s.mesh, Vec3(0.52, 2, 0.3));
  ASSERT_LT(behind, trunk_vertices);
  ASSERT_LT(beside, trunk_vertices);
  EXPECT_GT(weight_on(w[behind], 0) + weight_on(w[behind], 1), 0.6)
      << "behind the arm's start: the trunk's";
  EXPECT_GT(weight_on(w[beside], 3), 0.5) << "beside the arm's bone: the arm's";
}

TEST(SmoothWeights, AFootUnderTheRootCarriesOnTheBoneItEnds) {
  // A frog's IK foot. The rig's root stands on the ground at y = -5, with three children: a leg
  // (leg0 at y = 0, its leaf leg1 at 1, whose bone runs on to 2), an IK foot at the leg's tip
  // (y = 2), and an arm across the body at y = 6 (arm0 at x = -2, arm1 at 2). The leg and foot's
  // skin is a capsule up to y = 3.3; the arm's is a capsule round its bone. The foot's distance
  // back to the root (7) is no bone length: its bone carries the leg's last bone on, to where its
  // skin ends, and does not run on through the arm.
  Scene s;
  add_capsule(s.mesh, -0.3, 3.3, 0.3);
  add_capsule_along_x(s.mesh, -2.3, 2.3, 0.3, 6);
  s.skeleton = skeleton({{"root", "", Vec3(0, -5, 0)},
                         {"leg0", "root", Vec3(0, 0, 0)},
                         {"leg1", "leg0", Vec3(0, 1, 0)},
                         {"foot", "root", Vec3(0, 2, 0)},
                         {"arm0", "root", Vec3(-2, 6, 0)},
                         {"arm1", "arm0", Vec3(2, 6, 0)}});
  aim_along(s.skeleton, {4, 5}, Vec3::UnitX());
  s.finish();
  const auto w = s.weights();
  expect_valid(s, w);
  const std::size_t on_foot = nearest_vertex(s.mesh, Vec3(0.3, 2.8, 0)),
                    on_arm = nearest_vertex(s.mesh, Vec3(0, 6.3, 0));
  EXPECT_GT(weight_on(w[on_foot], 3), 0.5) << "the foot's own skin";
  EXPECT_GT(weight_on(w[on_arm], 4), 0.9) << "the arm's skin, which the foot's bone stops short of";
  EXPECT_EQ(weight_on(w[on_arm], 3), 0.0);
}
