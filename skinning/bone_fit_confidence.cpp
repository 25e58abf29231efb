// How sure bone_fit is of each kind of decision (bone_fit.h, namespace confidence). A fit's
// confidence comes from how clearly its bone wins; the decisions made by rule (hubs, fastened and
// nested pieces) get fixed levels by kind; the questions cap a shell below the default review
// threshold (0.5) so that it is flagged. docs/rigid-skinning.md gives the figures they were set on.
#include <algorithm>
#include <cmath>

#include "skinning/bone_fit.h"

namespace autorig::bone_fit::confidence {
namespace {

constexpr double kQuestionCap = 0.45;  // under the default review threshold
constexpr double kFastened = 0.6;
constexpr double kNested = 0.55;

}  // namespace

// phi (share) is the share of the surface nearer the winner's bone than the runner-up's, d1 and d2
// their mean distances.
double fit(double share, double best_mean, double second_mean) {
  const double ratio = second_mean > 0 ? best_mean / second_mean : 1.0;
  return std::clamp(2 * share - 1 + (1 - ratio), 0.0, 1.0);
}

double sole_bone() {
  return 1;
}
double no_bone() {
  return 0;
}
double only_joint() {
  return 1;
}

// 0.5 .. 1 by how far the shell is to one side.
double hub_side(double parent_share) {
  return 0.5 + std::abs(parent_share - 0.5);
}
double hub_pair(double gap) {
  return 0.55 + std::min(0.35, 2 * gap);
}
double hub_mate() {
  return 0.65;
}
double hub_housing() {
  return 0.6;
}

double fastened(double before) {
  return std::max(before, kFastened);
}
double nested() {
  return kNested;
}

double branching_root_cap(double c) {
  return std::min(c, kQuestionCap);
}
double passed_over_cap(double c) {
  return std::min(c, kQuestionCap);
}
double bridge_cap(double c) {
  return std::min(c, kQuestionCap);
}

}  // namespace autorig::bone_fit::confidence
