#include "framework/module.h"

#include <algorithm>
#include <cctype>
#include <set>

#include <fmt/format.h>

#include "framework/error.h"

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

std::vector<OptionSpec> ModuleBasic::basic_options(const nlohmann::json& default_length,
                                                   const std::string& what) {
  OptionSpec length = integer_option(
      "length", default_length,
      "number of " + (what.empty() ? "" : what + " ") + "joints, not counting the end joint" +
          (default_length.is_null() ? "; required unless joint_names names them" : ""),
      1, 1000);
  if (default_length.is_null()) length.unless = "joint_names";
  return {length,
          string_list_option("joint_names", nlohmann::json::array(),
                             "labels of the joints in chain order instead of numbers "
                             "(coxa, femur, tibia, tarsus); their count is the length"),
          boolean_option("ik", false,
                         "an IK control at the tip of each chain of two bones or more, with an "
                         "IK/FK switch (a tail, a spine, a claw's finger)")};
}

ModuleBasic::ModuleBasic(ModuleSpec spec, const Naming& naming)
    : ModuleBase(std::move(spec), naming) {
  std::vector<std::string> names = joint_names();
  if (names.empty()) {
    if (options().raw("length").is_null())
      throw Error(this->spec().file, this->spec().pointer,
                  "option 'joint_names' is empty: give the chain's joint names or its length");
    return;
  }
  auto fail = [&](const std::string& message) {
    throw Error(this->spec().file, this->spec().pointer, message);
  };
  std::set<std::string> seen;
  for (const std::string& label : names) {
    bool word = !label.empty() && std::all_of(label.begin(), label.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!word)
      fail(fmt::format("joint name '{}' in 'joint_names' must be letters, digits and underscores",
                       label));
    if (label == this->naming().end_label)
      fail(
          fmt::format("joint name '{}' in 'joint_names' is the end joint's label; the chain adds "
                      "its end joint by itself",
                      label));
    if (!seen.insert(label).second)
      fail(fmt::format("option 'joint_names' names '{}' twice", label));
  }
  if (options().given("length") && options().integer("length") != static_cast<int>(names.size()))
    fail(fmt::format("option 'length' is {} but 'joint_names' names {} joints; give one of them",
                     options().integer("length"), names.size()));
}

std::vector<std::string> ModuleBasic::joint_names() const {
  return options().strings("joint_names");
}

int ModuleBasic::length() const {
  std::vector<std::string> names = joint_names();
  if (!names.empty()) return static_cast<int>(names.size());
  return options().integer("length");
}

std::vector<std::string> ModuleBasic::chain_labels() const {
  std::vector<std::string> labels = joint_names();
  if (labels.empty()) return numbered_labels(options().integer("length"));
  labels.push_back(naming().end_label);
  return labels;
}

std::vector<ChainDef> ModuleBasic::chains() const {
  return {make_chain("", chain_labels())};
}

}  // namespace autorig
