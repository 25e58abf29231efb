// Chain: the ordered joints of one part of a module (a finger, a spine, one jaw of a claw ...). The
// rigid-skin stage walks chains through previous()/next(), so every joint answers both:
// - previous of a chain's first joint is the joint the chain attaches to (itself for the root);
// - next of a chain's last joint is the joint itself: a chain end has nothing further along it.
// A joint belongs to exactly one chain.
#pragma once

#include <string>
#include <vector>

#include "framework/skeleton.h"

namespace autorig {

struct Chain {
  std::string name;         // e.g. "arm_L" or "hand_L_thumb"
  std::string module;       // the module that made it, e.g. "arm_L"
  std::vector<int> joints;  // skeleton indices in chain order
  int attach = -1;          // the joint the first joint hangs from; -1 at the rig's root
};

// The chains of a skeleton with per-joint lookups.
class ChainSet {
 public:
  ChainSet() = default;
  // Throws Error if a joint is in two chains or a joint is in none.
  ChainSet(const Skeleton& skeleton, std::vector<Chain> chains);

  const std::vector<Chain>& chains() const { return chains_; }
  std::size_t size() const { return chains_.size(); }
  // Index of the chain a joint belongs to.
  int chain_of(int joint) const { return chain_of_[joint]; }
  int previous(int joint) const;
  int next(int joint) const;
  bool is_chain_end(int joint) const { return next(joint) == joint; }

 private:
  std::vector<Chain> chains_;
  std::vector<int> chain_of_, position_in_chain_;
};

// Sets Joint::chain_end_marker on the joints of a skeleton made by modules that only end a chain:
// a leaf that is not its chain's first joint (so the last one of a chain of two or more). A joint
// without a module (an imported skeleton) is never one.
void mark_chain_end_markers(Skeleton& skeleton, const ChainSet& chains);

// Chains for a skeleton that came without modules (an imported file): a joint with exactly one
// child continues its chain; a joint with several children ends its chain and each child starts a
// new one attached to it (a branch); a leaf ends its chain. Chains are listed in skeleton order.
std::vector<Chain> chains_from_hierarchy(const Skeleton& skeleton);

}  // namespace autorig
