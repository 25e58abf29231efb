// Runs the built `autorig` binary for the CLI tests and captures what it did. Every file a test
// writes goes under AUTORIG_BINARY_DIR/test_output/cli/<suite>/<test>, so tests never touch the
// source tree and can run in parallel.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace autorig::testing {

struct CliRun {
  int exit_code = -1;  // the process's exit status; -1 when it did not exit normally
  int signal = 0;      // the signal that killed it, 0 if none
  std::string out;     // everything it printed on stdout
  std::string err;     // and on stderr
};

// Runs AUTORIG_CLI with `args` (each passed as one argument, shell-quoted), stdout and stderr
// captured through files in `work_dir`.
CliRun run_cli(const std::vector<std::string>& args, const std::filesystem::path& work_dir);

// A fresh, empty folder for the running test: AUTORIG_BINARY_DIR/test_output/cli/<suite>/<test>.
std::filesystem::path fresh_test_dir();

std::string read_file(const std::filesystem::path& path);
// Writes `bytes` to `path` (replacing what was there), making its folder when missing.
void write_file(const std::filesystem::path& path, const std::string& bytes);

// Paths into the source tree and test data.
std::filesystem::path source_path(const std::string& relative);
std::filesystem::path test_data_path(const std::string& relative);

}  // namespace autorig::testing
