#include "skinning/pipeline.h"

#include <algorithm>
#include <cctype>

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

RigidSkinResult rigid_skin(const Mesh& mesh, const Rig& rig, const RigidSkinOptions& options,
                           const OverrideSet* overrides) {
  const RigidStrategyInfo& info =
      find_rigid_strategy(options.strategy.empty() ? default_rigid_strategy() : options.strategy);
  RigidSkinResult result;
  result.strategy = info.name;
  result.shells = find_shells(mesh);
  const RigidInput input{mesh, result.shells, rig.skeleton, rig.chains};
  RigidOptions rigid_options;
  rigid_options.review_threshold = options.review_threshold;
  result.assignments = info.run(input, rigid_options);
  if (overrides)
    result.unmatched_overrides = apply_overrides(*overrides, input, result.assignments);
  result.weights = Weights::rigid(joints_per_vertex(input, result.assignments));
  return result;
}

}  // namespace autorig
