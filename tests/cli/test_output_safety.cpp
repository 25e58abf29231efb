// What the writing subcommands do with their outputs, tried with real `autorig` processes: an
// output that is one of the inputs or a folder is a usage error; outputs are the same bytes run to
// run; a run killed with SIGKILL at any step of its commit leaves (once the next run has tidied
// the folder) the old outputs, all of them, and no temporary; SIGINT, SIGTERM and SIGHUP remove
// the temporaries; two runs writing the same outputs at once leave one run's set whole. The kill
// and stop points come from the test-only hooks AUTORIG_TEST_KILL_AFTER_RENAMES and
// AUTORIG_TEST_STOP_AFTER_RENAMES (framework/file_io.cpp).
#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string brachur_template() {
  return source_path("configs/brachur.json").string();
}
std::string brachur_guides() {
  return source_path("configs/brachur.guides.json").string();
}

// Two cubes (8 vertices, 6 quads each) around Brachur's spine and left knee, moved by `shift`
// along X so that two meshes give two different sets of outputs.
std::string two_cubes_obj(float shift) {
  const float boxes[2][6] = {{-3, 113, -7, 3, 122, 1}, {10, 15, -3, 16, 55, 3}};
  std::string out = "o cubes\n";
  for (const auto& b : boxes)
    for (int corner = 0; corner < 8; ++corner)
      out += "v " + std::to_string(((corner & 1) ? b[3] : b[0]) + shift) + " " +
             std::to_string((corner & 2) ? b[4] : b[1]) + " " +
             std::to_string((corner & 4) ? b[5] : b[2]) + "\n";
  static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int cube = 0; cube < 2; ++cube)
    for (const auto& f : faces)
      out += "f " + std::to_string(f[0] + 1 + 8 * cube) + " " +
             std::to_string(f[1] + 1 + 8 * cube) + " " + std::to_string(f[2] + 1 + 8 * cube) + " " +
             std::to_string(f[3] + 1 + 8 * cube) + "\n";
  return out;
}

// autorig's own leftovers in `dir`: temporaries, journals, backups (".NAME.autorig-...").
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".autorig-") != std::string::npos) out.push_back(name);
  }
  return out;
}

// ---- an autorig process of our own, to stop, signal and wait for -----------------------------

struct Child {
  pid_t pid = -1;
};

// Starts autorig with `args`, `env` added to the environment, stdout and stderr into files in
// `dir` named after `tag`. The signals a test sends get their default action in the child, whatever
// the test runner ignores.
Child spawn(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
            const fs::path& dir, const std::string& tag) {
  const std::string out = (dir / (tag + ".stdout")).string(),
                    err = (dir / (tag + ".stderr")).string();
  std::vector<std::string> argv_strings{AUTORIG_CLI};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  Child child;
  child.pid = ::fork();
  if (child.pid == 0) {
    for (const auto& [name, value] : env) ::setenv(name.c_str(), value.c_str(), 1);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) ::signal(s, SIG_DFL);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return child;
}

// Waits until the child stops (true) or ends (false, `status` set); `status` as waitpid gives it.
bool wait_stopped(const Child& child, int& status) {
  while (::waitpid(child.pid, &status, WUNTRACED) < 0)
    if (errno != EINTR) return false;
  return WIFSTOPPED(status);
}

int wait_end(const Child& child) {
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return status;
}

// Whether the child has ended within `seconds` (then `status` is set).
bool ended_within(const Child& child, double seconds, int& status) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (::waitpid(child.pid, &status, WNOHANG) == child.pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// `autorig rig` on Brachur and a mesh, writing a .glb, a report and a skeleton into `dir`.
std::vector<std::string> rig_args(const fs::path& dir, const std::string& mesh) {
  return {"rig",        brachur_template(),
          "--guides",   brachur_guides(),
          "--mesh",     (dir / mesh).string(),
          "-o",         (dir / "out.glb").string(),
          "--report",   (dir / "out.report.json").string(),
          "--skeleton", (dir / "out.skeleton.json").string()};
}
const std::vector<std::string> rig_outputs{"out.glb", "out.report.json", "out.skeleton.json"};

std::map<std::string, std::string> read_outputs(const fs::path& dir) {
  std::map<std::string, std::string> bytes;
  for (const std::string& name : rig_outputs) bytes[name] = read_file(dir / name);
  return bytes;
}

void write_old_outputs(const fs::path& dir) {
  for (const std::string& name : rig_outputs) write_bytes(dir / name, "the user's old " + name);
}

// ---- item 4: an output that is an input, an output that is a folder ---------------------------

TEST(OutputPaths, BuildRefusesToWriteOverItsOwnTemplateOrGuides) {
  const fs::path dir = fresh_test_dir();
  fs::copy_file(brachur_template(), dir / "t.json");
  fs::copy_file(source_path("configs/biped.json"), dir / "biped.json");  // which t.json extends
  fs::copy_file(brachur_guides(), dir / "g.json");
  fs::create_symlink(dir / "t.json", dir / "t_symlink.json");
  fs::create_hard_link(dir / "t.json", dir / "t_hardlink.json");
  const std::string before = read_file(dir / "t.json"), guides_before = read_file(dir / "g.json");
  const std::string t = (dir / "t.json").string(), g = (dir / "g.json").string();
  for (const std::string& out :
       {t, (dir / "." / "t.json").string(), (dir / "t_symlink.json").string(),
        (dir / "t_hardlink.json").string()}) {
    CliRun run = run_cli({"build", t, "--guides", g, "-o", out}, dir);
    EXPECT_EQ(run.exit_code, 1) << out << ": " << run.err;
    EXPECT_NE(run.err.find("--output '" + out + "' is the same file as the input TEMPLATE '" + t),
              std::string::npos)
        << run.err;
  }
  CliRun run = run_cli({"build", t, "--guides", g, "-o", g}, dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("the input --guides '" + g + "'"), std::string::npos) << run.err;
  EXPECT_EQ(read_file(dir / "t.json"), before);
  EXPECT_EQ(read_file(dir / "g.json"), guides_before);
  EXPECT_TRUE(fs::is_symlink(dir / "t_symlink.json"));
}

TEST(OutputPaths, AnOutputThatATemplateExtendsIsRefused) {
  const fs::path dir = fresh_test_dir();
  fs::copy_file(source_path("configs/biped.json"), dir / "base.json");
  write_bytes(dir / "child.json", R"({"name": "child", "extends": "base.json"})");
  const std::string before = read_file(dir / "base.json");
  CliRun run = run_cli(
      {"build", (dir / "child.json").string(), "--guides",
       source_path("configs/biped.guides.json").string(), "-o", (dir / "base.json").string()},
      dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("that this run read as an input"), std::string::npos) << run.err;
  EXPECT_EQ(read_file(dir / "base.json"), before);
}

TEST(OutputPaths, RigAndSkinRefuseAnOutputThatIsAnInput) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "mesh.obj", two_cubes_obj(0));
  write_bytes(dir / "overrides.json", R"({"format": "autorig-overrides", "overrides": []})");
  fs::copy_file(brachur_template(), dir / "t.json");
  fs::copy_file(source_path("configs/biped.json"), dir / "biped.json");  // which t.json extends
  ASSERT_EQ(run_cli({"rig", (dir / "t.json").string(), "--guides", brachur_guides(), "--mesh",
                     (dir / "mesh.obj").string(), "-o", (dir / "in.glb").string(), "--skeleton",
                     (dir / "skeleton.json").string()},
                    dir)
                .exit_code,
            0);
  const std::string t = (dir / "t.json").string(), mesh = (dir / "mesh.obj").string();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases{
      {{"rig", t, "--mesh", mesh, "-o", (dir / "x.glb").string(), "--skeleton", t},
       "--skeleton '" + t + "' is the same file as the input TEMPLATE"},
      {{"rig", t, "--mesh", mesh, "-o", (dir / "x.glb").string(), "--report",
        (dir / "overrides.json").string(), "--overrides", (dir / "overrides.json").string()},
       "is the same file as the input --overrides"},
      {{"skin", "--rig", (dir / "skeleton.json").string(), "--mesh", mesh, "-o",
        (dir / "skeleton.json").string()},
       "is the same file as the input --rig"},
      {{"skin", (dir / "in.glb").string(), "-o", (dir / "in.glb").string()},
       "is the same file as the input IN"},
      {{"skin", "--rig", t, "--mesh", (dir / "in.glb").string(), "-o", (dir / "in.glb").string()},
       "is the same file as the input --mesh"},
      {{"rig", t, "--mesh", mesh, "-o", (dir / "same.json").string(), "--skeleton",
        (dir / "same.json").string()},
       "are the same file; give each output its own"},
  };
  std::map<std::string, std::string> before;
  for (const char* name : {"t.json", "mesh.obj", "overrides.json", "in.glb", "skeleton.json"})
    before[name] = read_file(dir / name);
  for (const Case& c : cases) {
    CliRun run = run_cli(c.args, dir);
    EXPECT_EQ(run.exit_code, 1) << c.args[0] << " " << c.message << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << run.err;
  }
  for (const auto& [name, bytes] : before) EXPECT_EQ(read_file(dir / name), bytes) << name;
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
  EXPECT_FALSE(fs::exists(dir / "same.json"));
}

TEST(OutputPaths, AFolderGivenAsAnOutputIsAUsageError) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "mesh.obj", two_cubes_obj(0));
  fs::create_directories(dir / "folder.json");
  const std::string folder = (dir / "folder.json").string();
  const std::vector<std::vector<std::string>> commands{
      {"build", brachur_template(), "-o", folder},
      {"build", brachur_template(), "-o", (dir / "new_folder").string() + "/"},
      {"schema", "-o", folder},
      {"rig", brachur_template(), "--mesh", (dir / "mesh.obj").string(), "-o",
       (dir / "x.glb").string(), "--report", folder},
      {"skin", "--rig", brachur_template(), "--mesh", (dir / "mesh.obj").string(), "-o", folder},
  };
  for (const auto& args : commands) {
    CliRun run = run_cli(args, dir);
    EXPECT_EQ(run.exit_code, 1) << args[0] << ": " << run.err;
    EXPECT_NE(run.err.find("is a folder; give the path of the file to write"), std::string::npos)
        << run.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
  EXPECT_FALSE(fs::exists(dir / "new_folder"));
}

// ---- outputs: the same bytes every run --------------------------------------------------------

TEST(OutputBytes, TwoRunsWriteTheSameBytes) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "mesh.obj", two_cubes_obj(0));
  std::map<std::string, std::string> first;
  for (const char* run_dir : {"a", "b"}) {
    fs::create_directories(dir / run_dir);
    std::vector<std::string> args = rig_args(dir, "mesh.obj");
    for (std::string& a : args)
      if (a.starts_with((dir / "out").string()))
        a = (dir / run_dir / fs::path(a).filename()).string();
    CliRun run = run_cli(args, dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    // The same input re-skinned by skin, the report naming it: the same bytes too.
    CliRun skin = run_cli(
        {"skin", (dir / "a" / "out.glb").string(), "-o", (dir / run_dir / "reskinned.glb").string(),
         "--report", (dir / run_dir / "reskinned.report.json").string()},
        dir);
    ASSERT_EQ(skin.exit_code, 0) << skin.err;
    std::map<std::string, std::string> bytes = read_outputs(dir / run_dir);
    for (const char* name : {"reskinned.glb", "reskinned.report.json"})
      bytes[name] = read_file(dir / run_dir / name);
    if (first.empty()) {
      first = bytes;
      continue;
    }
    for (const auto& [name, b] : bytes) {
      EXPECT_FALSE(b.empty()) << name;
      EXPECT_TRUE(b == first[name]) << name << " differs between two runs";
    }
  }
}

// ---- a run killed mid-commit ------------------------------------------------------------------

class KilledMidCommit : public ::testing::TestWithParam<int> {};

// Runs `rig` on mesh.obj in `dir`, killed (SIGKILL) by the hook after `renames` renames; whether it
// died so.
bool rig_killed_after(const fs::path& dir, int renames) {
  Child child = spawn(rig_args(dir, "mesh.obj"),
                      {{"AUTORIG_TEST_KILL_AFTER_RENAMES", std::to_string(renames)}}, dir, "rig");
  const int status = wait_end(child);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

// Killed (SIGKILL) after 0, 1, 2 or all 3 renames: the journal is there, and the next run that
// writes in the folder puts every old output back before it does anything, then leaves no
// temporary, backup or journal.
TEST_P(KilledMidCommit, LeavesTheOldOutputsAllOfThem) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "mesh.obj", two_cubes_obj(0));
  write_old_outputs(dir);
  const auto old = read_outputs(dir);
  ASSERT_TRUE(rig_killed_after(dir, GetParam()))
      << "not killed at the commit: " << read_file(dir / "rig.stderr");
  bool journal = false;
  for (const std::string& name : leftovers(dir)) journal |= name.ends_with(".journal");
  EXPECT_TRUE(journal) << "the commit leaves its journal until its last rename is done";

  CliRun next = run_cli({"build", brachur_template(), "--guides", brachur_guides(), "-o",
                         (dir / "other.json").string()},
                        dir);
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(read_outputs(dir), old);
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir).front();

  // And the same command, run again, writes the new set whole.
  CliRun again = run_cli(rig_args(dir, "mesh.obj"), dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const auto& [name, bytes] : read_outputs(dir)) EXPECT_NE(bytes, old.at(name)) << name;
  EXPECT_TRUE(leftovers(dir).empty());
}

INSTANTIATE_TEST_SUITE_P(AfterRenames, KilledMidCommit, ::testing::Values(0, 1, 2, 3));

TEST(KilledMidCommit, ANewRunOfTheSameCommandGivesTheNewSetWhole) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "mesh.obj", two_cubes_obj(0));
  ASSERT_EQ(run_cli(rig_args(dir, "mesh.obj"), dir).exit_code, 0);
  const auto clean = read_outputs(dir);
  write_old_outputs(dir);
  ASSERT_TRUE(rig_killed_after(dir, 1)) << read_file(dir / "rig.stderr");
  CliRun again = run_cli(rig_args(dir, "mesh.obj"), dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_outputs(dir), clean);
  EXPECT_TRUE(leftovers(dir).empty());
}

// ---- signals ----------------------------------------------------------------------------------

// A signal sent to the process goes to any of its threads that does not block it (the CLI has more
// than one where OpenBLAS keeps workers); one sent with tgkill goes to its main thread.
enum class SentTo { main_thread, process };

void send(const Child& child, int signal, SentTo to) {
  if (to == SentTo::main_thread)
    ::syscall(SYS_tgkill, child.pid, child.pid, signal);
  else
    ::kill(child.pid, signal);
}

std::string signal_case_name(const ::testing::TestParamInfo<std::tuple<int, SentTo>>& info) {
  const int signal = std::get<0>(info.param);
  const std::string name = signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "SIGHUP";
  return name +
         (std::get<1>(info.param) == SentTo::main_thread ? "_ToTheMainThread" : "_ToTheProcess");
}

class Interrupted : public ::testing::TestWithParam<std::tuple<int, SentTo>> {
 protected:
  // Writes the old outputs and the mesh into `dir_`, starts `rig` stopped by the hook at
  // `stop_at` renames (-1: all staged, none renamed), calls `while_stopped`, then sends the test's
  // signal and lets the process go on. Returns its wait status (-1 when it did not stop).
  template <class WhileStopped>
  int signalled_at(int stop_at, WhileStopped while_stopped) {
    write_bytes(dir_ / "mesh.obj", two_cubes_obj(0));
    write_old_outputs(dir_);
    old_ = read_outputs(dir_);
    Child child =
        spawn(rig_args(dir_, "mesh.obj"),
              {{"AUTORIG_TEST_STOP_AFTER_RENAMES", std::to_string(stop_at)}}, dir_, "rig");
    int status = 0;
    if (!wait_stopped(child, status)) return -1;
    while_stopped();
    send(child, std::get<0>(GetParam()), std::get<1>(GetParam()));
    ::kill(child.pid, SIGCONT);
    return wait_end(child);
  }
  bool died_of_the_signal(int status) const {
    return status != -1 && WIFSIGNALED(status) && WTERMSIG(status) == std::get<0>(GetParam());
  }

  const fs::path dir_ = fresh_test_dir();
  std::map<std::string, std::string> old_;
};

// Stopped once its three outputs are staged (their temporaries written), then sent the signal:
// it dies of it, leaving no temporary and a whole set. Sent to the main thread, which handles it
// before the commit begins, the set is the old one; sent to the process, another thread may take
// it while the main thread has begun the commit, which then finishes: the old set or the new one.
TEST_P(Interrupted, RemovesItsTemporaries) {
  const int status = signalled_at(
      -1, [&] { EXPECT_EQ(leftovers(dir_).size(), 3u) << "three temporaries staged"; });
  ASSERT_NE(status, -1) << "did not stop: " << read_file(dir_ / "rig.stderr");
  EXPECT_TRUE(died_of_the_signal(status)) << status;
  EXPECT_TRUE(leftovers(dir_).empty()) << leftovers(dir_).front();
  const auto now = read_outputs(dir_);
  if (std::get<1>(GetParam()) == SentTo::main_thread || now == old_) {
    EXPECT_EQ(now, old_);
  } else {
    for (const auto& [name, bytes] : now)
      EXPECT_NE(bytes, old_.at(name)) << name << ": a mixed set";
  }
}

// Stopped in the middle of its commit (one of three outputs renamed into place), then sent the
// signal: the commit finishes first, whichever thread takes the signal, and the process then dies
// of it, leaving the new set whole and no temporary, backup or journal.
TEST_P(Interrupted, DuringTheCommitWaitsForItsEnd) {
  const int status = signalled_at(1, [] {});
  ASSERT_NE(status, -1) << "did not stop: " << read_file(dir_ / "rig.stderr");
  EXPECT_TRUE(died_of_the_signal(status)) << status;
  EXPECT_TRUE(leftovers(dir_).empty()) << leftovers(dir_).front();
  for (const auto& [name, bytes] : read_outputs(dir_)) EXPECT_NE(bytes, old_.at(name)) << name;
}

INSTANTIATE_TEST_SUITE_P(BySignal, Interrupted,
                         ::testing::Combine(::testing::Values(SIGINT, SIGTERM, SIGHUP),
                                            ::testing::Values(SentTo::main_thread,
                                                              SentTo::process)),
                         signal_case_name);

TEST(Interrupted, ATemporaryOfADeadRunIsRemovedByTheNextRun) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "mesh.obj", two_cubes_obj(0));
  Child child =
      spawn(rig_args(dir, "mesh.obj"), {{"AUTORIG_TEST_STOP_AFTER_RENAMES", "-1"}}, dir, "rig");
  int status = 0;
  ASSERT_TRUE(wait_stopped(child, status)) << read_file(dir / "rig.stderr");
  ::kill(child.pid, SIGKILL);  // as a kill -9 would: no handler runs
  wait_end(child);
  ASSERT_EQ(leftovers(dir).size(), 3u);
  CliRun next = run_cli({"build", brachur_template(), "--guides", brachur_guides(), "-o",
                         (dir / "other.json").string()},
                        dir);
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir).front();
}

// ---- two runs at once -------------------------------------------------------------------------

// Run A is stopped in the middle of its commit (its .glb renamed, its report not yet); run B, of
// another mesh, starts meanwhile. Whatever the order, the folder ends with one run's three
// outputs, never A's .glb beside B's report.
TEST(TwoRunsAtOnce, LeaveOneRunsOutputsWhole) {
  const fs::path dir = fresh_test_dir();
  write_bytes(dir / "a.obj", two_cubes_obj(0));
  write_bytes(dir / "b.obj", two_cubes_obj(0.5f));
  std::map<std::string, std::map<std::string, std::string>> expected;
  for (const char* mesh : {"a.obj", "b.obj"}) {
    ASSERT_EQ(run_cli(rig_args(dir, mesh), dir).exit_code, 0);
    expected[mesh] = read_outputs(dir);
  }
  ASSERT_NE(expected["a.obj"]["out.glb"], expected["b.obj"]["out.glb"]);
  ASSERT_NE(expected["a.obj"]["out.report.json"], expected["b.obj"]["out.report.json"]);

  Child a = spawn(rig_args(dir, "a.obj"), {{"AUTORIG_TEST_STOP_AFTER_RENAMES", "1"}}, dir, "a");
  int status = 0;
  ASSERT_TRUE(wait_stopped(a, status)) << read_file(dir / "a.stderr");
  Child b = spawn(rig_args(dir, "b.obj"), {}, dir, "b");
  int b_status = 0;
  // B waits for A's commit to end. The window must be long enough for B to run whole: were the
  // folder not locked, B would commit inside it, beside A's half, and the check below would fail.
  const bool b_ended = ended_within(b, 3.0, b_status);
  ::kill(a.pid, SIGCONT);
  status = wait_end(a);
  if (!b_ended) b_status = wait_end(b);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(dir / "a.stderr");
  ASSERT_TRUE(WIFEXITED(b_status) && WEXITSTATUS(b_status) == 0) << read_file(dir / "b.stderr");
  const auto now = read_outputs(dir);
  EXPECT_TRUE(now == expected["a.obj"] || now == expected["b.obj"])
      << "a mix of two runs' outputs: .glb of "
      << (now.at("out.glb") == expected["a.obj"]["out.glb"] ? "A" : "B") << ", report of "
      << (now.at("out.report.json") == expected["a.obj"]["out.report.json"] ? "A" : "B");
  EXPECT_TRUE(leftovers(dir).empty()) << leftovers(dir).front();
}

}  // namespace
}  // namespace autorig::testing
