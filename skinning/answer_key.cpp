#include "skinning/answer_key.h"

#include <algorithm>
#include <cmath>

namespace autorig {

AnswerKey::AnswerKey(Weights& key, std::size_t joint_count)
    : key_(key), joint_has_weight_(joint_count, 0) {
  key_.start.push_back(0);
}

void AnswerKey::add(int joint, float weight) {
  if (!std::isfinite(weight)) {
    not_finite_now_ = true;
    return;
  }
  if (weight < 0) ++negative_;
  if (!(weight > 0)) return;
  auto begin = key_.influences.begin() + static_cast<std::ptrdiff_t>(first_);
  auto same = std::find_if(begin, key_.influences.end(),
                           [&](const Influence& i) { return i.joint == joint; });
  if (same != key_.influences.end()) {
    same->weight += weight;
    repeats_ = true;
  } else {
    key_.influences.push_back({joint, weight});
  }
  sum_ += weight;
}

double AnswerKey::end_vertex() {
  const auto vertex = static_cast<std::uint32_t>(key_.start.size() - 1);
  double sum = sum_;
  if (not_finite_now_) {  // no truth: none of its weights is kept
    key_.influences.resize(first_);
    not_finite_.push_back(vertex);
    ++repairs_.not_finite;
    sum = 0;
  } else {
    if (negative_) negative_vertices_.push_back(vertex);
    repairs_.negative += negative_;
    if (repeats_) ++repairs_.repeated;
    if (key_.influences.size() == first_) ++repairs_.unweighted;
  }
  last_sum_ = sum;
  for (std::size_t i = first_; i < key_.influences.size(); ++i) {
    Influence& influence = key_.influences[i];
    influence.weight = static_cast<float>(influence.weight / sum);
    joint_has_weight_[influence.joint] = 1;
  }
  key_.start.push_back(static_cast<std::uint32_t>(key_.influences.size()));
  first_ = key_.influences.size();
  sum_ = 0;
  negative_ = 0;
  repeats_ = false;
  not_finite_now_ = false;
  return sum;
}

void AnswerKey::check_sum(double error, double tolerance) {
  if (!(error > tolerance)) return;
  ++repairs_.off_sum;
  off_sums_.push_back({static_cast<std::uint32_t>(key_.start.size() - 2), last_sum_});
  repairs_.worst_sum_error = std::max(repairs_.worst_sum_error, error);
}

}  // namespace autorig
