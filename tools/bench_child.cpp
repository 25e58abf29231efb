#include "bench_child.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "framework/error.h"
#include "framework/file_io.h"

extern char** environ;

namespace autorig::tools {

ChildRun run_child(const std::vector<std::string>& argv, const std::string& log) {
  using Clock = std::chrono::steady_clock;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  ChildRun out;
  pid_t pid = 0;
  auto start = Clock::now();
  int error = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return out;
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) < 0) return out;
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  out.peak_kib = usage.ru_maxrss;
  return out;
}

ChildRun best_child(int repeat, const std::vector<std::string>& argv, const std::string& log) {
  ChildRun best;
  best.seconds = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeat; ++r) {
    ChildRun run = run_child(argv, log);
    if (run.exit_code != 0) return run;
    best.exit_code = 0;
    best.seconds = std::min(best.seconds, run.seconds);
    best.slowest_seconds = std::max(best.slowest_seconds, run.seconds);
    best.peak_kib = std::max(best.peak_kib, run.peak_kib);
  }
  return best;
}

std::string file_text(const std::string& path) {
  try {
    return read_file(path);
  } catch (const Error&) {
    return "";
  }
}

std::optional<std::string> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    std::filesystem::path candidate = std::filesystem::path(dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return std::nullopt;
}

const char* const blender_auto_weights_script = R"(import numpy
if not hasattr(numpy, 'bool'):
    numpy.bool = bool
import bpy, sys, time
path = sys.argv[sys.argv.index('--') + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
objects = list(bpy.context.scene.objects)
armature = next(o for o in objects if o.type == 'ARMATURE')
meshes = [o for o in objects if o.type == 'MESH']
for m in meshes:
    m.vertex_groups.clear()
    for modifier in list(m.modifiers):
        m.modifiers.remove(modifier)
    world = m.matrix_world.copy()
    m.parent = None
    m.matrix_world = world
bpy.ops.object.select_all(action='DESELECT')
for m in meshes:
    m.select_set(True)
armature.select_set(True)
bpy.context.view_layer.objects.active = armature
start = time.perf_counter()
bpy.ops.object.parent_set(type='ARMATURE_AUTO')
print('AUTORIG_BLENDER_SECONDS %.6f' % (time.perf_counter() - start))
)";

std::optional<double> blender_seconds(const std::string& log_text) {
  const std::string key = "AUTORIG_BLENDER_SECONDS ";
  const std::size_t at = log_text.find(key);
  if (at == std::string::npos) return std::nullopt;
  return std::stod(log_text.substr(at + key.size()));
}

}  // namespace autorig::tools
