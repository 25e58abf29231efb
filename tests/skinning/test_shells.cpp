// Shell finding: welding seam splits per object, components over faces, vertices no face uses,
// degenerate and non-manifold faces, numbering, and the referee's cell rule.
#include <gtest/gtest.h>

#include "rigid_test_helpers.h"
#include "skinning/shells.h"

using namespace rigid_test;
using autorig::find_shells;
using autorig::Shells;

TEST(FindShells, ABoxSplitAtEveryCornerIsWeldedIntoOneShell) {
  Mesh mesh;
  add_split_box(mesh, Vec3(0, 0, 0), Vec3(1, 2, 3));
  ASSERT_EQ(mesh.vertex_count(), 24u);
  const Shells s = find_shells(mesh);
  ASSERT_EQ(s.count(), 1u);
  EXPECT_EQ(s.size(0), 24u);
  // Every vertex welds to the first vertex at its position.
  for (std::uint32_t v = 0; v < 24; ++v) {
    const std::uint32_t w = s.weld[v];
    EXPECT_LE(w, v);
    EXPECT_EQ(mesh.positions[w], mesh.positions[v]);
    for (std::uint32_t u = 0; u < w; ++u) EXPECT_NE(mesh.positions[u], mesh.positions[v]);
  }
}

TEST(FindShells, ASplitBoxHasOneFirstVertexPerCorner) {
  Mesh mesh;
  add_split_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Shells s = find_shells(mesh);
  std::size_t firsts = 0;
  for (std::uint32_t v = 0; v < 24; ++v) firsts += s.weld[v] == v;
  EXPECT_EQ(firsts, 8u);
}

TEST(FindShells, TwoObjectsAreNeverWeldedEvenWhereTheyShareCorners) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1), 0);
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1), 1);  // the same corners, another object
  const Shells s = find_shells(mesh);
  ASSERT_EQ(s.count(), 2u);
  EXPECT_EQ(s.shell_of[0], 0);
  EXPECT_EQ(s.shell_of[8], 1);
  EXPECT_EQ(s.weld[8], 8u);
}

TEST(FindShells, TwoBoxesOfOneObjectTouchingAtACornerAreOneShell) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  add_box(mesh, Vec3(1, 1, 1), Vec3(2, 2, 2));  // shares the corner (1, 1, 1)
  EXPECT_EQ(find_shells(mesh).count(), 1u);
}

TEST(FindShells, AVertexNoFaceUsesBelongsToNoShell) {
  Mesh mesh;
  add_vertex(mesh, Vec3(5, 5, 5));  // vertex 0: isolated
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Shells s = find_shells(mesh);
  ASSERT_EQ(s.count(), 1u);
  EXPECT_EQ(s.shell_of[0], -1);
  EXPECT_EQ(s.size(0), 8u);
  for (std::uint32_t m : s.members) EXPECT_NE(m, 0u);
}

TEST(FindShells, AnUnusedVertexAtAUsedPositionIsStillInNoShell) {
  // The referee labels input vertices: an unused twin of a used vertex stays out.
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  const std::uint32_t twin = add_vertex(mesh, Vec3(0, 0, 0));
  const Shells s = find_shells(mesh);
  EXPECT_EQ(s.shell_of[twin], -1);
  EXPECT_EQ(s.weld[twin], 0u);
}

TEST(FindShells, ADegenerateTriangleStillJoinsWhatItTouches) {
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  add_box(mesh, Vec3(3, 0, 0), Vec3(4, 1, 1));
  const std::uint32_t v = add_vertex(mesh, Vec3(2, 0, 0));
  mesh.add_face({0, v, v});  // zero area, repeated index: box 1, the new vertex
  mesh.add_face({v, 8, 8});  // and box 2
  const Shells s = find_shells(mesh);
  EXPECT_EQ(s.count(), 1u);
  EXPECT_EQ(s.size(0), 17u);
}

TEST(FindShells, ThreeTrianglesOnOneEdgeAreOneShell) {
  Mesh mesh;
  const std::uint32_t a = add_vertex(mesh, Vec3(0, 0, 0)), b = add_vertex(mesh, Vec3(0, 1, 0));
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t c = add_vertex(mesh, Vec3(std::cos(2.0 * k), 0.5, std::sin(2.0 * k)));
    mesh.add_face({a, b, c});
  }
  const Shells s = find_shells(mesh);
  ASSERT_EQ(s.count(), 1u);
  EXPECT_EQ(s.size(0), 5u);
}

TEST(FindShells, ShellsAreNumberedByTheirLowestVertexAndMembersAscend) {
  Mesh mesh;
  add_box(mesh, Vec3(10, 0, 0), Vec3(11, 1, 1));  // vertices 0..7
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));    // vertices 8..15
  // Interleave a third shell's vertices after both, with its faces listed first.
  Mesh reordered;
  reordered.positions = mesh.positions;
  add_box(reordered, Vec3(20, 0, 0), Vec3(21, 1, 1));  // vertices 16..23
  Mesh faces_first;
  faces_first.positions = reordered.positions;
  for (std::size_t f = reordered.face_count(); f-- > 0;)
    faces_first.add_face(&reordered.face_vertices[reordered.face_start[f]],
                         reordered.face_start[f + 1] - reordered.face_start[f]);
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    faces_first.add_face(&mesh.face_vertices[mesh.face_start[f]],
                         mesh.face_start[f + 1] - mesh.face_start[f]);
  const Shells s = find_shells(faces_first);
  ASSERT_EQ(s.count(), 3u);
  EXPECT_EQ(s.shell_of[0], 0);
  EXPECT_EQ(s.shell_of[8], 1);
  EXPECT_EQ(s.shell_of[16], 2);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::uint32_t i = s.start[k] + 1; i < s.start[k + 1]; ++i)
      EXPECT_LT(s.members[i - 1], s.members[i]);
}

TEST(FindShells, PositionsInOneCellOfAMillionthOfTheModelSizeWeldAndFartherOnesDoNot) {
  // Model diagonal sqrt(3): a cell is 1.73e-6 wide, cells are counted from the origin.
  Mesh mesh;
  add_box(mesh, Vec3(0, 0, 0), Vec3(1, 1, 1));
  // A triangle whose first corner is 4e-7 from box corner 7 (same cell), the others elsewhere.
  const std::uint32_t near = add_vertex(mesh, Vec3(1, 1, 1 - 4e-7));
  const std::uint32_t x = add_vertex(mesh, Vec3(0.5, 0.5, 2)),
                      y = add_vertex(mesh, Vec3(0.6, 0.5, 2));
  mesh.add_face({near, x, y});
  // And one 1e-3 away (hundreds of cells): a shell of its own.
  const std::uint32_t far = add_vertex(mesh, Vec3(1, 1, 1 - 1e-3));
  const std::uint32_t p = add_vertex(mesh, Vec3(-0.5, 0.5, 2)),
                      q = add_vertex(mesh, Vec3(-0.6, 0.5, 2));
  mesh.add_face({far, p, q});
  ASSERT_NE(mesh.positions[near], mesh.positions[7]);
  const Shells s = find_shells(mesh);
  EXPECT_EQ(s.count(), 2u);
  EXPECT_EQ(s.weld[near], 7u);
  EXPECT_EQ(s.weld[far], far);
}

TEST(FindShells, AMeshOfOnePointUsesAUnitCell) {
  Mesh mesh;
  const std::uint32_t a = add_vertex(mesh, Vec3(1, 1, 1));
  const std::uint32_t b = add_vertex(mesh, Vec3(1, 1, 1));
  mesh.add_face({a, b, a});
  const Shells s = find_shells(mesh);
  ASSERT_EQ(s.count(), 1u);
  EXPECT_EQ(s.weld[b], a);
}

TEST(FindShells, AnEmptyMeshHasNoShells) {
  const Shells s = find_shells(Mesh{});
  EXPECT_EQ(s.count(), 0u);
  EXPECT_TRUE(s.shell_of.empty());
}

TEST(FindShells, AHundredThousandSeparateTrianglesGiveAHundredThousandShells) {
  Mesh mesh;
  for (int i = 0; i < 100000; ++i) {
    const Vec3 o(i % 100, (i / 100) % 100, i / 10000);
    const std::uint32_t a = add_vertex(mesh, o), b = add_vertex(mesh, o + Vec3(0.5, 0, 0)),
                        c = add_vertex(mesh, o + Vec3(0, 0.5, 0));
    mesh.add_face({a, b, c});
  }
  const Shells s = find_shells(mesh);
  ASSERT_EQ(s.count(), 100000u);
  EXPECT_EQ(s.shell_of[299999], 99999);
}
