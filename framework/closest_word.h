// "Did you mean ...": the known name closest to a mistyped one, for the errors that list what is
// known (module types, options, joints, guide keys, strategies).
#pragma once

#include <string>
#include <vector>

namespace autorig {

// The closest of `candidates` to `word` by edit distance (case-insensitive; a substring counts as
// one edit), or "" when none is reasonably close.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace autorig
