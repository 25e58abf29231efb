// The checks every writing subcommand (build, schema, rig, skin) makes on its output options
// before it does any work, so that a run never writes over its own input nor fails late on an
// output it could never write: an output that is a folder, an output that is one of the inputs
// (the same file by device and inode, whatever the spelling, a link or a symlink), two outputs
// that are one file. Each is a usage error (exit 1) naming the options and paths.
#pragma once

#include <string>
#include <vector>

namespace autorig::cli {

// A path given on the command line and the option that gave it ("--output", "TEMPLATE").
struct PathOption {
  std::string option, path;
};

// Throws UsageError for an output (not empty, not "-") that is a folder or names one (ends in
// '/'), that is the same file as one of `inputs`, or that is the same file as another output.
// Then tidies the outputs' folders after runs that died there (tidy_folder_once,
// framework/file_io.h), before this run reads or writes anything.
void check_output_paths(const std::vector<PathOption>& inputs,
                        const std::vector<PathOption>& outputs);

// Throws UsageError when `output` is a file this run has read as an input that was not named on
// the command line (a template's "extends", a glTF's buffer): called just before writing.
void refuse_output_read_as_input(const std::string& output);

}  // namespace autorig::cli
