// Joint orientation. The aim axis points down the chain to the next joint; the up axis lies in the
// chain's plane (so a limb bends about the remaining axis, in its plane) or, for a straight chain,
// leans toward the template's up vector. A joint with nothing further along its chain (an end, a
// single-joint chain) takes its parent's orientation. Which local axis aims and which is up is set
// per template; the default follows Maya: X down the bone, Y up, Z the bend axis.
#pragma once

#include <string>
#include <vector>

#include "framework/math.h"

namespace autorig {

struct AxisConvention {
  int aim = 0;  // 0 = x, 1 = y, 2 = z
  bool aim_negative = false;
  int up = 1;
  bool up_negative = false;
  Vec3 up_vector = Vec3::UnitY();  // world direction for straight chains

  // Parses "x", "-y" ...; returns false for anything else.
  static bool parse_axis(const std::string& text, int& axis, bool& negative);
  static std::string axis_text(int axis, bool negative);
};

// World orientations for one chain's joints, given their world positions. `parent_orientation`
// is what a chain of one joint inherits. `plane` holds three indices into `positions` whose
// triangle is the bend plane; empty, the plane is that of all the chain's bends together.
std::vector<Quat> orient_chain(const std::vector<Vec3>& positions, const AxisConvention& axes,
                               const Quat& parent_orientation, const std::vector<int>& plane = {});

// The frame whose local `aim` axis is `aim_dir` and whose `up` axis is `up_dir` (both unit and
// perpendicular), as a rotation.
Quat frame_from_axes(const Vec3& aim_dir, const Vec3& up_dir, const AxisConvention& axes);

// Mirroring across the X = 0 plane.
inline Vec3 mirror_position(const Vec3& p) {
  return {-p.x(), p.y(), p.z()};
}
// Behaviour mirroring (Maya's "Behavior"): every axis of the reflected frame is negated, so the
// same local rotation on both sides gives mirror-image poses. The right side's aim axis therefore
// points back up the chain.
Quat mirror_behavior(const Quat& q);

}  // namespace autorig
