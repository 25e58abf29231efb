// The bone_rank model (bone_rank_model.h): softmax scores and the calibration.
#include "skinning/bone_rank_model.h"

#include <algorithm>
#include <cmath>

namespace autorig::bone_rank {

const Parameters& shipped_parameters() {
  static const Parameters p = [] {
    Parameters out;
    // The file sets out.members and the calibration.
#include "skinning/bone_rank_parameters.inc"
    return out;
  }();
  return p;
}

Probabilities probabilities(const ShellCandidates& shell, const Parameters& parameters) {
  Probabilities out;
  const std::size_t n = shell.features.size();
  out.candidate.assign(n, 0.0);
  std::vector<double> score(n + 1);
  const double share =
      1.0 / static_cast<double>(std::max<std::size_t>(1, parameters.members.size()));
  for (const Member& m : parameters.members) {
    for (std::size_t k = 0; k < n; ++k) score[k] = m.candidate.score(shell.features[k]);
    score[n] = m.none.score(shell.shell);
    const double top = *std::max_element(score.begin(), score.end());
    double sum = 0;
    for (double& s : score) sum += (s = std::exp(s - top));
    for (std::size_t k = 0; k < n; ++k) out.candidate[k] += share * score[k] / sum;
    out.none += share * score[n] / sum;
  }
  return out;
}

double calibrated(double p, const Parameters& parameters) {
  const double q = std::clamp(p, 1e-9, 1 - 1e-9);
  const double z =
      parameters.calibration_scale * std::log(q / (1 - q)) + parameters.calibration_offset;
  return 1 / (1 + std::exp(-z));
}

}  // namespace autorig::bone_rank
