// make_example: writes the bundled Brachur-like creature, a mesh of rigid pieces around the
// skeleton of configs/brachur.json (built with configs/brachur.guides.json):
//   OUT_DIR/brachur_mesh.obj   the mesh alone, for `autorig rig` and `autorig skin --mesh`
//   OUT_DIR/brachur_truth.glb  the same mesh skinned to the true joint of every piece, so that
//                              `autorig eval` and the referee can score a re-skinned copy of it
// With --template T.json [--guides G.json] the same creature is grown around any template's
// skeleton instead, written as OUT_DIR/<T's file stem>_mesh.obj and <stem>_truth.glb (the tests
// make one for every template in configs/).
// The same bytes on every run. Exit codes as autorig's: 2 for a broken config, 3 for an unwritable
// output, 4 for anything unexpected.
#include <exception>
#include <filesystem>
#include <iostream>
#include <set>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "creature_mesh.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/rig_template.h"
#include "framework/skeleton_json.h"
#include "skinning/gltf_io.h"
#include "skinning/weights.h"

namespace {

namespace fs = std::filesystem;
using namespace autorig;

// The rig of `template_path` (with `guides_path` when not empty), or Brachur's from `configs_dir`.
Rig load_example_rig(const std::string& configs_dir, const std::string& template_path,
                     const std::string& guides_path) {
  if (template_path.empty()) return tools::build_brachur_rig(configs_dir);
  RigTemplate rig_template = load_template(template_path);
  if (guides_path.empty()) return build_rig(rig_template);
  GuideFile guides = load_guides(guides_path);
  return build_rig(rig_template, &guides);
}

int run(const std::string& configs_dir, const std::string& template_path,
        const std::string& guides_path, const std::string& out_dir) {
  Rig rig = load_example_rig(configs_dir, template_path, guides_path);
  const std::string stem =
      template_path.empty() ? "brachur" : fs::path(template_path).stem().string();
  tools::CreatureMesh creature = tools::make_example_creature(rig);
  std::string obj = tools::creature_obj_text(
      creature, template_path.empty()
                    ? "the autorig example: a Brachur-like creature of rigid pieces around "
                      "configs/brachur.json (make_example)"
                    : "the autorig example creature of rigid pieces around " +
                          fs::path(template_path).filename().string() + " (make_example)");
  Weights truth = Weights::rigid(creature.joint_of_vertex);

  const std::string obj_path = (fs::path(out_dir) / (stem + "_mesh.obj")).string();
  const std::string glb_path = (fs::path(out_dir) / (stem + "_truth.glb")).string();
  write_file_atomically(obj_path, obj);
  write_skinned_glb(creature.mesh, rig, truth, glb_path);

  std::set<int> joints;
  for (const tools::CreaturePiece& piece : creature.pieces) joints.insert(piece.joint);
  std::cout << fmt::format(
      "made the {} example: {} vertices, {} faces, {} rigid pieces on {} of {} joints\n"
      "  mesh -> {}\n  true weights -> {}\n",
      template_path.empty() ? "Brachur" : rig.name, creature.mesh.vertex_count(),
      creature.mesh.face_count(), creature.pieces.size(), joints.size(), rig.skeleton.size(),
      obj_path, glb_path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "make_example: write the bundled Brachur-like example mesh (OBJ) and its true skinning "
      "(GLB).",
      "make_example");
  std::string configs_dir = (fs::path(AUTORIG_SOURCE_DIR) / "configs").string();
  std::string out_dir = "out", template_path, guides_path;
  app.add_option("--configs", configs_dir, "Folder holding brachur.json and brachur.guides.json")
      ->capture_default_str();
  app.add_option("-t,--template", template_path,
                 "Grow the creature around this rig template's skeleton instead of Brachur's");
  app.add_option("-g,--guides", guides_path, "Guides file (JSON) for --template")
      ->needs(app.get_option("--template"));
  app.add_option("-o,--out-dir", out_dir,
                 "Folder to write brachur_mesh.obj and brachur_truth.glb into")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return run(configs_dir, template_path, guides_path, out_dir);
  } catch (const OutputError& e) {
    std::cerr << "make_example: error: " << e.what() << std::endl;
    return 3;
  } catch (const Error& e) {
    std::cerr << "make_example: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_example: error: internal error: " << e.what() << std::endl;
    return 4;
  }
}
