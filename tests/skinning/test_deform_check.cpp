// The referee's deformation measure (skinning/deform_check.h) and its parts: the poses (a rotation
// numpy gave for one joint), the point-to-triangle distance and its tree, the referee's shell
// numbering, and the per-shell error on small rigs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rigid_test_helpers.h"
#include "skinning/deform_check.h"
#include "skinning/triangle_distance.h"

using namespace rigid_test;
using autorig::DeformPair;
using autorig::Influence;
using autorig::PoseRig;
using autorig::Weights;

namespace {

Weights one_joint(std::size_t vertices, const std::vector<int>& joint_of_range, std::size_t range) {
  std::vector<int> joints(vertices);
  for (std::size_t v = 0; v < vertices; ++v) joints[v] = joint_of_range[v / range];
  return Weights::rigid(joints);
}

// Two joints, the child at `child`, both named for their draws.
PoseRig two_joints(const Vec3& child) {
  return {{"Root", "Arm"}, {-1, 0}, {Vec3(0, 0, 0), child}};
}

std::vector<double> errors(const Mesh& mesh, const PoseRig& rig, const Weights& truth,
                           const Weights& fresh) {
  const autorig::Shells shells = autorig::find_shells(mesh);
  const std::vector<std::pair<std::uint32_t, double>> sums;
  return autorig::shell_deform_errors(mesh, shells, autorig::referee_shell_order(mesh, shells), rig,
                                      DeformPair{truth, sums, fresh});
}

}  // namespace

TEST(DeformCheck, APoseRotationIsTheReferees) {
  // deform.pose_rotation("Hips", 5), printed by numpy.
  const autorig::Mat3 r = autorig::pose_rotation("Hips", 5, 45);
  const double expected[3][3] = {{0.9762962753408198, 0.10824223600717275, -0.18742785572003398},
                                 {-0.0680478954511444, 0.9755575633152972, 0.2089423953700879},
                                 {0.20546305429520043, -0.19123561122993676, 0.9597988718045048}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r(i, j), expected[i][j], 1e-15) << i << j;
}

TEST(DeformCheck, ChildrenTurnWithTheirParentAboutTheirOwnPivot) {
  const PoseRig rig = two_joints(Vec3(0, 1, 0));
  const std::vector<autorig::PoseMatrix> m = autorig::pose_matrices(rig, 3, 45);
  const autorig::Mat3 root = autorig::pose_rotation("Root", 3, 45);
  const autorig::Mat3 arm = autorig::pose_rotation("Arm", 3, 45);
  EXPECT_TRUE(m[0].linear.isApprox(root));
  EXPECT_TRUE(m[1].linear.isApprox(root * arm));
  // The child's pivot goes where its parent takes it.
  const Vec3 pivot = m[1].linear * Vec3(0, 1, 0) + m[1].translation;
  EXPECT_TRUE(pivot.isApprox(root * Vec3(0, 1, 0)));
}

TEST(DeformCheck, PointTriangleDistanceByRegion) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_DOUBLE_EQ(autorig::point_triangle_distance(Vec3(0.2, 0.2, 3), a, b, c), 3);  // face
  EXPECT_DOUBLE_EQ(autorig::point_triangle_distance(Vec3(-1, -1, 0), a, b, c), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(autorig::point_triangle_distance(Vec3(0.5, -2, 0), a, b, c), 2);  // edge ab
  EXPECT_DOUBLE_EQ(autorig::point_triangle_distance(Vec3(1, 1, 0), a, b, c), std::sqrt(0.5));
}

TEST(DeformCheck, TheTreeFindsWhatTestingEveryTriangleFinds) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> points;
  std::vector<autorig::Triangle> triangles;
  for (std::uint32_t t = 0; t < 300; ++t) {
    const Vec3 centre(3 * u(gen), 3 * u(gen), 3 * u(gen));
    for (int k = 0; k < 3; ++k) points.push_back(centre + 0.3 * Vec3(u(gen), u(gen), u(gen)));
    triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  const autorig::TriangleTree tree(points, triangles);
  for (int q = 0; q < 200; ++q) {
    const Vec3 p(4 * u(gen), 4 * u(gen), 4 * u(gen));
    double best = 1e300;
    for (const autorig::Triangle& t : triangles)
      best = std::min(
          best, autorig::point_triangle_distance(p, points[t[0]], points[t[1]], points[t[2]]));
    EXPECT_EQ(tree.nearest(p), best);
    EXPECT_LE(tree.nearest(p, 10.0), 10.0);  // close enough: it may stop at any triangle
  }
}

TEST(DeformCheck, ShellsAreNumberedAsTheRefereeNumbersThem) {
  // Ours go by lowest vertex, the referee's by the sorted cells of their roots: the box at x = 0
  // comes first there although its vertices come second.
  Mesh mesh;
  add_box(mesh, Vec3(5, 0, 0), Vec3(6, 1, 1));
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  const autorig::Shells shells = autorig::find_shells(mesh);
  EXPECT_EQ(autorig::referee_shell_order(mesh, shells), (std::vector<std::uint32_t>{1, 0}));
}

TEST(DeformCheck, SameWeightsGiveNoErrorAndTheWrongBoneABigOne) {
  Mesh mesh;
  add_box(mesh, Vec3(-0.2, 1.5, -0.2), Vec3(0.2, 3, 0.2));   // on the arm, past its pivot
  add_box(mesh, Vec3(-0.2, -1, -0.2), Vec3(0.2, 0.5, 0.2));  // on the root
  const PoseRig rig = two_joints(Vec3(0, 1, 0));
  const Weights truth = one_joint(16, {1, 0}, 8);
  const std::vector<double> same = errors(mesh, rig, truth, truth);
  EXPECT_EQ(same, (std::vector<double>{0, 0}));
  const std::vector<double> swapped = errors(mesh, rig, truth, one_joint(16, {0, 1}, 8));
  EXPECT_GT(swapped[0], 0.02);
  EXPECT_GT(swapped[1], 0.02);
}

TEST(DeformCheck, VerticesWithoutTruthAreLeftOutOfTheirShellsComparison) {
  Mesh mesh;
  add_box(mesh, Vec3(-0.2, 1.5, -0.2), Vec3(0.2, 3, 0.2));   // on the arm
  add_box(mesh, Vec3(-0.2, -1, -0.2), Vec3(0.2, 0.5, 0.2));  // on the root
  const PoseRig rig = two_joints(Vec3(0, 1, 0));
  const autorig::Shells shells = autorig::find_shells(mesh);
  const std::vector<std::uint32_t> order = autorig::referee_shell_order(mesh, shells);
  // The file had NaN weights on vertex 0 of the arm's box, and on all of the root's box: the
  // answer key has nothing for them.
  std::vector<int> joints(16, 1);
  for (std::size_t v = 8; v < 16; ++v) joints[v] = -1;
  joints[0] = -1;
  const Weights truth = Weights::rigid(joints);
  const std::vector<std::uint32_t> no_truth = {0, 8, 9, 10, 11, 12, 13, 14, 15};
  const std::vector<std::pair<std::uint32_t, double>> sums;
  const Weights right = one_joint(16, {1, 0}, 8);
  const std::vector<double> e = autorig::shell_deform_errors(
      mesh, shells, order, rig, DeformPair{truth, sums, right, &no_truth});
  EXPECT_EQ(e, (std::vector<double>{0, 0}));
  const Weights wrong = one_joint(16, {0, 0}, 8);
  const std::vector<double> w = autorig::shell_deform_errors(
      mesh, shells, order, rig, DeformPair{truth, sums, wrong, &no_truth});
  EXPECT_TRUE(std::isfinite(w[0]));
  EXPECT_GT(w[0], 0.02);
  EXPECT_EQ(w[1], 0);  // nothing to compare it with
  // Without the list, vertex 0 is skinned with no weight at all (to the origin), as the referee
  // skins a vertex whose weights are all zero.
  const std::vector<double> unlisted = errors(mesh, rig, truth, right);
  EXPECT_GT(unlisted[0], 0.02);
}

TEST(DeformCheck, ABallOnAJointMovesRightOnEitherSide) {
  // A ball centred on the arm's pivot turns about its own centre whichever joint carries it: its
  // surface stays (nearly) where it was, the rest of its error the facets' turning.
  Mesh mesh;
  add_sphere(mesh, Vec3(0, 1, 0), 0.3, 24);
  const PoseRig rig = two_joints(Vec3(0, 1, 0));
  const std::size_t n = mesh.vertex_count();
  const std::vector<double> e = errors(mesh, rig, one_joint(n, {1}, n), one_joint(n, {0}, n));
  EXPECT_GT(e[0], 0);
  EXPECT_LE(e[0], 0.02);
}

// ---- the vertex error (deform.py, vertex_errors)

TEST(DeformCheck, TheVertexErrorIsTheReferees) {
  // Four vertices, the last used by no face: the arm's tip given to the root, a blend given to the
  // root, a root vertex whose stored weights summed to 0.9, and one the new weights leave without
  // any (skinned to the origin, as the referee's skin() leaves it). Numbers from deform.py.
  Mesh mesh;
  for (const Vec3& p : {Vec3(0, 2, 0), Vec3(0.5, 0.5, 0), Vec3(0, -1, 0), Vec3(1, 1, 1)})
    add_vertex(mesh, p);
  mesh.add_face({0, 1, 2});
  const PoseRig rig = two_joints(Vec3(0, 1, 0));
  Weights truth;
  truth.start = {0, 1, 3, 4, 5};
  truth.influences = {{1, 1.0f}, {0, 0.5f}, {1, 0.5f}, {0, 1.0f}, {1, 1.0f}};
  const std::vector<std::pair<std::uint32_t, double>> sums = {{2, 0.9}};
  const Weights fresh = Weights::rigid({0, 0, 0, -1});
  const std::vector<double> e =
      autorig::vertex_deform_errors(mesh, rig, DeformPair{truth, sums, fresh});
  const double expected[] = {0.17953608926191011, 0.07006847766385806, 0.030151134457776372,
                             0.5997595638684154};
  ASSERT_EQ(e.size(), 4u);
  for (std::size_t v = 0; v < 4; ++v) EXPECT_NEAR(e[v], expected[v], 1e-15) << v;
  const autorig::VertexErrorSummary s = autorig::summarize_vertex_errors(e);
  EXPECT_NEAR(s.mean, 0.21987881631299, 1e-15);
  EXPECT_NEAR(s.p95, 0.5367260426774395, 1e-15);
  EXPECT_EQ(s.vertices, 4u);
  EXPECT_EQ(s.left_out, 0u);
  // The same weights on both sides: no error anywhere.
  const std::vector<std::pair<std::uint32_t, double>> none;
  for (double x : autorig::vertex_deform_errors(mesh, rig, DeformPair{truth, none, truth}))
    EXPECT_EQ(x, 0);
}

TEST(DeformCheck, VerticesWithoutTruthHaveNoVertexErrorAndTheSummaryLeavesThemOut) {
  Mesh mesh;
  add_box(mesh, Vec3(-0.2, 1.5, -0.2), Vec3(0.2, 3, 0.2));
  const PoseRig rig = two_joints(Vec3(0, 1, 0));
  std::vector<int> joints(8, 1);
  joints[3] = -1;  // the file's weights were NaN: nothing in the answer key
  const Weights truth = Weights::rigid(joints);
  const std::vector<std::uint32_t> no_truth = {3};
  const std::vector<std::pair<std::uint32_t, double>> sums;
  const Weights fresh = Weights::rigid(std::vector<int>(8, 0));
  // The file's own weights given back as the new ones.
  const Weights stored = one_joint(8, {1}, 8);
  const std::vector<double> e =
      autorig::vertex_deform_errors(mesh, rig, DeformPair{truth, sums, fresh, &no_truth});
  EXPECT_TRUE(std::isnan(e[3]));
  const autorig::VertexErrorSummary s = autorig::summarize_vertex_errors(e);
  EXPECT_EQ(s.vertices, 7u);
  EXPECT_EQ(s.left_out, 1u);
  EXPECT_GT(s.mean, 0.02);
  const autorig::VertexErrorSummary same = autorig::summarize_vertex_errors(
      autorig::vertex_deform_errors(mesh, rig, DeformPair{truth, sums, stored, &no_truth}));
  EXPECT_EQ(same.mean, 0);
  EXPECT_EQ(same.p95, 0);
}

TEST(DeformCheck, PercentilesAreNumpys) {
  // np.percentile(x, q), numpy 1.24.
  const std::vector<double> x = {0.3, 0.1, 0.7, 0.2, 0.25, 0.9, 0.05};
  EXPECT_EQ(autorig::numpy_percentile(x, 95), 0.8399999999999999);
  EXPECT_EQ(autorig::numpy_percentile(x, 50), 0.25);
  EXPECT_EQ(autorig::numpy_percentile({0.3, 0.1}, 95), 0.29);
  std::vector<double> sevenths;
  for (int k = 0; k < 21; ++k) sevenths.push_back(k / 7.0);
  EXPECT_EQ(autorig::numpy_percentile(sevenths, 95), 2.7142857142857144);
  EXPECT_EQ(autorig::numpy_percentile({4.0}, 95), 4.0);
  EXPECT_TRUE(std::isnan(autorig::numpy_percentile({}, 95)));
  const autorig::VertexErrorSummary empty = autorig::summarize_vertex_errors({});
  EXPECT_TRUE(std::isnan(empty.mean));
  EXPECT_EQ(empty.vertices, 0u);
}
