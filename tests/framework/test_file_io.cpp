#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

// ---- StagedFile and commit_together against what goes wrong around an output: a symlink planted
// where a temporary would go, two writers of one target, a rename that fails in the middle of a
// set, temporaries, backups and journals that dead processes left behind.

std::string text_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// A pid that no process has: a child that has exited and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(OutputCommit, APlantedSymlinkIsNotFollowed) {
  const fs::path dir = fresh_dir("commit_symlink");
  write_text(dir / "victim.txt", "precious");
  // Symlinks planted at the very names a temporary is created at, to a file and to no file yet
  // (which O_CREAT alone would create through the link): the creation refuses both (StagedFile
  // then draws another name).
  const fs::path to_victim = dir / ".out.txt.autorig-1-0123456789abcdef.tmp",
                 dangling = dir / ".out.txt.autorig-1-fedcba9876543210.tmp";
  fs::create_symlink(dir / "victim.txt", to_victim);
  fs::create_symlink(dir / "made_through_the_link.txt", dangling);
  for (const fs::path& planted : {to_victim, dangling}) {
    const int fd = file_io_detail::create_new_file(planted.string());
    const int error = errno;
    EXPECT_EQ(fd, -1) << planted;
    EXPECT_EQ(error, EEXIST) << planted;
    if (fd >= 0) ::close(fd);
    EXPECT_TRUE(fs::is_symlink(planted)) << planted;
  }
  EXPECT_FALSE(fs::exists(dir / "made_through_the_link.txt"));
  const mode_t old_mask = ::umask(022);
  write_file_atomically((dir / "out.txt").string(), "new");
  ::umask(077);
  write_file_atomically((dir / "private.txt").string(), "new");
  ::umask(old_mask);
  EXPECT_EQ(text_of(dir / "victim.txt"), "precious");
  EXPECT_FALSE(fs::is_symlink(dir / "out.txt"));
  EXPECT_EQ(text_of(dir / "out.txt"), "new");
  struct stat st {};
  ASSERT_EQ(::stat((dir / "out.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u) << "0644 less the umask";
  ASSERT_EQ(::stat((dir / "private.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u) << "0644 less the umask";
}

TEST(OutputCommit, TwoWritersOfOneTargetHaveTheirOwnTemporaries) {
  const fs::path dir = fresh_dir("commit_two_writers");
  const std::string target = (dir / "out.txt").string();
  StagedFile first(target), second(target);
  first.write("first, and longer");
  second.write("second");
  first.commit();
  EXPECT_EQ(text_of(target), "first, and longer");
  second.commit();
  EXPECT_EQ(text_of(target), "second");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"out.txt"});
}

// The second of two renames fails (its temporary was taken away): the first output, already
// placed, goes back to the user's previous file, and nothing of the commit is left.
TEST(OutputCommit, ARenameThatFailsPutsBackEveryPreviousFile) {
  const fs::path dir = fresh_dir("commit_second_rename");
  write_text(dir / "a.glb", "old a");
  write_text(dir / "b.json", "old b");
  {
    StagedFile a((dir / "a.glb").string()), b((dir / "b.json").string()),
        c((dir / "c.txt").string());
    a.write("new a");
    b.write("new b");
    c.write("new c");
    for (const std::string& name : names_in(dir))
      if (name.starts_with(".b.json.autorig-")) fs::remove(dir / name);
    EXPECT_THROW(commit_together({&a, &c, &b}), OutputError);
  }
  EXPECT_EQ(text_of(dir / "a.glb"), "old a");
  EXPECT_EQ(text_of(dir / "b.json"), "old b");
  EXPECT_FALSE(fs::exists(dir / "c.txt")) << "there was no c.txt before";
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.glb", "b.json"}));
}

TEST(OutputCommit, ASetIsCommittedWholeAcrossFolders) {
  const fs::path dir = fresh_dir("commit_set");
  write_text(dir / "a.txt", "old a");
  StagedFile a((dir / "a.txt").string()), b((dir / "sub" / "b.txt").string());
  a.write("new a");
  b.write("new b");
  commit_together({&a, &b});
  EXPECT_EQ(text_of(dir / "a.txt"), "new a");
  EXPECT_EQ(text_of(dir / "sub" / "b.txt"), "new b");
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.txt", "sub"}));
  EXPECT_EQ(names_in(dir / "sub"), std::vector<std::string>{"b.txt"});
}

// What a run killed with SIGKILL leaves: temporaries and a backup. The next writer in the folder
// removes those of dead processes and keeps those still in use.
TEST(OutputCommit, TheNextWriterRemovesWhatDeadRunsLeft) {
  const fs::path dir = fresh_dir("commit_stale");
  const std::string dead = std::to_string(dead_pid()), alive = std::to_string(::getpid());
  const std::string token = "0123456789abcdef";
  const std::vector<std::string> stale{
      ".out.glb.autorig-" + dead + "-" + token + ".tmp",      // a dead process's temporary
      ".out.glb.autorig-" + dead + "-" + token + ".0.bak",    // a backup with no journal
      ".old.glb.autorig-" + alive + "-fedcba9876543210.tmp",  // an old one, its lock free
  };
  const std::vector<std::string> kept{
      ".busy.glb.autorig-" + dead + "-aaaaaaaaaaaaaaaa.tmp",    // locked: its writer lives on
      ".fresh.glb.autorig-" + alive + "-bbbbbbbbbbbbbbbb.tmp",  // a live pid, a moment ago
      ".user.autorig-notes.tmp", "keep.txt",                    // not autorig's naming
  };
  for (const std::string& name : stale) write_text(dir / name, "x");
  for (const std::string& name : kept) write_text(dir / name, "x");
  fs::last_write_time(dir / stale[2], fs::file_time_type::clock::now() - std::chrono::minutes(5));
  const int busy = ::open((dir / kept[0]).c_str(), O_RDONLY);
  ASSERT_EQ(::flock(busy, LOCK_EX), 0);
  {
    StagedFile out((dir / "out.glb").string());  // tidies the folder first
    out.write("new");
    out.commit();
  }
  ::close(busy);
  std::vector<std::string> expected = kept;
  expected.push_back("out.glb");
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names_in(dir), expected);
}

// A journal left by a process killed mid-commit: the next writer rolls the commit back, from the
// backups, before writing anything.
TEST(OutputCommit, AJournalOfADeadRunIsRolledBack) {
  const fs::path dir = fresh_dir("commit_journal");
  const std::string tag = ".autorig-" + std::to_string(dead_pid()) + "-00000000deadbeef";
  write_text(dir / "a.glb", "new a, placed before the kill");
  write_text(dir / (".a.glb" + tag + ".0.bak"), "old a");
  write_text(dir / "b.json", "old b, not yet replaced");
  write_text(dir / (".b.json" + tag + ".1.bak"), "old b, not yet replaced");
  write_text(dir / (".b.json" + tag + ".tmp"), "new b");
  auto record = [](const std::string& key, const fs::path& value) {
    return key + " " + std::to_string(value.string().size()) + " " + value.string() + "\n";
  };
  const fs::path journal = dir / (tag + ".journal");
  write_text(
      journal,
      "autorig commit journal 1\n" + record("journal", journal) + record("target", dir / "a.glb") +
          record("backup", dir / (".a.glb" + tag + ".0.bak")) +
          record("temporary", dir / (".a.glb" + tag + ".tmp")) + record("target", dir / "b.json") +
          record("backup", dir / (".b.json" + tag + ".1.bak")) +
          record("temporary", dir / (".b.json" + tag + ".tmp")) + record("target", dir / "c.txt") +
          record("backup", "") + record("temporary", dir / (".c.txt" + tag + ".tmp")));
  write_text(dir / "c.txt", "new c, placed before the kill");
  recover_interrupted_writes(dir.string());
  EXPECT_EQ(text_of(dir / "a.glb"), "old a");
  EXPECT_EQ(text_of(dir / "b.json"), "old b, not yet replaced");
  EXPECT_FALSE(fs::exists(dir / "c.txt"));
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.glb", "b.json"}));
}

}  // namespace
}  // namespace autorig
