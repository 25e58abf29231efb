#include "framework/chain.h"

#include "framework/error.h"

namespace autorig {

ChainSet::ChainSet(const Skeleton& skeleton, std::vector<Chain> chains)
    : chains_(std::move(chains)),
      chain_of_(skeleton.size(), -1),
      position_in_chain_(skeleton.size(), -1) {
  for (std::size_t c = 0; c < chains_.size(); ++c) {
    const Chain& chain = chains_[c];
    if (chain.joints.empty())
      throw Error("", "chain " + chain.name, "a chain needs at least one joint");
    for (std::size_t k = 0; k < chain.joints.size(); ++k) {
      int j = chain.joints[k];
      if (j < 0 || j >= static_cast<int>(skeleton.size()))
        throw Error("", "chain " + chain.name, "refers to a joint outside the skeleton");
      if (chain_of_[j] >= 0)
        throw Error("", "chain " + chain.name,
                    "joint '" + skeleton[j].id + "' is already in chain '" +
                        chains_[chain_of_[j]].name + "'");
      chain_of_[j] = static_cast<int>(c);
      position_in_chain_[j] = static_cast<int>(k);
    }
  }
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (chain_of_[j] < 0)
      throw Error("", "joint " + skeleton[j].id, "the joint belongs to no chain");
}

int ChainSet::previous(int joint) const {
  const Chain& chain = chains_[chain_of(joint)];
  int k = position_in_chain_[joint];
  if (k > 0) return chain.joints[k - 1];
  return chain.attach >= 0 ? chain.attach : joint;
}

int ChainSet::next(int joint) const {
  const Chain& chain = chains_[chain_of(joint)];
  auto k = static_cast<std::size_t>(position_in_chain_[joint]);
  if (k + 1 < chain.joints.size()) return chain.joints[k + 1];
  return joint;
}

void mark_chain_end_markers(Skeleton& skeleton, const ChainSet& chains) {
  std::vector<bool> has_child(skeleton.size(), false);
  for (const Joint& joint : skeleton.joints())
    if (joint.parent >= 0) has_child[joint.parent] = true;
  for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) {
    // A chain's first joint has as previous the joint it hangs from (or itself, at the root).
    const int before = chains.previous(j);
    const bool first_of_chain = before == j || chains.next(before) != j;
    skeleton[j].chain_end_marker = !skeleton[j].module.empty() && !has_child[j] && !first_of_chain;
  }
}

std::vector<Chain> chains_from_hierarchy(const Skeleton& skeleton) {
  std::vector<std::vector<int>> children(skeleton.size());
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (skeleton[j].parent >= 0) children[skeleton[j].parent].push_back(static_cast<int>(j));
  std::vector<Chain> chains;
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    int parent = skeleton[j].parent;
    bool starts_chain = parent < 0 || children[parent].size() != 1;
    if (!starts_chain) continue;
    Chain chain;
    chain.name = skeleton[j].id;
    chain.module = skeleton[j].module;
    chain.attach = parent;
    int cur = static_cast<int>(j);
    while (true) {
      chain.joints.push_back(cur);
      const auto& kids = children[cur];
      if (kids.size() != 1) break;
      cur = kids[0];
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

}  // namespace autorig
