// `autorig eval --corpus DIR... [--strategy NAME] [--json]` (eval.h): the developer's instrument
// over many characters. Each skinned file of the folders is scored as `eval IN` scores it, and gets
// that command's first line with its vertex error after it (the mean and 95th percentile of the
// second line); a file that cannot be read gets a line with the reason instead, and the rest still
// run. Then one line of totals over the files that were scored (the vertex error there is the mean,
// over those files, of their means and of their 95th percentiles), and the calibration
// table: the scored shells binned by the strategy's confidence, each bin with its shell count and
// the share of them that moves right, so that a confidence can be read as a promise.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/eval.h"
#include "framework/error.h"
#include "framework/json_file.h"
#include "skinning/pipeline.h"

namespace autorig::cli {
namespace {
namespace fs = std::filesystem;

// What is kept of one file once it has been scored.
struct FileScore {
  std::string path, name;
  std::string error;  // why it could not be scored; empty when it was
  EvalSummary summary;
  VertexErrorSummary vertex_error;
  std::size_t vertices = 0;
  std::vector<double> confidence;  // per scored shell
  std::vector<char> moves_right;   // per scored shell
};

bool is_skinned_file(const fs::path& path) {
  const std::string p = path.string();
  return has_extension(p, ".glb") || has_extension(p, ".gltf") || has_extension(p, ".fbx");
}

// The skinned files of the folders (not their subfolders): each folder's sorted by name, the
// folders in the order given.
std::vector<fs::path> corpus_files(const std::vector<std::string>& folders) {
  std::vector<fs::path> out;
  for (const std::string& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw Error(folder, "", "not a folder");
    std::vector<fs::path> here;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code kind;
      if (is_skinned_file(it->path()) && !it->is_directory(kind)) here.push_back(it->path());
    }
    if (ec) throw Error(folder, "", "cannot list the folder: " + ec.message());
    std::sort(here.begin(), here.end(), [](const fs::path& a, const fs::path& b) {
      return a.filename().string() < b.filename().string();
    });
    out.insert(out.end(), here.begin(), here.end());
  }
  if (out.empty()) throw Error("", "", "no skinned file (.glb, .gltf, .fbx) in the folders given");
  return out;
}

// The reason a file failed, without repeating its path when the error is about the file itself.
std::string reason(const Error& e, const std::string& path) {
  if (e.file() != path) return e.what();
  return (e.pointer().empty() ? "" : "at " + e.pointer() + ": ") + e.message();
}

FileScore score_one(const fs::path& path, const StrategyArgs& strategy) {
  FileScore f{path.string(), path.filename().string(), {}, {}, {}, 0, {}, {}};
  try {
    const Scored s = score_file(f.path, strategy, "", true);
    f.summary = s.summary;
    f.vertex_error = s.vertex_error;
    f.vertices = s.file.mesh.vertex_count();
    for (std::size_t shell = 0; shell < s.truth.size(); ++shell) {
      if (!s.truth[shell].known) continue;
      f.confidence.push_back(s.result.assignments[shell].confidence);
      f.moves_right.push_back(s.moves_right[shell]);
    }
  } catch (const Error& e) {
    f.error = reason(e, f.path);
  }
  return f;
}

struct Totals {
  std::size_t files = 0, failed = 0;
  EvalSummary sum;
  VertexErrorSummary vertex_error;  // the means over the scored files with a vertex error
};

Totals totals(const std::vector<FileScore>& files) {
  Totals t;
  for (const FileScore& f : files) {
    ++t.files;
    if (!f.error.empty()) {
      ++t.failed;
      continue;
    }
    const EvalSummary& e = f.summary;
    t.sum.shells += e.shells;
    t.sum.unscored += e.unscored;
    t.sum.rigid += e.rigid;
    t.sum.correct += e.correct;
    t.sum.rigid_correct += e.rigid_correct;
    t.sum.flagged += e.flagged;
    t.sum.moves_right += e.moves_right;
    t.sum.rigid_moves_right += e.rigid_moves_right;
    t.sum.wrong_unflagged += e.wrong_unflagged;
    t.vertex_error.left_out += f.vertex_error.left_out;
    if (std::isnan(f.vertex_error.mean)) continue;
    t.vertex_error.mean += f.vertex_error.mean;
    t.vertex_error.p95 += f.vertex_error.p95;
    ++t.vertex_error.vertices;  // here: the files
  }
  const auto counted = static_cast<double>(t.vertex_error.vertices);
  t.vertex_error.mean = counted ? t.vertex_error.mean / counted : std::nan("");
  t.vertex_error.p95 = counted ? t.vertex_error.p95 / counted : std::nan("");
  return t;
}

// One row of the calibration table: shells whose confidence is in [from, to), the last bin
// closed, and a last row of every shell at 0.9 or more.
struct Bin {
  std::string label;
  double from = 0, to = 0;
  std::size_t shells = 0, right = 0;
};

// The bin of a confidence: the largest k with c >= k/10 (so that 0.3 is in [0.3, 0.4) although
// 0.3 * 10 rounds below 3), 0 for a confidence below 0 or not a number, 9 above 1.
std::size_t bin_of(double c) {
  if (!(c >= 0)) return 0;
  if (c >= 1) return 9;
  auto k = static_cast<std::size_t>(std::floor(c * 10));
  if (k > 0 && c < static_cast<double>(k) / 10) --k;
  if (k < 9 && c >= static_cast<double>(k + 1) / 10) ++k;
  return std::min<std::size_t>(k, 9);
}

std::vector<Bin> calibration(const std::vector<FileScore>& files) {
  std::vector<Bin> bins;
  for (std::size_t k = 0; k < 10; ++k)
    bins.push_back({fmt::format("[{:.1f}, {:.1f}{}", 0.1 * static_cast<double>(k),
                                0.1 * static_cast<double>(k + 1), k == 9 ? "]" : ")"),
                    0.1 * static_cast<double>(k), 0.1 * static_cast<double>(k + 1), 0, 0});
  bins.push_back({">= 0.9", 0.9, 1.0, 0, 0});
  for (const FileScore& f : files)
    for (std::size_t shell = 0; shell < f.confidence.size(); ++shell) {
      const double c = f.confidence[shell];
      for (Bin* bin : {&bins[bin_of(c)], c >= 0.9 ? &bins[10] : nullptr}) {
        if (!bin) continue;
        ++bin->shells;
        bin->right += f.moves_right[shell] ? 1 : 0;
      }
    }
  return bins;
}

// "75.3%", or "-" of nothing.
std::string percent(std::size_t part, std::size_t whole) {
  if (whole == 0) return "-";
  return fmt::format("{:.1f}%", 100.0 * static_cast<double>(part) / static_cast<double>(whole));
}

std::string total_line(const std::string& strategy, const Totals& t) {
  const EvalSummary& e = t.sum;
  return fmt::format(
      "total ({}, {} files{}): shells {}  rigid {}  rigid moves right {}/{} ({})  flagged {} ({} "
      "of shells)  silent errors {} ({} of shells){}  {} (means over files)\n",
      strategy, t.files, t.failed ? fmt::format(", {} could not be scored", t.failed) : "",
      e.shells, e.rigid, e.rigid_moves_right, e.rigid, percent(e.rigid_moves_right, e.rigid),
      e.flagged, percent(e.flagged, e.shells), e.wrong_unflagged,
      percent(e.wrong_unflagged, e.shells),
      e.unscored ? fmt::format("  ({} shells without truth not scored)", e.unscored) : "",
      vertex_error_figures(t.vertex_error));
}

std::string corpus_text(const std::string& strategy, const std::vector<FileScore>& files) {
  std::string out;
  for (const FileScore& f : files)
    if (f.error.empty()) {
      std::string line = summary_line(f.name, f.summary);
      line.pop_back();  // its newline
      out += line + "  " + vertex_error_figures(f.vertex_error) + "\n";
    } else {
      out += fmt::format("{}: error: {}\n", f.name, f.error);
    }
  out += total_line(strategy, totals(files));
  out += fmt::format("{:<12}{:>8}  {:>10}\n", "confidence", "shells", "move right");
  for (const Bin& bin : calibration(files))
    out +=
        fmt::format("{:<12}{:>8}  {:>10}\n", bin.label, bin.shells, percent(bin.right, bin.shells));
  return out;
}

// A share in [0, 1], or null of nothing.
nlohmann::ordered_json share(std::size_t part, std::size_t whole) {
  if (whole == 0) return nullptr;
  return static_cast<double>(part) / static_cast<double>(whole);
}

nlohmann::ordered_json totals_json(const std::string& strategy, SkinMode mode, const Totals& t) {
  nlohmann::ordered_json out;
  out["strategy"] = strategy;
  out["mode"] = skin_mode_name(mode);
  out["files"] = t.files;
  out["failed"] = t.failed;
  add_summary_json(out, t.sum);
  // The means over the files of their vertex errors' means and 95th percentiles, and every
  // vertex left out.
  add_vertex_error_json(out, t.vertex_error);
  out["rigid_moves_right_share"] = share(t.sum.rigid_moves_right, t.sum.rigid);
  out["flagged_share"] = share(t.sum.flagged, t.sum.shells);
  out["silent_errors"] = t.sum.wrong_unflagged;
  out["silent_error_share"] = share(t.sum.wrong_unflagged, t.sum.shells);
  return out;
}

std::string corpus_json(const std::string& strategy, SkinMode mode,
                        const std::vector<FileScore>& files) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const FileScore& f : files) {
    nlohmann::ordered_json j;
    j["file"] = f.path;
    if (!f.error.empty()) {
      j["error"] = f.error;
    } else {
      j["vertices"] = f.vertices;
      add_summary_json(j, f.summary);
      add_vertex_error_json(j, f.vertex_error);
    }
    list.push_back(std::move(j));
  }
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  for (const Bin& bin : calibration(files))
    table.push_back({{"bin", bin.label},
                     {"from", bin.from},
                     {"to", bin.to},
                     {"shells", bin.shells},
                     {"moves_right", bin.right},
                     {"share", share(bin.right, bin.shells)}});
  nlohmann::ordered_json out;
  out["files"] = std::move(list);
  out["total"] = totals_json(strategy, mode, totals(files));
  out["calibration"] = std::move(table);
  return json_file_text(out);
}

}  // namespace

int run_eval_corpus(const std::vector<std::string>& folders, const StrategyArgs& strategy,
                    bool json) {
  const std::vector<fs::path> paths = corpus_files(folders);
  std::vector<FileScore> files;
  for (const fs::path& path : paths) files.push_back(score_one(path, strategy));
  const std::string name = strategy.strategy.empty() ? default_rigid_strategy() : strategy.strategy;
  // The total line names the strategy, and the mode where it is not the default.
  const std::string label = strategy.mode == SkinMode::automatic
                                ? name
                                : name + ", mode " + skin_mode_name(strategy.mode);
  print(json ? corpus_json(name, strategy.mode, files) : corpus_text(label, files));
  const Totals t = totals(files);
  if (t.failed == 0) return exit_ok;
  std::cerr << "autorig: error: " << t.failed << " of " << t.files
            << " files could not be scored (each is listed with the reason)" << std::endl;
  return exit_invalid_input;
}

}  // namespace autorig::cli
