// bench_smooth: smooth (organic) weights against the artist's and against Blender (a benchmark
// program, not a test). For each skinned .glb of the folders and files given (by default
// ../shared/models/corpus/organic beside the source tree):
//   autorig     `autorig skin IN -o OUT.glb` (default options, or --skin-args) as a child
//               process, timed end to end (best of --repeat); OUT read back and scored as
//               `referee.py deform IN OUT` scores it: the vertex error's mean and 95th percentile
//               (skinning/deform_check.h) and how many rigid shells move right;
//   Blender     Blender 3.4 headless on IN: every mesh's vertex groups cleared, then "Parent with
//               Automatic Weights" (bone heat, timed inside Blender); the script writes each
//               imported vertex's position (in the file's bind space and axes) and its weights by
//               bone, and each of the file's vertices takes the weights of the Blender vertex at
//               its position (the importer may drop or reorder vertices; the k-th of the file's
//               vertices at one position takes the k-th Blender vertex there). Vertices bone heat
//               leaves without weight ("failed to find solution for one or more bones") are scored
//               as the referee scores an unweighted vertex: skinned with no weight, to the origin.
// then one row per model and the issue's targets. Last, a size sweep: one model's triangles each
// cut into n x n (n = 2 is the midpoint subdivision; n chosen to come nearest each of --sizes),
// the skeleton kept, written with autorig's writer (and kept under the build folder for the next
// run), and `autorig skin` timed on each.
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "bench_child.h"
#include "skinning/deform_check.h"
#include "skinning/evaluation.h"
#include "skinning/gltf_io.h"
#include "skinning/shells.h"
#include "skinning/spatial_grid.h"

namespace {

namespace fs = std::filesystem;
using namespace autorig;
using tools::best_child;
using tools::ChildRun;
using tools::file_text;

// Issue 11's targets.
constexpr double target_mean = 0.02, target_p95 = 0.08;
constexpr double target_share_of_blender = 2.0 / 3;  // of Blender's mean, where that is below:
constexpr double blender_mean_limit = 0.05;
struct SizeTarget {
  std::size_t vertices;
  double seconds;
};
constexpr SizeTarget size_targets[] = {{50'000, 1.0}, {1'000'000, 10.0}};

struct BenchOptions {
  std::vector<std::string> inputs;  // folders and .glb files; none: the organic corpus
  std::vector<std::size_t> sizes{50'000, 1'000'000};
  std::string out_dir = AUTORIG_BENCH_DIR;
  std::string autorig = AUTORIG_CLI;
  std::string skin_args;  // passed to `autorig skin`, split at spaces
  std::string sweep_model;
  int repeat = 1;
  bool blender = true;
};

std::string default_corpus() {
  return (fs::path(AUTORIG_SOURCE_DIR) / ".." / "shared" / "models" / "corpus" / "organic")
      .lexically_normal()
      .string();
}

// The .glb files of the folders (each sorted by name) and the files given, in the order given.
std::vector<fs::path> model_paths(const std::vector<std::string>& inputs) {
  std::vector<fs::path> out;
  for (const std::string& input : inputs) {
    if (!fs::is_directory(input)) {
      out.emplace_back(input);
      continue;
    }
    std::vector<fs::path> here;
    for (const auto& entry : fs::directory_iterator(input))
      if (entry.path().extension() == ".glb") here.push_back(entry.path());
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// `autorig skin IN -o OUT [skin args]`, best of `repeat`.
ChildRun run_skin(const BenchOptions& options, const fs::path& in, const fs::path& out) {
  std::vector<std::string> argv = {options.autorig, "skin", in.string(), "-o", out.string()};
  for (const std::string& w : words(options.skin_args)) argv.push_back(w);
  fs::path log = out;
  log.replace_extension(".log");
  return best_child(options.repeat, argv, log.string());
}

// ---- scoring

struct Scores {
  VertexErrorSummary vertex;
  std::size_t rigid = 0, rigid_moves_right = 0;
};

std::vector<std::uint32_t> joined(std::vector<std::uint32_t> a,
                                  const std::vector<std::uint32_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

// The referee's `deform` figures of new weights for `in`'s mesh (fresh_sums: as a file stores
// them), with the shells' verdicts when `shells` is given.
Scores score(const SkinnedFile& in, const Weights& fresh,
             const std::vector<std::pair<std::uint32_t, double>>* fresh_sums,
             const std::vector<std::uint32_t>& no_truth, const Shells* shells) {
  const PoseRig rig = pose_rig(in.rig.skeleton);
  const DeformPair pair{in.answer_key, in.answer_key_sums, fresh, &no_truth, fresh_sums};
  Scores s;
  s.vertex = summarize_vertex_errors(vertex_deform_errors(in.mesh, rig, pair));
  if (!shells) return s;
  const std::vector<double> error =
      shell_deform_errors(in.mesh, *shells, referee_shell_order(in.mesh, *shells), rig, pair);
  const std::vector<ShellTruth> truth =
      shell_truth(*shells, in.answer_key, in.rig.skeleton.size(), no_truth);
  const std::vector<char> right = moves_right(error);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (!truth[k].known || truth[k].rigidity < 0.95) continue;
    ++s.rigid;
    s.rigid_moves_right += right[k] ? 1 : 0;
  }
  return s;
}

// ---- Blender

// Appended to the automatic-weights script: "bone X Y Z NAME" per bone (its head), then per
// imported mesh "mesh VERTICES GROUPS", a "group NAME" line per vertex group, then per vertex
// "v X Y Z N (GROUP WEIGHT)*N"; positions in Blender's world space in glTF's axes (the importer
// turns +Y up into +Z up). Where the file's bind space sits in that world (the importer scales and
// moves the armature and its meshes) is found from the bones, whose heads are the joints' bind
// positions (the importer's default: the original bind pose guessed from the file).
constexpr const char* blender_dump_script = R"(
out_path = sys.argv[sys.argv.index('--') + 2]
def gltf_axes(p):
    return '%.9g %.9g %.9g' % (p.x, p.z, -p.y)
with open(out_path, 'w') as out:
    for b in armature.data.bones:
        out.write('bone %s %s\n' % (gltf_axes(armature.matrix_world @ b.head_local), b.name))
    for m in meshes:
        out.write('mesh %d %d\n' % (len(m.data.vertices), len(m.vertex_groups)))
        for g in m.vertex_groups:
            out.write('group %s\n' % g.name)
        for v in m.data.vertices:
            groups = [(g.group, g.weight) for g in v.groups if g.weight > 0]
            out.write('v %s %d%s\n' % (gltf_axes(m.matrix_world @ v.co), len(groups),
                      ''.join(' %d %.9g' % g for g in groups)))
print('AUTORIG_BLENDER_WRITTEN')
)";

struct BlenderVertex {
  Vec3 position;
  std::vector<Influence> weights;  // by the file's joint, normalised
};

struct BlenderDump {
  std::vector<BlenderVertex> vertices;
  std::size_t unknown_groups = 0;  // groups that name no joint of the file
  // Bone heads in Blender's world and the bind positions of the file's joints of the same names.
  std::vector<Vec3> heads, joints;
};

// Brings the Blender vertices into the file's bind space: the similarity (turn, uniform scale,
// shift) that takes the bone heads nearest their joints' bind positions, by least squares
// (Umeyama's method). Returns the largest distance left between a head and its joint.
double to_bind_space(BlenderDump& dump) {
  if (dump.heads.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3Xd from(3, dump.heads.size()), to(3, dump.joints.size());
  for (std::size_t k = 0; k < dump.heads.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = dump.heads[k];
    to.col(static_cast<Eigen::Index>(k)) = dump.joints[k];
  }
  const Eigen::Matrix4d t = Eigen::umeyama(from, to, true);
  auto apply = [&](const Vec3& p) -> Vec3 {
    return t.topLeftCorner<3, 3>() * p + t.topRightCorner<3, 1>();
  };
  double worst = 0;
  for (std::size_t k = 0; k < dump.heads.size(); ++k)
    worst = std::max(worst, (apply(dump.heads[k]) - dump.joints[k]).norm());
  for (BlenderVertex& v : dump.vertices) v.position = apply(v.position);
  return worst;
}

// Reads what blender_dump_script wrote; the groups are matched to the file's joints by name.
BlenderDump read_blender_dump(const std::string& path, const Skeleton& skeleton) {
  BlenderDump dump;
  std::ifstream in(path);
  std::vector<int> joint_of_group;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("bone ", 0) == 0) {
      std::istringstream fields(line.substr(5));
      Vec3 head;
      fields >> head.x() >> head.y() >> head.z();
      std::string name;
      std::getline(fields >> std::ws, name);
      if (const std::optional<int> j = skeleton.find(name)) {
        dump.heads.push_back(head);
        dump.joints.push_back(skeleton[static_cast<std::size_t>(*j)].position);
      }
    } else if (line.rfind("mesh ", 0) == 0) {
      joint_of_group.clear();
    } else if (line.rfind("group ", 0) == 0) {
      const std::optional<int> j = skeleton.find(line.substr(6));
      joint_of_group.push_back(j.value_or(-1));
      dump.unknown_groups += j ? 0 : 1;
    } else if (line.rfind("v ", 0) == 0) {
      std::istringstream fields(line.substr(2));
      BlenderVertex v;
      std::size_t n = 0;
      fields >> v.position.x() >> v.position.y() >> v.position.z() >> n;
      double sum = 0;
      for (std::size_t k = 0; k < n; ++k) {
        std::size_t group = 0;
        float w = 0;
        fields >> group >> w;
        if (group >= joint_of_group.size() || joint_of_group[group] < 0) continue;
        v.weights.push_back({joint_of_group[group], w});
        sum += w;
      }
      for (Influence& inf : v.weights) inf.weight = static_cast<float>(inf.weight / sum);
      dump.vertices.push_back(std::move(v));
    }
  }
  return dump;
}

struct BlenderWeights {
  Weights weights;                        // per file vertex
  std::size_t unmatched = 0;              // file vertices with no Blender vertex at their position
  std::vector<std::uint32_t> unweighted;  // file vertices whose Blender vertex has no weight
  double worst_distance = 0;  // between a file vertex and its Blender vertex, of the size
  std::size_t blender_vertices = 0;
};

double diagonal(const Mesh& mesh) {
  if (mesh.positions.empty()) return 1;
  Vec3 lo = mesh.positions[0].cast<double>(), hi = lo;
  for (const Vec3f& p : mesh.positions) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return (hi - lo).norm() > 0 ? (hi - lo).norm() : 1.0;
}

// Each file vertex takes the weights of the Blender vertex at its position (within 1e-5 of the
// model's size): of the nearest ones, the k-th for the k-th file vertex there.
BlenderWeights map_to_file(const Mesh& mesh, const BlenderDump& dump) {
  const double size = diagonal(mesh), tolerance = 1e-5 * size;
  std::vector<Box> boxes;
  for (const BlenderVertex& v : dump.vertices) boxes.push_back({v.position, v.position});
  const BoxGrid grid(std::move(boxes), tolerance);
  BlenderWeights out;
  out.blender_vertices = dump.vertices.size();
  out.weights.start.push_back(0);
  std::map<std::size_t, std::size_t> taken;  // by the first of the nearest: how many took one
  for (const Vec3f& pf : mesh.positions) {
    const Vec3 p = pf.cast<double>();
    std::vector<std::size_t> near = grid.meeting(Box{p, p});
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b : near) best = std::min(best, (dump.vertices[b].position - p).norm());
    std::erase_if(near, [&](std::size_t b) {
      return (dump.vertices[b].position - p).norm() > best + 1e-12 * size;
    });
    if (near.empty() || best > tolerance) {
      ++out.unmatched;
    } else {
      std::size_t& k = taken[near.front()];
      const BlenderVertex& v = dump.vertices[near[std::min(k, near.size() - 1)]];
      ++k;
      out.worst_distance = std::max(out.worst_distance, best / size);
      if (v.weights.empty())
        out.unweighted.push_back(static_cast<std::uint32_t>(out.weights.start.size() - 1));
      out.weights.influences.insert(out.weights.influences.end(), v.weights.begin(),
                                    v.weights.end());
    }
    out.weights.start.push_back(static_cast<std::uint32_t>(out.weights.influences.size()));
  }
  return out;
}

struct BlenderResult {
  std::optional<Scores> scores;
  double seconds = 0;  // the operator's own time
  std::string note;    // why there are no scores, or what went wrong on the way
};

BlenderResult run_blender(const std::string& blender, const fs::path& model, const SkinnedFile& in,
                          const fs::path& dir) {
  const std::string stem = model.stem().string();
  const std::string log = (dir / (stem + ".blender.log")).string();
  const std::string dump_path = (dir / (stem + ".blender.txt")).string();
  fs::remove(dump_path);
  const std::string script = std::string(tools::blender_auto_weights_script) + blender_dump_script;
  const ChildRun run = tools::run_child({blender, "-b", "--factory-startup", "--python-expr",
                                         script, "--", model.string(), dump_path},
                                        log);
  BlenderResult r;
  const std::string text = file_text(log);
  const std::optional<double> seconds = tools::blender_seconds(text);
  if (run.exit_code != 0 || !seconds || text.find("AUTORIG_BLENDER_WRITTEN") == std::string::npos) {
    r.note = fmt::format("Blender failed (exit {}; see {})", run.exit_code, log);
    return r;
  }
  r.seconds = *seconds;
  BlenderDump dump = read_blender_dump(dump_path, in.rig.skeleton);
  const double fit = to_bind_space(dump) / diagonal(in.mesh);
  const BlenderWeights mapped = map_to_file(in.mesh, dump);
  std::vector<std::string> notes;
  if (!(fit <= 1e-5))
    notes.push_back(
        fmt::format("Blender's bones sit up to {:.2g} of the size off the joints", fit));
  if (text.find("failed to find solution") != std::string::npos)
    notes.push_back("bone heat: \"failed to find solution for one or more bones\"");
  r.scores = score(in, mapped.weights, nullptr, in.not_finite_weights.vertices, nullptr);
  if (!mapped.unweighted.empty()) {
    // What they cost: the figures with them left out instead.
    const Scores without =
        score(in, mapped.weights, nullptr,
              joined(in.not_finite_weights.vertices, mapped.unweighted), nullptr);
    notes.push_back(fmt::format(
        "{} vertices unweighted, scored as the referee scores them (skinned to the origin); "
        "without them mean {:.4f}, p95 {:.4f}",
        mapped.unweighted.size(), without.vertex.mean, without.vertex.p95));
  }
  if (mapped.unmatched)
    notes.push_back(fmt::format(
        "MAPPING INCOMPLETE: {} of {} vertices have no Blender vertex at their position (scored "
        "unweighted)",
        mapped.unmatched, in.mesh.vertex_count()));
  if (dump.unknown_groups)
    notes.push_back(fmt::format("{} groups name no joint", dump.unknown_groups));
  if (dump.vertices.size() != in.mesh.vertex_count())
    notes.push_back(fmt::format("Blender has {} vertices, the file {}", dump.vertices.size(),
                                in.mesh.vertex_count()));
  r.note = fmt::format("{}", fmt::join(notes, "; "));
  return r;
}

// ---- one model

struct ModelRow {
  std::string name;
  std::size_t vertices = 0, joints = 0;
  std::optional<Scores> autorig;
  double autorig_seconds = 0;
  std::string autorig_note;
  std::optional<BlenderResult> blender;
};

ModelRow bench_model(const BenchOptions& options, const fs::path& model,
                     const std::string& blender) {
  ModelRow row;
  row.name = model.filename().string();
  const SkinnedFile in = read_skinned_gltf(model.string());
  row.vertices = in.mesh.vertex_count();
  row.joints = in.rig.skeleton.size();
  const fs::path dir(options.out_dir);
  const fs::path out = dir / (model.stem().string() + ".autorig.glb");
  const ChildRun run = run_skin(options, model, out);
  if (run.exit_code != 0) {
    row.autorig_note = fmt::format("autorig skin failed (exit {}; see {})", run.exit_code,
                                   fs::path(out).replace_extension(".log").string());
  } else {
    row.autorig_seconds = run.seconds;
    const SkinnedFile copy = read_skinned_gltf(out.string());
    const ReskinnedWeights fresh = reskinned_weights(in, copy);
    const Shells shells = find_shells(in.mesh);
    row.autorig = score(in, fresh.weights, &fresh.sums,
                        joined(in.not_finite_weights.vertices, fresh.not_finite), &shells);
  }
  if (!blender.empty()) row.blender = run_blender(blender, model, in, dir);
  return row;
}

std::string figures(const std::optional<Scores>& s, double seconds) {
  if (!s) return fmt::format("{:>8} {:>8} {:>8}", "-", "-", "-");
  return fmt::format("{:>8.4f} {:>8.4f} {:>7.3f}s", s->vertex.mean, s->vertex.p95, seconds);
}

void print_header() {
  std::cout << fmt::format("\n{:<20} {:>8} {:>6}  {:^35}  {:^26}  {:>7}\n", "", "", "",
                           "---------- autorig skin ----------", "--- Blender auto weights ---",
                           "");
  std::cout << fmt::format(
      "{:<20} {:>8} {:>6}  {:>8} {:>8} {:>8} {:>9}  {:>8} {:>8} {:>8}  {:>7}\n", "model",
      "vertices", "joints", "mean", "p95", "time", "rigid ok", "mean", "p95", "time", "ratio");
}

void print_row(const ModelRow& r) {
  const std::optional<Scores> none;
  const std::optional<Scores>& b = r.blender ? r.blender->scores : none;
  const std::string rigid =
      r.autorig ? fmt::format("{}/{}", r.autorig->rigid_moves_right, r.autorig->rigid) : "-";
  const std::string ratio = r.autorig && b && b->vertex.mean > 0
                                ? fmt::format("{:.2f}", r.autorig->vertex.mean / b->vertex.mean)
                                : "-";
  std::cout << fmt::format("{:<20} {:>8} {:>6}  {} {:>9}  {}  {:>7}\n", r.name, r.vertices,
                           r.joints, figures(r.autorig, r.autorig_seconds), rigid,
                           figures(b, r.blender ? r.blender->seconds : 0), ratio);
  if (!r.autorig_note.empty()) std::cout << "    autorig: " << r.autorig_note << "\n";
  if (r.blender && !r.blender->note.empty())
    std::cout << "    Blender: " << r.blender->note << "\n";
}

const char* verdict(bool ok) {
  return ok ? "ok" : "MISSED";
}

void print_quality_targets(const std::vector<ModelRow>& rows) {
  std::size_t scored = 0, mean_ok = 0, p95_ok = 0, compared = 0, beat = 0;
  for (const ModelRow& r : rows) {
    if (!r.autorig) continue;
    ++scored;
    mean_ok += r.autorig->vertex.mean <= target_mean ? 1 : 0;
    p95_ok += r.autorig->vertex.p95 <= target_p95 ? 1 : 0;
    if (!r.blender || !r.blender->scores || !(r.blender->scores->vertex.mean < blender_mean_limit))
      continue;
    ++compared;
    beat += r.autorig->vertex.mean <= target_share_of_blender * r.blender->scores->vertex.mean;
  }
  std::cout << "\ntargets (issue 11):\n";
  std::cout << fmt::format("  {:<66} {:>3}/{:<3} {}\n", "vertex error mean <= 0.02 on every model",
                           mean_ok, scored, verdict(scored > 0 && mean_ok == scored));
  std::cout << fmt::format("  {:<66} {:>3}/{:<3} {}\n", "vertex error p95 <= 0.08 on every model",
                           p95_ok, scored, verdict(scored > 0 && p95_ok == scored));
  std::cout << fmt::format("  {:<66} {:>3}/{:<3} {}\n",
                           "autorig mean <= 2/3 of Blender's, where Blender's mean < 0.05", beat,
                           compared, compared == 0 ? "(no such model)" : verdict(beat == compared));
}

// ---- the size sweep

// Every triangle of `mesh` cut into n x n (a face of more corners fanned from its first): the
// points of each edge shared by the triangles on it. Each new vertex keeps the object of its
// triangle and takes the weights of the corner nearest it (`source`, per new vertex).
struct Subdivided {
  Mesh mesh;
  std::vector<std::uint32_t> source;
};

Subdivided subdivide(const Mesh& mesh, std::uint32_t n) {
  Subdivided out;
  Mesh& m = out.mesh;
  m.file = mesh.file;
  m.positions = mesh.positions;
  m.object = mesh.object;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) out.source.push_back(v);
  auto add = [&](const Vec3& p, std::uint32_t source, std::uint32_t object) {
    m.positions.push_back(p.cast<float>());
    out.source.push_back(source);
    if (!m.object.empty()) m.object.push_back(object);
    return static_cast<std::uint32_t>(m.positions.size() - 1);
  };
  auto at = [&](std::uint32_t v) { return mesh.positions[v].cast<double>(); };
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edges;  // -> first of n - 1
  // The k-th of the n - 1 points from u to v.
  auto edge_point = [&](std::uint32_t u, std::uint32_t v, std::uint32_t k) {
    const std::uint32_t lo = std::min(u, v), hi = std::max(u, v), from_lo = u == lo ? k : n - k;
    auto [it, fresh] = edges.try_emplace({lo, hi}, 0);
    if (fresh) {
      it->second = static_cast<std::uint32_t>(m.positions.size());
      for (std::uint32_t i = 1; i < n; ++i)
        add(at(lo) + (at(hi) - at(lo)) * (double(i) / n), 2 * i <= n ? lo : hi, mesh.object_of(lo));
    }
    return it->second + from_lo - 1;
  };
  std::vector<std::uint32_t> grid;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (std::uint32_t c = mesh.face_start[f] + 1; c + 1 < mesh.face_start[f + 1]; ++c) {
      const std::uint32_t a = mesh.face_vertices[mesh.face_start[f]], b = mesh.face_vertices[c],
                          d = mesh.face_vertices[c + 1];
      // grid[(i, j)]: the point a + (b - a) i / n + (d - a) j / n, i + j <= n.
      grid.assign((n + 1) * (n + 1), 0);
      for (std::uint32_t i = 0; i <= n; ++i)
        for (std::uint32_t j = 0; i + j <= n; ++j) {
          std::uint32_t& g = grid[i * (n + 1) + j];
          if (i == 0 && j == 0)
            g = a;
          else if (i == n)
            g = b;
          else if (j == n)
            g = d;
          else if (j == 0)
            g = edge_point(a, b, i);
          else if (i == 0)
            g = edge_point(a, d, j);
          else if (i + j == n)
            g = edge_point(d, b, i);
          else {
            const double u = double(i) / n, w = double(j) / n;
            const std::uint32_t near = 1 - u - w >= std::max(u, w) ? a : (u >= w ? b : d);
            g = add(at(a) + (at(b) - at(a)) * u + (at(d) - at(a)) * w, near, mesh.object_of(a));
          }
        }
      for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = 0; i + j < n; ++j) {
          const auto g = [&](std::uint32_t x, std::uint32_t y) { return grid[x * (n + 1) + y]; };
          m.add_face({g(i, j), g(i + 1, j), g(i, j + 1)});
          if (i + j + 2 <= n) m.add_face({g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)});
        }
    }
  return out;
}

// The vertices n x n subdivision gives: the corners, n - 1 a distinct edge, the triangles'
// inner points.
std::size_t subdivided_count(const Mesh& mesh, std::size_t n) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, char> edges;
  std::size_t triangles = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t u = mesh.face_vertices[c], v = mesh.face_vertices[c + 1 < e ? c + 1 : b];
      edges[{std::min(u, v), std::max(u, v)}] = 1;
    }
    for (std::uint32_t c = b + 2; c < e; ++c) {
      edges[{std::min(mesh.face_vertices[b], mesh.face_vertices[c]),
             std::max(mesh.face_vertices[b], mesh.face_vertices[c])}] = 1;
      ++triangles;
    }
  }
  return mesh.vertex_count() + edges.size() * (n - 1) + triangles * (n - 1) * (n - 2) / 2;
}

// The n whose count comes nearest `target` (by ratio).
std::uint32_t cuts_for(const Mesh& mesh, std::size_t target) {
  std::uint32_t best = 1;
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::uint32_t n = 1; n < 2000; ++n) {
    const double count = static_cast<double>(subdivided_count(mesh, n));
    const double gap = std::abs(std::log(count / static_cast<double>(target)));
    if (gap < best_gap) best = n, best_gap = gap;
    if (count > 2.0 * static_cast<double>(target)) break;
  }
  return best;
}

struct SweepRow {
  std::size_t requested = 0, vertices = 0;
  std::uint32_t cuts = 1;
  bool cached = false;
  ChildRun run;
  std::string note;
};

SweepRow sweep_size(const BenchOptions& options, const fs::path& model, const SkinnedFile& in,
                    std::size_t size) {
  SweepRow row;
  row.requested = size;
  row.cuts = cuts_for(in.mesh, size);
  const fs::path dir(options.out_dir);
  const std::string stem = fmt::format("sweep_{}_cut{}", model.stem().string(), row.cuts);
  const fs::path big = dir / (stem + ".glb");
  row.cached = fs::exists(big);
  if (!row.cached) {
    const Subdivided s = subdivide(in.mesh, row.cuts);
    Weights w;
    w.start.push_back(0);
    for (std::uint32_t src : s.source) {
      for (std::uint32_t i = in.answer_key.start[src]; i < in.answer_key.start[src + 1]; ++i)
        w.influences.push_back(in.answer_key.influences[i]);
      w.start.push_back(static_cast<std::uint32_t>(w.influences.size()));
    }
    const fs::path partial = dir / (stem + ".partial.glb");
    write_skinned_glb(s.mesh, in.rig, w, partial.string());
    fs::rename(partial, big);
  }
  row.vertices = in.mesh.vertex_count() == 0 ? 0 : subdivided_count(in.mesh, row.cuts);
  row.run = run_skin(options, big, dir / (stem + ".autorig.glb"));
  if (row.run.exit_code != 0)
    row.note = fmt::format("autorig skin failed (exit {}; see {})", row.run.exit_code,
                           (dir / (stem + ".autorig.log")).string());
  return row;
}

void run_sweep(const BenchOptions& options, const fs::path& model) {
  const SkinnedFile in = read_skinned_gltf(model.string());
  std::cout << fmt::format(
      "\nsize sweep: {} ({} vertices) with every triangle cut n x n; `autorig skin` end to end, "
      "best of {}\n",
      model.filename().string(), in.mesh.vertex_count(), options.repeat);
  std::vector<SweepRow> rows;
  for (std::size_t size : options.sizes) rows.push_back(sweep_size(options, model, in, size));
  std::cout << fmt::format("  {:>10} {:>4} {:>10} {:>10} {:>12} {:>10} {:>12}\n", "asked", "n",
                           "vertices", "time", "per vertex", "vs first", "peak RSS");
  const SweepRow* first = nullptr;
  for (const SweepRow& r : rows) {
    if (!r.note.empty()) {
      std::cout << fmt::format("  {:>10} {:>4} {:>10}  {}\n", r.requested, r.cuts, r.vertices,
                               r.note);
      continue;
    }
    if (!first) first = &r;
    auto per_vertex = [](const SweepRow& x) {
      return x.run.seconds / static_cast<double>(x.vertices);
    };
    std::cout << fmt::format(
        "  {:>10} {:>4} {:>10} {:>9.3f}s {:>9.1f} ns {:>9.2f}x {:>8.0f} MiB{}\n", r.requested,
        r.cuts, r.vertices, r.run.seconds, 1e9 * per_vertex(r), per_vertex(r) / per_vertex(*first),
        static_cast<double>(r.run.peak_kib) / 1024.0, r.cached ? "  (file cached)" : "");
  }
  for (const SizeTarget& t : size_targets)
    for (const SweepRow& r : rows)
      if (r.requested == t.vertices && r.note.empty())
        std::cout << fmt::format("  {:<66} {:>7.3f} s {}\n",
                                 fmt::format("autorig skin at {} vertices ({} made) <= {:g} s",
                                             t.vertices, r.vertices, t.seconds),
                                 r.run.seconds, verdict(r.run.seconds <= t.seconds));
}

int run(BenchOptions options) {
  fs::create_directories(options.out_dir);
  if (options.inputs.empty()) options.inputs.push_back(default_corpus());
  const std::vector<fs::path> models = model_paths(options.inputs);
  if (models.empty()) throw std::runtime_error("no .glb model in " + options.inputs.front());
  std::optional<std::string> blender =
      options.blender ? tools::find_on_path("blender") : std::nullopt;
  std::cout << fmt::format(
      "bench_smooth: {} models; autorig: {} skin IN -o OUT{}{}; best of {}; files in {}\n",
      models.size(), options.autorig, options.skin_args.empty() ? "" : " ", options.skin_args,
      options.repeat, options.out_dir);
  std::cout << "  scores: `referee.py deform`'s vertex error (mean, p95, of the model's size) and "
               "rigid shells that move right; Blender's time is its operator's alone\n";
  if (!blender)
    std::cout << "  Blender: skipped ("
              << (options.blender ? "no `blender` on PATH" : "--no-blender") << ")\n";
  print_header();
  std::vector<ModelRow> rows;
  for (const fs::path& model : models) {
    rows.push_back(bench_model(options, model, blender.value_or("")));
    print_row(rows.back());
    std::cout.flush();
  }
  print_quality_targets(rows);
  if (!options.sizes.empty())
    run_sweep(options,
              options.sweep_model.empty() ? models.front() : fs::path(options.sweep_model));
  return 0;
}

void add_options(CLI::App& app, BenchOptions& options, bool& no_blender) {
  app.add_option("MODELS", options.inputs,
                 "Skinned .glb files and folders of them (default: " + default_corpus() + ")");
  app.add_option("--sizes", options.sizes,
                 "Vertex counts for the size sweep (nearest the subdivision reaches); 0: none")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--sweep-model", options.sweep_model,
                 "The model the sweep subdivides (default: the first model)");
  app.add_option("--out-dir", options.out_dir, "Where the files written go (sweep files cached)")
      ->capture_default_str();
  app.add_option("--autorig", options.autorig, "The autorig binary")->capture_default_str();
  app.add_option("--skin-args", options.skin_args,
                 "More arguments for `autorig skin`, as one string: --skin-args=\"--mode smooth\"");
  app.add_option("--repeat", options.repeat,
                 "Runs of `autorig skin` per file; the best is reported")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_flag("--no-blender", no_blender, "Do not run Blender even where it is on PATH");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "bench_smooth: smooth weights against the artist's and Blender's automatic weights, and "
      "`autorig skin`'s time as the mesh grows.",
      "bench_smooth");
  BenchOptions options;
  bool no_blender = false;
  add_options(app, options, no_blender);
  CLI11_PARSE(app, argc, argv);
  options.blender = !no_blender;
  std::erase(options.sizes, std::size_t{0});
  std::sort(options.sizes.begin(), options.sizes.end());
  return tools::exit_status_of("bench_smooth", [&] { return run(options); });
}
