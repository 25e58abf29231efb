#include "framework/file_io.h"

#include <unistd.h>

#include <filesystem>

#include "framework/error.h"

namespace autorig {
namespace fs = std::filesystem;

void require_regular_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw Error(path, "", "cannot open the file: it does not exist");
  if (!fs::is_regular_file(status))
    throw Error(path, "", "cannot open the file: it is not a regular file");
}

std::string read_file(const std::string& path) {
  require_regular_file(path);
  std::error_code ec;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(path, "", "cannot open the file for reading");
  std::string bytes;
  const auto size = fs::file_size(path, ec);
  try {
    if (!ec) bytes.reserve(size);
    char buffer[1 << 16];
    std::size_t got;
    while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.append(buffer, got);
  } catch (const std::exception&) {  // std::bad_alloc or std::length_error: no memory for it
    std::fclose(file);
    throw Error(path, "",
                "cannot read the file: it is too large to hold in memory" +
                    (ec ? std::string() : " (" + std::to_string(size) + " bytes)"));
  }
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw Error(path, "", "cannot read the whole file");
  return bytes;
}

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  const fs::path target(path_);
  if (target.filename().empty()) throw OutputError(path_, "", "not a file name");
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec)
    throw OutputError(
        path_, "",
        "cannot create the folder " + target.parent_path().string() + ": " + ec.message());
  // Hidden and beside the target, so the rename stays on one file system.
  temp_ = (target.parent_path() / ("." + target.filename().string() + ".autorig-" +
                                   std::to_string(static_cast<long>(::getpid()))))
              .string();
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) throw OutputError(path_, "", "cannot open the file for writing");
}

StagedFile::~StagedFile() {
  if (file_) std::fclose(file_);
  if (!placed_) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
  }
}

void StagedFile::write(const void* bytes, std::size_t size) {
  if (!file_) throw OutputError(path_, "", "written after it was closed");
  if (size > 0 && std::fwrite(bytes, 1, size, file_) != size)
    throw OutputError(path_, "", "could not write the whole file (disk full?)");
}

void StagedFile::write(std::string_view bytes) {
  write(bytes.data(), bytes.size());
}

void StagedFile::close() {
  if (!file_) return;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed)
    throw OutputError(path_, "", "could not write the whole file (disk full?)");
}

void StagedFile::commit() {
  close();
  std::error_code ec;
  if (fs::is_directory(path_, ec)) throw OutputError(path_, "", "is a folder, not a file");
  fs::rename(temp_, path_, ec);
  if (ec) throw OutputError(path_, "", "cannot move the finished file into place: " + ec.message());
  placed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  StagedFile file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace autorig
