#include "modules/limb.h"

#include <algorithm>

namespace autorig {

OptionSpec ModuleLimb::twist_option(const std::string& segments) {
  return integer_option("twist_joints", 0, "number of twist joints along each of the " + segments,
                        0, 6);
}

std::vector<OptionSpec> ModuleLimb::ik_options() {
  return {
      boolean_option("ik", true,
                     "an IK control at the wrist, ankle or paw with a pole and an IK/FK switch"),
      number_option("pole_distance", 0.5,
                    "how far the pole control stands out from the elbow or knee, in lengths "
                    "of the limb",
                    0.01, 100)};
}

std::vector<OptionSpec> ModuleLimb::with_ik_options(std::vector<OptionSpec> own) {
  for (OptionSpec& o : ik_options()) own.push_back(std::move(o));
  return own;
}

void ModuleLimb::add_controls(const ControlContext& context, ControlRig& out) const {
  if (options().boolean("fk")) add_fk_chain(context, context.chains.front(), out);
  const std::vector<std::string> labels = main_labels(), plane = bend_plane();
  if (options().boolean("ik") && !plane.empty()) {
    auto first = std::find(labels.begin(), labels.end(), plane.front());
    auto tip = std::find(labels.begin(), labels.end(), ik_tip());
    std::vector<std::string> bones;
    for (auto it = first; it < tip; ++it) bones.push_back(id(*it));
    if (!bones.empty() && tip != labels.end())
      add_ik(context, "", bones, id(*tip), id(plane[1]), ik_default(), out);
  }
  for (const TwistSegment& segment : twist_segments()) {
    const std::vector<std::string> twists = twist_labels(segment);
    for (std::size_t k = 0; k < twists.size(); ++k)
      out.drivers.push_back({DriverKind::twist, id(twists[k]), id(segment.to),
                             static_cast<double>(k + 1) / static_cast<double>(twists.size() + 1)});
  }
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
