// `autorig build TEMPLATE [--guides G] -o SKELETON.json`: builds the rig and writes the skeleton
// file. Everything is built and serialised before the file is touched, and the file is written
// through a temporary and a rename, so a failure never leaves an output behind.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/output_paths.h"
#include "cli/skin_stage.h"
#include "framework/builder.h"
#include "framework/skeleton_json.h"

namespace autorig::cli {
namespace {

struct BuildArgs {
  std::string template_path;
  std::string guides_path;
  std::string output_path;
};

int run_build(const BuildArgs& args) {
  check_output_paths({{"TEMPLATE", args.template_path}, {"--guides", args.guides_path}},
                     {{"--output", args.output_path}});
  Input input = load_input(args.template_path, args.guides_path);
  std::vector<std::string> warnings;
  Rig rig = build_rig(input.rig_template, input.guides_or_null(), &warnings);
  for (const std::string& w : warnings) warn(w);
  std::string text = skeleton_to_text(rig, warnings);
  write_output(args.output_path, text);
  std::string summary =
      fmt::format("built {}: {} joints, {} chains, {} controls -> {}\n", rig.name,
                  rig.skeleton.size(), rig.chains.size(), rig.controls.controls.size(),
                  args.output_path == "-" ? "stdout" : args.output_path);
  // With the skeleton itself on stdout, the summary goes to stderr so a pipe gets pure JSON.
  if (args.output_path == "-") {
    std::cerr << summary;
  } else {
    print(summary);
  }
  return exit_ok;
}

}  // namespace

void add_build_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* sub = app.add_subcommand("build", "Build a rig template into a skeleton file");
  sub->add_option("TEMPLATE", args->template_path, "Rig template (JSON)")->required();
  sub->add_option("-g,--guides", args->guides_path,
                  "Guides file (JSON) overriding the template's guides");
  sub->add_option("-o,--output", args->output_path,
                  "Skeleton file to write (JSON), or - for stdout")
      ->required();
  sub->callback([args, &action] { action = [args] { return run_build(*args); }; });
}

}  // namespace autorig::cli
