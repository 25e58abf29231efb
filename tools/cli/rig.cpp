// `autorig rig TEMPLATE --mesh MESH [--guides G] -o OUT.glb|.json|.xml [--report R] [--skeleton
// S.json]`: builds the rig and skins the mesh to it in one step (what `build` then `skin --rig`
// would do), writing the skinned .glb and, when asked, the shell report and the skeleton file. All
// outputs appear together or not at all.
#include <memory>

#include "cli/command.h"
#include "cli/skin_stage.h"

namespace autorig::cli {

void add_rig_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<RigAndMeshArgs>();
  args->rig_option = "TEMPLATE";
  CLI::App* sub =
      app.add_subcommand("rig", "Build a rig template and rigid-skin a mesh to it in one step");
  sub->add_option("TEMPLATE", args->rig_path,
                  "Rig template (JSON), or a skeleton file (\"format\": \"autorig-skeleton\")")
      ->required();
  sub->add_option("-m,--mesh", args->mesh_path,
                  "Mesh to skin: OBJ, PLY, OFF, STL, or the meshes of a glTF or FBX")
      ->required();
  sub->add_option("-g,--guides", args->guides_path,
                  "Guides file (JSON) overriding the template's guides");
  sub->add_option("-o,--output", args->output_path,
                  "Skinned glTF to write (.glb), .json for the weights alone, or .xml for Maya's "
                  "deformerWeights -import")
      ->required()
      ->check(output_extension({".glb", ".json", ".xml"}));
  sub->add_option("--report", args->report_path,
                  "Also write the per-shell report (JSON): joint, confidence, reason, candidates")
      ->check(output_extension({".json"}));
  sub->add_option("--skeleton", args->skeleton_path,
                  "Also write the skeleton file (JSON), as `autorig build` does")
      ->check(output_extension({".json"}));
  sub->add_option(
      "--overrides", args->overrides_path,
      "Manual fixes (JSON) applied after the strategy; ones matching no shell are warned about");
  add_strategy_options(sub, args->strategy);
  add_maya_options(sub, *args);
  add_mesh_placement_options(sub, *args);
  sub->callback([args, &action] { action = [args] { return skin_rig_and_mesh(*args); }; });
}

}  // namespace autorig::cli
