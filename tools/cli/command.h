// What every `autorig` subcommand shares: the exit codes, how a subcommand is added to the command
// line, and the input and output steps (load a template and its guides; write a file or stdout).
// A subcommand is one file in tools/cli/ defining an add_*_command function, listed once in
// autorig.cpp. Parsing and running are kept apart: a subcommand's parse callback only records
// what to run, and main runs it after the whole command line has been accepted.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "framework/rig_template.h"

namespace autorig::cli {

enum ExitCode : int {
  exit_ok = 0,
  exit_usage = 1,          // bad command line
  exit_invalid_input = 2,  // template, guides, mesh: any autorig::Error while reading or building
  exit_cannot_write = 3,   // the output file (or stdout) cannot be written
  exit_internal = 4,       // an unexpected exception: a bug in autorig
};

// The exit-code table, as shown at the end of --help.
std::string exit_codes_help();

// Thrown for a command line that parses but makes no sense (an unknown module type to list);
// main turns it into exit_usage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the chosen subcommand runs once parsing succeeded; returns the exit code.
using Action = std::function<int()>;

// Adds one subcommand to `app`; when the user chooses it, its callback sets `action`.
using AddCommand = void (*)(CLI::App& app, Action& action);

void add_modules_command(CLI::App& app, Action& action);
void add_validate_command(CLI::App& app, Action& action);
void add_build_command(CLI::App& app, Action& action);
void add_schema_command(CLI::App& app, Action& action);
void add_rig_command(CLI::App& app, Action& action);
void add_skin_command(CLI::App& app, Action& action);
void add_eval_command(CLI::App& app, Action& action);
void add_shells_command(CLI::App& app, Action& action);

// A template and, when a path was given, its guides file: loaded and checked for form.
struct Input {
  RigTemplate rig_template;
  std::optional<GuideFile> guides;

  const GuideFile* guides_or_null() const { return guides ? &*guides : nullptr; }
};
// Throws autorig::Error (exit_invalid_input) for anything wrong in either file.
Input load_input(const std::string& template_path, const std::string& guides_path);

// Writes `text` to `path` through a temporary file and a rename ("-" writes to stdout). Throws
// autorig::OutputError (exit_cannot_write) when it cannot, leaving no partial file behind.
void write_output(const std::string& path, const std::string& text);
// Prints `text` to stdout; throws autorig::OutputError when stdout fails (a closed pipe, a full
// disk).
void print(const std::string& text);

}  // namespace autorig::cli
