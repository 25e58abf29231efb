// Internal to the CLI (tools/cli/eval.cpp, eval_corpus.cpp): what `autorig eval IN` and
// `autorig eval --corpus DIR...` share. One file is read, re-skinned from its own skeleton and
// scored the same way by both; the corpus form keeps only each file's summary and, per shell, the
// confidence and whether it moves right, for its totals and its calibration table.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/skin_stage.h"
#include "skinning/deform_check.h"
#include "skinning/evaluation.h"

namespace autorig::cli {

struct Scored {
  SkinnedFile file;
  SkinResult result;
  std::vector<ShellTruth> truth;
  std::vector<double> deform_error;  // per shell (skinning/deform_check.h)
  std::vector<char> moves_right;
  std::vector<std::uint32_t> referee_number;  // per shell, its number in the referee's output
  EvalSummary summary;
  VertexErrorSummary vertex_error;    // the referee's vertex error (skinning/deform_check.h)
  std::vector<double> vertex_errors;  // per vertex (NaN: no truth)
};

// Reads the skinned file at `path`, re-skins it with `strategy` (and the overrides file, when a
// path is given) and scores every shell. Its warnings go to stderr; with `name_warnings` each
// starts with the file's name. Throws Error for a file that cannot be read.
Scored score_file(const std::string& path, const StrategyArgs& strategy,
                  const std::string& overrides_path, bool name_warnings);

// "NAME: correct a/b  rigid correct c/d  rigid moves right e/d  flagged f  wrong but not flagged
// g", the first line of `eval`, with its newline.
std::string summary_line(const std::string& name, const EvalSummary& e);
// The summary's counts as JSON members, in the order `eval --json` gives them.
void add_summary_json(nlohmann::ordered_json& out, const EvalSummary& e);
// "vertex error mean 0.0123, p95 0.0456", `referee.py deform`'s figures with its four decimals.
std::string vertex_error_figures(const VertexErrorSummary& v);
// The vertex error as JSON members: vertex_error_mean, vertex_error_p95 (null when no vertex has
// truth) and vertex_error_left_out (the vertices without truth, left out of both).
void add_vertex_error_json(nlohmann::ordered_json& out, const VertexErrorSummary& v);

// `eval --corpus`: every skinned file (.glb, .gltf, .fbx) of the folders, by name, one line each,
// then the totals and the calibration table (or all of it as one JSON document). Returns
// exit_invalid_input when any file could not be scored, after scoring the others.
int run_eval_corpus(const std::vector<std::string>& folders, const StrategyArgs& strategy,
                    bool json);

}  // namespace autorig::cli
