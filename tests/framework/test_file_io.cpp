#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "framework/error.h"
#include "framework/file_io.h"

namespace autorig {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  fs::path dir = fs::path(AUTORIG_BINARY_DIR) / "test_output" / "file_io" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(FileIo, ReadFileGivesEveryByteAndNamesAMissingFile) {
  const fs::path dir = fresh_dir("read");
  const std::string bytes("a\0b\r\nc", 6);
  std::ofstream(dir / "x.bin", std::ios::binary) << bytes;
  EXPECT_EQ(read_file((dir / "x.bin").string()), bytes);
  try {
    read_file((dir / "missing.obj").string());
    FAIL() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "missing.obj").string());
    EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_file(dir.string()), Error) << "a folder is not a file";
}

// A file larger than memory (here a sparse one of 1 TiB) is an input error naming it, not the
// allocator's std::bad_alloc ("internal error"). Needs an allocator that refuses the reservation.
TEST(FileIo, AFileTooLargeForMemoryIsAnInputError) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reports a failed allocation instead of throwing std::bad_alloc";
#endif
  std::ifstream policy("/proc/sys/vm/overcommit_memory");
  int overcommit = 0;
  if (policy >> overcommit && overcommit == 1)
    GTEST_SKIP() << "vm.overcommit_memory is 1: a 1 TiB reservation would be granted";
  const fs::path path = fresh_dir("huge") / "huge.obj";
  std::ofstream(path, std::ios::binary).put('v');
  std::error_code ec;
  fs::resize_file(path, std::uintmax_t{1} << 40, ec);
  if (ec) GTEST_SKIP() << "the file system holds no sparse file of 1 TiB: " << ec.message();
  try {
    read_file(path.string());
    FAIL() << "no error for a file of 1 TiB";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.message().find("too large to hold in memory (1099511627776 bytes)"),
              std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

TEST(FileIo, AStagedFileAppearsOnlyWhenCommitted) {
  const fs::path dir = fresh_dir("staged");
  const fs::path target = dir / "sub" / "out.txt";
  {
    StagedFile file(target.string());
    file.write("half");
    EXPECT_FALSE(fs::exists(target));
  }  // destroyed uncommitted: nothing is left, not even the temporary
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir / "sub"));
  {
    StagedFile file(target.string());
    file.write("whole");
    file.commit();
  }
  std::ifstream in(target);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "whole");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "sub"), fs::directory_iterator()), 1);
}

TEST(FileIo, AFolderInTheWayIsAnOutputErrorAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("folder");
  fs::create_directories(dir / "taken");
  EXPECT_THROW(write_file_atomically((dir / "taken").string(), "text"), OutputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_THROW(StagedFile((dir / "taken" / "").string()), OutputError) << "not a file name";
}

}  // namespace
}  // namespace autorig
