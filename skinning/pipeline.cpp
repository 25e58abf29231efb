#include "skinning/pipeline.h"

#include <algorithm>
#include <cctype>

#include "framework/error.h"
#include "skinning/gltf_io.h"
#include "skinning/mesh_io.h"

namespace autorig {

bool has_extension(const std::string& path, const std::string& extension) {
  if (path.size() < extension.size()) return false;
  return std::equal(extension.begin(), extension.end(),
                    path.end() - static_cast<std::ptrdiff_t>(extension.size()), [](char a, char b) {
                      return std::tolower(static_cast<unsigned char>(a)) ==
                             std::tolower(static_cast<unsigned char>(b));
                    });
}

SkinnedFile read_skinned_file(const std::string& path) {
  return has_extension(path, ".fbx") ? read_skinned_fbx(path) : read_skinned_gltf(path);
}

Mesh read_input_mesh(const std::string& path, std::vector<std::string>& warnings) {
  if (has_extension(path, ".glb") || has_extension(path, ".gltf") || has_extension(path, ".fbx")) {
    SkinnedFile file = read_skinned_file(path);
    warnings.insert(warnings.end(), file.warnings.begin(), file.warnings.end());
    return std::move(file.mesh);
  }
  return read_mesh(path);
}

namespace {

// The flags the strategy sees. A seed rule gives shells to every joint, so it keeps the rig's own
// flags; asking it to leave joints out is an error rather than an option silently ignored.
DeformJoints deform_decision(const Mesh& mesh, const Skeleton& skeleton,
                             const RigidStrategyInfo& strategy, const DeformJointOptions& options) {
  if (strategy.honours_deform) return decide_deform_joints(skeleton, mesh_box(mesh), options);
  if (!options.only.empty() || !options.never.empty())
    throw Error("", options.only.empty() ? options.never_option : options.only_option,
                "strategy " + strategy.name +
                    " gives a shell to every joint, as the seed rules did; leave the option out or "
                    "use " +
                    default_rigid_strategy());
  DeformJoints d;
  for (const Joint& j : skeleton.joints()) d.deform.push_back(j.deform ? 1 : 0);
  return d;
}

// Each vertex's list: its smooth influences where its shell is smooth, else its shell's joint.
Weights combine(const std::vector<int>& rigid, const VertexInfluences& smooth) {
  Weights w;
  w.start.reserve(rigid.size() + 1);
  w.influences.reserve(rigid.size());
  w.start.push_back(0);
  for (std::size_t v = 0; v < rigid.size(); ++v) {
    if (!smooth.empty() && smooth[v][0].joint >= 0) {
      for (const Influence& i : smooth[v])
        if (i.joint >= 0) w.influences.push_back(i);
    } else if (rigid[v] >= 0) {
      w.influences.push_back({rigid[v], 1.0f});
    }
    w.start.push_back(static_cast<std::uint32_t>(w.influences.size()));
  }
  return w;
}

}  // namespace

RigidSkinResult rigid_skin(const Mesh& mesh, const Rig& rig, const RigidSkinOptions& options,
                           const OverrideSet* overrides) {
  const RigidStrategyInfo& info =
      find_rigid_strategy(options.strategy.empty() ? default_rigid_strategy() : options.strategy);
  RigidSkinResult result;
  result.strategy = info.name;
  result.deform = deform_decision(mesh, rig.skeleton, info, options.deform);
  const Skeleton skeleton = with_deform_flags(rig.skeleton, result.deform);
  result.shells = find_shells(mesh);
  const RigidInput input{mesh, result.shells, skeleton, rig.chains};
  RigidOptions rigid_options;
  rigid_options.review_threshold = options.review_threshold;
  rigid_options.ball_side = options.ball_side;
  result.assignments = info.run(input, rigid_options);
  std::vector<ForcedTreatment> forced;
  if (overrides)
    result.unmatched_overrides = apply_overrides(*overrides, input, result.assignments, &forced);
  // The seed's rules put every shell whole on one joint, as the seed did: `auto` keeps them so
  // (an explicit --mode smooth still blends).
  const SkinMode mode =
      !info.honours_deform && options.mode == SkinMode::automatic ? SkinMode::rigid : options.mode;
  SkinModes modes = skin_modes(input, result.assignments, mode, forced);
  result.treatments = std::move(modes.treatments);
  // A smooth shell's label is where most of its weight went, as a skinned file's reader sees it.
  // It keeps the rigid stage's flag: no one joint was sure to move it, and its blend is a guess a
  // rigger should look at too.
  for (std::size_t s = 0; s < result.treatments.size(); ++s) {
    const ShellTreatment& t = result.treatments[s];
    ShellAssignment& a = result.assignments[s];
    if (t.strongest < 0) continue;
    // A rigid piece seated in smooth skin, moved off the rigid strategy's joint: that strategy
    // gave its own joint `confidence`, so it leaves at most the rest to any other, and where the
    // two disagree neither is sure (at most an even chance): the piece is one to review.
    if (!t.smooth && a.joint != t.strongest) {
      a.confidence = std::min({a.confidence, 1.0 - a.confidence, t.share});
      a.flagged = a.confidence < options.review_threshold;
      a.reason = t.reason;
    }
    a.joint = t.strongest;
  }
  result.weights = combine(joints_per_vertex(input, result.assignments), modes.smooth);
  return result;
}

}  // namespace autorig
