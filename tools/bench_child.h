// What the benchmark programs (bench_skin, bench_smooth) share: running a child process with its
// output into a log, timed and with its peak memory; finding a program on PATH; and the Blender
// script that times "Parent with Automatic Weights" (bone heat) on an imported glTF.
#pragma once

#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace autorig::tools {

struct ChildRun {
  int exit_code = -1;
  double seconds = 0;
  double slowest_seconds = 0;  // of the runs best_child made
  long peak_kib = 0;           // ru_maxrss: kibibytes on Linux
};

// Runs `argv` with stdout and stderr into `log`, waits with wait4 for its resource usage.
ChildRun run_child(const std::vector<std::string>& argv, const std::string& log);

// The best time of `repeat` runs and the slowest, with the peak memory of the largest of them;
// the first run that fails is returned as it is.
ChildRun best_child(int repeat, const std::vector<std::string>& argv, const std::string& log);

// A child's log; empty when it wrote none.
std::string file_text(const std::string& path);

std::optional<std::string> find_on_path(const std::string& name);

// Python for `blender -b --factory-startup --python-expr SCRIPT -- IN.glb ...`: imports IN.glb,
// clears every mesh's vertex groups and modifiers and unparents it (keeping where it is), then
// parents the meshes to the armature with automatic weights and prints
// "AUTORIG_BLENDER_SECONDS <seconds>", the operator's own time. It leaves `armature` and `meshes`
// defined for a script appended to it.
// Blender 3.4's glTF importer still uses numpy's `bool` alias, which numpy 1.24 (Debian 12)
// removed; the script puts it back for its own run only.
extern const char* const blender_auto_weights_script;

// The seconds a log of that script gives, if it has them.
std::optional<double> blender_seconds(const std::string& log_text);

// What `body` returns, or 1 when it throws, after "PROGRAM: error: WHAT" on stderr.
template <class F>
int exit_status_of(const char* program, F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace autorig::tools
