// Internal to the skinned-file readers (gltf_read.cpp, fbx_read.cpp; not part of the skinning API):
// the matrix steps and message pieces both take from a bind pose.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/math.h"

namespace autorig::skinned_read_detail {

using Mat4 = Eigen::Matrix4d;

// m's inverse; Error naming `path` and `where` when m is singular or not finite.
Mat4 inverse_or_throw(const Mat4& m, const std::string& path, const std::string& where);

// The rotation of m's upper 3x3 (its polar part, so scale and shear drop out; a mirrored bind
// keeps a proper rotation); the identity where m's rotation is not finite.
Quat rotation_of(const Mat4& m);

// "a, b, c" of the first `limit` names, then ", ... (N in all)" when there are more.
std::string list_names(const std::vector<std::string>& names, std::size_t limit = 8);

}  // namespace autorig::skinned_read_detail
