// autorig: build rigs from JSON templates and rigid-skin meshes to them on the command line. main
// only wires the subcommands (each in tools/cli/) and turns failures into the documented exit codes
// and one-line errors.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/command.h"
#include "framework/error.h"

namespace {

using namespace autorig::cli;

// The subcommands, in the order --help lists them.
constexpr AddCommand commands[] = {
    add_build_command, add_validate_command, add_modules_command, add_schema_command,
    add_rig_command,   add_skin_command,     add_eval_command,    add_shells_command,
};

int fail(const std::string& message, int code) {
  std::cerr << "autorig: error: " << message << std::endl;
  return code;
}

int run(const Action& action) {
  try {
    return action();
  } catch (const UsageError& e) {
    return fail(std::string(e.what()) + " (see 'autorig --help')", exit_usage);
  } catch (const autorig::OutputError& e) {
    return fail(e.what(), exit_cannot_write);
  } catch (const autorig::Error& e) {
    return fail(e.what(), exit_invalid_input);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), exit_internal);
  } catch (...) {
    return fail("internal error: unknown exception", exit_internal);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "autorig: build skeletons from modular rig templates (JSON) and rigid-skin meshes to them.",
      "autorig");
  app.footer("\n" + exit_codes_help());  // set first: subcommands copy it when they are added
  app.set_version_flag("--version", AUTORIG_VERSION);
  app.require_subcommand(1);
  Action action;
  for (AddCommand add : commands) add(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
      return app.exit(e);  // --help
    return fail(std::string(e.what()) + " (see 'autorig --help')", exit_usage);
  }
  if (!action) return fail("no command given (see 'autorig --help')", exit_usage);
  return run(action);
}
