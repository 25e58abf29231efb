// Whole files in and out, the one place autorig touches the file system for its inputs and
// outputs. Reads throw Error naming the file; writes throw OutputError (framework/error.h) and
// never leave a partial file: bytes go to a temporary beside the target, which a rename puts in
// place only once everything is written.
//
// Outputs are safe against a run that fails, is interrupted or is killed (docs/architecture.md,
// "Writing outputs"):
// - a temporary has an unpredictable name (.NAME.autorig-PID-RANDOM.tmp), is created with
//   O_EXCL|O_NOFOLLOW (a file or symlink planted there is never followed nor reused) and is
//   locked (flock) while its process lives;
// - SIGINT, SIGTERM and SIGHUP remove the temporaries before the process dies of the signal (the
//   handlers are installed with the first StagedFile, only where the signal has its default
//   action); one that comes during a commit's renames waits for the commit to finish, whichever
//   thread takes it;
// - after a SIGKILL, the next run that writes beside them removes the temporaries of dead
//   processes;
// - several outputs of one run are committed as a set (commit_together): a run that fails or is
//   killed mid-commit leaves the old files, all of them, or the new set whole; never a mix.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace autorig {

// Throws Error when `path` is missing or not a regular file (a folder, a device).
void require_regular_file(const std::string& path);

// The whole file as bytes. Throws Error when it is missing, not a regular file (a folder, a
// device) or cannot be read. Every file read is remembered (input_read_as).
std::string read_file(const std::string& path);

// The path by which this process read (read_file) the file that `path` names, the same file by
// device and inode whatever the spelling or links; empty when it read no such file. The CLI uses
// it to refuse an output that would replace one of its own inputs.
std::string input_read_as(const std::string& path);

// An output written whole or not at all. The constructor creates missing parent folders, first
// tidies the folder (tidy_folder_once) and creates the temporary beside `path`; write()
// appends; commit() closes it and renames it onto `path`. A StagedFile destroyed before commit()
// removes its temporary. Several StagedFiles are committed as one with commit_together.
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
  // Flushes and closes the temporary: after it, every byte is written or OutputError was thrown.
  void close();
  // close(), then the rename. Throws OutputError (the target a folder, a read-only folder).
  void commit();

 private:
  friend class Commit;
  struct Quiet {
  };  // a temporary of the commit itself (a journal): no tidying, the folder is locked
  StagedFile(std::string path, Quiet);
  void open_temporary();
  void placed();  // renamed onto path_: nothing to remove any more

  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  int lock_ = -1;  // the temporary, locked while this process lives (flock)
  int slot_ = -1;  // its place in the list the signal handlers remove
  bool placed_ = false;
};

// Closes every file and renames them all onto their targets as one set. Before the first rename
// each target folder gets a journal naming the targets and hard-linked backups of the files they
// replace; the journals go once every rename is done, then the backups. A failed rename puts the
// previous files back (all of them) and throws OutputError; a run killed before the journals are
// gone is rolled back by the next run that writes beside them (recover_interrupted_writes).
// Commits in one folder are serialised (a lock on the folder), so two runs writing the same
// outputs at once leave one run's set whole.
void commit_together(const std::vector<StagedFile*>& files);

// Tidies `folder` after runs that died: rolls back a commit that a dead process left half done
// (its journal), removes that commit's backups, and removes the temporaries of dead processes.
// Errors are ignored (a folder that cannot be read or written is left as it is). It tidies every
// time it is called; StagedFile and the CLI go through tidy_folder_once.
void recover_interrupted_writes(const std::string& folder);

// recover_interrupted_writes(folder) the first time this process asks for that folder, whatever
// its spelling ("out", "./out/", a symlink to it); nothing the times after.
void tidy_folder_once(const std::string& folder);

// `bytes` to `path` through a StagedFile.
void write_file_atomically(const std::string& path, std::string_view bytes);

namespace file_io_detail {  // for StagedFile, and exposed for its tests

// Creates a new file at exactly `path` for writing, mode 0644 less the umask, with
// O_CREAT|O_EXCL|O_NOFOLLOW: when anything is already there (a file, a symlink, even a dangling
// one) it fails with EEXIST, and nothing is followed nor reused. The descriptor, or -1 (errno).
int create_new_file(const std::string& path);

}  // namespace file_io_detail

}  // namespace autorig
