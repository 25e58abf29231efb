// `autorig shells MESH [--json]`: the shells (connected pieces after welding seam splits) of a
// mesh, as the skinning commands see them: how many, and how their sizes spread (min / median / max
// vertices and a histogram in powers of two). Reads OBJ, PLY, OFF, STL, glTF and FBX.
#include <algorithm>
#include <memory>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/skin_stage.h"
#include "framework/json_file.h"

namespace autorig::cli {
namespace {

struct ShellsArgs {
  std::string mesh_path;
  bool json = false;
};

struct Bucket {
  std::size_t low, high, count;  // sizes in [low, high]
};

// Sizes in power-of-two buckets, from the smallest size's bucket to the largest's.
std::vector<Bucket> histogram(const std::vector<std::size_t>& sorted) {
  std::vector<Bucket> out;
  if (sorted.empty()) return out;
  std::size_t low = 1;
  while (low * 2 <= sorted.front()) low *= 2;
  auto it = sorted.begin();
  while (it != sorted.end()) {
    std::size_t high = low * 2 - 1;
    auto end = std::upper_bound(it, sorted.end(), high);
    out.push_back({low, high, static_cast<std::size_t>(end - it)});
    it = end;
    low *= 2;
  }
  return out;
}

double median(const std::vector<std::size_t>& sorted) {
  const std::size_t n = sorted.size();
  if (n == 0) return 0;
  return n % 2 ? static_cast<double>(sorted[n / 2])
               : 0.5 * static_cast<double>(sorted[n / 2 - 1] + sorted[n / 2]);
}

int run_shells(const ShellsArgs& args) {
  std::vector<std::string> warnings;
  Mesh mesh = read_input_mesh(args.mesh_path, warnings);
  for (const std::string& w : warnings) warn(w);
  Shells shells = find_shells(mesh);

  std::vector<std::size_t> sizes(shells.count());
  for (std::size_t s = 0; s < shells.count(); ++s) sizes[s] = shells.size(s);
  std::sort(sizes.begin(), sizes.end());
  std::size_t welded = 0, loose = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (shells.shell_of[v] < 0)
      ++loose;
    else if (shells.weld[v] == v)
      ++welded;
  }
  std::set<std::uint32_t> objects(mesh.object.begin(), mesh.object.end());
  const std::size_t object_count = std::max<std::size_t>(1, objects.size());
  std::vector<Bucket> buckets = histogram(sizes);

  if (args.json) {
    nlohmann::ordered_json out;
    out["file"] = args.mesh_path;
    out["vertices"] = mesh.vertex_count();
    out["welded_vertices"] = welded;
    out["vertices_in_no_shell"] = loose;
    out["faces"] = mesh.face_count();
    out["objects"] = object_count;
    out["shells"] = shells.count();
    if (!sizes.empty()) {
      out["size"] = {{"min", sizes.front()}, {"median", median(sizes)}, {"max", sizes.back()}};
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const Bucket& b : buckets)
        list.push_back({{"min", b.low}, {"max", b.high}, {"shells", b.count}});
      out["histogram"] = std::move(list);
    }
    print(json_file_text(out));
    return exit_ok;
  }

  std::string out =
      fmt::format("{}: {} shells; {} vertices ({} after welding seams{}), {} faces{}\n",
                  args.mesh_path, shells.count(), mesh.vertex_count(), welded,
                  loose ? fmt::format(", {} in no face", loose) : "", mesh.face_count(),
                  object_count > 1 ? fmt::format(", {} objects", object_count) : "");
  if (sizes.empty()) {
    print(out);
    return exit_ok;
  }
  out += fmt::format("shell size (vertices): min {}, median {}, max {}\n", sizes.front(),
                     median(sizes), sizes.back());
  std::size_t most = 0;
  for (const Bucket& b : buckets) most = std::max(most, b.count);
  const std::string range_width = fmt::format("{}-{}", buckets.back().low, buckets.back().high);
  for (const Bucket& b : buckets) {
    std::size_t bar = most ? (b.count * 40 + most - 1) / most : 0;
    out += fmt::format("  {:>{}}  {:>6}  {}\n", fmt::format("{}-{}", b.low, b.high),
                       range_width.size(), b.count, std::string(bar, '#'));
  }
  print(out);
  return exit_ok;
}

}  // namespace

void add_shells_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ShellsArgs>();
  CLI::App* sub = app.add_subcommand(
      "shells", "Count a mesh's shells (rigid pieces) and show how their sizes spread");
  sub->add_option("MESH", args->mesh_path,
                  "Mesh: OBJ, PLY, OFF, STL, or the skinned meshes of a glTF or FBX")
      ->required();
  sub->add_flag("--json", args->json, "Print a JSON document instead of text");
  sub->callback([args, &action] { action = [args] { return run_shells(*args); }; });
}

}  // namespace autorig::cli
