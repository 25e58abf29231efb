// What the skinning subcommands (skin, rig, eval, shells) share: their strategy options, running
// the rigid-skin stage with the CLI's options (shells, strategy, overrides, per-vertex joints),
// warnings, and writing several outputs so that either all of them appear or none does. They read
// a rig with load_rig (framework/builder.h) and a mesh with read_input_mesh (skinning/pipeline.h),
// and print skin_summary (skinning/skin_report.h).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "framework/builder.h"
#include "framework/file_io.h"
#include "skinning/gltf_io.h"
#include "skinning/overrides.h"
#include "skinning/pipeline.h"
#include "skinning/rigid.h"
#include "skinning/shells.h"
#include "skinning/skin_report.h"
#include "skinning/weights.h"

namespace autorig::cli {

// --strategy (its help lists rigid_strategies(), the default first), --review-threshold, and
// --deform-joints / --no-deform (skinning/deform_joints.h).
struct StrategyArgs {
  std::string strategy;  // empty: the default
  double review_threshold = RigidOptions{}.review_threshold;
  std::vector<std::string> deform_joints, no_deform;  // joint names
  BallSide ball_side = RigidOptions{}.ball_side;      // --ball-joints
  SkinMode mode = SkinMode::automatic;                // --mode
};
void add_strategy_options(CLI::App* sub, StrategyArgs& args);

// skinning's rigid_skin with the CLI's options: the overrides file is read first, so a broken one
// fails before any work is done.
using SkinResult = RigidSkinResult;
SkinResult skin_mesh(const Mesh& mesh, const Rig& rig, const StrategyArgs& strategy,
                     const std::string& overrides_path);

// Prints "autorig: warning: ..." on stderr.
void warn(const std::string& message);

// Several output files written together: each is first written whole to its StagedFile, then
// all are committed as one set (commit_together, framework/file_io.h). If anything fails, or the
// run is killed, the previous files are left, all of them (or the new set whole), and no
// temporary. An output that this run read as an input is a UsageError.
class OutputSet {
 public:
  // `write` writes the output's bytes into the StagedFile it is given.
  void add(const std::string& path, std::function<void(StagedFile&)> write);
  void add_text(const std::string& path, std::string text);
  void commit();

 private:
  struct Pending {
    std::string path;
    std::function<void(StagedFile&)> write;
  };
  std::vector<Pending> pending_;
};

// The one job of `autorig skin --rig ... --mesh ...` and `autorig rig`: a rig (template or skeleton
// file) and a mesh in, a new skinned .glb (or the weights as .json, or as Maya's deformerWeights
// .xml), the report and the skeleton file out. Returns the exit code.
struct RigAndMeshArgs {
  std::string rig_path, guides_path, mesh_path;
  std::string rig_option = "--rig";  // how errors name rig_path: "--rig" or "TEMPLATE"
  std::string output_path, report_path, skeleton_path, overrides_path;
  StrategyArgs strategy;
  // For an .xml output (Maya's deformerWeights): the shape and deformer names written in it.
  std::string maya_shape, maya_deformer = "skinCluster1";
  // --mesh-scale and --mesh-up (skinning/mesh_fit.h): 0 and "" when not given.
  double mesh_scale = 0;
  std::string mesh_up;
};
// --mesh-scale and --mesh-up: how the mesh is taken into the rig's units and up axis.
void add_mesh_placement_options(CLI::App* sub, RigAndMeshArgs& args);
// --maya-shape and --maya-deformer, checked as Maya node names.
void add_maya_options(CLI::App* sub, RigAndMeshArgs& args);
int skin_rig_and_mesh(const RigAndMeshArgs& args);

// Checks an output option's file name: one of `extensions` (".glb", ".json" ...), compared as
// has_extension (skinning/pipeline.h) does.
CLI::Validator output_extension(const std::vector<std::string>& extensions);

}  // namespace autorig::cli
