// Every .glb autorig writes passes the Khronos glTF Validator (npm gltf-validator, run with Node by
// tools/validator/validate.mjs) with 0 errors. The inputs are listed in
// tests/data/validator/inputs.txt, one kind a line (rig templates, skinned files to re-skin); each
// file they match is one test here, which writes that input's outputs under AUTORIG_BINARY_DIR,
// validates them all in one run of the validator, prints the counts per file and fails on any
// error. Where Node or the validator is absent (tools/setup.sh installs it) the tests skip, saying
// so; so does a line matching nothing (../shared/models absent).
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../skinning/draco_test_files.h"
#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

struct ValidatorInput {
  std::string kind;     // "template" or "reskin"
  std::string pattern;  // the line's glob, placeholders replaced
  std::string file;     // a file it matched; empty when it matched none
  std::string name;     // the test's name
};

// How gtest names a parameter (in test listings): its input file, or its line's pattern.
void PrintTo(const ValidatorInput& input, std::ostream* out) {
  *out << input.kind << " " << (input.file.empty() ? input.pattern : input.file);
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

bool ends_with(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// '*' matches any run of characters; everything else itself.
bool glob_match(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, n = 0, star = std::string::npos, resume = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = n;
    } else if (p < pattern.size() && pattern[p] == name[n]) {
      ++p;
      ++n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::string test_name(const std::string& kind, const std::string& file) {
  std::string name = kind + "_" + fs::path(file).filename().string();
  if (kind == "template") name = kind + "_" + fs::path(file).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

// The inputs file's lines, each expanded to the files it matches (sorted), or to one entry
// without a file when it matches none. A malformed line is an entry the test reports as failed.
std::vector<ValidatorInput> validator_inputs() {
  std::vector<ValidatorInput> out;
  const fs::path list = fs::path(AUTORIG_TEST_DATA) / "validator" / "inputs.txt";
  std::ifstream in(list);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    ValidatorInput input;
    std::string extra;
    if (!(fields >> input.kind) || input.kind[0] == '#') continue;
    if (!(fields >> input.pattern) || (fields >> extra) ||
        (input.kind != "template" && input.kind != "reskin")) {
      out.push_back({"malformed", list.string() + ":" + std::to_string(number) + ": " + line, "",
                     "malformed_line_" + std::to_string(number)});
      continue;
    }
    input.pattern = replace_all(input.pattern, "{source}", AUTORIG_SOURCE_DIR);
    input.pattern =
        replace_all(input.pattern, "{models}", std::string(AUTORIG_SHARED_DIR) + "/models");
    const fs::path dir = fs::path(input.pattern).parent_path();
    const std::string glob = fs::path(input.pattern).filename().string();
    std::vector<std::string> files;
    std::error_code ec;
    if (fs::is_directory(dir, ec))
      for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (!entry.is_regular_file() || !glob_match(glob, name)) continue;
        if (input.kind == "template" &&
            (ends_with(name, ".guides.json") || ends_with(name, ".schema.json")))
          continue;
        files.push_back(entry.path().string());
      }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
      input.name = input.kind + "_nothing_matches_line_" + std::to_string(number);
      out.push_back(input);
    }
    for (const std::string& file : files) {
      ValidatorInput matched = input;
      matched.file = file;
      matched.name = test_name(input.kind, file);
      out.push_back(matched);
    }
  }
  if (out.empty())
    out.push_back({"malformed", list.string() + ": no input lines", "", "no_inputs"});
  return out;
}

std::string quote(const std::string& arg) {
  return "'" + replace_all(arg, "'", "'\\''") + "'";
}

// Runs a shell command with its output into `log`; the exit status (0 for success).
int run_logged(const std::string& command, const fs::path& log) {
  return std::system((command + " >" + quote(log.string()) + " 2>&1 </dev/null").c_str());
}

// The strategies `autorig skin --help` lists: "-s,--strategy NAME:{a,b,c}".
std::vector<std::string> strategies(const fs::path& dir) {
  CliRun help = run_cli({"skin", "--help"}, dir);
  std::smatch m;
  std::vector<std::string> out;
  if (!std::regex_search(help.out, m, std::regex(R"(--strategy NAME:\{([a-z0-9_,]+)\})")))
    return out;
  std::stringstream names(m[1].str());
  for (std::string name; std::getline(names, name, ',');) out.push_back(name);
  return out;
}

struct Counts {
  bool found = false;
  int errors = 0, warnings = 0, infos = 0, hints = 0;
  std::string line, details;  // the counts line and the error lines under it
};

// What validate.mjs printed about `file`.
Counts counts_for(const std::string& report, const std::string& file) {
  Counts c;
  std::istringstream lines(report);
  static const std::regex counts(
      R"(: ([0-9]+) errors?, ([0-9]+) warnings?, ([0-9]+) infos?, ([0-9]+) hints?$)");
  bool in_file = false;
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (line.rfind(file + ": ", 0) == 0 && std::regex_search(line, m, counts)) {
      c.found = in_file = true;
      c.line = line;
      c.errors = std::stoi(m[1]);
      c.warnings = std::stoi(m[2]);
      c.infos = std::stoi(m[3]);
      c.hints = std::stoi(m[4]);
    } else if (in_file && line.rfind("  ", 0) == 0) {
      c.details += line + "\n";
    } else {
      in_file = false;
    }
  }
  return c;
}

// Why the glTF validator cannot run here (the tests skip, saying so), or empty when it can.
std::string validator_absent() {
  const std::string node = AUTORIG_NODE;
  if (node.empty() || node.find("NOTFOUND") != std::string::npos || !fs::exists(node))
    return "node (Node.js) was not found when configuring: the glTF validator cannot run";
  if (fs::exists(fs::path(AUTORIG_VALIDATOR).parent_path() / "node_modules" / "gltf-validator"))
    return "";
  std::ostringstream why;
  why << "the glTF validator is not installed in " << fs::path(AUTORIG_VALIDATOR).parent_path()
      << "/node_modules (tools/setup.sh installs it; or npm ci there)";
  return why.str();
}

class GltfValidator : public ::testing::TestWithParam<ValidatorInput> {
 protected:
  void SetUp() override {
    const std::string absent = validator_absent();
    if (!absent.empty()) GTEST_SKIP() << absent;
  }

  // Validates `outputs` in one run; every one must be there, with 0 errors.
  void expect_valid(const std::vector<fs::path>& outputs, const fs::path& dir) {
    ASSERT_FALSE(outputs.empty());
    std::string command = quote(AUTORIG_NODE) + " " + quote(AUTORIG_VALIDATOR);
    for (const fs::path& p : outputs) command += " " + quote(p.string());
    const fs::path log = dir / "validator.out";
    const int status = run_logged(command, log);
    const std::string report = read_file(log);
    int errors = 0, warnings = 0;
    for (const fs::path& p : outputs) {
      Counts c = counts_for(report, p.string());
      ASSERT_TRUE(c.found) << "the validator said nothing about " << p << ":\n" << report;
      EXPECT_EQ(c.errors, 0) << c.line << "\n" << c.details;
      errors += c.errors;
      warnings += c.warnings;
      std::cout << "validated " << p.filename().string() << ": " << c.errors << " errors, "
                << c.warnings << " warnings, " << c.infos << " infos, " << c.hints << " hints\n";
    }
    std::cout << "validated " << outputs.size() << " files of " << GetParam().file << ": " << errors
              << " errors, " << warnings << " warnings\n";
    EXPECT_EQ(status == 0, errors == 0) << "validate.mjs exited with " << status << ":\n" << report;
  }
};

TEST_P(GltfValidator, EveryGlbWrittenFromTheInputHasNoErrors) {
  const ValidatorInput& input = GetParam();
  ASSERT_NE(input.kind, "malformed") << input.pattern << " (expected: KIND GLOB)";
  if (input.file.empty()) GTEST_SKIP() << "no file matches " << input.pattern;
  const fs::path dir = fresh_test_dir();
  const std::vector<std::string> names = strategies(dir);
  ASSERT_FALSE(names.empty()) << "no strategy found in `autorig skin --help`";
  const std::string stem = fs::path(input.file).stem().string();
  std::vector<fs::path> outputs;

  // `autorig ARGS`, which must succeed and write `output`.
  auto run_autorig = [&](std::vector<std::string> args, const fs::path& output) {
    args.push_back("-o");
    args.push_back(output.string());
    CliRun run = run_cli(args, dir);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::exists(output)) << output;
    if (fs::exists(output)) outputs.push_back(output);
  };

  if (input.kind == "reskin") {
    for (const std::string& s : names)
      run_autorig({"skin", input.file, "--strategy", s}, dir / (stem + "." + s + ".glb"));
  } else {
    std::vector<std::string> rig = {input.file};
    const fs::path guides = fs::path(input.file).replace_extension(".guides.json");
    if (fs::exists(guides)) rig = {input.file, "--guides", guides.string()};
    const fs::path make_example = fs::path(AUTORIG_CLI).parent_path() / "make_example";
    std::string command = quote(make_example.string()) + " -t " + quote(input.file);
    if (fs::exists(guides)) command += " -g " + quote(guides.string());
    command += " -o " + quote(dir.string());
    ASSERT_EQ(run_logged(command, dir / "make_example.out"), 0)
        << read_file(dir / "make_example.out");
    const fs::path mesh = dir / (stem + "_mesh.obj"), truth = dir / (stem + "_truth.glb");
    ASSERT_TRUE(fs::exists(mesh)) << read_file(dir / "make_example.out");
    outputs.push_back(truth);

    std::vector<std::string> args = {"rig"};
    args.insert(args.end(), rig.begin(), rig.end());
    args.insert(args.end(), {"--mesh", mesh.string()});
    run_autorig(args, dir / (stem + ".rig.glb"));
    for (const std::string& s : names) {
      args = {"skin", "--rig"};
      args.insert(args.end(), rig.begin(), rig.end());
      args.insert(args.end(), {"--mesh", mesh.string(), "--strategy", s});
      run_autorig(args, dir / (stem + "." + s + ".glb"));
    }
    run_autorig({"skin", truth.string()}, dir / (stem + "_truth.reskinned.glb"));
  }
  expect_valid(outputs, dir);
}

// Skeleton.glb's 44 validator errors (weights not summing to 1) are one warning with their count
// and place when autorig reads it, and none is left in the re-skinned file.
TEST(GltfValidatorRepairs, SkeletonGlbsWeightErrorsAreOneWarningAndGoneFromTheOutput) {
  const std::string node = AUTORIG_NODE;
  const fs::path model = fs::path(AUTORIG_SHARED_DIR) / "models" / "Skeleton.glb";
  if (!fs::exists(model)) GTEST_SKIP() << model << " is absent";
  const std::string absent = validator_absent();
  if (!absent.empty()) GTEST_SKIP() << absent;
  const fs::path dir = fresh_test_dir(), out = dir / "Skeleton.reskinned.glb";
  CliRun run = run_cli({"skin", model.string(), "-o", out.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::size_t weight_warnings = 0;
  std::istringstream lines(run.err);
  for (std::string line; std::getline(lines, line);)
    if (line.find("do not sum to 1") != std::string::npos) {
      ++weight_warnings;
      EXPECT_EQ(line.rfind("autorig: warning: 44 vertices have weights that do not sum to 1", 0),
                0u)
          << line;
      EXPECT_NE(line.find("in accessor 4 (WEIGHTS_0 of /meshes/0/primitives/0): renormalised"),
                std::string::npos)
          << line;
    }
  EXPECT_EQ(weight_warnings, 1u) << run.err;
  const fs::path log = dir / "validator.out";
  run_logged(quote(node) + " " + quote(AUTORIG_VALIDATOR) + " " + quote(model.string()) + " " +
                 quote(out.string()),
             log);
  const std::string report = read_file(log);
  const Counts before = counts_for(report, model.string()),
               after = counts_for(report, out.string());
  ASSERT_TRUE(before.found && after.found) << report;
  EXPECT_EQ(before.errors, 44) << report;
  std::size_t non_normalized = 0;
  for (std::size_t at = before.details.find("ACCESSOR_WEIGHTS_NON_NORMALIZED");
       at != std::string::npos; at = before.details.find("ACCESSOR_WEIGHTS_NON_NORMALIZED", at + 1))
    ++non_normalized;
  EXPECT_EQ(non_normalized, 44u);
  EXPECT_EQ(after.errors, 0) << after.details;
  std::cout << before.line << "\n" << after.line << "\n";
}

// A Draco-compressed file (KHR_draco_mesh_compression; tests/skinning/draco_test_files.h makes
// it with the Draco encoder), re-skinned under every strategy: each output has no error.
TEST(GltfValidatorDraco, EveryStrategysReskinOfADracoFileHasNoErrors) {
  const std::string node = AUTORIG_NODE;
  const std::string absent = validator_absent();
  if (!absent.empty()) GTEST_SKIP() << absent;
  const fs::path dir = fresh_test_dir(), in = dir / "grid_draco.glb";
  gltf_test::DracoOptions options;
  options.edgebreaker = true;
  options.position_bits = 11;
  write_file(in, gltf_test::grid_glb(gltf_test::grid_mesh(), true, options).glb());
  std::string command = quote(node) + " " + quote(AUTORIG_VALIDATOR);
  std::vector<fs::path> outputs;
  for (const std::string& s : strategies(dir)) {
    outputs.push_back(dir / ("grid_draco." + s + ".glb"));
    CliRun run =
        run_cli({"skin", in.string(), "--strategy", s, "-o", outputs.back().string()}, dir);
    ASSERT_EQ(run.exit_code, 0) << s << ": " << run.err;
    command += " " + quote(outputs.back().string());
  }
  ASSERT_FALSE(outputs.empty()) << "no strategy found in `autorig skin --help`";
  const fs::path log = dir / "validator.out";
  run_logged(command, log);
  const std::string report = read_file(log);
  for (const fs::path& out : outputs) {
    const Counts c = counts_for(report, out.string());
    ASSERT_TRUE(c.found) << report;
    EXPECT_EQ(c.errors, 0) << c.line << "\n" << c.details;
    std::cout << c.line << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, GltfValidator, ::testing::ValuesIn(validator_inputs()),
                         [](const ::testing::TestParamInfo<ValidatorInput>& param) {
                           return param.param.name;
                         });

}  // namespace
}  // namespace autorig::testing
