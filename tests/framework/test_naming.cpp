#include <gtest/gtest.h>

#include "framework/naming.h"

using autorig::Naming;
using autorig::Side;

TEST(Naming, DefaultPatternReproducesTheSeedNames) {
  Naming n;
  EXPECT_EQ(n.format("finger", Side::left, "1"), "finger_L_1");
  EXPECT_EQ(n.format("finger", Side::left, n.number(3)), "finger_L_3");
  EXPECT_EQ(n.format("finger", Side::left, n.end_label), "finger_L_end");
  EXPECT_EQ(n.format("spine", Side::center, "5"), "spine_C_5");
  EXPECT_EQ(n.format("arm", Side::right, "elbow"), "arm_R_elbow");
}

TEST(Naming, AnEmptyIndexDropsItsSeparator) {
  Naming n;
  EXPECT_EQ(n.format("root", Side::center, ""), "root_C");
  n.pattern = "{index}_{name}_{side}";
  EXPECT_EQ(n.format("root", Side::center, ""), "root_C");
}

TEST(Naming, SideLabelsPaddingAndPatternAreConfigurable) {
  Naming n;
  n.pattern = "{side}{name}{index}";
  n.side_labels = {"l", "r", "c"};
  n.padding = 2;
  EXPECT_EQ(n.format("finger", Side::left, n.number(3)), "lfinger03");
  EXPECT_EQ(n.format("finger", Side::right, n.number(12)), "rfinger12");
  n.pattern = "{name}_{side}{index}";
  n.side_labels = {"Left", "Right", ""};
  EXPECT_EQ(n.format("tail", Side::center, n.number(1)), "tail_01");
  EXPECT_EQ(n.format("tail", Side::left, n.number(1)), "tail_Left01");
}
