#include "framework/skeleton.h"

#include <cmath>

#include "framework/error.h"

namespace autorig {

int Skeleton::add(Joint joint) {
  if (joint.id.empty())
    throw Error("", "joint " + std::to_string(joints_.size()), "a joint needs an ID");
  if (by_id_.count(joint.id))
    throw Error("", "joint " + joint.id, "duplicate joint ID '" + joint.id + "'");
  if (joint.parent < -1 || joint.parent >= static_cast<int>(joints_.size()))
    throw Error("", "joint " + joint.id, "its parent must come before it in the skeleton");
  int index = static_cast<int>(joints_.size());
  by_id_.emplace(joint.id, index);
  joints_.push_back(std::move(joint));
  return index;
}

std::optional<int> Skeleton::find(const std::string& id) const {
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return std::nullopt;
  return it->second;
}

int Skeleton::index(const std::string& id) const {
  auto found = find(id);
  if (!found) throw Error("", "", "no joint named '" + id + "' in the skeleton");
  return *found;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> out;
  for (std::size_t i = joint + 1; i < joints_.size(); ++i)
    if (joints_[i].parent == joint) out.push_back(static_cast<int>(i));
  return out;
}

Transform Skeleton::world(int joint) const {
  const Joint& j = joints_.at(joint);
  return {j.position, j.orientation};
}

Transform Skeleton::local(int joint) const {
  const Joint& j = joints_.at(joint);
  if (j.parent < 0) return world(joint);
  return world(j.parent).inverse() * world(joint);
}

void Skeleton::validate() const {
  std::unordered_map<std::string, int> seen;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    std::string where = "joint " + (j.id.empty() ? std::to_string(i) : j.id);
    if (j.id.empty()) throw Error("", where, "a joint needs an ID");
    if (!seen.emplace(j.id, static_cast<int>(i)).second)
      throw Error("", where, "duplicate joint ID '" + j.id + "'");
    if (j.parent >= static_cast<int>(i) || j.parent < -1)
      throw Error("", where, "its parent must come before it (a parent cycle or a bad index)");
    if (!j.position.allFinite() || !j.orientation.coeffs().allFinite())
      throw Error("", where, "its bind transform is not finite");
    if (std::abs(j.orientation.norm() - 1.0) > 1e-6)
      throw Error("", where, "its orientation is not a unit quaternion");
  }
}

ParentsFirst parents_first(const std::vector<int>& parent) {
  const std::size_t n = parent.size();
  ParentsFirst out;
  out.place.assign(n, -1);
  out.order.reserve(n);
  std::vector<int> walk;
  std::vector<char> on_walk(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    walk.clear();
    for (int k = static_cast<int>(j); k >= 0 && out.place[k] < 0; k = parent[k]) {
      if (on_walk[k]) {
        for (int c = k;;) {
          out.cycle.push_back(c);
          c = parent[c];
          if (c == k) break;
        }
        out.order.clear();
        out.place.clear();
        return out;
      }
      on_walk[k] = 1;
      walk.push_back(k);
    }
    for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
      out.place[*it] = static_cast<int>(out.order.size());
      out.order.push_back(*it);
    }
    for (int k : walk) on_walk[k] = 0;
  }
  return out;
}

}  // namespace autorig
