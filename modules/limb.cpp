#include "modules/limb.h"

namespace autorig {

OptionSpec ModuleLimb::twist_option(const std::string& segments) {
  return integer_option("twist_joints", 0, "number of twist joints along each of the " + segments,
                        0, 6);
}

int ModuleLimb::twist_count() const {
  return options().values().count("twist_joints") ? options().integer("twist_joints") : 0;
}

std::vector<std::string> ModuleLimb::twist_labels(const TwistSegment& segment) const {
  std::vector<std::string> labels;
  for (int k = 1; k <= twist_count(); ++k)
    labels.push_back(segment.name + "_twist_" + naming().number(k));
  return labels;
}

std::vector<ChainDef> ModuleLimb::chains() const {
  std::vector<ChainDef> out = {make_chain("", main_labels())};
  for (const std::string& label : bend_plane()) out.front().plane.push_back(id(label));
  for (const TwistSegment& segment : twist_segments())
    for (const std::string& label : twist_labels(segment))
      out.push_back(make_chain(label, {label}, id(segment.from)));
  return out;
}

Vec3 ModuleLimb::guided_or(const ModuleGuides& guides, const std::string& label,
                           const Vec3& derived) const {
  return guided_position(guides, id(label),
                         {GuideSource::point(label), GuideSource::line_start(label)})
      .value_or(derived);
}

std::map<std::string, Vec3> ModuleLimb::place(const ModuleGuides& guides) const {
  std::map<std::string, Vec3> out;
  place_chain(guides, make_chain("", main_labels()), out);
  for (const TwistSegment& segment : twist_segments()) {
    std::vector<std::string> labels = twist_labels(segment);
    const Vec3 from = out.at(id(segment.from));
    const Vec3 to = out.at(id(segment.to));
    for (std::size_t k = 0; k < labels.size(); ++k) {
      double t = static_cast<double>(k + 1) / static_cast<double>(labels.size() + 1);
      out[id(labels[k])] = guided_or(guides, labels[k], from + t * (to - from));
    }
  }
  return out;
}

}  // namespace autorig
