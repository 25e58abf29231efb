#include "fuzz_readers.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <typeinfo>

#include "framework/builder.h"
#include "framework/error.h"
#include "framework/rig_template.h"
#include "skinning/overrides.h"
#include "skinning/pipeline.h"
#include "skinning/shells.h"

namespace autorig::fuzz {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void finding(std::string_view reader, const std::string& what) {
  std::fprintf(stderr, "fuzz %.*s: FINDING: %s\n", static_cast<int>(reader.size()), reader.data(),
               what.c_str());
  std::fflush(stderr);
  std::abort();
}

// This process's own folder under the build folder (libFuzzer's -fork and -jobs run several), made
// on first use and removed at exit. It holds biped.json, for templates that extend it.
const fs::path& work_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::path(AUTORIG_FUZZ_WORK_DIR) / std::to_string(getpid());
    fs::create_directories(d);
    fs::copy_file(std::string(AUTORIG_SOURCE_DIR) + "/configs/biped.json", d / "biped.json",
                  fs::copy_options::overwrite_existing);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(work_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

// The bytes as a file named input.EXTENSION (the readers take paths and pick formats by extension).
std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const fs::path path = work_dir() / ("input." + extension);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) finding("harness", "cannot write " + path.string());
  return path.string();
}

const std::string kConfigs = std::string(AUTORIG_SOURCE_DIR) + "/configs/";

// The rig and mesh the overrides are applied to: the biped with its guides, the pieces fixture.
const Rig& biped() {
  static const Rig rig = load_rig(kConfigs + "biped.json", kConfigs + "biped.guides.json");
  return rig;
}

const Mesh& pieces() {
  static const Mesh mesh = [] {
    std::vector<std::string> warnings;
    return read_input_mesh(std::string(AUTORIG_SOURCE_DIR) + "/tests/data/meshes/pieces.obj",
                           warnings);
  }();
  return mesh;
}

// A mesh as `autorig shells` reads it: the reader (read_mesh's checks included), then its shells.
void read_mesh_file(const std::string& path) {
  std::vector<std::string> warnings;
  const Mesh mesh = read_input_mesh(path, warnings);
  find_shells(mesh);
}

using Reader = std::function<void(const std::string& path)>;

struct Entry {
  std::string extension;
  Reader read;
};

const std::map<std::string, Entry, std::less<>>& readers() {
  static const std::map<std::string, Entry, std::less<>> table = {
      {"template", {"json", [](const std::string& p) { build_rig(load_template(p)); }}},
      {"guides",
       {"guides.json",
        [](const std::string& p) {
          static const RigTemplate biped_template = load_template(kConfigs + "biped.json");
          const GuideFile guides = load_guides(p);
          build_rig(biped_template, &guides);
        }}},
      {"overrides",
       {"json",
        [](const std::string& p) {
          const OverrideSet overrides = load_overrides(p);
          RigidSkinOptions options;
          options.strategy = "nearest_center";
          rigid_skin(pieces(), biped(), options, &overrides);
        }}},
      {"obj", {"obj", read_mesh_file}},
      {"ply", {"ply", read_mesh_file}},
      {"off", {"off", read_mesh_file}},
      {"stl", {"stl", read_mesh_file}},
      {"gltf", {"gltf", [](const std::string& p) { read_skinned_file(p); }}},
      {"glb", {"glb", [](const std::string& p) { read_skinned_file(p); }}},
      {"fbx", {"fbx", [](const std::string& p) { read_skinned_file(p); }}},
  };
  return table;
}

}  // namespace

std::vector<std::string> reader_names() {
  std::vector<std::string> names;
  for (const auto& [name, entry] : readers()) names.push_back(name);
  return names;
}

Outcome run_reader(std::string_view name, const std::uint8_t* data, std::size_t size) {
  const auto found = readers().find(name);
  if (found == readers().end()) finding(name, "no such reader");
  const std::string path = input_file(data, size, found->second.extension);
  try {
    found->second.read(path);
    return {};
  } catch (const OutputError& e) {
    finding(name, std::string("an output error from a reader: ") + e.what());
  } catch (const Error& e) {
    return {true, e.what()};
  } catch (const std::exception& e) {
    finding(name, std::string("not an input error (") + typeid(e).name() + "): " + e.what());
  } catch (...) {
    finding(name, "an exception that is not a std::exception");
  }
}

}  // namespace autorig::fuzz
