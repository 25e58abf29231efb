// `autorig eval`'s vertex error against the referee's (../shared/referee/deform.py,
// vertex_errors, as `referee.py deform` prints it) on every organic model of the shared corpus:
// each model is re-skinned by `autorig skin` (the default: smooth weights where the skin bends,
// rigid pieces whole) and the copy scored by the referee. `referee.py deform` also measures
// every shell's surface, which takes it a quarter of a minute a model; the test runs the referee's
// own `deform` with that one part replaced by zeros, and has it print the vertex error's mean and
// 95th percentile in full beside its own line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

// referee.py deform without the per-shell surface distances (zeros), printing the vertex error
// figures at full precision: python3 SCRIPT REFEREE_DIR ORIGINAL RESKINNED.
constexpr const char* referee_vertex_script = R"(import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import referee, deform as df
df.shell_errors = lambda a, jidx, jw, lab, *rest, **options: np.zeros(lab.max() + 1)
vertex_errors = df.vertex_errors
def full(*args, **options):
    e = vertex_errors(*args, **options)
    print('AUTORIG_VERTEX_ERROR %.17g %.17g' % (e.mean(), np.percentile(e, 95)))
    return e
df.vertex_errors = full
referee.deform(sys.argv[2], sys.argv[3])
)";

fs::path referee_dir() {
  return fs::path(AUTORIG_SHARED_DIR) / "referee";
}

bool referee_available() {
  return fs::exists(referee_dir() / "referee.py") &&
         std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

struct Figures {
  double mean = NAN, p95 = NAN;
};

// The two numbers after `pattern`'s match, or NaN.
Figures figures_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return {};
  return {std::stod(m[1].str()), std::stod(m[2].str())};
}

// The referee's figures for a re-skinned copy: in full, then as it prints them (four decimals).
std::pair<Figures, Figures> referee_vertex_error(const fs::path& original, const fs::path& copy,
                                                 const fs::path& dir) {
  const fs::path script = dir / "referee_vertex.py", out = dir / "referee.out";
  std::ofstream(script) << referee_vertex_script;
  const std::string command = "/usr/bin/python3 '" + script.string() + "' '" +
                              referee_dir().string() + "' '" + original.string() + "' '" +
                              copy.string() + "' >'" + out.string() + "' 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << read_file(out);
  const std::string text = read_file(out);
  return {figures_after(text, "AUTORIG_VERTEX_ERROR ([-+0-9.eE]+) ([-+0-9.eE]+)"),
          figures_after(text, "vertex error mean ([0-9.]+) p95 ([0-9.]+) of the model's size")};
}

TEST(VertexErrorReferee, EvalGivesTheRefereesVertexErrorOnEveryOrganicModel) {
  const fs::path organic = fs::path(AUTORIG_SHARED_DIR) / "models" / "corpus" / "organic";
  if (!fs::is_directory(organic))
    GTEST_SKIP() << "no " << organic << ": the shared models are not here";
  if (!referee_available())
    GTEST_SKIP() << "the referee (../shared/referee, python3-numpy) is not available";
  std::vector<fs::path> models;
  for (const auto& entry : fs::directory_iterator(organic))
    if (entry.path().extension() == ".glb") models.push_back(entry.path());
  std::sort(models.begin(), models.end());
  ASSERT_FALSE(models.empty()) << organic << " holds no .glb model";
  const fs::path dir = fresh_test_dir();
  for (const fs::path& model : models) {
    const std::string name = model.filename().string();
    const fs::path copy = dir / ("reskinned_" + name);
    CliRun skin = run_cli({"skin", model.string(), "-o", copy.string()}, dir);
    ASSERT_EQ(skin.exit_code, 0) << name << ": " << skin.err;
    CliRun json_run = run_cli({"eval", model.string(), "--json"}, dir);
    ASSERT_EQ(json_run.exit_code, 0) << name << ": " << json_run.err;
    const nlohmann::json scored = nlohmann::json::parse(json_run.out);
    const Figures ours{scored.at("vertex_error_mean").get<double>(),
                       scored.at("vertex_error_p95").get<double>()};
    CliRun text_run = run_cli({"eval", model.string()}, dir);
    ASSERT_EQ(text_run.exit_code, 0) << name << ": " << text_run.err;
    const Figures printed = figures_after(
        text_run.out, "\nvertex error mean ([0-9.]+), p95 ([0-9.]+) \\(of the model's size\\)\n");
    const auto [full, theirs_printed] = referee_vertex_error(model, copy, dir);
    // The answer key holds each vertex's weights divided by their sum as floats, the referee the
    // stored float32 weights, which sum to 1 only within about 1.5e-7: the two skinnings of a
    // vertex may differ by that share of its distance from the origin.
    EXPECT_NEAR(ours.mean, full.mean, 5e-7) << name;
    EXPECT_NEAR(ours.p95, full.p95, 5e-7) << name;
    EXPECT_TRUE(ours.mean >= 0 && ours.mean <= ours.p95 + 1e-12 && ours.p95 < 1) << name;
    // As printed, four decimals each: the same up to the last one's rounding.
    EXPECT_NEAR(printed.mean, theirs_printed.mean, 0.00011) << name << "\n" << text_run.out;
    EXPECT_NEAR(printed.p95, theirs_printed.p95, 0.00011) << name << "\n" << text_run.out;
    std::printf(
        "  %s: vertex error mean %.10f (referee %.10f, %.1e relative), p95 %.10f (referee "
        "%.10f, %.1e relative)\n",
        name.c_str(), ours.mean, full.mean, std::abs(ours.mean / full.mean - 1), ours.p95, full.p95,
        std::abs(ours.p95 / full.p95 - 1));
  }
}

}  // namespace
}  // namespace autorig::testing
