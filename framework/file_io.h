// Whole files in and out, the one place autorig touches the file system for its inputs and
// outputs. Reads throw Error naming the file; writes throw OutputError (framework/error.h) and
// never leave a partial file: bytes go to a temporary beside the target, which a rename puts in
// place only once everything is written.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace autorig {

// Throws Error when `path` is missing or not a regular file (a folder, a device).
void require_regular_file(const std::string& path);

// The whole file as bytes. Throws Error when it is missing, not a regular file (a folder, a
// device) or cannot be read.
std::string read_file(const std::string& path);

// An output written whole or not at all. The constructor creates missing parent folders and opens
// a temporary beside `path`; write() appends; commit() closes it and renames it onto `path`. A
// StagedFile destroyed before commit() removes its temporary. Several StagedFiles committed one
// after another give a command's outputs all together (the CLI's OutputSet).
class StagedFile {
 public:
  explicit StagedFile(std::string path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  const std::string& path() const { return path_; }
  // Appends bytes; throws OutputError when they cannot be written (a full disk).
  void write(std::string_view bytes);
  void write(const void* bytes, std::size_t size);
  // Flushes and closes the temporary: after it, every byte is on disk or OutputError was thrown.
  void close();
  // close(), then the rename. Throws OutputError (the target a folder, a read-only folder).
  void commit();

 private:
  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  bool placed_ = false;
};

// `bytes` to `path` through a StagedFile.
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace autorig
