// The fit of bone_rank (fit_bone_rank_math.h). Features are standardised over the training shells
// for the descent and the weights turned back to raw features after it; the descent is plain
// full-batch gradient descent with momentum from zero, a fixed number of steps, one thread, so the
// result depends on the data alone.
#include "fit_bone_rank_math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>

#include <fmt/format.h>

namespace autorig::fit_rank {
namespace {

using bone_rank::kCandidateFeatures;
using bone_rank::kShellFeatures;
using bone_rank::Parameters;
constexpr std::size_t F = kCandidateFeatures, GS = kShellFeatures;

// Boosting: kRounds trees of depth kDepth over the candidates (kNoneDepth over the shells), each
// step a Newton step on the softmax loss, shrunk by kRate; leaves are regularised by kLambda.
constexpr int kRounds = 150, kDepth = 3, kNoneDepth = 2;
constexpr double kRate = 0.1, kLambda = 1.0, kMinHessian = 1e-3;
constexpr std::size_t kCuts = 24;   // split thresholds per feature, at quantiles of its values
constexpr double kFlagBelow = 0.5;  // the default review threshold

using Shells = std::vector<const LabelledShell*>;

// Rows to grow trees on: one feature vector each, binned by the thresholds of each feature.
struct Table {
  std::size_t width = 0;
  std::vector<double> x;                  // row-major
  std::vector<std::vector<double>> cuts;  // per feature, ascending
  std::vector<std::uint8_t> bin;          // row-major: the first cut at or above the value
  std::size_t rows() const { return width ? x.size() / width : 0; }
  double at(std::size_t r, std::size_t f) const { return x[r * width + f]; }
};

void bin_table(Table& t) {
  const std::size_t n = t.rows();
  t.cuts.assign(t.width, {});
  std::vector<double> v(n);
  for (std::size_t f = 0; f < t.width; ++f) {
    for (std::size_t r = 0; r < n; ++r) v[r] = t.at(r, f);
    std::sort(v.begin(), v.end());
    for (std::size_t q = 1; q <= kCuts && n > 0; ++q) {
      // Halfway from the quantile's value to the next larger one, so that a value met in
      // training does not sit on the threshold.
      const double at = v[std::min(n - 1, q * n / (kCuts + 1))];
      const auto next = std::upper_bound(v.begin(), v.end(), at);
      if (next == v.end()) continue;
      const double c = 0.5 * (at + *next);
      if (t.cuts[f].empty() || c > t.cuts[f].back()) t.cuts[f].push_back(c);
    }
  }
  t.bin.resize(n * t.width);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t f = 0; f < t.width; ++f) {
      const auto& c = t.cuts[f];
      t.bin[r * t.width + f] =
          static_cast<std::uint8_t>(std::lower_bound(c.begin(), c.end(), t.at(r, f)) - c.begin());
    }
}

struct Split {
  double gain = 0;
  std::size_t feature = 0, cut = 0;
  bool found = false;
};

Split best_split(const Table& t, const std::vector<std::size_t>& rows, const std::vector<double>& g,
                 const std::vector<double>& h) {
  double G = 0, H = 0;
  for (std::size_t r : rows) {
    G += g[r];
    H += h[r];
  }
  Split best;
  std::vector<double> bg, bh;
  for (std::size_t f = 0; f < t.width; ++f) {
    const std::size_t nc = t.cuts[f].size();
    bg.assign(nc + 1, 0.0);
    bh.assign(nc + 1, 0.0);
    for (std::size_t r : rows) {
      bg[t.bin[r * t.width + f]] += g[r];
      bh[t.bin[r * t.width + f]] += h[r];
    }
    double gl = 0, hl = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      gl += bg[c];
      hl += bh[c];
      const double gr = G - gl, hr = H - hl;
      if (hl < kMinHessian || hr < kMinHessian) continue;
      const double gain =
          gl * gl / (hl + kLambda) + gr * gr / (hr + kLambda) - G * G / (H + kLambda);
      if (gain > best.gain + 1e-12) best = {gain, f, c, true};
    }
  }
  return best;
}

int grow(const Table& t, const std::vector<std::size_t>& rows, const std::vector<double>& g,
         const std::vector<double>& h, int depth, bone_rank::Forest& forest) {
  const int index = static_cast<int>(forest.nodes.size());
  forest.nodes.emplace_back();
  const Split s = depth > 0 && rows.size() >= 4 ? best_split(t, rows, g, h) : Split{};
  if (!s.found) {
    double G = 0, H = 0;
    for (std::size_t r : rows) {
      G += g[r];
      H += h[r];
    }
    forest.nodes[index].value = -kRate * G / (H + kLambda);
    return index;
  }
  std::vector<std::size_t> left, right;
  for (std::size_t r : rows) (t.bin[r * t.width + s.feature] <= s.cut ? left : right).push_back(r);
  const int l = grow(t, left, g, h, depth - 1, forest);
  const int r = grow(t, right, g, h, depth - 1, forest);
  bone_rank::TreeNode& node = forest.nodes[index];
  node.feature = static_cast<int>(s.feature);
  node.threshold = t.cuts[s.feature][s.cut];
  node.left = l;
  node.right = r;
  return index;
}

// Adds to `score` the newest tree's value on every row.
void add_tree(const Table& t, const bone_rank::Forest& forest, std::vector<double>& score) {
  const int root = forest.roots.back();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    int n = root;
    while (forest.nodes[n].feature >= 0) {
      const bone_rank::TreeNode& node = forest.nodes[n];
      n = t.at(r, static_cast<std::size_t>(node.feature)) <= node.threshold ? node.left
                                                                            : node.right;
    }
    score[r] += forest.nodes[n].value;
  }
}

// The training data as two tables (candidates and shells) with each candidate's shell.
struct Data {
  Table candidates, shells;
  std::vector<std::size_t> first;  // per shell: its first candidate row; first.back() = rows
  std::vector<char> good, any_good;
};

Data data_of(const Shells& shells) {
  Data d;
  d.candidates.width = F;
  d.shells.width = GS;
  d.first.push_back(0);
  for (const LabelledShell* x : shells) {
    for (std::size_t k = 0; k < x->candidates.features.size(); ++k) {
      d.candidates.x.insert(d.candidates.x.end(), x->candidates.features[k].begin(),
                            x->candidates.features[k].end());
      d.good.push_back(x->good[k]);
    }
    d.shells.x.insert(d.shells.x.end(), x->candidates.shell.begin(), x->candidates.shell.end());
    d.any_good.push_back(std::any_of(x->good.begin(), x->good.end(), [](char c) { return c; }));
    d.first.push_back(d.candidates.x.size() / F);
  }
  bin_table(d.candidates);
  bin_table(d.shells);
  return d;
}

// The softmax gradient and Newton weight of every candidate and shell ("none") score.
void gradients(const Data& d, const std::vector<double>& sc, const std::vector<double>& sn,
               std::vector<double>& gc, std::vector<double>& hc, std::vector<double>& gn,
               std::vector<double>& hn) {
  for (std::size_t s = 0; s + 1 < d.first.size(); ++s) {
    const std::size_t b = d.first[s], e = d.first[s + 1];
    double top = sn[s];
    for (std::size_t r = b; r < e; ++r) top = std::max(top, sc[r]);
    double sum = std::exp(sn[s] - top), good = 0;
    for (std::size_t r = b; r < e; ++r) sum += std::exp(sc[r] - top);
    for (std::size_t r = b; r < e; ++r) good += d.good[r] ? std::exp(sc[r] - top) / sum : 0.0;
    for (std::size_t r = b; r < e; ++r) {
      const double p = std::exp(sc[r] - top) / sum;
      const double q = d.any_good[s] && d.good[r] ? p / good : 0.0;
      gc[r] = p - q;
      hc[r] = std::max(p * (1 - p), 1e-6);
    }
    const double p = std::exp(sn[s] - top) / sum;
    gn[s] = p - (d.any_good[s] ? 0.0 : 1.0);
    hn[s] = std::max(p * (1 - p), 1e-6);
  }
}

Parameters train(const Shells& shells) {
  const Data d = data_of(shells);
  const std::size_t nc = d.candidates.rows(), ns = d.shells.rows();
  std::vector<double> sc(nc, 0.0), sn(ns, 0.0), gc(nc), hc(nc), gn(ns), hn(ns);
  std::vector<std::size_t> all_c(nc), all_s(ns);
  for (std::size_t r = 0; r < nc; ++r) all_c[r] = r;
  for (std::size_t r = 0; r < ns; ++r) all_s[r] = r;
  Parameters p;
  for (int round = 0; round < kRounds; ++round) {
    gradients(d, sc, sn, gc, hc, gn, hn);
    p.candidate.roots.push_back(grow(d.candidates, all_c, gc, hc, kDepth, p.candidate));
    p.none.roots.push_back(grow(d.shells, all_s, gn, hn, kNoneDepth, p.none));
    add_tree(d.candidates, p.candidate, sc);
    add_tree(d.shells, p.none, sn);
  }
  return p;
}

// The trees fitted on the models `chosen` (indices into `models`).
Parameters fit_on(const std::vector<Model>& models, const std::vector<std::size_t>& chosen) {
  Shells shells;
  for (const std::size_t m : chosen)
    for (const LabelledShell& x : models[m].shells) shells.push_back(&x);
  return train(shells);
}

// The trees fitted on every model but `leave_out` (on all of them when it is models.size()).
Parameters fit_parameters(const std::vector<Model>& models, std::size_t leave_out) {
  std::vector<std::size_t> chosen;
  for (std::size_t m = 0; m < models.size(); ++m)
    if (m != leave_out) chosen.push_back(m);
  return fit_on(models, chosen);
}

// What the strategy decides for a shell, scored: the winner's raw probability and whether it moves
// the shell right.
struct Prediction {
  std::size_t model, shell;
  double probability;
  bool right, rigid;
  int joint;
};

std::vector<Prediction> predict(const std::vector<Model>& models, std::size_t m, Parameters p) {
  p.calibration_scale = 1;
  p.calibration_offset = 0;
  std::vector<Prediction> out;
  for (std::size_t s = 0; s < models[m].shells.size(); ++s) {
    const LabelledShell& x = models[m].shells[s];
    const ShellAssignment a =
        bone_rank::decide(models[m].skeleton, x.candidates, p, RigidOptions{});
    const auto& j = x.candidates.joints;
    const std::size_t k = std::find(j.begin(), j.end(), a.joint) - j.begin();
    out.push_back({m, s, a.confidence, x.good[k] != 0, x.rigid, a.joint});
  }
  return out;
}

double logit(double p) {
  const double q = std::clamp(p, 1e-9, 1 - 1e-9);
  return std::log(q / (1 - q));
}

// Platt scaling: the scale and offset of the logit that best predict moving right (Newton's
// method on the log loss, from the identity), over the predictions of other models than `skip`.
std::pair<double, double> platt(const std::vector<Prediction>& preds, std::size_t skip) {
  double a = 1, b = 0;
  for (int it = 0; it < 50; ++it) {
    double ga = 0, gb = 0, haa = 1e-6, hab = 0, hbb = 1e-6;
    for (const Prediction& p : preds) {
      if (p.model == skip) continue;
      const double z = logit(p.probability), q = 1 / (1 + std::exp(-(a * z + b)));
      const double r = q - (p.right ? 1.0 : 0.0), w = q * (1 - q);
      ga += r * z;
      gb += r;
      haa += w * z * z;
      hab += w * z;
      hbb += w;
    }
    const double det = haa * hbb - hab * hab;
    if (!(det > 0)) break;
    a -= (hbb * ga - hab * gb) / det;
    b -= (haa * gb - hab * ga) / det;
  }
  return {a, b};
}

struct Figures {
  std::size_t shells = 0, rigid = 0, rigid_right = 0, flagged = 0, silent = 0;
  std::array<std::size_t, 10> bin{}, bin_right{};
};

void add(Figures& f, const Prediction& p, double confidence) {
  ++f.shells;
  f.rigid += p.rigid;
  f.rigid_right += p.rigid && p.right;
  const bool flagged = confidence < kFlagBelow;
  f.flagged += flagged;
  f.silent += !flagged && !p.right;
  const std::size_t b = std::min<std::size_t>(9, static_cast<std::size_t>(confidence * 10));
  ++f.bin[b];
  f.bin_right[b] += p.right;
}

double percent(std::size_t a, std::size_t b) {
  return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 100.0;
}

std::string figures_line(const std::string& name, const Figures& f) {
  return fmt::format(
      "  {:<28} rigid moves right {:>3}/{:<3} ({:5.1f}%)  flagged {:>3}/{:<3} "
      "({:4.1f}%)  silent {:>2} ({:.1f}%)\n",
      name, f.rigid_right, f.rigid, percent(f.rigid_right, f.rigid), f.flagged, f.shells,
      percent(f.flagged, f.shells), f.silent, percent(f.silent, f.shells));
}

std::string calibration_table(const Figures& f) {
  std::string out = "  confidence   shells  move right\n";
  std::size_t hi = 0, hi_right = 0;
  for (std::size_t b = 0; b < 10; ++b) {
    out +=
        fmt::format("  {:.1f} .. {:.1f}   {:>6}  {:>9.1f}%\n", 0.1 * static_cast<double>(b),
                    0.1 * static_cast<double>(b + 1), f.bin[b], percent(f.bin_right[b], f.bin[b]));
    if (b == 9) {
      hi = f.bin[b];
      hi_right = f.bin_right[b];
    }
  }
  out += fmt::format("  >= 0.9      {:>6}  {:>9.1f}%\n", hi, percent(hi_right, hi));
  return out;
}

std::string figures_block(const std::string& title, const std::vector<Model>& models,
                          const std::vector<Prediction>& preds,
                          const std::vector<std::pair<double, double>>& calibration) {
  std::vector<Figures> per(models.size());
  Figures total;
  for (const Prediction& p : preds) {
    const auto [a, b] = calibration[p.model];
    const double c = 1 / (1 + std::exp(-(a * logit(p.probability) + b)));
    add(per[p.model], p, c);
    add(total, p, c);
  }
  std::string out = title + "\n";
  double worst = 100;
  for (std::size_t m = 0; m < models.size(); ++m) {
    out += figures_line(models[m].name, per[m]);
    worst = std::min(worst, percent(per[m].rigid_right, per[m].rigid));
  }
  out += figures_line("total", total);
  out += fmt::format("  the worst model: {:.1f}% of its rigid shells move right\n", worst);
  return out + calibration_table(total);
}

}  // namespace

Fit fit_all(const std::vector<Model>& models) {
  const std::size_t none = models.size();
  std::vector<Prediction> cv, in_sample;
  for (std::size_t m = 0; m < models.size(); ++m) {
    const std::vector<Prediction> p = predict(models, m, fit_parameters(models, m));
    cv.insert(cv.end(), p.begin(), p.end());
  }
  Fit fit;
  fit.parameters = fit_parameters(models, none);
  std::tie(fit.parameters.calibration_scale, fit.parameters.calibration_offset) = platt(cv, none);
  for (std::size_t m = 0; m < models.size(); ++m) {
    const std::vector<Prediction> p = predict(models, m, fit.parameters);
    in_sample.insert(in_sample.end(), p.begin(), p.end());
  }
  std::vector<std::pair<double, double>> cv_calibration,
      shipped(models.size(), {fit.parameters.calibration_scale, fit.parameters.calibration_offset});
  for (std::size_t m = 0; m < models.size(); ++m) cv_calibration.push_back(platt(cv, m));
  for (const Prediction& p : cv) {
    if (!p.rigid || p.right) continue;
    const Model& m = models[p.model];
    const LabelledShell& x = m.shells[p.shell];
    std::string good;
    for (std::size_t k = 0; k < x.good.size(); ++k)
      if (x.good[k]) good += " " + m.skeleton[x.candidates.joints[k]].id;
    fit.errors += fmt::format("{} shell {}: {} ({:.2f}); right:{}\n", m.name, p.shell,
                              m.skeleton[p.joint].id, p.probability, good);
  }
  fit.report = figures_block(
      "Leave one model out (each model decided by parameters and a calibration fitted without it):",
      models, cv, cv_calibration);
  fit.report +=
      figures_block("In sample (the shipped parameters on the models they were fitted on):", models,
                    in_sample, shipped);
  return fit;
}

namespace {

std::string forest_text(const std::string& name, const bone_rank::Forest& f) {
  std::string out = fmt::format("out.{}.roots = {{", name);
  for (std::size_t i = 0; i < f.roots.size(); ++i)
    out += fmt::format("{}{}", i ? ", " : "", f.roots[i]);
  out += fmt::format("}};\nout.{}.nodes = {{\n", name);
  for (const bone_rank::TreeNode& n : f.nodes)
    out += n.feature < 0 ? fmt::format("    {{-1, 0, -1, -1, {:.17g}}},\n", n.value)
                         : fmt::format("    {{{}, {:.17g}, {}, {}, 0}},\n", n.feature, n.threshold,
                                       n.left, n.right);
  return out + "};\n";
}

}  // namespace

std::string parameters_text(const Parameters& p, const std::vector<Model>& models) {
  std::string names;
  for (const Model& m : models) names += "//   " + m.name + "\n";
  std::string out = fmt::format(
      "// The parameters of bone_rank, written by tools/fit_bone_rank from {} models:\n{}"
      "// Do not edit: rebuild with build/tools/fit_bone_rank --write "
      "skinning/bone_rank_parameters.inc\n//   ../shared/models ../shared/models/corpus/rigid\n"
      "// Features: see rank_features.h (candidate features by CandidateFeature, none by "
      "ShellFeature).\n",
      models.size(), names);
  out += forest_text("candidate", p.candidate) + forest_text("none", p.none);
  out += fmt::format("out.calibration_scale = {:.17g};\nout.calibration_offset = {:.17g};\n",
                     p.calibration_scale, p.calibration_offset);
  return out;
}

namespace {

// `count` of the indices 0 .. n-1 but `skip`, drawn without replacement by a Fisher-Yates shuffle
// from a generator seeded with `seed` (std::mt19937_64 is the same sequence on every platform, and
// the shuffle is written out here, so the draw is too).
std::vector<std::size_t> draw_models(std::size_t n, std::size_t skip, std::size_t count,
                                     std::uint64_t seed) {
  std::vector<std::size_t> pool;
  for (std::size_t m = 0; m < n; ++m)
    if (m != skip) pool.push_back(m);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < count && i + 1 < pool.size(); ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng() % (pool.size() - i));
    std::swap(pool[i], pool[j]);
  }
  pool.resize(std::min(count, pool.size()));
  std::sort(pool.begin(), pool.end());
  return pool;
}

// The training sizes of the curve: 2, 4, then every 3 models, and all the others.
std::vector<std::size_t> curve_sizes(std::size_t others) {
  std::vector<std::size_t> sizes;
  for (std::size_t n = 2; n < others; n = n < 4 ? 4 : n + 3) sizes.push_back(n);
  if (others >= 1) sizes.push_back(others);
  return sizes;
}

}  // namespace

std::string learning_curve(const std::vector<Model>& models, int repeats) {
  const std::size_t others = models.size() - 1;
  std::string out = fmt::format(
      "Learning curve (each model decided by trees fitted on a random n of the {} others; "
      "the mean of {} draws, one where n is all of them):\n  training models  rigid moves right\n",
      others, repeats);
  std::vector<double> log_n, share;
  for (const std::size_t n : curve_sizes(others)) {
    const int draws = n == others ? 1 : repeats;
    std::size_t rigid = 0, right = 0;
    for (int r = 0; r < draws; ++r)
      for (std::size_t m = 0; m < models.size(); ++m) {
        const std::uint64_t seed = 1000003ULL * n + 7919ULL * static_cast<std::uint64_t>(r) + m;
        for (const Prediction& p :
             predict(models, m, fit_on(models, draw_models(models.size(), m, n, seed)))) {
          rigid += p.rigid;
          right += p.rigid && p.right;
        }
      }
    const double pct = percent(right, rigid);
    out += fmt::format("  {:>15}  {:>16.1f}%\n", n, pct);
    log_n.push_back(std::log2(static_cast<double>(n)));
    share.push_back(pct);
  }
  // The least-squares slope of the share against log2(n): points gained per doubling of the data.
  const double k = static_cast<double>(log_n.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < log_n.size(); ++i) {
    sx += log_n[i];
    sy += share[i];
    sxx += log_n[i] * log_n[i];
    sxy += log_n[i] * share[i];
  }
  const double d = k * sxx - sx * sx;
  if (log_n.size() >= 2 && d > 0)
    out += fmt::format("  {:.1f} points per doubling of the training models (least squares)\n",
                       (k * sxy - sx * sy) / d);
  return out;
}

}  // namespace autorig::fit_rank
