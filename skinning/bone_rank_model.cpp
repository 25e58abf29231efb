// The bone_rank model (bone_rank_model.h): softmax scores and the calibration.
#include "skinning/bone_rank_model.h"

#include <algorithm>
#include <cmath>

namespace autorig::bone_rank {

const Parameters& shipped_parameters() {
  static const Parameters p = [] {
    Parameters out;
    // The file sets out.candidate, out.none and the calibration.
#include "skinning/bone_rank_parameters.inc"
    return out;
  }();
  return p;
}

Probabilities probabilities(const ShellCandidates& shell, const Parameters& parameters) {
  Probabilities out;
  const std::size_t n = shell.features.size();
  std::vector<double> score(n + 1);
  for (std::size_t k = 0; k < n; ++k) score[k] = parameters.candidate.score(shell.features[k]);
  score[n] = parameters.none.score(shell.shell);
  const double top = *std::max_element(score.begin(), score.end());
  double sum = 0;
  for (double& s : score) sum += (s = std::exp(s - top));
  out.candidate.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.candidate[k] = score[k] / sum;
  out.none = score[n] / sum;
  return out;
}

double calibrated(double p, const Parameters& parameters) {
  const double q = std::clamp(p, 1e-9, 1 - 1e-9);
  const double z =
      parameters.calibration_scale * std::log(q / (1 - q)) + parameters.calibration_offset;
  return 1 / (1 + std::exp(-z));
}

}  // namespace autorig::bone_rank
