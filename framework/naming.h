// Naming: one pattern per template turns (module name, side, index) into a joint ID, so modules
// never spell names themselves (after mGear's naming templates). The default reproduces the seed:
// "{name}_{side}_{index}" gives finger_L_1 ... finger_L_3 and finger_L_end.
#pragma once

#include <array>
#include <string>

namespace autorig {

enum class Side { left, right, center };

const char* side_name(Side side);  // "left", "right", "center"
Side opposite(Side side);          // left <-> right; center stays

struct Naming {
  std::string pattern = "{name}_{side}_{index}";
  std::array<std::string, 3> side_labels = {"L", "R", "C"};  // indexed by Side
  std::string end_label = "end";                             // index label of a chain's end joint
  int padding = 0;  // zero-padding of numeric indices: 2 gives 01, 02 ...

  const std::string& label(Side side) const { return side_labels[static_cast<int>(side)]; }
  // Index label of the n-th (1-based) joint of a chain, padded.
  std::string number(int n) const;
  // Fills the pattern. An empty index (or side label) drops its placeholder together with one
  // adjacent separator, so a root module's joint is "root_C", not "root_C_".
  std::string format(const std::string& name, Side side, const std::string& index) const;
};

// Whether two joint labels are the same index written with other zero-padding ("5" and "05"): a
// number names the same joint whatever the naming's padding, in a parent reference and in a
// guides file's "joints".
bool same_index_label(const std::string& a, const std::string& b);

}  // namespace autorig
