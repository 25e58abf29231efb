// The fuzz harness's readers (tests/fuzz/README.md): each takes the bytes of one input file and
// calls the library entry point the CLI uses for that kind of file. An autorig::Error is the
// expected outcome of a bad input; anything else (another exception, a crash, a sanitizer report,
// a hang, an allocation far bigger than the input) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace autorig::fuzz {

// The readers' names: template, guides, overrides, obj, ply, off, stl, gltf, glb, fbx.
std::vector<std::string> reader_names();

// What one input gave.
struct Outcome {
  bool input_error = false;  // an autorig::Error (its sentence in `message`); false: read fine
  std::string message;
};

// Runs reader `name` on the bytes. A finding prints what it was (naming the reader) on stderr and
// aborts, so libFuzzer and the replay both stop on it. An unknown name aborts too.
Outcome run_reader(std::string_view name, const std::uint8_t* data, std::size_t size);

}  // namespace autorig::fuzz
