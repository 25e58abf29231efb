// What bone_fit reports of each decision: the candidates (the decision's two, then the rest by
// distance, each with its distance) and the line a rigger reads.
#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "skinning/bone_fit.h"

namespace autorig::bone_fit {
namespace {

using rigid_detail::short_number;

std::string pct(double share) {
  return fmt::format("{:.0f}%", 100 * share);
}

void add_candidates(const Decision& d, ShellAssignment& a) {
  auto add = [&](int j) {
    if (j < 0 || std::find(a.candidates.begin(), a.candidates.end(), j) != a.candidates.end())
      return;
    a.candidates.push_back(j);
    double score = j == d.passed_over ? d.passed_over_score
                   : j == d.bridge    ? d.bridge_score
                                      : std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < d.order.size(); ++k)
      if (d.order[k] == j) score = d.scores[k];
    a.candidate_scores.push_back(score);
  };
  add(d.joint);
  add(d.bridge >= 0 ? d.bridge : d.kind == Kind::side ? d.passed_over : d.second);
  for (int j : d.order)
    if (a.candidates.size() < 3) add(j);
}

std::string fit_reason(const Decision& d, const Skeleton& skeleton) {
  const std::string& joint = skeleton[d.joint].id;
  if (d.second < 0) return fmt::format("{}'s bone is the only one near", joint);
  return fmt::format(
      "{}'s bone fits best: {} of the surface is nearer to it than to {}'s (mean distance {} vs "
      "{})",
      joint, pct(d.share), skeleton[d.second].id, short_number(d.scores[0]),
      short_number(d.scores[1]));
}

std::string hub_reason(const Decision& d, const Skeleton& skeleton) {
  auto name = [&](int j) -> const std::string& { return skeleton[j].id; };
  const std::string& joint = name(d.joint);
  switch (d.kind) {
    case Kind::hub_side:
      return fmt::format("straddles joint {} with {} of its surface on {}'s side", name(d.hub),
                         pct(d.joint == d.hub ? 1 - d.share : d.share), joint);
    case Kind::hub_pair:
      if (d.joint == d.hub)
        return fmt::format(
            "one of the pieces centred on joint {}; another reaches further toward {}, so this one "
            "goes with {}",
            name(d.hub), name(d.second), joint);
      return fmt::format(
          "of the pieces centred on joint {} this one reaches furthest toward {} ({} of its "
          "surface), so it goes with {}",
          name(d.hub), joint, pct(d.share), joint);
    case Kind::hub_mate:
      return fmt::format(
          "centred on joint {}; the piece beside it goes with {}, so this one goes with {}",
          name(d.hub), name(d.second), joint);
    default:  // Kind::hub_housing
      return fmt::format(
          "centred on joint {}: the housing at the end of {}'s bone, so it goes with {}",
          name(d.hub), joint, joint);
  }
}

std::string reason(const Decision& d, const Skeleton& skeleton) {
  auto name = [&](int j) -> const std::string& { return skeleton[j].id; };
  const std::string& joint = name(d.joint);
  switch (d.kind) {
    case Kind::only_joint:
      return "the skeleton's only joint";
    case Kind::fit:
      return fit_reason(d, skeleton);
    case Kind::side:
      return fmt::format(
          "{} is nearer but is a side joint that does not reach into the shell; {}'s bone fits "
          "best",
          name(d.passed_over), joint);
    case Kind::fastened:
      return fmt::format(
          "sits in the larger piece #{} ({} of its box inside it), which goes with {}; its own fit "
          "is a near tie ({}'s bone {} vs {}'s {})",
          d.fastened_to, pct(d.share), joint, name(d.second), short_number(d.scores[1]), joint,
          short_number(d.scores[0]));
    case Kind::nested:
      return fmt::format(
          "nested in the larger piece #{}, which goes with {}; {} moves nothing else and is nearer "
          "than {}'s bone",
          d.fastened_to, name(d.second), joint, name(d.second));
    case Kind::hub_side:
    case Kind::hub_pair:
    case Kind::hub_mate:
    case Kind::hub_housing:
      return hub_reason(d, skeleton);
  }
  return {};
}

// The questions asked of the shell, each a clause after the reason.
std::string questions(const Decision& d, const Skeleton& skeleton, const BoneModel& bones) {
  std::string out;
  if (d.root_capped && d.joint == d.order.front() && bones.branching_root[d.joint])
    out += fmt::format(
        "; {} is a branching root, and whether a root carries a piece is the rig's convention",
        skeleton[d.joint].id);
  if (d.bridge >= 0)
    out += fmt::format(
        "; it also reaches into a larger piece that goes with {}, so it may be fastened to that",
        skeleton[d.bridge].id);
  return out;
}

}  // namespace

std::vector<ShellAssignment> assignments(const std::vector<Decision>& decisions,
                                         const Skeleton& skeleton, const BoneModel& bones) {
  std::vector<ShellAssignment> out(decisions.size());
  for (std::size_t s = 0; s < decisions.size(); ++s) {
    const Decision& d = decisions[s];
    ShellAssignment& a = out[s];
    a.joint = d.joint;
    a.confidence = d.confidence;
    add_candidates(d, a);
    a.reason = reason(d, skeleton) + questions(d, skeleton, bones);
  }
  return out;
}

}  // namespace autorig::bone_fit
