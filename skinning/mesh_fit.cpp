#include "skinning/mesh_fit.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "framework/error.h"
#include "skinning/deform_joints.h"
#include "skinning/spatial_grid.h"

namespace autorig {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!s.empty() && s.front() == '+') s.erase(0, 1);
  return s;
}

Vec3 size(const Box& b) {
  return b.hi - b.lo;
}

Box joint_box(const Skeleton& skeleton) {
  Box e{Vec3::Zero(), Vec3::Zero()};
  if (skeleton.empty()) return e;
  e.lo = e.hi = skeleton[0].position;
  for (const Joint& j : skeleton.joints()) {
    e.lo = e.lo.cwiseMin(j.position);
    e.hi = e.hi.cwiseMax(j.position);
  }
  return e;
}

std::string describe(const Box& e) {
  const Vec3 s = size(e);
  return fmt::format(
      "[{:.4g}, {:.4g}, {:.4g}] to [{:.4g}, {:.4g}, {:.4g}] ({:.4g} x {:.4g} x {:.4g})", e.lo.x(),
      e.lo.y(), e.lo.z(), e.hi.x(), e.hi.y(), e.hi.z(), s.x(), s.y(), s.z());
}

std::string both_boxes(const Box& mesh, const Box& joints) {
  return "the mesh's box is " + describe(mesh) + ", its rig's joints span " + describe(joints);
}

// "--mesh-scale 100" for the CLI's option; "mesh_scale=100" (a string value quoted) for a keyword.
std::string option_with(const std::string& option, const std::string& value, bool text) {
  if (!option.ends_with('=')) return option + " " + value;
  return option + (text ? "\"" + value + "\"" : value);
}

void check_size(const Mesh& mesh, const Box& m, const Box& s, const MeshFitCheck& check) {
  const double ratio = size(m).norm() / size(s).norm();
  if (ratio < kMeshTooBigFactor && ratio > 1.0 / kMeshTooSmallFactor) return;
  // The factor that takes the mesh into the rig's units, as the power of ten nearest to it.
  const double fix = std::pow(10.0, std::round(-std::log10(ratio)));
  throw Error(
      mesh.file, "",
      fmt::format("the mesh is {:.3g} times {} than its rig ({}): a mesh in other units than "
                  "the rig? Give {} to scale it into the rig's units, or {} to skin it as it is",
                  ratio > 1 ? ratio : 1 / ratio, ratio > 1 ? "bigger" : "smaller", both_boxes(m, s),
                  option_with(check.scale_option, fmt::format("{:g}", fix), false),
                  option_with(check.scale_option, "1", false)));
}

// The share of the mesh's vertices that `turn` takes outside `box`.
double share_outside(const Mesh& mesh, const Mat3& turn, const Box& box) {
  std::size_t outside = 0;
  for (const Vec3f& p : mesh.positions) {
    const Vec3 q = turn * p.cast<double>();
    if ((q.array() < box.lo.array()).any() || (q.array() > box.hi.array()).any()) ++outside;
  }
  return static_cast<double>(outside) / static_cast<double>(mesh.positions.size());
}

void check_axes(const Mesh& mesh, const Box& m, const Box& s, const MeshFitCheck& check) {
  Box near = s;  // the joints' box, with room for what no joint reaches (a head, the toes)
  const double margin = kJointBoxMargin * size(s).maxCoeff();
  near.lo.array() -= margin;
  near.hi.array() += margin;
  const double as_is = share_outside(mesh, Mat3::Identity(), near);
  if (as_is < kMeshOutsideShare) return;
  std::string best;
  double best_share = as_is;
  for (const char* up : {"z", "-z", "x", "-x", "-y"}) {
    const double share = share_outside(mesh, MeshPlacement{1.0, up}.turn(), near);
    if (share < best_share) {
      best = up;
      best_share = share;
    }
  }
  if (best.empty() || best_share > as_is / 2) return;  // no turn fits it: not an up axis
  throw Error(
      mesh.file, "",
      fmt::format("the mesh lies along other axes than its rig: {:.0f}% of its vertices are "
                  "outside the box of the rig's joints (widened by {:g} of its longest side), "
                  "{:.0f}% once its {} axis is turned up ({}): a mesh with another up axis than "
                  "the rig's +Y? Give {} to turn it, or {} to skin it as it is",
                  100 * as_is, kJointBoxMargin, 100 * best_share, best, both_boxes(m, s),
                  option_with(check.up_option, best, true),
                  option_with(check.up_option, "y", true)));
}

}  // namespace

bool is_mesh_up_axis(const std::string& up) {
  const std::string u = lower(up);
  return u == "x" || u == "y" || u == "z" || u == "-x" || u == "-y" || u == "-z";
}

Mat3 MeshPlacement::turn(const std::string& up_option) const {
  const std::string u = lower(up);
  Mat3 r;
  if (u == "y")
    r.setIdentity();
  else if (u == "z")
    r << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // (x, y, z) -> (x, z, -y)
  else if (u == "-z")
    r << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // (x, y, z) -> (x, -z, y)
  else if (u == "-y")
    r << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // upside down, turned about X
  else if (u == "x")
    r << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // (x, y, z) -> (-y, x, z)
  else if (u == "-x")
    r << 0, 1, 0, -1, 0, 0, 0, 0, 1;  // (x, y, z) -> (y, -x, z)
  else
    throw Error("", up_option,
                "expected the mesh's up axis: x, y, z, -x, -y or -z, not '" + up + "'");
  return r;
}

Mesh mesh_in_rig_space(const Mesh& mesh, const MeshPlacement& placement) {
  Mesh out = mesh;
  const Mat3 r = placement.turn() * placement.scale;
  for (Vec3f& p : out.positions) p = (r * p.cast<double>()).cast<float>();
  return out;
}

Rig rig_in_mesh_space(const Rig& rig, const MeshPlacement& placement) {
  Rig out = rig;
  const Mat3 back = placement.turn().transpose();
  const Quat turn_back(back);
  for (std::size_t j = 0; j < out.skeleton.size(); ++j) {
    Joint& joint = out.skeleton[j];
    joint.position = back * joint.position / placement.scale;
    joint.orientation = (turn_back * joint.orientation).normalized();
  }
  return out;
}

void check_mesh_fits_rig(const Mesh& mesh, const Skeleton& skeleton, const MeshFitCheck& check) {
  const Box m = mesh_box(mesh), s = joint_box(skeleton);
  if (!(size(s).norm() > 0) || !(size(m).norm() > 0)) return;
  if (check.scale) check_size(mesh, m, s, check);
  if (check.up) check_axes(mesh, m, s, check);
}

std::optional<Mesh> placed_and_checked(const Mesh& mesh, const Skeleton& skeleton,
                                       const MeshPlacement& placement, const MeshFitCheck& check) {
  std::optional<Mesh> placed;
  if (!placement.is_identity()) placed = mesh_in_rig_space(mesh, placement);
  check_mesh_fits_rig(placed ? *placed : mesh, skeleton, check);
  return placed;
}

}  // namespace autorig
