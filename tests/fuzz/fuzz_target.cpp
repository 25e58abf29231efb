// One libFuzzer target: the reader named by AUTORIG_FUZZ_READER (tests/fuzz/CMakeLists.txt
// compiles this file once per reader, with -fsanitize=fuzzer, when AUTORIG_FUZZ is on).
#include <cstddef>
#include <cstdint>

#include "fuzz_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  autorig::fuzz::run_reader(AUTORIG_FUZZ_READER, data, size);
  return 0;
}
