// The strategy table, joints_per_vertex, and what the strategies share (rigid_detail.h).
#include "skinning/rigid.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framework/closest_word.h"
#include "framework/error.h"
#include "skinning/rigid_detail.h"

namespace autorig {

namespace rigid_detail {

Neighbours::Neighbours(const Skeleton& skeleton, const ChainSet& chains)
    : previous_(skeleton.size()), next_(skeleton.size()), children_(skeleton.size()) {
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (skeleton[j].parent >= 0) children_[skeleton[j].parent].push_back(static_cast<int>(j));
  std::size_t covered = 0;
  for (const Chain& chain : chains.chains()) covered += chain.joints.size();
  const bool use_chains = chains.size() > 0 && covered == skeleton.size();
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    const int joint = static_cast<int>(j);
    if (use_chains) {
      previous_[j] = chains.previous(joint);
      next_[j] = chains.next(joint);
    } else {
      previous_[j] = skeleton[j].parent >= 0 ? skeleton[j].parent : joint;
      next_[j] = children_[j].size() == 1 ? children_[j][0] : joint;
    }
  }
}

Vec3 shell_mean(const Mesh& mesh, const Shells& shells, std::size_t shell) {
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t k = shells.start[shell]; k < shells.start[shell + 1]; ++k)
    sum += position(mesh, shells.members[k]);
  const std::size_t n = shells.size(shell);
  return n ? Vec3(sum / static_cast<double>(n)) : sum;
}

NearestTwo nearest_two(const Skeleton& skeleton, const Vec3& p) {
  NearestTwo out;
  double d1 = std::numeric_limits<double>::infinity(), d2 = d1;
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    const double d = (skeleton[j].position - p).squaredNorm();
    if (d < d1) {
      d2 = d1;
      out.second = out.first;
      d1 = d;
      out.first = static_cast<int>(j);
    } else if (d < d2) {
      d2 = d;
      out.second = static_cast<int>(j);
    }
  }
  out.first_distance = out.first >= 0 ? std::sqrt(d1) : 0;
  out.second_distance = out.second >= 0 ? std::sqrt(d2) : 0;
  return out;
}

int nearest_joint(const Skeleton& skeleton, const Vec3& p) {
  return nearest_two(skeleton, p).first;
}

int nearest_deforming_joint(const Skeleton& skeleton, const Vec3& p) {
  int best = -1;
  double best_d2 = 0;
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    if (!skeleton[j].deform) continue;
    const double d2 = (skeleton[j].position - p).squaredNorm();
    if (best < 0 || d2 < best_d2) {
      best = static_cast<int>(j);
      best_d2 = d2;
    }
  }
  return best >= 0 ? best : nearest_joint(skeleton, p);
}

double distance_margin(double best, double second) {
  if (!(second > 0)) return 0;
  double m = 1.0 - best / second;
  return m < 0 ? 0 : (m > 1 ? 1 : m);
}

std::string short_number(double value) {
  return fmt::format("{:.3g}", value);
}

std::vector<ShellAssignment> no_joints(std::size_t shells, const RigidOptions& options) {
  std::vector<ShellAssignment> out(shells);
  for (ShellAssignment& a : out) {
    a.confidence = 0;
    a.reason = "the skeleton has no joints";
  }
  apply_threshold(out, options);
  return out;
}

void apply_threshold(std::vector<ShellAssignment>& shells, const RigidOptions& options) {
  for (ShellAssignment& a : shells) a.flagged = a.confidence < options.review_threshold;
}

}  // namespace rigid_detail

bool built_from_template(const Skeleton& skeleton) {
  if (skeleton.empty()) return false;
  for (const Joint& j : skeleton.joints())
    if (j.module.empty()) return false;
  return true;
}

std::vector<ShellAssignment> rigid_auto(const RigidInput& input, const RigidOptions& options) {
  return built_from_template(input.skeleton) ? rigid_bone_fit(input, options)
                                             : rigid_bone_rank(input, options);
}

const std::vector<RigidStrategyInfo>& rigid_strategies() {
  static const std::vector<RigidStrategyInfo> table = {
      {"auto",
       "bone_fit on a rig built from a template (whose joints' roles autorig knows), bone_rank on "
       "an imported skeleton (whose joints it knows only by the hierarchy)",
       &rigid_auto, true},
      {"bone_rank",
       "the joint a model fitted on many rigged characters ranks first among the few whose bones "
       "lie nearest the shell; its confidence is calibrated to the share of such shells that move "
       "right",
       &rigid_bone_rank, true},
      {"bone_fit",
       "the bone that best explains the shell's surface (area-weighted distance to each joint's "
       "bone), "
       "with hubs at joints, side joints and chain ends handled; says how sure it is",
       &rigid_bone_fit, true},
      {"u_direction",
       "the seed method: nearest joint to the centre, its previous and next joint, the shell's "
       "lowest-U "
       "vertex, and the joint closest to it",
       &rigid_u_direction, false},
      {"nearest_center", "the joint closest to the shell's centre (the seed's first idea)",
       &rigid_nearest_center, false},
  };
  return table;
}

const std::string& default_rigid_strategy() {
  return rigid_strategies().front().name;
}

const RigidStrategyInfo& find_rigid_strategy(const std::string& name) {
  std::vector<std::string> names;
  for (const RigidStrategyInfo& s : rigid_strategies()) {
    if (s.name == name) return s;
    names.push_back(s.name);
  }
  std::string message = "unknown rigid strategy '" + name + "'";
  const std::string near = closest(name, names);
  if (!near.empty()) message += " (did you mean '" + near + "'?)";
  message += "; the strategies are " + fmt::format("{}", fmt::join(names, ", "));
  throw Error("", "--strategy", message);
}

std::vector<int> joints_per_vertex(const RigidInput& input,
                                   const std::vector<ShellAssignment>& shells) {
  const Mesh& mesh = input.mesh;
  if (shells.size() != input.shells.count())
    throw Error(
        mesh.file, "",
        fmt::format("{} shell assignments for {} shells", shells.size(), input.shells.count()));
  std::vector<int> out(mesh.vertex_count(), -1);
  for (std::size_t v = 0; v < out.size(); ++v) {
    const std::int32_t s = v < input.shells.shell_of.size() ? input.shells.shell_of[v] : -1;
    if (s >= 0) out[v] = shells[s].joint;
    if (out[v] < 0)
      out[v] = rigid_detail::nearest_deforming_joint(
          input.skeleton, rigid_detail::position(mesh, static_cast<std::uint32_t>(v)));
  }
  return out;
}

}  // namespace autorig
