// Scoring against a file's own weights, with the referee's definitions (../shared/referee).
#include "skinning/evaluation.h"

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

}  // namespace autorig
