// TriangleTree's segment queries (skinning/triangle_distance.h): segments through a closed box's
// faces are blocked, segments that stop short of a face, run beside the box or stay inside it are
// not; a segment from a vertex of the surface is not blocked by the triangles that vertex lies on;
// and a surface of many triangles (the hierarchy's inner nodes) answers as testing every triangle
// would.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "skinning/triangle_distance.h"

using autorig::TriangleTree;
using autorig::Vec3;
using Triangles = std::vector<std::array<std::uint32_t, 3>>;

namespace {

// The unit cube [0, 1]^3, two triangles a face.
void unit_cube(std::vector<Vec3>& positions, Triangles& triangles) {
  for (int k = 0; k < 8; ++k) positions.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) {
    triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                         static_cast<std::uint32_t>(f[2])});
    triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[2]),
                         static_cast<std::uint32_t>(f[3])});
  }
}

}  // namespace

TEST(TriangleTreeSegments, AFaceBetweenTheEndsBlocks) {
  std::vector<Vec3> positions;
  Triangles triangles;
  unit_cube(positions, triangles);
  const TriangleTree walls(positions, triangles);
  EXPECT_TRUE(walls.blocked(Vec3(0.3, 0.4, 0.5), Vec3(0.3, 0.4, 1.5), 0));   // out through the top
  EXPECT_TRUE(walls.blocked(Vec3(-1, 0.3, 0.6), Vec3(2, 0.3, 0.6), 0));      // right through
  EXPECT_FALSE(walls.blocked(Vec3(0.3, 0.4, 0.2), Vec3(0.6, 0.7, 0.8), 0));  // inside
  EXPECT_FALSE(walls.blocked(Vec3(0.3, 0.4, 1.2), Vec3(0.6, 0.7, 3.0), 0));  // above it
  EXPECT_FALSE(walls.blocked(Vec3(0.3, 0.4, 0.5), Vec3(0.3, 0.4, 0.9), 0));  // short of the top
  EXPECT_FALSE(walls.blocked(Vec3(-1, 2, 0.5), Vec3(2, 2, 0.5), 0));         // beside it
}

TEST(TriangleTreeSegments, AVertexsOwnTrianglesDoNotBlockIt) {
  std::vector<Vec3> positions;
  Triangles triangles;
  unit_cube(positions, triangles);
  const TriangleTree walls(positions, triangles);
  // From the corner (1, 1, 1) into the cube and out of the far corner's faces.
  EXPECT_FALSE(walls.blocked(Vec3(1, 1, 1), Vec3(0.5, 0.5, 0.5), 1e-3));
  EXPECT_TRUE(walls.blocked(Vec3(1, 1, 1), Vec3(-0.5, 0.3, 0.2), 1e-3));
}

TEST(TriangleTreeSegments, ManyTrianglesAnswerAsTestingEveryOne) {
  // Random small triangles in a box; the hierarchy's answer for random segments against one
  // TriangleTree per triangle (a leaf each, so no hierarchy).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> in(0, 10), offset(-0.5, 0.5);
  std::vector<Vec3> positions;
  Triangles triangles;
  for (std::uint32_t t = 0; t < 2000; ++t) {
    const Vec3 c(in(random), in(random), in(random));
    for (int k = 0; k < 3; ++k)
      positions.push_back(c + Vec3(offset(random), offset(random), offset(random)));
    triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  const TriangleTree all(positions, triangles);
  std::vector<TriangleTree> each;
  std::vector<Triangles> one(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) one[t] = {triangles[t]};
  for (std::size_t t = 0; t < triangles.size(); ++t) each.emplace_back(positions, one[t]);
  int blocked = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 a(in(random), in(random), in(random)), b(in(random), in(random), in(random));
    bool any = false;
    for (const TriangleTree& e : each) any = any || e.blocked(a, b, 0);
    EXPECT_EQ(all.blocked(a, b, 0), any) << "segment " << k;
    blocked += any;
  }
  EXPECT_GT(blocked, 30) << "the test would say little if few segments met a triangle";
  EXPECT_LT(blocked, 290);
}
