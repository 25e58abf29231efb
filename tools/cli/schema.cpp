// `autorig schema [-o PATH]`: the JSON Schema of rig templates, generated from the registered
// module types. Without -o (or with "-") it goes to stdout; the committed copy is regenerated with
// `autorig schema -o configs/rig.schema.json`.
#include <memory>

#include "cli/command.h"
#include "cli/output_paths.h"
#include "framework/json_file.h"
#include "framework/schema.h"

namespace autorig::cli {
namespace {

struct SchemaArgs {
  std::string output_path = "-";
};

int run_schema(const SchemaArgs& args) {
  check_output_paths({}, {{"--output", args.output_path}});
  write_output(args.output_path, json_file_text(rig_template_schema()));
  return exit_ok;
}

}  // namespace

void add_schema_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<SchemaArgs>();
  CLI::App* sub = app.add_subcommand("schema", "Write the JSON Schema of rig templates");
  sub->add_option("-o,--output", args->output_path,
                  "File to write, or - for stdout (default: -); the repository keeps it in "
                  "configs/rig.schema.json");
  sub->callback([args, &action] { action = [args] { return run_schema(*args); }; });
}

}  // namespace autorig::cli
