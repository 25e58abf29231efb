// bench_skin: how the rigid-skin pipeline scales (a benchmark program, not a test). For each size
// it generates a many-shell creature around the Brachur skeleton (about N vertices in pieces of a
// few dozen to a hundred vertices), writes it as a skinned .glb, then times each stage separately,
// best of --repeat runs:
//   read        read_skinned_gltf
//   shells      find_shells: the weld and the connected pieces together (skinning/shells.h does
//               both in one call and exposes no weld of its own)
//   assignment  the strategy, joints_per_vertex and Weights::rigid: the default strategy and the
//               seed's u_direction side by side
//   write       write_reskinned_glb
// and `autorig skin IN.glb -o OUT.glb` end to end as a child process, with its peak resident memory
// (wait4's ru_maxrss) per vertex. Where `blender` is on PATH it also times Blender's "Parent with
// Automatic Weights" on the same file. The targets (at 10^6 vertices) are checked at the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "bench_child.h"
#include "creature_mesh.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "skinning/gltf_io.h"
#include "skinning/rigid.h"
#include "skinning/shells.h"

namespace {

namespace fs = std::filesystem;
using namespace autorig;
using Clock = std::chrono::steady_clock;
using tools::best_child;
using tools::ChildRun;
using tools::file_text;
using tools::find_on_path;
using tools::run_child;

// Targets at 10^6 vertices.
constexpr double target_end_to_end_seconds = 2.0;
constexpr double target_fast_end_to_end_seconds = 0.5;  // issue 10: the default at 10^6 vertices
constexpr double target_shells_assignment_seconds = 0.3;
constexpr double target_scaling = 1.5;
constexpr double target_bytes_per_vertex = 500;

struct BenchOptions {
  std::vector<std::size_t> sizes{10'000, 100'000, 1'000'000};
  std::string out_dir = AUTORIG_BENCH_DIR;
  std::string autorig = AUTORIG_CLI;
  std::string configs = (fs::path(AUTORIG_SOURCE_DIR) / "configs").string();
  int repeat = 3;
  bool blender = true;
  std::size_t blender_max = 1'000'000;  // Blender's bone heat grows fast (25 s at 10^6 here)
};

template <class F>
double best_seconds(int repeat, F&& run) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeat; ++r) {
    auto start = Clock::now();
    run();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

// Blender's "Parent with Automatic Weights" (bone heat) on the imported file; the operator alone is
// timed inside Blender (bench_child.h).
std::optional<double> time_blender(const std::string& blender, const std::string& glb,
                                   const std::string& log) {
  ChildRun run = run_child({blender, "-b", "--factory-startup", "--python-expr",
                            tools::blender_auto_weights_script, "--", glb},
                           log);
  if (run.exit_code != 0) return std::nullopt;
  return tools::blender_seconds(file_text(log));
}

struct StageTimes {
  double assignment = 0, end_to_end = 0, slowest_end_to_end = 0;
  long peak_kib = 0;
};

struct SizeResult {
  std::size_t requested = 0, vertices = 0, shells = 0;
  double read = 0, find_shells = 0, write = 0;
  StageTimes by_strategy[2];      // the default, then u_direction
  double earlier_end_to_end = 0;  // `autorig skin --strategy bone_fit`, the default until issue 10
  std::optional<double> blender;
  bool blender_tried = false;
  std::string blender_note;
};

double per_vertex_ns(double seconds, std::size_t vertices) {
  return 1e9 * seconds / static_cast<double>(vertices);
}

std::string mib(long kib) {
  return fmt::format("{:.1f} MiB", static_cast<double>(kib) / 1024.0);
}

SizeResult bench_size(const BenchOptions& options, const Rig& rig, std::size_t size,
                      const std::string& blender) {
  SizeResult r;
  r.requested = size;
  const std::string strategies[2] = {default_rigid_strategy(), "u_direction"};
  fs::path dir(options.out_dir);
  const std::string input = (dir / fmt::format("bench_{}.glb", size)).string();
  {
    tools::CreatureMesh creature = tools::make_benchmark_creature(rig, size);
    write_skinned_glb(creature.mesh, rig, Weights::rigid(creature.joint_of_vertex), input);
  }

  std::optional<SkinnedFile> file;
  r.read = best_seconds(options.repeat, [&] { file = read_skinned_gltf(input); });
  r.vertices = file->mesh.vertex_count();
  Shells shells;
  r.find_shells = best_seconds(options.repeat, [&] { shells = find_shells(file->mesh); });
  r.shells = shells.count();
  const RigidInput rigid_input{file->mesh, shells, file->rig.skeleton, file->rig.chains};
  Weights weights;
  for (int s = 0; s < 2; ++s) {
    const RigidStrategyInfo& strategy = find_rigid_strategy(strategies[s]);
    r.by_strategy[s].assignment = best_seconds(options.repeat, [&] {
      std::vector<ShellAssignment> assignments = strategy.run(rigid_input, RigidOptions{});
      weights = Weights::rigid(joints_per_vertex(rigid_input, assignments));
    });
    if (s == 0) {
      // The default strategy's weights are the ones written.
      const std::string output = (dir / fmt::format("bench_{}.reskinned.glb", size)).string();
      r.write = best_seconds(options.repeat, [&] { write_reskinned_glb(*file, weights, output); });
    }
  }
  // `autorig skin` end to end: the default, u_direction, and bone_fit, the default until issue 10.
  auto time_skin = [&](const std::string& strategy) {
    const std::string output = (dir / fmt::format("bench_{}.skin_{}.glb", size, strategy)).string();
    const std::string log = (dir / fmt::format("bench_{}.skin_{}.log", size, strategy)).string();
    ChildRun run =
        best_child(options.repeat,
                   {options.autorig, "skin", input, "-o", output, "--strategy", strategy}, log);
    if (run.exit_code != 0)
      throw std::runtime_error(fmt::format("autorig skin failed (exit {}); its output:\n{}",
                                           run.exit_code, file_text(log)));
    return run;
  };
  for (int s = 0; s < 2; ++s) {
    const ChildRun run = time_skin(strategies[s]);
    r.by_strategy[s].end_to_end = run.seconds;
    r.by_strategy[s].slowest_end_to_end = run.slowest_seconds;
    r.by_strategy[s].peak_kib = run.peak_kib;
  }
  r.earlier_end_to_end = time_skin("bone_fit").seconds;
  if (!blender.empty() && size > options.blender_max)
    r.blender_note = fmt::format("skipped (over --blender-max {})", options.blender_max);
  if (!blender.empty() && size <= options.blender_max) {
    r.blender_tried = true;
    r.blender =
        time_blender(blender, input, (dir / fmt::format("bench_{}.blender.log", size)).string());
    if (!r.blender)
      r.blender_note =
          "failed (see " + (dir / fmt::format("bench_{}.blender.log", size)).string() + ")";
  }
  return r;
}

void print_size(const SizeResult& r, const SizeResult& first, const std::string& default_name) {
  auto ratio = [&](double seconds, double first_seconds) {
    return fmt::format("{:.2f}x", per_vertex_ns(seconds, r.vertices) /
                                      per_vertex_ns(first_seconds, first.vertices));
  };
  auto cells = [&](double seconds, double first_seconds) {
    return fmt::format("{:>9.4f} s {:>9.1f} ns {:>8}", seconds, per_vertex_ns(seconds, r.vertices),
                       ratio(seconds, first_seconds));
  };
  auto row = [&](const std::string& stage, const std::string& both, const std::string& baseline) {
    return fmt::format("  {:<41} {:>33}   {:>33}\n", stage, both, baseline);
  };
  std::cout << fmt::format(
      "\n== {} vertices requested: {} vertices, {} shells (mean {:.0f} vertices a shell)\n",
      r.requested, r.vertices, r.shells,
      static_cast<double>(r.vertices) / static_cast<double>(std::max<std::size_t>(1, r.shells)));
  std::cout << row("", fmt::format("{:-^33}", " default: " + default_name + " "),
                   fmt::format("{:-^33}", " baseline: u_direction "));
  const std::string header = fmt::format("{:>11} {:>12} {:>8}", "time", "per vertex",
                                         fmt::format("vs {}", first.requested));
  std::cout << row("stage", header, header);
  const StageTimes& d = r.by_strategy[0];
  const StageTimes& u = r.by_strategy[1];
  const StageTimes& fd = first.by_strategy[0];
  const StageTimes& fu = first.by_strategy[1];
  const std::string same = "(same)";
  std::cout << row("read (read_skinned_gltf)", cells(r.read, first.read), same);
  std::cout << row("weld+shells (find_shells, together)", cells(r.find_shells, first.find_shells),
                   same);
  std::cout << row("assignment (strategy, joints_per_vertex)", cells(d.assignment, fd.assignment),
                   cells(u.assignment, fu.assignment));
  std::cout << row("shells + assignment",
                   cells(r.find_shells + d.assignment, first.find_shells + fd.assignment),
                   cells(r.find_shells + u.assignment, first.find_shells + fu.assignment));
  std::cout << row("write (write_reskinned_glb)", cells(r.write, first.write), same);
  std::cout << row("autorig skin, end to end", cells(d.end_to_end, fd.end_to_end),
                   cells(u.end_to_end, fu.end_to_end));
  auto peak = [&](const StageTimes& t) {
    return fmt::format("{} = {:.0f} B/vertex", mib(t.peak_kib),
                       1024.0 * static_cast<double>(t.peak_kib) / static_cast<double>(r.vertices));
  };
  std::cout << row("autorig skin, peak RSS", peak(d), peak(u));
  if (!r.blender_tried)
    std::cout << "  Blender automatic weights: "
              << (r.blender_note.empty() ? "skipped (no `blender` on PATH)" : r.blender_note)
              << "\n";
  else if (!r.blender)
    std::cout << "  Blender automatic weights: " << r.blender_note << "\n";
  else
    std::cout << fmt::format(
        "  Blender automatic weights: {:.3f} s, {:.1f}x autorig's assignment, {:.1f}x autorig skin "
        "end to end\n",
        *r.blender, *r.blender / d.assignment, *r.blender / d.end_to_end);
}

void print_targets(const SizeResult& first, const SizeResult& last, int repeat) {
  auto verdict = [](bool ok) { return ok ? "ok" : "MISSED"; };
  const StageTimes& d = last.by_strategy[0];
  const StageTimes& fd = first.by_strategy[0];
  double shells_assignment = last.find_shells + d.assignment;
  double bytes = 1024.0 * static_cast<double>(d.peak_kib) / static_cast<double>(last.vertices);
  double scaling_e2e =
      per_vertex_ns(d.end_to_end, last.vertices) / per_vertex_ns(fd.end_to_end, first.vertices);
  double scaling_core = per_vertex_ns(shells_assignment, last.vertices) /
                        per_vertex_ns(first.find_shells + fd.assignment, first.vertices);
  std::cout << fmt::format("\ntargets at {} vertices (default strategy):\n", last.vertices);
  if (last.requested != 1'000'000)
    std::cout << "  (the targets are set for 10^6 vertices; this run's largest size is "
              << last.requested << ")\n";
  std::cout << fmt::format("  {:<60} {:>8.3f} s    {}\n", "autorig skin end to end <= 2 s",
                           d.end_to_end, verdict(d.end_to_end <= target_end_to_end_seconds));
  // "Stays under": every run, so the slowest of them is what is judged.
  std::cout << fmt::format(
      "  {:<60} {:>8.3f} s    {}   (the slowest of {} runs; the best {:.3f} s; bone_fit, the "
      "earlier default: {:.3f} s)\n",
      "autorig skin end to end <= 0.5 s, every run", d.slowest_end_to_end,
      verdict(d.slowest_end_to_end <= target_fast_end_to_end_seconds), repeat, d.end_to_end,
      last.earlier_end_to_end);
  std::cout << fmt::format("  {:<60} {:>8.3f} s    {}\n", "shells + assignment <= 0.3 s",
                           shells_assignment,
                           verdict(shells_assignment <= target_shells_assignment_seconds));
  std::cout << fmt::format(
      "  {:<60} {:>8.2f}x     {}\n",
      fmt::format("time/vertex {} -> {}, end to end <= 1.5x", first.requested, last.requested),
      scaling_e2e, verdict(scaling_e2e <= target_scaling));
  std::cout << fmt::format("  {:<60} {:>8.2f}x     {}\n",
                           fmt::format("time/vertex {} -> {}, shells+assignment <= 1.5x",
                                       first.requested, last.requested),
                           scaling_core, verdict(scaling_core <= target_scaling));
  std::cout << fmt::format("  {:<60} {:>8.0f} B    {}\n",
                           "peak RSS of autorig skin <= 500 B/vertex", bytes,
                           verdict(bytes <= target_bytes_per_vertex));
}

int run(const BenchOptions& options) {
  fs::create_directories(options.out_dir);
  Rig rig = tools::build_brachur_rig(options.configs);
  std::optional<std::string> blender = options.blender ? find_on_path("blender") : std::nullopt;
  std::cout << fmt::format(
      "bench_skin: {} joints (configs/brachur.json), {} bones carrying pieces; best of {} runs; "
      "files in {}\n",
      rig.skeleton.size(), tools::bone_joints(rig).size(), options.repeat, options.out_dir);
  std::cout << "  default strategy: " << default_rigid_strategy()
            << "; baseline: u_direction; autorig: " << options.autorig << "\n";
  if (!blender)
    std::cout << "  Blender: skipped ("
              << (options.blender ? "no `blender` on PATH" : "--no-blender") << ")\n";
  std::vector<SizeResult> results;
  for (std::size_t size : options.sizes) {
    results.push_back(bench_size(options, rig, size, blender.value_or("")));
    print_size(results.back(), results.front(), default_rigid_strategy());
    std::cout.flush();
  }
  if (!results.empty()) print_targets(results.front(), results.back(), options.repeat);
  // Against Blender, on the largest file both ran on.
  for (auto it = results.rbegin(); it != results.rend(); ++it) {
    if (!it->blender) continue;
    // Like for like: Blender's operator works on a mesh already in memory, as find_shells and the
    // strategy do; `autorig skin` end to end also reads and writes the file.
    const double core = it->find_shells + it->by_strategy[0].assignment;
    const double ratio = *it->blender / core;
    std::cout << fmt::format(
        "  {:<60} {:>8.0f}x     {}\n",
        fmt::format("Blender automatic weights / autorig shells+assignment at {} >= 100x",
                    it->requested),
        ratio, ratio >= 100 ? "ok" : "MISSED");
    std::cout << fmt::format(
        "  {:<60} {:>8.0f}x\n",
        fmt::format("Blender automatic weights / autorig skin end to end at {}", it->requested),
        *it->blender / it->by_strategy[0].end_to_end);
    break;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "bench_skin: time the rigid-skin pipeline stage by stage and `autorig skin` end to end.",
      "bench_skin");
  BenchOptions options;
  app.add_option("--sizes", options.sizes,
                 "Vertex counts to generate, smallest first (the ratios are against the first)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--out-dir", options.out_dir, "Where the generated and re-skinned files go")
      ->capture_default_str();
  app.add_option("--autorig", options.autorig, "The autorig binary to time end to end")
      ->capture_default_str();
  app.add_option("--configs", options.configs, "Folder holding brachur.json and its guides")
      ->capture_default_str();
  app.add_option("--repeat", options.repeat, "Runs per stage; the best is reported")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  bool no_blender = false;
  app.add_flag("--no-blender", no_blender, "Do not time Blender even where it is on PATH");
  app.add_option("--blender-max", options.blender_max,
                 "Time Blender only on sizes up to this many vertices (its automatic weights take "
                 "minutes beyond)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.blender = !no_blender;
  std::sort(options.sizes.begin(), options.sizes.end());
  return tools::exit_status_of("bench_skin", [&] { return run(options); });
}
