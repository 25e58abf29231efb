// BoxGrid (skinning/spatial_grid.h): what it finds is what testing every pair finds.
#include <gtest/gtest.h>

#include <random>

#include "skinning/spatial_grid.h"

namespace {

using autorig::Box;
using autorig::BoxGrid;
using autorig::Vec3;

std::vector<Box> random_boxes(std::mt19937& rng, int count, double world, double largest) {
  std::uniform_real_distribution<double> at(0, world), size(0, largest);
  std::vector<Box> boxes;
  for (int i = 0; i < count; ++i) {
    const Vec3 lo(at(rng), at(rng), at(rng));
    boxes.push_back({lo, lo + Vec3(size(rng), size(rng), size(rng))});
  }
  return boxes;
}

std::vector<std::size_t> brute_force(const BoxGrid& grid, const Box& query, std::size_t skip) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (i != skip && grid.meet(query, grid.box(i))) out.push_back(i);
  return out;
}

TEST(SpatialGrid, FindsEveryBoxThatMeetsAQueryBoxAsTestingEveryPairDoes) {
  std::mt19937 rng(7);
  for (double largest : {0.5, 5.0, 40.0}) {
    const BoxGrid grid(random_boxes(rng, 400, 100, largest), 1e-7);
    for (std::size_t i = 0; i < grid.size(); ++i)
      ASSERT_EQ(grid.meeting(i), brute_force(grid, grid.box(i), i)) << "box " << i;
    for (const Box& query : random_boxes(rng, 100, 120, 3 * largest))
      ASSERT_EQ(grid.meeting(query), brute_force(grid, query, BoxGrid::kNone));
  }
}

TEST(SpatialGrid, BoxesWithinTheToleranceMeetAndFartherOnesDoNot) {
  const BoxGrid grid({{Vec3(0, 0, 0), Vec3(1, 1, 1)},
                      {Vec3(1.05, 0, 0), Vec3(2, 1, 1)},
                      {Vec3(1.2, 0, 0), Vec3(2, 1, 1)}},
                     0.1);
  EXPECT_EQ(grid.meeting(0), (std::vector<std::size_t>{1}));
  EXPECT_EQ(grid.meeting(2), (std::vector<std::size_t>{1}));
}

TEST(SpatialGrid, AHugeBoxAmongSmallOnesIsFoundByEveryQueryAndFindsThemAll) {
  std::mt19937 rng(11);
  std::vector<Box> boxes = random_boxes(rng, 300, 10, 0.2);
  boxes.push_back({Vec3::Constant(-1e30), Vec3::Constant(1e30)});
  const std::size_t huge = boxes.size() - 1;
  const BoxGrid grid(boxes, 1e-9);
  for (std::size_t i = 0; i < huge; ++i) {
    const std::vector<std::size_t> met = grid.meeting(i);
    ASSERT_EQ(met, brute_force(grid, grid.box(i), i));
    EXPECT_EQ(met.back(), huge);
  }
  EXPECT_EQ(grid.meeting(huge).size(), huge);
}

TEST(SpatialGrid, PointsSpreadAlongALineFillTheGridsLongestAxisAndAreStillAllFound) {
  std::vector<Box> boxes;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(i * 333.0, 0, 0);
    boxes.push_back({p, p});
  }
  const BoxGrid grid(boxes, 400);  // each point meets its neighbours on both sides
  for (std::size_t i = 0; i < grid.size(); i += 7)
    ASSERT_EQ(grid.meeting(i), brute_force(grid, grid.box(i), i)) << "box " << i;
  EXPECT_EQ(grid.meeting(10), (std::vector<std::size_t>{9, 11}));
}

TEST(SpatialGrid, AQueryFarOutsideEveryBoxFindsNothing) {
  std::mt19937 rng(3);
  const BoxGrid grid(random_boxes(rng, 50, 1, 0.1), 1e-9);
  EXPECT_TRUE(grid.meeting(Box{Vec3::Constant(1e20), Vec3::Constant(2e20)}).empty());
  EXPECT_TRUE(grid.meeting(Box{Vec3::Constant(-2e20), Vec3::Constant(-1e20)}).empty());
}

TEST(SpatialGrid, BoxesThatAreAllOnePointAllMeet) {
  const BoxGrid grid(std::vector<Box>(5, Box{Vec3(1, 2, 3), Vec3(1, 2, 3)}), 0);
  EXPECT_EQ(grid.meeting(2), (std::vector<std::size_t>{0, 1, 3, 4}));
}

TEST(SpatialGrid, AGridOfNoBoxesFindsNothing) {
  const BoxGrid grid({}, 1e-9);
  EXPECT_EQ(grid.size(), 0u);
  EXPECT_TRUE(grid.meeting(Box{Vec3::Zero(), Vec3::Ones()}).empty());
}

}  // namespace
