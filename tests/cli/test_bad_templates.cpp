// Every broken template in tests/data/bad/ must be refused cleanly by both `autorig build` and
// `autorig validate`: exit code 2 (invalid input, never a crash or an internal error), one error
// line on stderr holding what NAME.expect says, and no output file. A new case is two new files:
// NAME.json and NAME.expect (format in tests/data/bad/README.md).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

struct BadCase {
  std::string name;  // NAME of NAME.json
  fs::path template_path;
  fs::path guides_path;               // empty unless the .expect names one
  std::vector<std::string> expected;  // substrings the error must contain
};

// Shown by gtest in place of the raw bytes of a parameter.
void PrintTo(const BadCase& c, std::ostream* out) {
  *out << c.name;
}

fs::path bad_dir() {
  return test_data_path("bad");
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string trim(const std::string& text) {
  auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  auto end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

// Cases are the NAME.json files directly in bad/; NAME.guides.json files are guides, and helpers
// that are not cases themselves live in subfolders.
std::vector<BadCase> load_cases() {
  std::vector<BadCase> cases;
  if (!fs::is_directory(bad_dir())) return cases;
  for (const fs::directory_entry& entry : fs::directory_iterator(bad_dir())) {
    std::string file = entry.path().filename().string();
    if (!entry.is_regular_file() || !ends_with(file, ".json") || ends_with(file, ".guides.json"))
      continue;
    BadCase c;
    c.name = file.substr(0, file.size() - 5);
    c.template_path = entry.path();
    std::ifstream expect(bad_dir() / (c.name + ".expect"));
    for (std::string line; std::getline(expect, line);) {
      line = trim(line);
      if (line.empty() || line[0] == '#') continue;
      if (line.rfind("guides:", 0) == 0) {
        c.guides_path = bad_dir() / trim(line.substr(7));
        continue;
      }
      c.expected.push_back(line);
    }
    cases.push_back(std::move(c));
  }
  std::sort(cases.begin(), cases.end(),
            [](const BadCase& a, const BadCase& b) { return a.name < b.name; });
  return cases;
}

std::vector<std::string> arguments(const std::string& command, const BadCase& c) {
  std::vector<std::string> args = {command, c.template_path.string()};
  if (!c.guides_path.empty()) {
    args.push_back("--guides");
    args.push_back(c.guides_path.string());
  }
  return args;
}

void expect_clean_refusal(const CliRun& run, const BadCase& c) {
  EXPECT_EQ(run.signal, 0) << "autorig was killed by signal " << run.signal << "\n" << run.err;
  EXPECT_NE(run.exit_code, 4) << "an internal error instead of a clear message:\n" << run.err;
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(run.err.rfind("autorig: error: ", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "expected one error line:\n"
                                                                 << run.err;
  for (const std::string& part : c.expected)
    EXPECT_NE(run.err.find(part), std::string::npos)
        << "the error should contain \"" << part << "\"; it was:\n"
        << run.err;
}

class BadTemplate : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadTemplate, BuildExitsTwoWithTheExpectedErrorAndWritesNothing) {
  const BadCase& c = GetParam();
  ASSERT_FALSE(c.expected.empty()) << c.name << ".expect is missing or holds no expected text";
  if (!c.guides_path.empty()) {
    ASSERT_TRUE(fs::exists(c.guides_path)) << c.guides_path;
  }
  fs::path dir = fresh_test_dir();
  fs::path output = dir / "out" / (c.name + ".skeleton.json");
  std::vector<std::string> args = arguments("build", c);
  args.push_back("-o");
  args.push_back(output.string());
  CliRun run = run_cli(args, dir);
  expect_clean_refusal(run, c);
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_FALSE(fs::exists(output)) << "a failed build left " << output;
  // Not even a temporary file: the output folder is absent or empty.
  EXPECT_TRUE(!fs::exists(dir / "out") || fs::is_empty(dir / "out"));
}

TEST_P(BadTemplate, ValidateExitsTwoWithTheExpectedError) {
  const BadCase& c = GetParam();
  ASSERT_FALSE(c.expected.empty()) << c.name << ".expect is missing or holds no expected text";
  CliRun run = run_cli(arguments("validate", c), fresh_test_dir());
  expect_clean_refusal(run, c);
  EXPECT_TRUE(run.out.empty()) << run.out;
}

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) {
  std::string name = info.param.name;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Data, BadTemplate, ::testing::ValuesIn(load_cases()), case_name);

TEST(BadTemplates, TheCollectionCoversAtLeastEighteenMistakes) {
  std::vector<BadCase> cases = load_cases();
  EXPECT_GE(cases.size(), 18u);
  for (const BadCase& c : cases)
    EXPECT_TRUE(fs::exists(bad_dir() / (c.name + ".expect"))) << c.name << ".json has no .expect";
}

TEST(BadTemplates, EveryExpectFileBelongsToATemplate) {
  int expect_files = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(bad_dir())) {
    if (entry.path().extension() != ".expect") continue;
    ++expect_files;
    fs::path json = entry.path();
    json.replace_extension(".json");
    EXPECT_TRUE(fs::exists(json)) << entry.path() << " has no template";
  }
  EXPECT_GT(expect_files, 0) << bad_dir() << " holds no .expect file";
}

}  // namespace
}  // namespace autorig::testing
