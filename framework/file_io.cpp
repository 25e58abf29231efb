// Reading whole files, and writing outputs so that nothing is ever half-written, mixed or left
// behind (file_io.h; the design is in docs/architecture.md, "Writing outputs"). The names of
// everything autorig leaves beside an output while it writes:
//   .NAME.autorig-PID-TOKEN.tmp        a temporary, locked (flock) while its process lives
//   .autorig-PID-TOKEN.journal         a commit of several files in progress (one per folder)
//   .NAME.autorig-PID-TOKEN.I.bak      the previous file at the commit's I-th target
// PID is the writing process, TOKEN 16 random hex digits (getrandom).
#include "framework/file_io.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <tuple>

#include "framework/error.h"
#include "framework/input_limits.h"

namespace autorig {
namespace fs = std::filesystem;

namespace {

// ---- the names of temporaries, journals and backups ------------------------------------------

constexpr std::string_view marker = ".autorig-";
constexpr std::size_t token_digits = 16;
// Of the target's name, this much goes into its temporaries' names, so that a long file name
// still leaves room for the suffix (NAME_MAX is 255 bytes).
constexpr std::size_t kept_name_bytes = 96;

std::string random_token() {
  unsigned char bytes[token_digits / 2];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got < sizeof bytes) {  // no getrandom (an old kernel): the C++ library's source
    std::random_device device;
    for (unsigned char& b : bytes) b = static_cast<unsigned char>(device());
  }
  static constexpr char hex[] = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += hex[b >> 4];
    token += hex[b & 15];
  }
  return token;
}

// ".autorig-PID-TOKEN": what every file of one temporary or one commit carries.
std::string new_tag() {
  return std::string(marker) + std::to_string(static_cast<long>(::getpid())) + "-" + random_token();
}

std::string hidden_name(const fs::path& target, const std::string& tag, const std::string& suffix) {
  return "." + target.filename().string().substr(0, kept_name_bytes) + tag + suffix;
}

enum class Kind { none, temporary, journal, backup };
struct OwnName {
  Kind kind = Kind::none;
  long pid = 0;
  std::string tag;  // ".autorig-PID-TOKEN"
};

bool all_of(const std::string& s, std::size_t from, std::size_t to, bool (*ok)(char)) {
  if (from >= to || to > s.size()) return false;
  return std::all_of(s.begin() + static_cast<long>(from), s.begin() + static_cast<long>(to), ok);
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_token_digit(char c) {
  return is_digit(c) || (c >= 'a' && c <= 'f');
}

// What a file name in an output folder is to autorig: one of its own, or none.
OwnName parse_own_name(const std::string& name) {
  OwnName own;
  const std::size_t at = name.rfind(marker);
  if (name.empty() || name[0] != '.' || at == std::string::npos) return own;
  const std::size_t pid_from = at + marker.size(), dash = name.find('-', pid_from);
  if (dash == std::string::npos || dash - pid_from > 9 || !all_of(name, pid_from, dash, is_digit))
    return own;
  const std::size_t token_end = dash + 1 + token_digits;
  if (!all_of(name, dash + 1, token_end, is_token_digit)) return own;
  const std::string rest = name.substr(token_end);
  if (rest == ".tmp") {
    own.kind = Kind::temporary;
  } else if (rest == ".journal" && at == 0) {
    own.kind = Kind::journal;
  } else if (rest.size() > 5 && rest.front() == '.' && rest.ends_with(".bak") &&
             all_of(rest, 1, rest.size() - 4, is_digit)) {
    own.kind = Kind::backup;
  } else {
    return own;
  }
  own.pid = std::stol(name.substr(pid_from, dash - pid_from));
  own.tag = name.substr(at, token_end - at);
  return own;
}

// autorig's own files of the given kinds in `folder`, in one pass over it.
std::vector<std::pair<fs::path, OwnName>> own_files(const fs::path& folder,
                                                    std::initializer_list<Kind> kinds) {
  std::vector<std::pair<fs::path, OwnName>> found;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    OwnName own = parse_own_name(it->path().filename().string());
    if (std::find(kinds.begin(), kinds.end(), own.kind) != kinds.end())
      found.emplace_back(it->path(), std::move(own));
  }
  return found;
}

// ---- the temporaries SIGINT, SIGTERM and SIGHUP remove ----------------------------------------
// A fixed list in static memory, so that the handler needs no allocation and no lock: a slot is
// claimed (free -> filling), its path copied, then published (ready); the handler only reads ready
// slots and atomics, and only calls unlink, sigaction and raise, which are async-signal-safe.

constexpr int slot_count = 64;
constexpr std::size_t slot_bytes = 4096;
enum SlotState : int { slot_free, slot_filling, slot_ready };
struct Slot {
  std::atomic<int> state{slot_free};
  char path[slot_bytes];
};
static_assert(std::atomic<int>::is_always_lock_free);
Slot slots[slot_count];

// ---- holding SIGINT, SIGTERM and SIGHUP during a commit -----------------------------------------
// A commit or a roll-back (a few renames) is not cut short by these signals: one that arrives
// meanwhile waits, and ends the process when the last hold is let go. A signal mask cannot do
// this: a signal sent to the process goes to any thread that does not block it (OpenBLAS keeps
// worker threads, say), whose handler would then run beside the commit. So the handler reads one
// process-wide word instead: how many holds there are, the signal waiting, and whether the process
// is dying.

constexpr unsigned hold_count_mask = 0xffffu;
constexpr unsigned waiting_shift = 16;  // the signal waiting, in bits 16-23 (0: none)
constexpr unsigned dying_bit = 1u << 31;
std::atomic<unsigned> hold_state{0};
static_assert(std::atomic<unsigned>::is_always_lock_free);

// Removes the temporaries, then ends the process by `signal` with its default action. In a handler
// the signal is blocked until the handler returns, and then kills; elsewhere it kills at once.
void remove_temporaries_and_die(int signal) {
  const int saved = errno;
  for (Slot& slot : slots)
    if (slot.state.load() == slot_ready) ::unlink(slot.path);
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal, &default_action, nullptr);
  errno = saved;
  ::raise(signal);
}

void on_signal(int signal) {
  unsigned state = hold_state.load();
  for (;;) {
    if ((state & dying_bit) != 0) return;  // another thread is ending the process
    if ((state & hold_count_mask) == 0) {
      if (hold_state.compare_exchange_weak(state, dying_bit))
        return remove_temporaries_and_die(signal);
    } else {
      const bool one_waits = (state >> waiting_shift & 0xffu) != 0;
      const unsigned next =
          one_waits ? state : state | static_cast<unsigned>(signal) << waiting_shift;
      if (hold_state.compare_exchange_weak(state, next)) return;
    }
  }
}

// Installed once, and only for a signal whose action is still the default: a program that handles
// it (Python's KeyboardInterrupt) or ignores it (nohup) keeps its own.
void install_signal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(signal, nullptr, &old) != 0) continue;
      if ((old.sa_flags & SA_SIGINFO) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction action {};
      action.sa_handler = on_signal;
      sigemptyset(&action.sa_mask);
      action.sa_flags = SA_RESTART;  // a held signal returns from the handler: resume what it cut
      ::sigaction(signal, &action, nullptr);
    }
  });
}

// While one lives, the three signals wait (in every thread); the last one let go delivers the
// signal that waited, if any.
class SignalsHeld {
 public:
  SignalsHeld() {
    unsigned state = hold_state.load();
    for (;;) {
      if ((state & dying_bit) != 0)
        for (;;) ::pause();  // a handler on another thread is ending the process
      if (hold_state.compare_exchange_weak(state, state + 1)) return;
    }
  }
  ~SignalsHeld() {
    unsigned state = hold_state.load();
    for (;;) {
      const int waiting = static_cast<int>(state >> waiting_shift & 0xffu);
      const bool last = (state & hold_count_mask) == 1;
      const unsigned next = last && waiting != 0 ? dying_bit : state - 1;
      if (hold_state.compare_exchange_weak(state, next)) {
        if (next == dying_bit) remove_temporaries_and_die(waiting);
        return;
      }
    }
  }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;
};

// Returns the slot, or -1 when the list is full (that temporary is then left to the next run).
int register_temporary(const std::string& path) {
  if (path.size() >= slot_bytes) return -1;
  for (int i = 0; i < slot_count; ++i) {
    int expected = slot_free;
    if (slots[i].state.compare_exchange_strong(expected, slot_filling)) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].state.store(slot_ready);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int& slot) {
  if (slot >= 0) slots[slot].state.store(slot_free);
  slot = -1;
}

// ---- folder locks -----------------------------------------------------------------------------
// A commit holds an exclusive flock on each of its target folders, from its journal to its last
// backup removed. So a journal found in a folder whose lock one holds belongs to a dead process,
// and two commits into one folder never interleave. The locks are taken in one order (device,
// inode), so two commits over the same folders cannot wait on each other. Where a file system
// refuses flock on a folder, no lock is held and nothing is recovered there.

class FolderLocks {
 public:
  explicit FolderLocks(const std::vector<fs::path>& folders) {
    std::vector<std::tuple<dev_t, ino_t, fs::path>> order;
    for (const fs::path& folder : folders) {
      struct stat st {};
      if (::stat(folder.c_str(), &st) == 0) order.emplace_back(st.st_dev, st.st_ino, folder);
    }
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (i > 0 && std::get<0>(order[i]) == std::get<0>(order[i - 1]) &&
          std::get<1>(order[i]) == std::get<1>(order[i - 1]))
        continue;
      const int fd = ::open(std::get<2>(order[i]).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      int locked = -1;
      if (fd >= 0)
        while ((locked = ::flock(fd, LOCK_EX)) != 0 && errno == EINTR) {
        }
      if (locked != 0) {
        held_ = false;
        if (fd >= 0) ::close(fd);
        continue;
      }
      fds_.push_back(fd);
    }
  }
  ~FolderLocks() {
    for (int fd : fds_) ::close(fd);
  }
  FolderLocks(const FolderLocks&) = delete;
  FolderLocks& operator=(const FolderLocks&) = delete;
  bool all_held() const { return held_; }

 private:
  std::vector<int> fds_;
  bool held_ = true;
};

// ---- journals ---------------------------------------------------------------------------------
// A journal is text: a header line, then records "KEY LENGTH BYTES\n" (so that any path fits):
// "journal" for each copy of it (one per target folder), then per target "target", "backup"
// (empty: there was no previous file) and "temporary". Paths are absolute.

constexpr std::string_view journal_header = "autorig commit journal 1\n";

struct JournalEntry {
  std::string target, backup, temporary;
};
struct Journal {
  std::vector<std::string> copies;
  std::vector<JournalEntry> entries;
};

void put_record(std::string& out, std::string_view key, const std::string& value) {
  out.append(key).append(" ").append(std::to_string(value.size())).append(" ");
  out.append(value).append("\n");
}

std::string journal_text(const Journal& journal) {
  std::string text(journal_header);
  for (const std::string& copy : journal.copies) put_record(text, "journal", copy);
  for (const JournalEntry& e : journal.entries) {
    put_record(text, "target", e.target);
    put_record(text, "backup", e.backup);
    put_record(text, "temporary", e.temporary);
  }
  return text;
}

bool take_record(const std::string& text, std::size_t& at, std::string& key, std::string& value) {
  const std::size_t space = text.find(' ', at);
  if (space == std::string::npos) return false;
  const std::size_t length_end = text.find(' ', space + 1);
  if (length_end == std::string::npos || length_end - space > 8 ||
      !all_of(text, space + 1, length_end, is_digit))
    return false;
  const std::size_t length = std::stoul(text.substr(space + 1, length_end - space - 1));
  const std::size_t end = length_end + 1 + length;
  if (end >= text.size() || text[end] != '\n') return false;
  key = text.substr(at, space - at);
  value = text.substr(length_end + 1, length);
  at = end + 1;
  return true;
}

// False for anything but a whole journal of this form (then it is left alone).
bool parse_journal(const std::string& text, Journal& journal) {
  if (!text.starts_with(journal_header)) return false;
  std::size_t at = journal_header.size();
  std::string key, value;
  while (at < text.size()) {
    if (!take_record(text, at, key, value)) return false;
    if (key == "journal") {
      journal.copies.push_back(value);
    } else if (key == "target") {
      journal.entries.push_back({value, "", ""});
    } else if (key == "backup" && !journal.entries.empty()) {
      journal.entries.back().backup = value;
    } else if (key == "temporary" && !journal.entries.empty()) {
      journal.entries.back().temporary = value;
    } else {
      return false;
    }
  }
  return !journal.copies.empty() && !journal.entries.empty();
}

// A small file of autorig's own, read without following a link; false when it is not there.
bool read_own_file(const fs::path& path, std::string& text) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size < (1 << 20);
  text.clear();
  char buffer[4096];
  ssize_t got;
  while (ok && (got = ::read(fd, buffer, sizeof buffer)) != 0) {
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) ok = false;
    if (got > 0) text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return ok;
}

// Puts back what a commit replaced, whichever of its renames were done: the previous files from
// their backups, and no file where there was none. Then removes its temporaries and journals.
// Doing it again changes nothing, so a recovery that is itself interrupted is simply redone.
void roll_back(const Journal& journal) {
  for (const JournalEntry& e : journal.entries) {
    if (e.backup.empty()) {
      ::unlink(e.target.c_str());
    } else if (::access(e.backup.c_str(), F_OK) == 0) {
      ::rename(e.backup.c_str(), e.target.c_str());
      ::unlink(e.backup.c_str());  // a rename between two links of one file leaves both
    }
    ::unlink(e.temporary.c_str());
  }
  for (const std::string& copy : journal.copies) ::unlink(copy.c_str());
}

// Rolls back the commit of the journal at `path` when its process is gone: under the locks of
// every folder it touches, which a living committer would hold.
void roll_back_journal(const fs::path& path) {
  std::string text, again;
  Journal journal;
  if (!read_own_file(path, text) || !parse_journal(text, journal)) return;
  std::vector<fs::path> folders{path.parent_path()};
  for (const std::string& copy : journal.copies) folders.push_back(fs::path(copy).parent_path());
  for (const JournalEntry& e : journal.entries) folders.push_back(fs::path(e.target).parent_path());
  FolderLocks locks(folders);
  if (!locks.all_held() || !read_own_file(path, again) || again != text) return;
  SignalsHeld held;
  roll_back(journal);
}

// ---- stale temporaries ------------------------------------------------------------------------

// A temporary whose process has died for longer than a moment, or that is older than this
// whatever its pid says (a process of another pid namespace writing the same folder keeps it
// locked anyway).
constexpr std::time_t stale_seconds = 60;

bool process_alive(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// Removes the temporary at `path` when no process holds its lock and its writer is gone.
void remove_if_stale(const fs::path& path, long pid) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return;
  struct stat st {
  }, now{};
  bool stale = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (stale && process_alive(pid)) stale = std::time(nullptr) - st.st_mtime > stale_seconds;
  if (stale && ::lstat(path.c_str(), &now) == 0 && now.st_dev == st.st_dev &&
      now.st_ino == st.st_ino)
    ::unlink(path.c_str());
  ::close(fd);
}

// ---- inputs read ------------------------------------------------------------------------------

struct InputRead {
  dev_t device;
  ino_t inode;
  std::string path;
};
std::mutex inputs_mutex;
std::vector<InputRead> inputs_read;

// The input read that is the file `st` describes; nullptr when none. inputs_mutex is held.
const InputRead* find_input(const struct stat& st) {
  for (const InputRead& r : inputs_read)
    if (r.device == st.st_dev && r.inode == st.st_ino) return &r;
  return nullptr;
}

// Remembers that `path`, the file `st` describes (the one opened), was read.
void remember_input(const std::string& path, const struct stat& st) {
  std::lock_guard<std::mutex> lock(inputs_mutex);
  if (!find_input(st)) inputs_read.push_back({st.st_dev, st.st_ino, path});
}

// ---- test-only hooks --------------------------------------------------------------------------
// TEST ONLY (the CLI tests set them; nothing else should): with AUTORIG_TEST_KILL_AFTER_RENAMES=N
// a commit kills its own process (SIGKILL, as `kill -9` would) once N of its targets are renamed
// into place, and with AUTORIG_TEST_STOP_AFTER_RENAMES=N it stops it there (SIGSTOP) until a
// SIGCONT; N = -1 stops it once everything is staged, before the commit begins. They let a test
// reach every step of a commit with a real process.

int hook_setting(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return -2;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  return *end == '\0' && n >= -1 && n < 1000000 ? static_cast<int>(n) : -2;
}

void test_hook(int renames) {
  static const int kill_at = hook_setting("AUTORIG_TEST_KILL_AFTER_RENAMES");
  static const int stop_at = hook_setting("AUTORIG_TEST_STOP_AFTER_RENAMES");
  if (renames == kill_at) ::raise(SIGKILL);
  if (renames == stop_at) ::raise(SIGSTOP);
}

std::string system_error() {
  return std::strerror(errno);
}

}  // namespace

// ---- reading ----------------------------------------------------------------------------------

void require_regular_file(const std::string& path) {
  check_path_length(path);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw Error(path, "", "cannot open the file: it does not exist");
  if (!fs::is_regular_file(status))
    throw Error(path, "", "cannot open the file: it is not a regular file");
}

std::string read_file(const std::string& path) {
  require_regular_file(path);
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(path, "", "cannot open the file for reading");
  // The file opened, which is the one read and remembered (the path may have changed since).
  struct stat st {};
  const bool known = ::fstat(::fileno(file), &st) == 0;
  if (known) remember_input(path, st);
  const auto size = known ? static_cast<std::uintmax_t>(st.st_size) : 0;
  std::string bytes;
  try {
    if (known) bytes.reserve(size);
    char buffer[1 << 16];
    std::size_t got;
    while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.append(buffer, got);
  } catch (const std::exception&) {  // std::bad_alloc or std::length_error: no memory for it
    std::fclose(file);
    throw Error(path, "",
                "cannot read the file: it is too large to hold in memory" +
                    (known ? " (" + std::to_string(size) + " bytes)" : std::string()));
  }
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw Error(path, "", "cannot read the whole file");
  return bytes;
}

std::string input_read_as(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  std::lock_guard<std::mutex> lock(inputs_mutex);
  const InputRead* read = find_input(st);
  return read ? read->path : "";
}

// ---- StagedFile -------------------------------------------------------------------------------

namespace file_io_detail {

int create_new_file(const std::string& path) {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
}

}  // namespace file_io_detail

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  const fs::path target(path_);
  if (target.filename().empty()) throw OutputError(path_, "", "not a file name");
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec)
    throw OutputError(
        path_, "",
        "cannot create the folder " + target.parent_path().string() + ": " + ec.message());
  tidy_folder_once(fs::absolute(target, ec).parent_path().string());
  open_temporary();
}

StagedFile::StagedFile(std::string path, Quiet) : path_(std::move(path)) {
  open_temporary();
}

void StagedFile::open_temporary() {
  install_signal_handlers();
  const fs::path target(path_);
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    // Hidden and beside the target, so the rename stays on one file system. Whatever is already
    // at that name (a planted symlink) makes create_new_file fail, and a new name is drawn.
    temp_ = (target.parent_path() / hidden_name(target, new_tag(), ".tmp")).string();
    fd = file_io_detail::create_new_file(temp_);
    if (fd < 0 && (errno != EEXIST || attempt == 10)) {
      const std::string why = system_error();
      temp_.clear();
      throw OutputError(path_, "", "cannot create a temporary file beside it: " + why);
    }
  }
  std::error_code ec;
  slot_ = register_temporary(fs::absolute(temp_, ec).string());
  lock_ = fd;
  ::flock(lock_, LOCK_EX);  // never waits: the file is new; tells other runs it is in use
  const int write_fd = ::dup(lock_);
  if (write_fd >= 0) file_ = ::fdopen(write_fd, "wb");
  if (!file_) {
    if (write_fd >= 0) ::close(write_fd);
    throw OutputError(path_, "", "cannot open the file for writing");
  }
}

StagedFile::~StagedFile() {
  if (file_) std::fclose(file_);
  if (!placed_ && !temp_.empty()) ::unlink(temp_.c_str());
  unregister_temporary(slot_);
  if (lock_ >= 0) ::close(lock_);
}

void StagedFile::placed() {
  placed_ = true;
  unregister_temporary(slot_);
  if (lock_ >= 0) ::close(lock_);
  lock_ = -1;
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
  commit_together({this});
}

// ---- commits ----------------------------------------------------------------------------------

// One commit_together: the steps in order, each undone by roll_back when a later one fails.
class Commit {
 public:
  explicit Commit(const std::vector<StagedFile*>& files) : files_(files) {}

  void run() {
    for (StagedFile* f : files_) {
      std::error_code ec;
      if (fs::is_directory(f->path_, ec))
        throw OutputError(f->path_, "", "is a folder, not a file");
    }
    const std::vector<fs::path> folders = target_folders();
    test_hook(-1);
    // A signal while this waits for another process's commit ends the run at once.
    const std::unique_ptr<FolderLocks> locks = lock_for_commit(folders);
    SignalsHeld held;
    if (files_.size() > 1) {  // one file needs no journal: its rename is all or nothing
      write_journals(folders);
      keep_backups();
    }
    for (std::size_t i = 0; i < files_.size(); ++i) {
      test_hook(static_cast<int>(i));
      rename_into_place(i);
    }
    test_hook(static_cast<int>(files_.size()));
    // The commit point: once the last journal is gone, the new set stands.
    for (const std::string& copy : journal_.copies) ::unlink(copy.c_str());
    for (const JournalEntry& e : journal_.entries)
      if (!e.backup.empty()) ::unlink(e.backup.c_str());
  }

 private:
  // The folders of the targets, each once (by device and inode, as FolderLocks takes them).
  std::vector<fs::path> target_folders() const {
    std::vector<fs::path> folders;
    std::set<std::pair<dev_t, ino_t>> seen;
    std::set<std::string> seen_names;  // a folder that cannot be looked at: by its name
    for (StagedFile* f : files_) {
      std::error_code ec;
      fs::path folder = fs::absolute(f->path_, ec).parent_path();
      struct stat st {};
      const bool is_new = ::stat(folder.c_str(), &st) == 0
                              ? seen.emplace(st.st_dev, st.st_ino).second
                              : seen_names.insert(folder.lexically_normal().string()).second;
      if (is_new) folders.push_back(std::move(folder));
    }
    return folders;
  }

  // The locks of `folders` (each once), with every journal a dead process left in them rolled back
  // first: a journal there under the locks cannot be a living commit's.
  static std::unique_ptr<FolderLocks> lock_for_commit(const std::vector<fs::path>& folders) {
    for (int round = 0;; ++round) {
      auto locks = std::make_unique<FolderLocks>(folders);
      if (!locks->all_held() || round == 4) return locks;
      std::vector<fs::path> stale;
      for (const fs::path& folder : folders)
        for (const auto& [path, own] : own_files(folder, {Kind::journal})) stale.push_back(path);
      if (stale.empty()) return locks;
      locks.reset();
      for (const fs::path& journal : stale) roll_back_journal(journal);
    }
  }

  // `folders`: the targets' folders, each once.
  void write_journals(const std::vector<fs::path>& folders) {
    const std::string tag = new_tag();
    for (const fs::path& folder : folders)
      journal_.copies.push_back((folder / (tag + ".journal")).string());
    for (std::size_t i = 0; i < files_.size(); ++i) {
      std::error_code ec;
      const fs::path target = fs::absolute(files_[i]->path_, ec);
      struct stat st {};
      const bool existed = ::lstat(target.c_str(), &st) == 0;
      journal_.entries.push_back(
          {target.string(),
           existed
               ? (target.parent_path() / hidden_name(target, tag, "." + std::to_string(i) + ".bak"))
                     .string()
               : "",
           fs::absolute(files_[i]->temp_, ec).string()});
    }
    const std::string text = journal_text(journal_);
    for (std::size_t i = 0; i < journal_.copies.size(); ++i) {
      try {
        StagedFile copy(journal_.copies[i], StagedFile::Quiet{});
        copy.write(text);
        copy.close();
        if (::rename(copy.temp_.c_str(), journal_.copies[i].c_str()) != 0)
          throw OutputError(journal_.copies[i], "",
                            "cannot write the commit journal: " + system_error());
        copy.placed();
      } catch (...) {
        for (std::size_t j = 0; j < i; ++j) ::unlink(journal_.copies[j].c_str());
        throw;
      }
    }
  }

  // Each previous file gets a second name (a hard link; a copy where the file system has no
  // links) that the rename over it leaves in place.
  void keep_backups() {
    for (const JournalEntry& e : journal_.entries) {
      if (e.backup.empty()) continue;
      if (::link(e.target.c_str(), e.backup.c_str()) == 0) continue;
      std::error_code ec;
      if (errno != EEXIST && fs::copy_file(e.target, e.backup, ec) && !ec) continue;
      const std::string why = errno != EEXIST && ec ? ec.message() : system_error();
      roll_back(journal_);
      throw OutputError(e.target, "", "cannot keep the previous file while replacing it: " + why);
    }
  }

  void rename_into_place(std::size_t i) {
    StagedFile& f = *files_[i];
    if (::rename(f.temp_.c_str(), f.path_.c_str()) != 0) {
      const std::string why = system_error();
      if (!journal_.entries.empty()) roll_back(journal_);  // every output back as it was
      throw OutputError(f.path_, "", "cannot move the finished file into place: " + why);
    }
    f.placed();
  }

  const std::vector<StagedFile*>& files_;
  Journal journal_;
};

void commit_together(const std::vector<StagedFile*>& files) {
  for (StagedFile* f : files) f->close();
  if (!files.empty()) Commit(files).run();
}

void recover_interrupted_writes(const std::string& folder_name) {
  std::error_code ec;
  const fs::path folder = fs::absolute(folder_name.empty() ? "." : folder_name, ec);
  for (const auto& [journal, own] : own_files(folder, {Kind::journal})) roll_back_journal(journal);
  const FolderLocks lock({folder});
  if (!lock.all_held()) return;
  // Under the lock no commit is under way here: a backup without its journal is left over from a
  // commit that was done (or rolled back) when its process died.
  for (const auto& [path, own] : own_files(folder, {Kind::backup, Kind::temporary})) {
    if (own.kind == Kind::temporary)
      remove_if_stale(path, own.pid);
    else if (!fs::exists(folder / (own.tag + ".journal"), ec))
      ::unlink(path.c_str());
  }
}

void tidy_folder_once(const std::string& folder_name) {
  static std::mutex mutex;
  static std::set<std::string> done;
  std::error_code ec;
  // One spelling per folder: absolute, its links resolved, no "." or "..", no trailing '/'.
  fs::path key = fs::absolute(folder_name.empty() ? "." : folder_name, ec);
  const fs::path resolved = fs::weakly_canonical(key, ec);
  key = ec ? key.lexically_normal() : resolved;
  if (!key.has_filename() && key.has_relative_path()) key = key.parent_path();
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!done.insert(key.string()).second) return;
  }
  recover_interrupted_writes(folder_name);
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  StagedFile file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace autorig
