#include "cli/output_paths.h"

#include <sys/stat.h>

#include <filesystem>
#include <set>

#include "cli/command.h"
#include "framework/file_io.h"

namespace autorig::cli {
namespace fs = std::filesystem;

namespace {

bool is_output(const PathOption& p) {
  return !p.path.empty() && p.path != "-";
}

std::string named(const PathOption& p) {
  return p.option + " '" + p.path + "'";
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  // An output not yet there is another output only by its path, once resolved.
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  return !ea && !eb && ca == cb;
}

void refuse_folder(const PathOption& out) {
  std::error_code ec;
  if (fs::is_directory(out.path, ec) || out.path.ends_with('/'))
    throw UsageError(named(out) +
                     " is a folder; give the path of the file to write (for "
                     "example " +
                     (fs::path(out.path) / "NAME").string() + " with its extension)");
}

}  // namespace

void check_output_paths(const std::vector<PathOption>& inputs,
                        const std::vector<PathOption>& outputs) {
  std::set<std::string> folders;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const PathOption& out = outputs[i];
    if (!is_output(out)) continue;
    refuse_folder(out);
    for (const PathOption& in : inputs)
      if (!in.path.empty() && same_file(out.path, in.path))
        throw UsageError(named(out) + " is the same file as the input " + named(in) +
                         ": writing it would destroy the input; choose another output file");
    for (std::size_t j = 0; j < i; ++j)
      if (is_output(outputs[j]) && same_file(out.path, outputs[j].path))
        throw UsageError(named(outputs[j]) + " and " + named(out) +
                         " are the same file; give each output its own");
    std::error_code ec;
    folders.insert(fs::absolute(out.path, ec).parent_path().string());
  }
  for (const std::string& folder : folders) recover_interrupted_writes(folder);
}

void refuse_output_read_as_input(const std::string& output) {
  if (output.empty() || output == "-") return;
  const std::string input = input_read_as(output);
  if (!input.empty())
    throw UsageError("the output '" + output + "' is the file '" + input +
                     "' that this run read as an input: writing it would destroy the input; "
                     "choose another output file");
}

}  // namespace autorig::cli
