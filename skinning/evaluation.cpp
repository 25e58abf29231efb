// Scoring against a file's own weights, with the referee's definitions (../shared/referee).
#include "skinning/evaluation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "framework/error.h"

namespace autorig {

std::vector<ShellTruth> shell_truth(const Shells& shells, const Weights& answer_key,
                                    std::size_t joint_count,
                                    const std::vector<std::uint32_t>& no_truth) {
  if (answer_key.vertex_count() != shells.shell_of.size())
    throw Error("", "",
                fmt::format("the answer key has {} vertices, the mesh {}",
                            answer_key.vertex_count(), shells.shell_of.size()));
  std::vector<ShellTruth> out(shells.count());
  for (std::uint32_t v : no_truth)
    if (v < shells.shell_of.size() && shells.shell_of[v] >= 0)
      ++out[static_cast<std::size_t>(shells.shell_of[v])].left_out;
  std::vector<double> mass(joint_count, 0.0);
  std::vector<int> touched;
  for (std::size_t s = 0; s < shells.count(); ++s) {
    ShellTruth& t = out[s];
    if (t.left_out == shells.size(s)) {  // nothing to score it by
      t.known = false;
      continue;
    }
    double total = 0;
    for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
      const std::uint32_t v = shells.members[k];
      for (std::uint32_t i = answer_key.start[v]; i < answer_key.start[v + 1]; ++i) {
        const Influence& inf = answer_key.influences[i];
        if (inf.joint < 0 || static_cast<std::size_t>(inf.joint) >= joint_count)
          throw Error("", "vertex " + std::to_string(v),
                      fmt::format("weight on joint {}, which does not exist", inf.joint));
        if (mass[inf.joint] == 0) touched.push_back(inf.joint);
        mass[inf.joint] += inf.weight;
        total += inf.weight;
      }
    }
    // The referee's argmax: the first joint of largest mass; a shell with no weight at all gets
    // joint 0 and rigidity 0, as numpy's argmax over zeros does.
    t.joint = joint_count > 0 ? 0 : -1;
    double best = joint_count > 0 ? mass[0] : 0;
    for (int j : touched)
      if (mass[j] > best || (mass[j] == best && j < t.joint)) {
        best = mass[j];
        t.joint = j;
      }
    t.rigidity = best / std::max(total, 1e-12);
    for (int j : touched) mass[j] = 0;
    touched.clear();
  }
  return out;
}

std::vector<char> moves_right(const std::vector<double>& deform_error, double tolerance) {
  std::vector<char> out;
  for (double e : deform_error) out.push_back(e <= tolerance);
  return out;
}

EvalSummary evaluate(const std::vector<ShellTruth>& truth,
                     const std::vector<ShellAssignment>& assigned,
                     const std::vector<char>& moves_right) {
  if (truth.size() != assigned.size())
    throw Error("", "", fmt::format("{} truths for {} assignments", truth.size(), assigned.size()));
  if (!moves_right.empty() && moves_right.size() != truth.size())
    throw Error("", "",
                fmt::format("{} truths for {} deformations", truth.size(), moves_right.size()));
  EvalSummary e;
  for (std::size_t s = 0; s < truth.size(); ++s) {
    if (!truth[s].known) {
      ++e.unscored;
      continue;
    }
    ++e.shells;
    const bool rigid = truth[s].rigidity >= 0.95;
    const bool correct = assigned[s].joint == truth[s].joint;
    e.rigid += rigid;
    e.correct += correct;
    e.rigid_correct += rigid && correct;
    const bool right = moves_right.empty() ? correct : moves_right[s] != 0;
    e.flagged += assigned[s].flagged;
    e.moves_right += right;
    e.rigid_moves_right += rigid && right;
    e.wrong_unflagged += !right && !assigned[s].flagged;
  }
  return e;
}

namespace {

// The joint with the largest weight among `w`'s influences of vertex v (ties to the lower joint);
// -1 where it has none.
int strongest(const Weights& w, std::size_t v) {
  int best = -1;
  float weight = 0;
  for (std::uint32_t k = w.start[v]; k < w.start[v + 1]; ++k) {
    const Influence& i = w.influences[k];
    if (i.weight > weight || (i.weight == weight && best >= 0 && i.joint < best)) {
      best = i.joint;
      weight = i.weight;
    }
  }
  return best;
}

// The region's joints with the mean weights of both sides, the largest difference first.
std::vector<RegionError::Split> splits_of(const std::map<int, std::pair<double, double>>& sums,
                                          std::size_t vertices, std::size_t keep) {
  std::vector<RegionError::Split> out;
  const double n = static_cast<double>(vertices);
  for (const auto& [joint, sum] : sums)
    if (std::abs(sum.first - sum.second) >= 0.005 * n)
      out.push_back({joint, sum.first / n, sum.second / n});
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::abs(a.file - a.fresh) > std::abs(b.file - b.fresh);
  });
  if (out.size() > keep) out.resize(keep);
  return out;
}

}  // namespace

std::vector<RegionError> vertex_error_by_region(const Weights& answer_key, const Weights& fresh,
                                                const std::vector<double>& errors,
                                                std::size_t splits) {
  if (answer_key.vertex_count() != errors.size() || fresh.vertex_count() != errors.size())
    throw Error("", "", "vertex_error_by_region: the weights and errors differ in vertex count");
  std::map<int, std::vector<std::size_t>> members;  // by joint
  double total = 0;
  for (std::size_t v = 0; v < errors.size(); ++v) {
    const int j = strongest(answer_key, v);
    if (j < 0 || std::isnan(errors[v])) continue;
    members[j].push_back(v);
    total += errors[v];
  }
  std::vector<RegionError> out;
  for (const auto& [joint, vs] : members) {
    RegionError r;
    r.joint = joint;
    r.vertices = vs.size();
    std::vector<double> e;
    std::map<int, std::pair<double, double>> sums;  // joint: file, fresh
    for (std::size_t v : vs) {
      e.push_back(errors[v]);
      for (std::uint32_t k = answer_key.start[v]; k < answer_key.start[v + 1]; ++k)
        sums[answer_key.influences[k].joint].first += answer_key.influences[k].weight;
      for (std::uint32_t k = fresh.start[v]; k < fresh.start[v + 1]; ++k)
        sums[fresh.influences[k].joint].second += fresh.influences[k].weight;
    }
    double sum = 0;
    for (double x : e) sum += x;
    r.share = total > 0 ? sum / total : 0.0;
    r.mean = sum / static_cast<double>(e.size());
    r.p95 = numpy_percentile(std::move(e), 95);
    r.splits = splits_of(sums, r.vertices, splits);
    out.push_back(std::move(r));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const RegionError& a, const RegionError& b) { return a.share > b.share; });
  return out;
}

}  // namespace autorig
