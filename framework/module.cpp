#include "framework/module.h"

namespace autorig {

ModuleBase::ModuleBase(ModuleSpec spec, const Naming& naming)
    : spec_(std::move(spec)), naming_(naming) {}

std::string ModuleBase::instance_name() const {
  return naming_.format(spec_.name, spec_.side, "");
}

std::string ModuleBase::id(const std::string& label) const {
  return naming_.format(spec_.name, spec_.side, label);
}

std::string ModuleBase::id(const std::string& name, Side side, const std::string& label) const {
  return naming_.format(name, side, label);
}

ChainDef ModuleBase::make_chain(const std::string& key, const std::vector<std::string>& labels,
                                const std::string& attach, const std::string& name) const {
  ChainDef chain;
  chain.key = key;
  chain.labels = labels;
  chain.attach = attach;
  const std::string& base = name.empty() ? spec_.name : name;
  for (const auto& label : labels) chain.ids.push_back(naming_.format(base, spec_.side, label));
  return chain;
}

void ModuleBase::place_chain(const ModuleGuides& guides, const ChainDef& chain,
                             std::map<std::string, Vec3>& out) {
  std::vector<Vec3> positions = guides.chain(chain.key, chain.ids);
  for (std::size_t i = 0; i < chain.ids.size(); ++i) out[chain.ids[i]] = positions[i];
}

std::optional<Vec3> ModuleBase::guided_position(const ModuleGuides& guides,
                                                const std::string& joint_id,
                                                const std::vector<GuideSource>& sources) {
  if (auto p = guides.joint(joint_id)) return p;
  for (const GuideSource& source : sources) {
    if (source.kind == GuideSource::Kind::point) {
      if (auto p = guides.point(source.key)) return p;
    } else if (const GuideLine* line = guides.line(source.key)) {
      return source.kind == GuideSource::Kind::line_start ? line->points.front()
                                                          : line->points.back();
    }
  }
  return std::nullopt;
}

std::map<std::string, Vec3> ModuleBase::place(const ModuleGuides& guides) const {
  std::map<std::string, Vec3> out;
  for (const ChainDef& chain : chains()) place_chain(guides, chain, out);
  return out;
}

std::vector<std::string> ModuleBase::numbered_labels(int n) const {
  std::vector<std::string> labels;
  for (int i = 1; i <= n; ++i) labels.push_back(naming().number(i));
  labels.push_back(naming().end_label);
  return labels;
}

std::vector<OptionSpec> ModuleBasic::basic_options(int default_length, const std::string& what) {
  return {integer_option("length", default_length,
                         "number of " + what + " joints, not counting the end joint", 1, 1000)};
}

std::vector<ChainDef> ModuleBasic::chains() const {
  return {make_chain("", numbered_labels(length()))};
}

}  // namespace autorig
