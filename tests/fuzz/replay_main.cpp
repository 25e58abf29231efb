// The fuzz targets without libFuzzer (the normal and sanitizer builds, and CI): runs one reader on
// every file given, or on every file of every folder given (the seed corpus and the regressions),
// and fails on the first finding. Each input has a time limit (a hang is a finding) and the process
// a memory limit (an allocation far bigger than any of these small inputs warrants is a finding).
//
//   fuzz_replay READER [--seconds N] PATH...
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_readers.h"

// AddressSanitizer: GCC says so with __SANITIZE_ADDRESS__, clang (14) only through __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define AUTORIG_FUZZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AUTORIG_FUZZ_ASAN 1
#endif
#endif

#if defined(AUTORIG_FUZZ_ASAN)
// Under AddressSanitizer the address-space limit below cannot be used (the shadow memory needs
// terabytes of it); the allocator's own ceiling reports an over-sized allocation instead.
extern "C" const char* __asan_default_options() {
  return "max_allocation_size_mb=1024";
}
#endif

namespace {

namespace fs = std::filesystem;

char current_input[4096] = "";

void on_alarm(int) {
  const char head[] = "fuzz replay: FINDING: a hang (over the time limit) on ";
  [[maybe_unused]] ssize_t n = write(STDERR_FILENO, head, sizeof head - 1);
  n = write(STDERR_FILENO, current_input, std::strlen(current_input));
  n = write(STDERR_FILENO, "\n", 1);
  _exit(1);
}

std::vector<fs::path> inputs_of(const std::vector<std::string>& paths) {
  std::vector<fs::path> inputs;
  for (const std::string& p : paths) {
    if (!fs::is_directory(p)) {
      inputs.emplace_back(p);
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(p))
      if (entry.is_regular_file() && entry.path().filename() != "README.md")
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    inputs.insert(inputs.end(), files.begin(), files.end());
  }
  return inputs;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: fuzz_replay READER [--seconds N] PATH...\n  READER:";
    for (const std::string& name : autorig::fuzz::reader_names()) std::cerr << " " << name;
    std::cerr << "\n";
    return 1;
  }
  const std::string reader = argv[1];
  unsigned seconds = 10;
  std::vector<std::string> paths;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--seconds" && i + 1 < argc)
      seconds = static_cast<unsigned>(std::stoul(argv[++i]));
    else
      paths.emplace_back(argv[i]);
  }
#if !defined(AUTORIG_FUZZ_ASAN)
  const rlim_t limit = rlim_t{4} << 30;  // 4 GiB of address space
  const rlimit address_space{limit, limit};
  setrlimit(RLIMIT_AS, &address_space);
#endif
  std::signal(SIGALRM, on_alarm);
  const std::vector<fs::path> inputs = inputs_of(paths);
  if (inputs.empty()) {
    std::cerr << "fuzz replay: no inputs in the paths given\n";
    return 1;
  }
  for (const fs::path& input : inputs) {
    std::ifstream in(input, std::ios::binary);
    if (!in) {
      std::cerr << "fuzz replay: cannot read " << input << "\n";
      return 1;
    }
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::snprintf(current_input, sizeof current_input, "%s", input.c_str());
    std::cout << input.filename().string() << ": " << std::flush;  // named before a crash
    alarm(seconds);
    const autorig::fuzz::Outcome outcome = autorig::fuzz::run_reader(
        reader, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    alarm(0);
    std::cout << (outcome.input_error ? "input error: " + outcome.message : "read") << std::endl;
  }
  std::cout << "fuzz replay " << reader << ": " << inputs.size() << " inputs, no finding\n";
  return 0;
}
