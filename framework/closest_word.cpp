#include "framework/closest_word.h"

#include <algorithm>
#include <cctype>
#include <limits>

namespace autorig {

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        std::size_t up = row[j];
        char ca = static_cast<char>(std::tolower(static_cast<unsigned char>(a[i - 1])));
        char cb = static_cast<char>(std::tolower(static_cast<unsigned char>(b[j - 1])));
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (ca == cb ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    std::size_t d = distance(word, c);
    // A substring match ("finger" in "basic_finger") is as good as one edit.
    if (c.find(word) != std::string::npos || word.find(c) != std::string::npos)
      d = std::min<std::size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  if (best_distance > std::max<std::size_t>(2, word.size() / 2)) return "";
  return best;
}

}  // namespace autorig
