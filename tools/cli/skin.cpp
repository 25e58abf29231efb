// `autorig skin`: rigid skinning, each shell whole to one joint.
//   autorig skin IN.glb|IN.fbx -o OUT.glb [--strategy NAME] [--overrides F] [--report R.json]
//       re-skins a skinned glTF or FBX against its own skeleton; the file's weights are never read
//       (weights that are not finite numbers are replaced like the others, with a warning);
//       a glTF is written back with everything but the weights as it was, an FBX as a new skinned
//       .glb of its mesh and skeleton;
//   autorig skin --rig TEMPLATE.json|SKELETON.json --mesh MESH [--guides G] -o
//   OUT.glb|OUT.json|OUT.xml
//       skins a mesh (OBJ, PLY, OFF, STL or a glTF's mesh) to a rig built from a template or read
//       from a skeleton file, writing a new skinned .glb, the weights as JSON, or the weights as
//       Maya's deformerWeights XML (skinning/maya_weights.h; either form takes .json and .xml).
// Everything is computed before any file is touched, and all outputs appear together or not at all.
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/output_paths.h"
#include "cli/skin_stage.h"
#include "framework/json_file.h"
#include "framework/skeleton_json.h"
#include "skinning/maya_weights.h"
#include "skinning/mesh_fit.h"
#include "skinning/skin_report.h"

namespace autorig::cli {
namespace {

struct SkinArgs {
  std::string input_path;  // a skinned glTF to re-skin; empty with --rig
  RigAndMeshArgs rig;      // --rig, --mesh, --guides and the outputs
};

std::string report_text(const Mesh& mesh, const Rig& rig, const SkinResult& result) {
  const RigidInput input{mesh, result.shells, rig.skeleton, rig.chains};
  return json_file_text(shell_report_to_json(input, result.assignments, result.strategy,
                                             result.deform.left_out, result.treatments));
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) warn(w);
}

// Weights in the file that are not finite numbers are no reason to refuse it: every weight is
// replaced. Says how many vertices had them.
void warn_not_finite_weights(const std::string& input_path, const SkinnedFile& file) {
  const BadWeights& bad = file.not_finite_weights;
  if (bad.vertices.empty()) return;
  warn(fmt::format("{}: {} {} weights that are not finite numbers{}; their weights were replaced",
                   std::filesystem::path(input_path).filename().string(), bad.vertices.size(),
                   bad.vertices.size() == 1 ? "vertex had" : "vertices had",
                   bad.places.empty() ? "" : " (in " + bad.places + ")"));
}

std::string written_text(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out;
  for (const auto& [what, path] : files) out += fmt::format("  {} -> {}\n", what, path);
  return out;
}

// The .json (weights alone) or .xml (Maya's deformerWeights) output, when `path` asks for one.
bool add_weights_output(OutputSet& outputs,
                        std::vector<std::pair<std::string, std::string>>& written,
                        const RigAndMeshArgs& a, const Mesh& mesh, const Skeleton& skeleton,
                        const Weights& weights) {
  if (has_extension(a.output_path, ".json")) {
    outputs.add_text(a.output_path, json_file_text(weights_to_json(skeleton, weights)));
    written.emplace_back("weights", a.output_path);
    return true;
  }
  if (has_extension(a.output_path, ".xml")) {
    MayaWeightsOptions maya;
    maya.shape = a.maya_shape;
    maya.deformer = a.maya_deformer;
    outputs.add_text(a.output_path, maya_weights_xml(mesh, skeleton, weights, maya));
    written.emplace_back("Maya deformerWeights", a.output_path);
    return true;
  }
  return false;
}

int run_reskin(const SkinArgs& args) {
  const RigAndMeshArgs& a = args.rig;
  check_output_paths({{"IN", args.input_path}, {"--overrides", a.overrides_path}},
                     {{"--output", a.output_path}, {"--report", a.report_path}});
  SkinnedFile file = read_skinned_file(args.input_path);
  print_warnings(file.warnings);
  warn_not_finite_weights(args.input_path, file);
  SkinResult result = skin_mesh(file.mesh, file.rig, a.strategy, a.overrides_path);
  print_warnings(result.unmatched_overrides);

  OutputSet outputs;
  std::vector<std::pair<std::string, std::string>> written;
  if (!add_weights_output(outputs, written, a, file.mesh, file.rig.skeleton, result.weights)) {
    if (file.document) {
      outputs.add(a.output_path,
                  [&](StagedFile& out) { write_reskinned_glb(file, result.weights, out); });
      written.emplace_back("re-skinned glTF", a.output_path);
    } else {  // an FBX: nothing to re-write, a new glTF of its mesh and skeleton
      outputs.add(a.output_path, [&](StagedFile& out) {
        write_skinned_glb(file.mesh, file.rig, result.weights, out);
      });
      written.emplace_back("skinned glTF", a.output_path);
    }
  }
  if (!a.report_path.empty()) {
    outputs.add_text(a.report_path, report_text(file.mesh, file.rig, result));
    written.emplace_back("shell report", a.report_path);
  }
  outputs.commit();
  print(skin_summary(args.input_path, file.mesh, file.rig, result) + written_text(written));
  return exit_ok;
}

}  // namespace

int skin_rig_and_mesh(const RigAndMeshArgs& a) {
  check_output_paths(
      {{a.rig_option, a.rig_path},
       {"--mesh", a.mesh_path},
       {"--guides", a.guides_path},
       {"--overrides", a.overrides_path}},
      {{"--output", a.output_path}, {"--report", a.report_path}, {"--skeleton", a.skeleton_path}});
  std::vector<std::string> rig_warnings;
  Rig rig = load_rig(a.rig_path, a.guides_path, &rig_warnings);
  print_warnings(rig_warnings);
  std::vector<std::string> warnings;
  const Mesh mesh = read_input_mesh(a.mesh_path, warnings);
  print_warnings(warnings);
  // The mesh is skinned in the rig's space (--mesh-scale, --mesh-up); a .glb keeps the mesh as
  // read, with the skeleton taken into the mesh's space, so that it lines up with the mesh file.
  const MeshPlacement placement{a.mesh_scale > 0 ? a.mesh_scale : 1.0,
                                a.mesh_up.empty() ? "y" : a.mesh_up};
  MeshFitCheck fit;
  fit.scale = a.mesh_scale <= 0;
  fit.up = a.mesh_up.empty();
  const std::optional<Mesh> placed = placed_and_checked(mesh, rig.skeleton, placement, fit);
  const Mesh& skinned = placed ? *placed : mesh;
  SkinResult result = skin_mesh(skinned, rig, a.strategy, a.overrides_path);
  print_warnings(result.unmatched_overrides);

  OutputSet outputs;
  std::vector<std::pair<std::string, std::string>> written;
  if (!add_weights_output(outputs, written, a, mesh, rig.skeleton, result.weights)) {
    outputs.add(a.output_path, [&](StagedFile& out) {
      if (placed)
        write_skinned_glb(mesh, rig_in_mesh_space(rig, placement), result.weights, out);
      else
        write_skinned_glb(mesh, rig, result.weights, out);
    });
    written.emplace_back("skinned glTF", a.output_path);
  }
  if (!a.report_path.empty()) {
    outputs.add_text(a.report_path, report_text(skinned, rig, result));
    written.emplace_back("shell report", a.report_path);
  }
  if (!a.skeleton_path.empty()) {
    outputs.add_text(a.skeleton_path, skeleton_to_text(rig, rig_warnings));
    written.emplace_back("skeleton", a.skeleton_path);
  }
  outputs.commit();
  print(skin_summary(a.mesh_path, skinned, rig, result) + written_text(written));
  return exit_ok;
}

void add_skin_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<SkinArgs>();
  CLI::App* sub = app.add_subcommand(
      "skin", "Rigid-skin a mesh: each shell (connected piece) follows exactly one joint");
  sub->footer(
      "\nTwo forms:\n"
      "  autorig skin IN.glb|IN.fbx -o OUT.glb [OPTIONS]\n"
      "      re-skin a skinned glTF against its own skeleton (everything but the weights kept),\n"
      "      or a skinned FBX (written as a new skinned glTF)\n"
      "  autorig skin --rig TEMPLATE.json|SKELETON.json --mesh MESH [--guides G] -o "
      "OUT.glb|OUT.json|OUT.xml [OPTIONS]\n"
      "      skin a mesh to a rig built from a template, or read from a skeleton file\n\n" +
      exit_codes_help());
  CLI::Option* input = sub->add_option(
      "IN", args->input_path,
      "Skinned glTF (.glb/.gltf) or FBX (.fbx) to re-skin against its own skeleton; its weights "
      "are never read");
  CLI::Option* rig =
      sub->add_option("-r,--rig", args->rig.rig_path,
                      "Rig template (JSON) or skeleton file (\"format\": \"autorig-skeleton\")");
  CLI::Option* mesh = sub->add_option(
      "-m,--mesh", args->rig.mesh_path,
      "Mesh to skin with --rig: OBJ, PLY, OFF, STL, or the meshes of a glTF or FBX");
  CLI::Option* guides = sub->add_option("-g,--guides", args->rig.guides_path,
                                        "Guides file (JSON) for a rig template given with --rig");
  sub->add_option("-o,--output", args->rig.output_path,
                  "File to write: a skinned .glb, .json for the weights alone (per joint, "
                  "vertex -> weight), or .xml for Maya's deformerWeights -import")
      ->required()
      ->check(output_extension({".glb", ".json", ".xml"}));
  sub->add_option("--report", args->rig.report_path,
                  "Also write the per-shell report (JSON): joint, confidence, reason, candidates")
      ->check(output_extension({".json"}));
  sub->add_option(
      "--overrides", args->rig.overrides_path,
      "Manual fixes (JSON) applied after the strategy; ones matching no shell are warned about");
  add_strategy_options(sub, args->rig.strategy);
  add_maya_options(sub, args->rig);
  add_mesh_placement_options(sub, args->rig);
  for (const char* placement : {"--mesh-scale", "--mesh-up"})
    sub->get_option(placement)->needs(mesh);
  input->excludes(rig)->excludes(mesh)->excludes(guides);
  rig->needs(mesh);
  mesh->needs(rig);
  guides->needs(rig);
  sub->callback([args, &action, sub] {
    if (args->input_path.empty() && args->rig.rig_path.empty())
      throw CLI::RequiredError(
          sub->get_name() +
          ": give a skinned glTF or FBX to re-skin (IN.glb, IN.fbx), or --rig and --mesh");
    if (!args->input_path.empty())
      action = [args] { return run_reskin(*args); };
    else
      action = [args] { return skin_rig_and_mesh(args->rig); };
  });
}

}  // namespace autorig::cli
