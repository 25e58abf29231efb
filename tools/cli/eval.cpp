// `autorig eval IN.glb|IN.fbx [--strategy NAME] [--json]`: how a strategy does on a file rigged
// elsewhere. It re-skins the file from its own skeleton (never reading its weights), then scores
// every shell against the file's weights with the referee's definitions (skinning/evaluation.h): a
// shell's truth is its dominant joint, rigid shells are those at 0.95 or more on it. The first line
// has the form of `referee.py score ORIGINAL.glb RESKINNED.glb`, with the same figures, and adds
// how many rigid shells move right (`referee.py deform`'s measure, skinning/deform_check.h; "wrong
// but not flagged" counts the shells that do not move right and are not flagged). The second line
// gives the figure for smooth weights that `referee.py deform` prints beside: the vertex error's
// mean and 95th percentile (each vertex's largest distance between the two skinnings over the
// poses, of the model's bind-pose bounding-box diagonal); then the shells
// the strategy got wrong (by label or by how they move) and the ones it flagged. Vertices whose
// weights in the file are not finite numbers have no truth: they are left out, with a warning, and
// a shell made only of them is not scored. `--corpus DIR...` scores every skinned file of the
// folders (eval_corpus.cpp). `--by-region` breaks the vertex error down by region of the body: the
// vertices the file's weights put most on one joint, with both weightings' mean weights there.
#include "cli/eval.h"

#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "cli/command.h"
#include "framework/json_file.h"
#include "skinning/skin_report.h"

namespace autorig::cli {
namespace {

struct EvalArgs {
  std::string input_path;
  std::vector<std::string> corpus;
  std::string overrides_path;
  StrategyArgs strategy;
  bool json = false;
  bool by_region = false;
};

// Wrong by label or by how it moves; a shell without truth is neither.
bool is_listed_wrong(const Scored& s, std::size_t shell) {
  if (!s.truth[shell].known) return false;
  return s.result.assignments[shell].joint != s.truth[shell].joint || !s.moves_right[shell];
}

// The shells that lost vertices to weights that are not finite: "shell 3 on 847 of its 859
// vertices" or "shell 5 not scored (none of its 8 vertices has finite weights)".
std::string partial_shells(const Scored& s) {
  std::vector<std::string> parts;
  for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
    const ShellTruth& t = s.truth[shell];
    if (t.left_out == 0) continue;
    const std::size_t size = s.result.shells.size(shell);
    parts.push_back(
        t.known ? fmt::format("shell {} on {} of its {} vertices", shell, size - t.left_out, size)
                : fmt::format("shell {} not scored (none of its {} vertices has finite weights)",
                              shell, size));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

// The warning for vertices whose weights are not finite numbers: left out of the answer key.
std::string not_finite_warning(const std::string& name, const Scored& s) {
  const BadWeights& bad = s.file.not_finite_weights;
  std::string where = bad.places.empty() ? "" : " (in " + bad.places + ")";
  std::string shells = partial_shells(s);
  return fmt::format(
      "{}: {} {} weights that are not finite numbers{}: left out of the answer key, so they "
      "are not scored{}",
      name, bad.vertices.size(), bad.vertices.size() == 1 ? "vertex has" : "vertices have", where,
      shells.empty() ? "" : "; " + shells);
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

std::vector<RegionError> regions(const Scored& s) {
  return vertex_error_by_region(s.file.answer_key, s.result.weights, s.vertex_errors);
}

// --by-region: one line per region of the body, the largest share of the error first.
std::string regions_text(const Scored& s) {
  const Skeleton& skeleton = s.file.rig.skeleton;
  std::string out =
      "vertex error by region (the vertices the file puts most on one joint; share of the error, "
      "mean, p95; mean weights, file -> new):\n";
  for (const RegionError& r : regions(s)) {
    std::vector<std::string> splits;
    for (const RegionError::Split& x : r.splits)
      splits.push_back(
          fmt::format("{} {:.2f} -> {:.2f}", joint_name(skeleton, x.joint), x.file, x.fresh));
    out +=
        fmt::format("  {}: {} vertices, {:.1f}% of the error, mean {:.4f}, p95 {:.4f}{}\n",
                    joint_name(skeleton, r.joint), r.vertices, 100 * r.share, r.mean, r.p95,
                    splits.empty() ? std::string() : fmt::format("; {}", fmt::join(splits, ", ")));
  }
  return out;
}

nlohmann::ordered_json regions_json(const Scored& s) {
  const Skeleton& skeleton = s.file.rig.skeleton;
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const RegionError& r : regions(s)) {
    nlohmann::ordered_json splits = nlohmann::ordered_json::array();
    for (const RegionError::Split& x : r.splits)
      splits.push_back(
          {{"joint", joint_name(skeleton, x.joint)}, {"file", x.file}, {"new", x.fresh}});
    out.push_back({{"joint", joint_name(skeleton, r.joint)},
                   {"vertices", r.vertices},
                   {"share", r.share},
                   {"mean", r.mean},
                   {"p95", r.p95},
                   {"weights", std::move(splits)}});
  }
  return out;
}

std::string eval_text(const EvalArgs& args, const Scored& s) {
  const EvalSummary& e = s.summary;
  std::string out =
      summary_line(std::filesystem::path(args.input_path).filename().string(), s.summary);
  out += vertex_error_figures(s.vertex_error) + " (of the model's size" +
         (s.vertex_error.left_out
              ? fmt::format("; {} vertices without truth left out", s.vertex_error.left_out)
              : std::string()) +
         ")\n";
  out += fmt::format(
      "strategy {}: {} shells ({} rigid{}), {} vertices, {} joints\n", s.result.strategy, e.shells,
      e.rigid,
      e.unscored ? fmt::format("; {} more without truth, not scored", e.unscored) : std::string(),
      s.file.mesh.vertex_count(), s.file.rig.skeleton.size());
  const std::string left_out = left_out_summary(s.file.rig.skeleton, s.result.deform.left_out);
  if (!left_out.empty()) out += left_out + "\n";
  if (args.by_region) out += regions_text(s);
  std::string wrong, flagged;
  for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
    if (is_listed_wrong(s, shell)) wrong += shell_line(s, shell);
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
  j["equivalent"] = a.equivalent;
  j["reason"] = a.reason;
  j["candidates"] = std::move(candidates);
  return j;
}

// The shells that lost vertices to weights that are not finite, for --json.
nlohmann::ordered_json partial_shells_json(const Scored& s) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
    if (s.truth[shell].left_out == 0) continue;
    nlohmann::ordered_json j;
    j["shell"] = shell;
    j["referee_shell"] = s.referee_number[shell];
    j["vertices"] = s.result.shells.size(shell);
    j["left_out"] = s.truth[shell].left_out;
    j["scored"] = s.truth[shell].known;
    out.push_back(std::move(j));
  }
  return out;
}

std::string eval_json(const EvalArgs& args, const Scored& s) {
  nlohmann::ordered_json out;
  out["file"] = args.input_path;
  out["strategy"] = s.result.strategy;
  out["vertices"] = s.file.mesh.vertex_count();
  add_summary_json(out, s.summary);
  add_vertex_error_json(out, s.vertex_error);
  out["not_finite_weights"] = s.file.not_finite_weights.vertices.size();
  out["shells_without_some_truth"] = partial_shells_json(s);
  out["left_out_joints"] = left_out_to_json(s.file.rig.skeleton, s.result.deform.left_out);
  if (args.by_region) out["vertex_error_by_region"] = regions_json(s);
  nlohmann::ordered_json wrong = nlohmann::ordered_json::array(),
                         flagged = nlohmann::ordered_json::array();
  for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
    if (is_listed_wrong(s, shell)) wrong.push_back(shell_json(s, shell));
    if (s.result.assignments[shell].flagged) flagged.push_back(shell_json(s, shell));
  }
  out["wrong_shells"] = std::move(wrong);
  out["flagged_shells"] = std::move(flagged);
  return json_file_text(out);
}

int run_eval(const EvalArgs& args) {
  if (!args.corpus.empty()) return run_eval_corpus(args.corpus, args.strategy, args.json);
  const Scored s = score_file(args.input_path, args.strategy, args.overrides_path, false);
  print(args.json ? eval_json(args, s) : eval_text(args, s));
  return exit_ok;
}

}  // namespace

Scored score_file(const std::string& path, const StrategyArgs& strategy,
                  const std::string& overrides_path, bool name_warnings) {
  const std::string name = std::filesystem::path(path).filename().string();
  auto say = [&](const std::string& w) { warn(name_warnings ? name + ": " + w : w); };
  Scored s{read_skinned_file(path), {}, {}, {}, {}, {}, {}, {}, {}};
  for (const std::string& w : s.file.warnings) say(w);
  s.result = skin_mesh(s.file.mesh, s.file.rig, strategy, overrides_path);
  for (const std::string& w : s.result.unmatched_overrides) say(w);
  s.truth = shell_truth(s.result.shells, s.file.answer_key, s.file.rig.skeleton.size(),
                        s.file.not_finite_weights.vertices);
  s.deform_error = shell_deform_errors(s.file, s.result.shells, s.result.weights);
  s.moves_right = moves_right(s.deform_error);
  const std::vector<std::uint32_t> order = referee_shell_order(s.file.mesh, s.result.shells);
  s.referee_number.resize(order.size());
  for (std::size_t r = 0; r < order.size(); ++r)
    s.referee_number[order[r]] = static_cast<std::uint32_t>(r);
  s.summary = evaluate(s.truth, s.result.assignments, s.moves_right);
  s.vertex_errors = vertex_deform_errors(s.file, s.result.weights);
  s.vertex_error = summarize_vertex_errors(s.vertex_errors);
  if (!s.file.not_finite_weights.vertices.empty()) warn(not_finite_warning(name, s));
  return s;
}

std::string summary_line(const std::string& name, const EvalSummary& e) {
  return fmt::format(
      "{}: correct {}/{}  rigid correct {}/{}  rigid moves right {}/{}  flagged {}  wrong but not "
      "flagged {}\n",
      name, e.correct, e.shells, e.rigid_correct, e.rigid, e.rigid_moves_right, e.rigid, e.flagged,
      e.wrong_unflagged);
}

void add_summary_json(nlohmann::ordered_json& out, const EvalSummary& e) {
  out["shells"] = e.shells;
  out["unscored"] = e.unscored;
  out["rigid"] = e.rigid;
  out["correct"] = e.correct;
  out["rigid_correct"] = e.rigid_correct;
  out["moves_right"] = e.moves_right;
  out["rigid_moves_right"] = e.rigid_moves_right;
  out["flagged"] = e.flagged;
  out["wrong_unflagged"] = e.wrong_unflagged;
}

std::string vertex_error_figures(const VertexErrorSummary& v) {
  return fmt::format("vertex error mean {:.4f}, p95 {:.4f}", v.mean, v.p95);
}

void add_vertex_error_json(nlohmann::ordered_json& out, const VertexErrorSummary& v) {
  auto number = [](double x) {
    return std::isnan(x) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(x);
  };
  out["vertex_error_mean"] = number(v.mean);
  out["vertex_error_p95"] = number(v.p95);
  out["vertex_error_left_out"] = v.left_out;
}

void add_eval_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub =
      app.add_subcommand("eval",
                         "Re-skin a skinned glTF or FBX from its own skeleton and score it, "
                         "per shell, against its own weights");
  CLI::Option* input =
      sub->add_option("IN", args->input_path,
                      "Skinned glTF (.glb/.gltf) or FBX (.fbx) whose weights are the answer key");
  CLI::Option* corpus = sub->add_option(
      "--corpus", args->corpus,
      "Score every skinned file (.glb, .gltf, .fbx) in these folders (not their subfolders), "
      "one line each, then the totals and a table of confidence against the share that moves "
      "right");
  corpus->type_name("DIR")->expected(1, -1);
  CLI::Option* overrides = sub->add_option("--overrides", args->overrides_path,
                                           "Manual fixes (JSON) applied after the strategy");
  add_strategy_options(sub, args->strategy);
  sub->add_flag("--json", args->json, "Print a JSON document instead of text");
  CLI::Option* by_region = sub->add_flag(
      "--by-region", args->by_region,
      "Break the vertex error down by region of the body (the vertices the file puts most on one "
      "joint), with how the file's weights and the new ones share each region among its joints");
  input->excludes(corpus);
  overrides->excludes(corpus);
  by_region->excludes(corpus);
  sub->callback([args, &action, sub] {
    if (args->input_path.empty() && args->corpus.empty())
      throw CLI::RequiredError(sub->get_name() +
                               ": give a skinned file to score (IN), or --corpus DIR...");
    action = [args] { return run_eval(*args); };
  });
}

}  // namespace autorig::cli
