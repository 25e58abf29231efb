#include "skinning/skinned_read_detail.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "framework/error.h"

namespace autorig::skinned_read_detail {

Mat4 inverse_or_throw(const Mat4& m, const std::string& path, const std::string& where) {
  Mat4 inverse;
  bool invertible = false;
  m.computeInverseWithCheck(inverse, invertible, 1e-300);
  if (!invertible || !inverse.allFinite() || !m.allFinite())
    throw Error(path, where, "the matrix is not invertible (or not finite)");
  return inverse;
}

Quat rotation_of(const Mat4& m) {
  Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(linear, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  if ((u * v.transpose()).determinant() < 0)
    fix(2, 2) = -1;  // a mirrored bind: keep a proper rotation
  Quat q(u * fix * v.transpose());
  q.normalize();
  return q.coeffs().allFinite() ? q : Quat::Identity();
}

std::string list_names(const std::vector<std::string>& names, std::size_t limit) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < limit; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > limit) out += ", ... (" + std::to_string(names.size()) + " in all)";
  return out;
}

}  // namespace autorig::skinned_read_detail
