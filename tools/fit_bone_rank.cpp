// fit_bone_rank: fits the parameters of the bone_rank strategy (skinning/bone_rank_model.h) on
// artist-rigged characters, reports how well they hold on a character they were not fitted on
// (leave-one-model-out cross-validation), and writes skinning/bone_rank_parameters.inc.
//
//   fit_bone_rank [--write FILE | --check FILE] [--quiet] [--skip-if-missing] [--errors]
//                 [--learning-curve] [--dump FILE] MODEL_OR_FOLDER...
//
// --skip-if-missing: exit 77 (a skipped test) when a model or folder is not there.
// --errors: also list the rigid shells the cross-validation got wrong (model, shell, the joint it
// gave, its probability, the joints that would have moved it right).
// --dump FILE: write every candidate's labels and features, one line each, for study elsewhere.
// --learning-curve: also print how the cross-validated figure grows with the number of training
// models (36 s on the 20 shared rigid models).
//
// Each model's weights are the answer: for every shell and each of its candidate joints, whether
// giving the shell wholly to that joint moves it right (the referee's deformation measure,
// skinning/deform_check.h). A model with no rigid shell is left out. The fit is deterministic:
// the same models give the same parameters to the last digit, which is how CI checks (--check)
// that the shipped parameters are the ones this program makes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "fit_bone_rank_math.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "skinning/deform_joints.h"
#include "skinning/evaluation.h"
#include "skinning/pipeline.h"

namespace {

using namespace autorig;
using namespace autorig::bone_rank;
using namespace autorig::fit_rank;

std::vector<std::string> model_files(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (!std::filesystem::is_directory(a)) {
      out.push_back(a);
      continue;
    }
    std::vector<std::string> in_folder;
    for (const auto& e : std::filesystem::directory_iterator(a))
      if (e.is_regular_file() && has_extension(e.path().string(), ".glb"))
        in_folder.push_back(e.path().string());
    std::sort(in_folder.begin(), in_folder.end());
    out.insert(out.end(), in_folder.begin(), in_folder.end());
  }
  return out;
}

// Per shell, whether each candidate moves it right: one deformation check per candidate rank.
std::vector<std::vector<char>> candidate_labels(const SkinnedFile& file, const RigidInput& input,
                                                const std::vector<ShellCandidates>& shells) {
  std::vector<std::vector<char>> good(shells.size());
  for (std::size_t k = 0; k < kMaxCandidates; ++k) {
    std::vector<ShellAssignment> pick(shells.size());
    bool any = false;
    for (std::size_t s = 0; s < shells.size(); ++s) {
      const std::vector<int>& j = shells[s].joints;
      pick[s].joint = j[std::min(k, j.size() - 1)];
      any = any || k < j.size();
    }
    if (!any) break;
    const Weights fresh = Weights::rigid(joints_per_vertex(input, pick));
    // Every vertex, not the referee's sample of 600 a shell: its sampler draws from one stream
    // for the shells that need posing, so its sample of a shell depends on what the others were
    // given; the largest error over every vertex is at least the sampled one, whatever the rest.
    DeformOptions every_vertex;
    every_vertex.max_points = std::numeric_limits<std::size_t>::max();
    const std::vector<double> error = shell_deform_errors(file, input.shells, fresh, every_vertex);
    for (std::size_t s = 0; s < shells.size(); ++s)
      if (k < shells[s].joints.size()) good[s].push_back(error[s] <= DeformOptions{}.tolerance);
  }
  return good;
}

bool load_model(const std::string& path, Model& out) {
  const SkinnedFile file = read_skinned_file(path);
  const Shells shells = find_shells(file.mesh);
  // The joints the pipeline would leave out (skinning/deform_joints.h), left out here too, so the
  // fit sees the candidates `autorig skin` will.
  const Skeleton skeleton = with_deform_flags(
      file.rig.skeleton, decide_deform_joints(file.rig.skeleton, mesh_box(file.mesh), {}));
  const RigidInput input{file.mesh, shells, skeleton, file.rig.chains};
  const std::vector<ShellTruth> truth =
      shell_truth(shells, file.answer_key, file.rig.skeleton.size());
  out.name = std::filesystem::path(path).filename().string();
  out.skeleton = skeleton;
  std::size_t rigid = 0;
  for (const ShellTruth& t : truth) rigid += t.rigidity >= 0.95;
  if (rigid == 0) return false;
  std::vector<ShellCandidates> candidates = shell_candidates(input);
  std::vector<std::vector<char>> good = candidate_labels(file, input, candidates);
  for (std::size_t s = 0; s < candidates.size(); ++s)
    out.shells.push_back({std::move(candidates[s]), std::move(good[s]), truth[s].rigidity >= 0.95});
  return true;
}

// One line per candidate: model, shell, rank, joint, parent, rigid, moves right, sphere error,
// the candidate features, then the shell features (for studying the data outside this program).
std::string dump_text(const std::vector<Model>& models) {
  std::string out;
  for (const Model& m : models)
    for (std::size_t s = 0; s < m.shells.size(); ++s) {
      const LabelledShell& x = m.shells[s];
      for (std::size_t k = 0; k < x.candidates.joints.size(); ++k) {
        const int j = x.candidates.joints[k];
        out += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.6g}", m.name, s, k, m.skeleton[j].id,
                           m.skeleton[j].parent, x.rigid ? 1 : 0, x.good[k] ? 1 : 0,
                           x.candidates.sphere_error[k]);
        for (double f : x.candidates.features[k]) out += fmt::format("\t{:.6g}", f);
        for (double f : x.candidates.shell) out += fmt::format("\t{:.6g}", f);
        out += "\n";
      }
    }
  return out;
}

struct Args {
  std::string write_path, check_path, dump_path;
  bool quiet = false, skip_if_missing = false, errors = false, learning_curve = false;
  std::vector<std::string> inputs;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if ((s == "--write" || s == "--check" || s == "--dump") && i + 1 < argc)
      (s == "--write" ? a.write_path : s == "--check" ? a.check_path : a.dump_path) = argv[++i];
    else if (s == "--quiet")
      a.quiet = true;
    else if (s == "--errors")
      a.errors = true;
    else if (s == "--learning-curve")
      a.learning_curve = true;
    else if (s == "--skip-if-missing")
      a.skip_if_missing = true;
    else if (!s.empty() && s[0] == '-')
      throw Error("", s,
                  "unknown option; usage: fit_bone_rank [--write FILE | --check FILE] "
                  "[--quiet] [--errors] [--learning-curve] [--dump FILE] MODEL_OR_FOLDER...");
    else
      a.inputs.push_back(s);
  }
  if (a.inputs.empty()) throw Error("", "", "no models given");
  return a;
}

int run(const Args& args) {
  for (const std::string& path : args.inputs)
    if (args.skip_if_missing && !std::filesystem::exists(path)) {
      fmt::print("fit_bone_rank: skipped: {} is not there\n", path);
      return 77;
    }
  std::vector<Model> models;
  for (const std::string& path : model_files(args.inputs)) {
    Model m;
    try {
      if (load_model(path, m))
        models.push_back(std::move(m));
      else if (!args.quiet)
        fmt::print("{}: no rigid shell, left out\n", path);
    } catch (const Error& e) {
      fmt::print(stderr, "fit_bone_rank: warning: {} left out: {}\n", path, e.what());
    }
  }
  if (models.size() < 2) throw Error("", "", "need at least two models with rigid shells");
  if (!args.dump_path.empty()) write_file_atomically(args.dump_path, dump_text(models));
  const Fit fit = fit_all(models);
  const std::string text = parameters_text(fit.parameters, models);
  if (!args.quiet) fmt::print("{}", fit.report);
  if (args.errors) fmt::print("Wrong in the cross-validation:\n{}", fit.errors);
  if (args.learning_curve) fmt::print("{}", learning_curve(models, 3));
  if (!args.write_path.empty()) write_file_atomically(args.write_path, text);
  if (!args.check_path.empty()) {
    if (read_file(args.check_path) != text) {
      fmt::print(stderr,
                 "fit_bone_rank: {} is not what the fit makes; rebuild it with fit_bone_rank "
                 "--write {}\n--- the fit makes:\n{}",
                 args.check_path, args.check_path, text);
      return 1;
    }
    fmt::print("fit_bone_rank: {} matches the fit\n", args.check_path);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    fmt::print(stderr, "fit_bone_rank: error: {}\n", e.what());
    return 2;
  }
}
