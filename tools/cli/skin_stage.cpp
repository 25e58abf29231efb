#include "cli/skin_stage.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/output_paths.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/rig_template.h"
#include "framework/skeleton_json.h"
#include "skinning/maya_weights.h"
#include "skinning/mesh_fit.h"
#include "skinning/mesh_io.h"

namespace autorig::cli {
namespace fs = std::filesystem;

namespace {

std::string strategy_help() {
  std::string help = "Rigid strategy (each shell goes, whole, to one joint); default: " +
                     default_rigid_strategy() + ".";
  for (const RigidStrategyInfo& s : rigid_strategies()) help += "\n  " + s.name + ": " + s.help;
  return help;
}

// A validator named `name` that takes a value when `ok` says so, and otherwise says
// "'VALUE': expected WHAT".
CLI::Validator expects(std::function<bool(const std::string&)> ok, const std::string& what,
                       const std::string& name) {
  return CLI::Validator(
      [ok = std::move(ok), what](std::string& text) -> std::string {
        if (ok(text)) return "";
        return "'" + text + "': expected " + what;
      },
      "", name);
}

}  // namespace

CLI::Validator output_extension(const std::vector<std::string>& extensions) {
  return expects(
      [extensions](const std::string& path) {
        return std::any_of(extensions.begin(), extensions.end(),
                           [&](const std::string& e) { return has_extension(path, e); });
      },
      "a file name ending in " + fmt::format("{}", fmt::join(extensions, " or ")), "output file");
}

void add_maya_options(CLI::App* sub, RigAndMeshArgs& args) {
  auto maya_name = CLI::Validator(
      [](std::string& name) -> std::string {
        if (is_maya_node_name(name)) return "";
        return "'" + name +
               "' is not a Maya node name (letters, digits and _, not starting with a "
               "digit; ':' between namespaces)";
      },
      "NAME", "Maya node name");
  sub->add_option("--maya-shape", args.maya_shape,
                  "For an .xml output: the mesh shape's name in Maya (default: the mesh file's "
                  "name + \"Shape\")")
      ->check(maya_name);
  sub->add_option("--maya-deformer", args.maya_deformer,
                  "For an .xml output: the skinCluster's name in Maya")
      ->check(maya_name)
      ->capture_default_str();
}

void add_mesh_placement_options(CLI::App* sub, RigAndMeshArgs& args) {
  sub->add_option("--mesh-scale", args.mesh_scale,
                  "Multiply the mesh's positions by this to take it into the rig's units (100 for "
                  "a mesh in metres and a rig in centimetres) before skinning; giving it also "
                  "turns off the check that the mesh and rig are about the same size")
      ->type_name("S")
      ->check(expects(
          [](const std::string& text) {
            double value = 0;
            return CLI::detail::lexical_cast(text, value) && std::isfinite(value) && value > 0;
          },
          "a number greater than 0", "scale"));
  sub->add_option("--mesh-up", args.mesh_up,
                  "The mesh's up axis (x, y, z, -x, -y or -z), turned to the rig's +Y before "
                  "skinning; z for a Z-up tool's mesh: (x, y, z) -> (x, z, -y). Giving it also "
                  "turns off the check that the mesh and rig lie along the same axes")
      ->type_name("AXIS")
      ->check(expects(is_mesh_up_axis, "x, y, z, -x, -y or -z", "axis"));
}

void add_strategy_options(CLI::App* sub, StrategyArgs& args) {
  std::vector<std::string> names;
  for (const RigidStrategyInfo& s : rigid_strategies()) names.push_back(s.name);
  sub->add_option("-s,--strategy", args.strategy, strategy_help())
      ->type_name("NAME")
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            try {
              find_rigid_strategy(name);
              return "";
            } catch (const Error& e) {
              return e.message();
            }
          },
          "{" + fmt::format("{}", fmt::join(names, ",")) + "}", "strategy"));
  sub->add_option("--review-threshold", args.review_threshold,
                  "Shells with a confidence under this are flagged for review")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  const std::map<std::string, BallSide> sides{{"parent", BallSide::parent},
                                              {"child", BallSide::child}};
  sub->add_option("--ball-joints", args.ball_side,
                  "The rig's convention for a ball centred on a joint, which the joint and its "
                  "parent move the same: give it to the parent or the child")
      ->transform(CLI::CheckedTransformer(sides, CLI::ignore_case).description(""))
      ->type_name("{parent,child}")
      ->default_str("child");
  std::map<std::string, SkinMode> modes;
  for (const auto& [name, mode] : kSkinModeNames) modes.emplace(name, mode);
  sub->add_option("--mode", args.mode,
                  "Per shell, whole to one joint (rigid) or blended over the joints where its "
                  "skin bends (smooth); auto decides shell by shell")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case).description(""))
      ->type_name("{auto,rigid,smooth}")
      ->default_str("auto");
  sub->add_option("--deform-joints", args.deform_joints,
                  "Only these joints take shells (names, comma-separated); the name and outside "
                  "rules are then not used")
      ->type_name("NAME,...")
      ->delimiter(',');
  sub->add_option("--no-deform", args.no_deform,
                  "These joints take no shell (names, comma-separated), besides those the rules "
                  "leave out: joints of an imported rig named as controls (IK, pole, target, "
                  "ctrl ...) or far outside the mesh")
      ->type_name("NAME,...")
      ->delimiter(',');
}

SkinResult skin_mesh(const Mesh& mesh, const Rig& rig, const StrategyArgs& strategy,
                     const std::string& overrides_path) {
  std::optional<OverrideSet> overrides;
  if (!overrides_path.empty()) overrides = load_overrides(overrides_path);
  RigidSkinOptions options;
  options.strategy = strategy.strategy;
  options.review_threshold = strategy.review_threshold;
  options.ball_side = strategy.ball_side;
  options.mode = strategy.mode;
  options.deform.only = strategy.deform_joints;
  options.deform.never = strategy.no_deform;
  try {
    return rigid_skin(mesh, rig, options, overrides ? &*overrides : nullptr);
  } catch (const Error& e) {
    // A joint name the rig lacks is a mistake on the command line, not in the input.
    if (e.pointer() == options.deform.only_option || e.pointer() == options.deform.never_option)
      throw UsageError(e.pointer() + ": " + e.message());
    throw;
  }
}

void warn(const std::string& message) {
  std::cerr << "autorig: warning: " << message << std::endl;
}

void OutputSet::add(const std::string& path, std::function<void(StagedFile&)> write) {
  for (const Pending& p : pending_)
    if (fs::path(p.path).lexically_normal() == fs::path(path).lexically_normal())
      throw Error(path, "", "two outputs would go to the same file");
  pending_.push_back({path, std::move(write)});
}

void OutputSet::add_text(const std::string& path, std::string text) {
  add(path, [text = std::move(text)](StagedFile& file) { file.write(text); });
}

void OutputSet::commit() {
  // Every output is written whole before the first is placed, then all are committed as one set
  // (framework/file_io.h): a failure leaves the previous files, all of them, and no temporary.
  for (const Pending& p : pending_) refuse_output_read_as_input(p.path);
  std::vector<std::unique_ptr<StagedFile>> staged;
  std::vector<StagedFile*> files;
  for (const Pending& p : pending_) {
    staged.push_back(std::make_unique<StagedFile>(p.path));
    p.write(*staged.back());
    files.push_back(staged.back().get());
  }
  commit_together(files);
}

}  // namespace autorig::cli
