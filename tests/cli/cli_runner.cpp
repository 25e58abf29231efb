#include "cli_runner.h"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace autorig::testing {
namespace fs = std::filesystem;

namespace {

std::string shell_quote(const std::string& arg) {
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// Test names from parameterised suites hold '/', which would make nested folders.
std::string folder_name(std::string name) {
  for (char& c : name)
    if (c == '/') c = '.';
  return name;
}

}  // namespace

CliRun run_cli(const std::vector<std::string>& args, const fs::path& work_dir) {
  fs::create_directories(work_dir);
  fs::path out_file = work_dir / "cli.stdout", err_file = work_dir / "cli.stderr";
  std::string command = shell_quote(AUTORIG_CLI);
  for (const std::string& arg : args) command += " " + shell_quote(arg);
  command += " >" + shell_quote(out_file.string()) + " 2>" + shell_quote(err_file.string()) +
             " </dev/null";
  int status = std::system(command.c_str());
  CliRun run;
  // std::system runs `sh -c`; a child killed by a signal shows as the shell exiting 128 + signal.
  if (status != -1 && WIFEXITED(status)) {
    run.exit_code = WEXITSTATUS(status);
    if (run.exit_code > 128) {
      run.signal = run.exit_code - 128;
      run.exit_code = -1;
    }
  } else if (status != -1 && WIFSIGNALED(status)) {
    run.signal = WTERMSIG(status);
  }
  run.out = read_file(out_file);
  run.err = read_file(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return run;
}

fs::path fresh_test_dir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(AUTORIG_BINARY_DIR) / "test_output" / "cli";
  if (info != nullptr) dir = dir / folder_name(info->test_suite_name()) / folder_name(info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const fs::path& path, const std::string& bytes) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

fs::path source_path(const std::string& relative) {
  return fs::path(AUTORIG_SOURCE_DIR) / relative;
}
fs::path test_data_path(const std::string& relative) {
  return fs::path(AUTORIG_TEST_DATA) / relative;
}

}  // namespace autorig::testing
