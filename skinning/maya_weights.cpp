// Maya's deformerWeights XML (see maya_weights.h for the format and the choices made).
#include "skinning/maya_weights.h"

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <unordered_set>

#include <fmt/format.h>

#include "framework/error.h"

namespace autorig {
namespace {

bool is_letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_name_char(char c) {
  return is_letter(c) || (c >= '0' && c <= '9');
}

// One node name without namespace: letters, digits and '_', not starting with a digit.
std::string legal_name(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 1);
  for (char c : text) out += is_name_char(c) ? c : '_';
  if (out.empty() || !is_letter(out.front())) out.insert(out.begin(), '_');
  return out;
}

// Text for an XML attribute value in double quotes.
std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '\n':
        out += "&#10;";
        break;
      case '\r':
        out += "&#13;";
        break;
      case '\t':
        out += "&#9;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Fixed decimals, never "-0.000000".
std::string fixed(double value, int decimals) {
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

}  // namespace

bool is_maya_node_name(const std::string& name) {
  if (name.empty()) return false;
  std::size_t begin = 0;
  while (true) {
    std::size_t end = name.find(':', begin);
    std::string part =
        name.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (part.empty() || !is_letter(part.front()) ||
        !std::all_of(part.begin(), part.end(), is_name_char))
      return false;
    if (end == std::string::npos) return true;
    begin = end + 1;
  }
}

std::vector<std::string> maya_node_names(const Skeleton& skeleton) {
  std::vector<std::string> ids;
  ids.reserve(skeleton.size());
  for (const Joint& joint : skeleton.joints()) ids.push_back(joint.id);
  return maya_node_names(ids);
}

std::vector<std::string> maya_node_names(const std::vector<std::string>& ids) {
  std::vector<std::string> names;
  names.reserve(ids.size());
  std::unordered_set<std::string> taken;
  for (const std::string& id : ids) {
    std::string base = legal_name(id), name = base;
    for (int n = 1; taken.count(name); ++n) name = fmt::format("{}_{}", base, n);
    taken.insert(name);
    names.push_back(std::move(name));
  }
  return names;
}

std::string maya_shape_name(const std::string& mesh_file) {
  std::string stem = std::filesystem::path(mesh_file).stem().string();
  return legal_name(stem.empty() ? std::string("autorig") : stem) + "Shape";
}

std::string maya_weights_xml(const Mesh& mesh, const Skeleton& skeleton, const Weights& weights,
                             const MayaWeightsOptions& options) {
  const std::size_t n = mesh.vertex_count();
  if (weights.vertex_count() != n)
    throw Error(
        mesh.file, "",
        fmt::format("the weights cover {} vertices, the mesh has {}", weights.vertex_count(), n));
  const std::string shape = options.shape.empty() ? maya_shape_name(mesh.file) : options.shape;
  auto check_name = [](const std::string& name, const char* what) {
    if (!is_maya_node_name(name))
      throw Error("", "",
                  fmt::format("'{}' is not a Maya node name for the {} (letters, digits and _, "
                              "not starting with a digit; ':' between namespaces)",
                              name, what));
  };
  check_name(shape, "shape");
  check_name(options.deformer, "deformer");
  if (options.weight_precision < 1 || options.weight_precision > 9)
    throw Error("", "",
                fmt::format("weight precision {} is outside 1..9", options.weight_precision));

  // Per joint, its (vertex, weight) pairs in vertex order.
  std::vector<std::vector<std::pair<std::uint32_t, float>>> per_joint(skeleton.size());
  for (std::size_t v = 0; v < n; ++v)
    for (std::uint32_t i = weights.start[v]; i < weights.start[v + 1]; ++i) {
      const Influence& inf = weights.influences[i];
      if (inf.joint < 0 || static_cast<std::size_t>(inf.joint) >= skeleton.size())
        throw Error(mesh.file, fmt::format("vertex {}", v),
                    fmt::format("weight on joint {}, which the skeleton ({} joints) lacks",
                                inf.joint, skeleton.size()));
      if (inf.weight != 0.0f)
        per_joint[inf.joint].emplace_back(static_cast<std::uint32_t>(v), inf.weight);
    }

  std::string out;
  out.reserve(96 * n + 64 * weights.influences.size() + 256 * skeleton.size() + 512);
  auto to = std::back_inserter(out);

  out += "<?xml version=\"1.0\"?>\n<deformerWeight>\n";
  fmt::format_to(to, "  <headerInfo fileName=\"{}\" worldMatrix=\"",
                 escape(options.file_name.empty() ? mesh.file : options.file_name));
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) fmt::format_to(to, "{} ", fixed(r == c ? 1.0 : 0.0, 6));
  out += "\"/>\n";

  fmt::format_to(to, "  <shape name=\"{}\" group=\"{}\" stride=\"3\" size=\"{}\" max=\"{}\">\n",
                 escape(shape), options.group, n, n);
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3f& p = mesh.positions[v];
    fmt::format_to(to, "    <point index=\"{}\" value=\"{} {} {}\"/>\n", v, fixed(p.x(), 6),
                   fixed(p.y(), 6), fixed(p.z(), 6));
  }
  out += "  </shape>\n";

  const std::vector<std::string> names = maya_node_names(skeleton);
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    const auto& points = per_joint[j];
    fmt::format_to(
        to,
        "  <weights deformer=\"{}\" source=\"{}\" shape=\"{}\" layer=\"{}\" defaultValue=\"0.000\" "
        "size=\"{}\" max=\"{}\">\n",
        escape(options.deformer), escape(names[j]), escape(shape), j, points.size(),
        points.empty() ? 0u : points.back().first);
    for (const auto& [v, w] : points)
      fmt::format_to(to, "    <point index=\"{}\" value=\"{}\"/>\n", v,
                     fixed(w, options.weight_precision));
    out += "  </weights>\n";
  }
  out += "</deformerWeight>\n";
  return out;
}

}  // namespace autorig
