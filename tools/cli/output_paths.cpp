#include "cli/output_paths.h"

#include <sys/stat.h>

#include <filesystem>
#include <set>

#include "cli/command.h"
#include "framework/file_io.h"

namespace autorig::cli {
namespace fs = std::filesystem;

namespace {

bool is_output(const std::string& path) {
  return !path.empty() && path != "-";
}

std::string named(const PathOption& p) {
  return p.option + " '" + p.path + "'";
}

// What tells whether two paths are one file, looked up once per path.
struct FileKey {
  bool exists = false;  // then device and inode say which file it is
  dev_t device = 0;
  ino_t inode = 0;
  bool resolved = false;  // then `canonical` is the path resolved
  fs::path canonical;
};

FileKey file_key(const std::string& path) {
  FileKey key;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    key.exists = true;
    key.device = st.st_dev;
    key.inode = st.st_ino;
  }
  std::error_code ec;
  key.canonical = fs::weakly_canonical(path, ec);
  key.resolved = !ec;
  return key;
}

bool same_file(const FileKey& a, const FileKey& b) {
  if (a.exists && b.exists) return a.device == b.device && a.inode == b.inode;
  // An output not yet there is another output only by its path, once resolved.
  return a.resolved && b.resolved && a.canonical == b.canonical;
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
  std::vector<FileKey> input_keys, output_keys;
  for (const PathOption& in : inputs)
    input_keys.push_back(in.path.empty() ? FileKey{} : file_key(in.path));
  for (const PathOption& out : outputs)
    output_keys.push_back(is_output(out.path) ? file_key(out.path) : FileKey{});
  std::set<std::string> folders;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const PathOption& out = outputs[i];
    if (!is_output(out.path)) continue;
    refuse_folder(out);
    for (std::size_t j = 0; j < inputs.size(); ++j)
      if (!inputs[j].path.empty() && same_file(output_keys[i], input_keys[j]))
        throw UsageError(named(out) + " is the same file as the input " + named(inputs[j]) +
                         ": writing it would destroy the input; choose another output file");
    for (std::size_t j = 0; j < i; ++j)
      if (is_output(outputs[j].path) && same_file(output_keys[i], output_keys[j]))
        throw UsageError(named(outputs[j]) + " and " + named(out) +
                         " are the same file; give each output its own");
    std::error_code ec;
    folders.insert(fs::absolute(out.path, ec).parent_path().string());
  }
  for (const std::string& folder : folders) tidy_folder_once(folder);
}

void refuse_output_read_as_input(const std::string& output) {
  if (!is_output(output)) return;
  const std::string input = input_read_as(output);
  if (!input.empty())
    throw UsageError("the output '" + output + "' is the file '" + input +
                     "' that this run read as an input: writing it would destroy the input; "
                     "choose another output file");
}

}  // namespace autorig::cli
