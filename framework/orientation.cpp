#include "framework/orientation.h"

#include <cmath>

namespace autorig {

bool AxisConvention::parse_axis(const std::string& text, int& axis, bool& negative) {
  std::string t = text;
  negative = false;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    negative = t[0] == '-';
    t = t.substr(1);
  }
  if (t == "x")
    axis = 0;
  else if (t == "y")
    axis = 1;
  else if (t == "z")
    axis = 2;
  else
    return false;
  return true;
}

std::string AxisConvention::axis_text(int axis, bool negative) {
  std::string out = negative ? "-" : "";
  out += static_cast<char>('x' + axis);
  return out;
}

Quat frame_from_axes(const Vec3& aim_dir, const Vec3& up_dir, const AxisConvention& axes) {
  Mat3 r;
  r.col(axes.aim) = axes.aim_negative ? Vec3(-aim_dir) : aim_dir;
  r.col(axes.up) = axes.up_negative ? Vec3(-up_dir) : up_dir;
  int third = 3 - axes.aim - axes.up;
  // Right-handed: each axis is the cross product of the next two, cyclically.
  r.col(third) = r.col((third + 1) % 3).cross(r.col((third + 2) % 3));
  Quat q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q;
}

namespace {

// A unit vector perpendicular to `aim`, as close as possible to `up` (or a fallback axis when up
// is parallel to aim).
Vec3 perpendicular_toward(const Vec3& aim, const Vec3& up) {
  for (const Vec3& candidate :
       {up, Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitX()), Vec3(Vec3::UnitY())}) {
    Vec3 v = candidate - candidate.dot(aim) * aim;
    if (v.norm() > 1e-6 * std::max(1.0, candidate.norm())) return v.normalized();
  }
  return Vec3::UnitY();
}

}  // namespace

std::vector<Quat> orient_chain(const std::vector<Vec3>& positions, const AxisConvention& axes,
                               const Quat& parent_orientation, const std::vector<int>& plane) {
  const std::size_t n = positions.size();
  std::vector<Quat> out(n, parent_orientation);
  if (n < 2) return out;

  // The chain's plane: the sum of the bends' normals, kept only when the chain really bends.
  Vec3 normal = Vec3::Zero();
  double scale = 0.0;
  auto add_bend = [&](const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    Vec3 a = p1 - p0, b = p2 - p1;
    normal += a.cross(b);
    scale += a.norm() * b.norm();
  };
  if (plane.size() == 3) {
    add_bend(positions.at(plane[0]), positions.at(plane[1]), positions.at(plane[2]));
  } else {
    for (std::size_t i = 1; i + 1 < n; ++i)
      add_bend(positions[i - 1], positions[i], positions[i + 1]);
  }
  bool planar = scale > 0 && normal.norm() > 1e-3 * scale;
  const Vec3 up = axes.up_vector.normalized();
  if (planar) {
    normal.normalize();
    // Of the two normals, take the one that makes the up axis lean toward the up vector.
    Vec3 first = positions[1] - positions[0];
    if (first.norm() > 0) {
      Vec3 x = first.normalized();
      double lean = normal.cross(x).dot(up);
      if (lean < -1e-9 || (std::abs(lean) <= 1e-9 && normal.dot(x.cross(up)) < -1e-9))
        normal = -normal;
    }
  }

  Quat previous = parent_orientation;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    Vec3 bone = positions[i + 1] - positions[i];
    if (bone.norm() <= 1e-12) {
      out[i] = previous;  // coincident joints: keep the orientation reached so far
      continue;
    }
    Vec3 x = bone.normalized();
    Vec3 y;
    Vec3 z = planar ? Vec3(normal - normal.dot(x) * x) : Vec3::Zero();
    if (planar && z.norm() > 1e-6) {
      z.normalize();
      y = z.cross(x);
    } else {
      y = perpendicular_toward(x, up);
    }
    out[i] = frame_from_axes(x, y, axes);
    previous = out[i];
  }
  out[n - 1] = out[n - 2];  // the end joint takes its parent's orientation
  return out;
}

Quat mirror_behavior(const Quat& q) {
  Mat3 m = Mat3::Identity();
  m(0, 0) = -1;
  Mat3 r = -(m * q.toRotationMatrix());
  Quat out(r);
  out.normalize();
  if (out.w() < 0) out.coeffs() *= -1.0;
  return out;
}

}  // namespace autorig
