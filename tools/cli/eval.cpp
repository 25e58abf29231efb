// `autorig eval IN.glb|IN.fbx [--strategy NAME] [--json]`: how a strategy does on a file rigged
// elsewhere. It re-skins the file from its own skeleton (never reading its weights), then scores
// every shell against the file's weights with the referee's definitions (skinning/evaluation.h): a
// shell's truth is its dominant joint, rigid shells are those at 0.95 or more on it. The first line
// has the form of `referee.py score ORIGINAL.glb RESKINNED.glb`, with the same figures, and adds
// how many rigid shells move right (`referee.py deform`'s measure, skinning/deform_check.h; "wrong
// but not flagged" counts the shells that do not move right and are not flagged); then the shells
// the strategy got wrong (by label or by how they move) and the ones it flagged.
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/skin_stage.h"
#include "skinning/evaluation.h"

namespace autorig::cli {
namespace {

struct EvalArgs {
  std::string input_path;
  std::string overrides_path;
  StrategyArgs strategy;
  bool json = false;
};

struct Scored {
  SkinnedFile file;
  SkinResult result;
  std::vector<ShellTruth> truth;
  std::vector<double> deform_error;  // per shell (skinning/deform_check.h)
  std::vector<char> moves_right;
  std::vector<std::uint32_t> referee_number;  // per shell, its number in the referee's output
  EvalSummary summary;
};

bool is_wrong(const Scored& s, std::size_t shell) {
  return s.result.assignments[shell].joint != s.truth[shell].joint;
}

std::string shell_line(const Scored& s, std::size_t shell) {
  const Skeleton& skeleton = s.file.rig.skeleton;
  const ShellAssignment& a = s.result.assignments[shell];
  const ShellTruth& t = s.truth[shell];
  std::vector<std::string> candidates;
  for (std::size_t c = 0; c < a.candidates.size() && c < 2; ++c)
    candidates.push_back(joint_name(skeleton, a.candidates[c]));
  return fmt::format(
      "  {}: {} (confidence {:.2f}{}{}), truth {} (rigidity {:.2f}), {} (deform error {:.3f}); "
      "candidates {}{}\n",
      shell_label(s.file.mesh, s.result.shells, shell), joint_name(skeleton, a.joint), a.confidence,
      a.flagged ? ", flagged" : "", a.overridden ? ", overridden" : "",
      joint_name(skeleton, t.joint), t.rigidity,
      s.moves_right[shell] ? "moves right" : "does not move right", s.deform_error[shell],
      candidates.empty() ? std::string("none") : fmt::format("{}", fmt::join(candidates, ", ")),
      a.reason.empty() ? "" : ": " + a.reason);
}

std::string eval_text(const EvalArgs& args, const Scored& s) {
  const EvalSummary& e = s.summary;
  std::string name = std::filesystem::path(args.input_path).filename().string();
  std::string out = fmt::format(
      "{}: correct {}/{}  rigid correct {}/{}  rigid moves right {}/{}  flagged {}  wrong but not "
      "flagged {}\n",
      name, e.correct, e.shells, e.rigid_correct, e.rigid, e.rigid_moves_right, e.rigid, e.flagged,
      e.wrong_unflagged);
  out +=
      fmt::format("strategy {}: {} shells ({} rigid), {} vertices, {} joints\n", s.result.strategy,
                  e.shells, e.rigid, s.file.mesh.vertex_count(), s.file.rig.skeleton.size());
  const std::string left_out = left_out_summary(s.file.rig.skeleton, s.result.deform.left_out);
  if (!left_out.empty()) out += left_out + "\n";
  std::string wrong, flagged;
  for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
    if (is_wrong(s, shell) || !s.moves_right[shell]) wrong += shell_line(s, shell);
    if (s.result.assignments[shell].flagged) flagged += shell_line(s, shell);
  }
  out += wrong.empty() ? "wrong shells: none\n" : "wrong shells:\n" + wrong;
  out += flagged.empty() ? "flagged shells: none\n" : "flagged shells:\n" + flagged;
  return out;
}

nlohmann::ordered_json shell_json(const Scored& s, std::size_t shell) {
  const Skeleton& skeleton = s.file.rig.skeleton;
  const ShellAssignment& a = s.result.assignments[shell];
  ShellKey key = shell_key(s.file.mesh, s.result.shells, shell);
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (int c : a.candidates) candidates.push_back(joint_name(skeleton, c));
  nlohmann::ordered_json j;
  j["shell"] = shell;
  j["referee_shell"] = s.referee_number[shell];
  j["vertices"] = key.welded_vertices;
  j["center"] = {key.center.x(), key.center.y(), key.center.z()};
  j["joint"] = joint_name(skeleton, a.joint);
  j["truth"] = joint_name(skeleton, s.truth[shell].joint);
  j["rigidity"] = s.truth[shell].rigidity;
  j["deform_error"] = s.deform_error[shell];
  j["moves_right"] = s.moves_right[shell] != 0;
  j["confidence"] = a.confidence;
  j["flagged"] = a.flagged;
  j["overridden"] = a.overridden;
  j["reason"] = a.reason;
  j["candidates"] = std::move(candidates);
  return j;
}

std::string eval_json(const EvalArgs& args, const Scored& s) {
  const EvalSummary& e = s.summary;
  nlohmann::ordered_json out;
  out["file"] = args.input_path;
  out["strategy"] = s.result.strategy;
  out["shells"] = e.shells;
  out["vertices"] = s.file.mesh.vertex_count();
  out["rigid"] = e.rigid;
  out["correct"] = e.correct;
  out["rigid_correct"] = e.rigid_correct;
  out["moves_right"] = e.moves_right;
  out["rigid_moves_right"] = e.rigid_moves_right;
  out["flagged"] = e.flagged;
  out["wrong_unflagged"] = e.wrong_unflagged;
  out["left_out_joints"] = left_out_to_json(s.file.rig.skeleton, s.result.deform.left_out);
  nlohmann::ordered_json wrong = nlohmann::ordered_json::array(),
                         flagged = nlohmann::ordered_json::array();
  for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
    if (is_wrong(s, shell) || !s.moves_right[shell]) wrong.push_back(shell_json(s, shell));
    if (s.result.assignments[shell].flagged) flagged.push_back(shell_json(s, shell));
  }
  out["wrong_shells"] = std::move(wrong);
  out["flagged_shells"] = std::move(flagged);
  return out.dump(2) + "\n";
}

int run_eval(const EvalArgs& args) {
  Scored s{read_skinned_file(args.input_path), {}, {}, {}, {}, {}, {}};
  for (const std::string& w : s.file.warnings) warn(w);
  s.result = skin_mesh(s.file.mesh, s.file.rig, args.strategy, args.overrides_path);
  for (const std::string& w : s.result.unmatched_overrides) warn(w);
  s.truth = shell_truth(s.result.shells, s.file.answer_key, s.file.rig.skeleton.size());
  s.deform_error = shell_deform_errors(s.file, s.result.shells, s.result.weights);
  s.moves_right = moves_right(s.deform_error);
  const std::vector<std::uint32_t> order = referee_shell_order(s.file.mesh, s.result.shells);
  s.referee_number.resize(order.size());
  for (std::size_t r = 0; r < order.size(); ++r)
    s.referee_number[order[r]] = static_cast<std::uint32_t>(r);
  s.summary = evaluate(s.truth, s.result.assignments, s.moves_right);
  print(args.json ? eval_json(args, s) : eval_text(args, s));
  return exit_ok;
}

}  // namespace

void add_eval_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub =
      app.add_subcommand("eval",
                         "Re-skin a skinned glTF or FBX from its own skeleton and score it, "
                         "per shell, against its own weights");
  sub->add_option("IN", args->input_path,
                  "Skinned glTF (.glb/.gltf) or FBX (.fbx) whose weights are the answer key")
      ->required();
  sub->add_option("--overrides", args->overrides_path,
                  "Manual fixes (JSON) applied after the strategy");
  add_strategy_options(sub, args->strategy);
  sub->add_flag("--json", args->json, "Print a JSON document instead of text");
  sub->callback([args, &action] { action = [args] { return run_eval(*args); }; });
}

}  // namespace autorig::cli
