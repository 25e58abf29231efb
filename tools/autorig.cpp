// autorig: build rigs from JSON templates and rigid-skin meshes to them on the command line. main
// only wires the subcommands (each in tools/cli/) and turns failures into the documented exit codes
// and one-line errors.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

#include <CLI/CLI.hpp>

#include "cli/command.h"
#include "framework/closest_word.h"
#include "framework/error.h"
#include "framework/input_limits.h"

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

// "PATH: cannot use the path: File name too long", the path shortened past the system's limit.
std::string path_problem(const std::filesystem::filesystem_error& e) {
  const std::string path = autorig::shortened_path(e.path1().string());
  if (path.empty()) return e.what();
  return path + ": cannot use the path: " + e.code().message();
}

// The error for a first argument that names no subcommand ("autorig biuld"), with the closest
// one; "" when the first argument is an option or a subcommand. CLI11 alone would only say that
// a subcommand is required.
std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  if (std::find(names.begin(), names.end(), word) != names.end()) return "";
  const std::string hint = autorig::closest(word, names);
  std::string message = "unknown command '" + word + "'";
  if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
  message += "; the commands are ";
  for (std::size_t i = 0; i < names.size(); ++i) message += (i ? ", " : "") + names[i];
  return message;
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
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (too long, a loop of links, a file where a folder should be),
    // met by a library call that throws: the paths a run looks at come from its inputs.
    return fail(path_problem(e), exit_invalid_input);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), exit_internal);
  } catch (...) {
    return fail("internal error: unknown exception", exit_internal);
  }
}

// A run allocates a few large buffers a stage (the file, the welded mesh, the shells, the weights,
// the output) and frees each before the next stage. By default glibc maps every large block afresh
// and returns it to the system when it is freed, so each stage pays again for the kernel to hand
// over and zero its pages (a fifth of `skin`'s time at 10^6 vertices, bench_skin). Keeping freed
// memory in the process for reuse costs nothing in peak memory, since the stages do not overlap.
//
// The heap is also put on transparent huge pages where the system allows them on request
// (/sys/kernel/mm/transparent_hugepage/enabled: madvise, Debian's default): each first touch of a
// page is a fault into the kernel, dear on a virtual machine, and a 2 MiB page takes one fault
// where 4 KiB pages take 512. glibc advises its heap itself only when told so before the program
// starts (GLIBC_TUNABLES=glibc.malloc.hugetlb=1), so the heap is grown here by one block of
// address space, advised, and the block freed: later allocations are carved from it, and the trim
// threshold keeps it. Nothing of it is touched until used, so it costs no memory. At 10^6
// vertices this takes `skin` from 0.43 s to 0.30 s, best of 10 (docs/rigid-skinning.md, "Speed:
// the heap on huge pages").
void keep_freed_memory() {
#if defined(__GLIBC__)
  constexpr int big = 1 << 30;
  mallopt(M_MMAP_THRESHOLD, big);  // large blocks from the heap, not from fresh mappings
  mallopt(M_TRIM_THRESHOLD, big);  // and not given back to the system when freed
  mallopt(M_TOP_PAD, 64 << 20);    // the heap grows in steps of 64 MiB, not page by page
  constexpr std::size_t advised = std::size_t{512} << 20;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  if (void* block = std::malloc(advised)) {
    const auto at = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t first = (at + huge - 1) & ~(huge - 1), last = (at + advised) & ~(huge - 1);
    if (last > first)
      madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // a hint: may fail
    std::free(block);
  }
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  CLI::App app(
      "autorig: build skeletons from modular rig templates (JSON) and rigid-skin meshes to them.",
      "autorig");
  app.footer("\n" + exit_codes_help());  // set first: subcommands copy it when they are added
  app.set_version_flag("--version", AUTORIG_VERSION);
  app.require_subcommand(1);
  Action action;
  for (AddCommand add : commands) add(app, action);
  if (std::string unknown = unknown_command(app, argc, argv); !unknown.empty())
    return fail(unknown + " (see 'autorig --help')", exit_usage);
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
