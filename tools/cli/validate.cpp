// `autorig validate TEMPLATE [--guides G]`: checks a template (and its guides) the way build does,
// without placing joints or writing anything.
#include <algorithm>
#include <memory>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/skin_stage.h"
#include "framework/builder.h"

namespace autorig::cli {
namespace {

struct ValidateArgs {
  std::string template_path;
  std::string guides_path;
};

int run_validate(const ValidateArgs& args) {
  Input input = load_input(args.template_path, args.guides_path);
  for (const std::string& w : validate_rig(input.rig_template, input.guides_or_null())) warn(w);
  const auto& modules = input.rig_template.modules;
  // Mirror twins are modules of the rig too, though the template writes them once.
  auto count = modules.size() +
               static_cast<std::size_t>(std::count_if(
                   modules.begin(), modules.end(), [](const ModuleSpec& m) { return m.mirror; }));
  print(fmt::format("ok: {} modules\n", count));
  return exit_ok;
}

}  // namespace

void add_validate_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* sub =
      app.add_subcommand("validate", "Check a rig template (and guides) without building it");
  sub->add_option("TEMPLATE", args->template_path, "Rig template (JSON)")->required();
  sub->add_option("-g,--guides", args->guides_path,
                  "Guides file (JSON) overriding the template's guides");
  sub->callback([args, &action] { action = [args] { return run_validate(*args); }; });
}

}  // namespace autorig::cli
