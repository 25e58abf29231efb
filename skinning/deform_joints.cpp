// The decision of deform_joints.h. Plain functions of the skeleton, the mesh's box and the options:
// the same inputs give the same flags and the same list, in skeleton order.
#include "skinning/deform_joints.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

#include <fmt/format.h>

#include "framework/closest_word.h"
#include "framework/error.h"

namespace autorig {
namespace {

enum class CharClass { lower, upper, digit, other };

CharClass char_class(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x80) return CharClass::lower;  // a byte of a UTF-8 letter: part of a word
  if (std::islower(u)) return CharClass::lower;
  if (std::isupper(u)) return CharClass::upper;
  if (std::isdigit(u)) return CharClass::digit;
  return CharClass::other;
}

// Whether a new word starts at name[i] (name[i] is a letter or a digit).
bool starts_word(const std::string& name, std::size_t i) {
  if (i == 0) return true;
  const CharClass before = char_class(name[i - 1]), here = char_class(name[i]);
  if (before == CharClass::other) return true;
  if ((before == CharClass::digit) != (here == CharClass::digit)) return true;
  if (before == CharClass::lower && here == CharClass::upper) return true;
  // "IKTarget": the T begins a word, as the lower-case letter after it shows.
  return before == CharClass::upper && here == CharClass::upper && i + 1 < name.size() &&
         char_class(name[i + 1]) == CharClass::lower;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Whole words that name a joint that moves no mesh (deform_joints.h lists them).
constexpr std::array<std::string_view, 17> kControlWords = {
    "ik",     "fk",      "pole", "target", "tgt",  "ctrl", "ctl", "control",  "controller",
    "helper", "locator", "aim",  "dummy",  "null", "mch",  "nub", "footsteps"};
// Long words that also count at the end of a longer word ("legcontrol").
constexpr std::array<std::string_view, 6> kControlEndings = {"control", "controller", "ctrl",
                                                             "target",  "locator",    "helper"};

bool is_control_word(const std::string& token) {
  const std::string t = lower(token);
  for (std::string_view w : kControlWords)
    if (t == w) return true;
  for (std::string_view w : kControlEndings)
    if (t.size() > w.size() && t.compare(t.size() - w.size(), w.size(), w) == 0) return true;
  return false;
}

bool first_word_is_def(const std::string& name) {
  const std::vector<std::string> words = name_tokens(name);
  return !words.empty() && lower(words.front()) == "def";
}

double distance_to_box(const Box& box, const Vec3& p) {
  const Vec3 below = (box.lo - p).cwiseMax(0.0), above = (p - box.hi).cwiseMax(0.0);
  return below.cwiseMax(above).norm();
}

std::size_t deforming_count(const std::vector<char>& deform) {
  return static_cast<std::size_t>(std::count(deform.begin(), deform.end(), 1));
}

// Joints of an imported skeleton (no module made them) that `rule` marks, each with its reason.
template <class Rule>
std::vector<LeftOutJoint> imported_matching(const Skeleton& skeleton,
                                            const std::vector<char>& deform, LeftOutRule kind,
                                            Rule rule) {
  std::vector<LeftOutJoint> out;
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    if (!deform[j] || !skeleton[j].module.empty()) continue;
    std::string why;
    if (rule(skeleton[j], why)) out.push_back({static_cast<int>(j), kind, std::move(why)});
  }
  return out;
}

// Per joint: whether a child of it has no control word in its name. Such a joint is a bone of the
// hierarchy the mesh hangs on, whatever its name says: Blender's animal rigs (the quadrupeds of
// the organic corpus) root each foot at an "IKFrontLeg.L" whose child is the hoof, and the artist
// weighted both. A control that moves no mesh (a pole, an IK target, a handle) is a leaf, or
// parents only other controls (a reverse-foot rig's pivots).
std::vector<char> parents_deforming_bone(const Skeleton& skeleton) {
  std::vector<char> out(skeleton.size(), 0);
  for (const Joint& j : skeleton.joints())
    if (j.parent >= 0 && non_deforming_token(j.id).empty()) out[j.parent] = 1;
  return out;
}

// Whether the rig names its deforming bones by a first word `DEF` (Blender Rigify's `DEF-spine`,
// beside its `ORG-` and `MCH-` bones and its controls), which it does for two joints or more.
bool names_deform_bones(const Skeleton& skeleton) {
  std::size_t named = 0;
  for (const Joint& j : skeleton.joints())
    if (j.module.empty() && first_word_is_def(j.id)) ++named;
  return named >= 2;
}

// Turns the joints off, unless that would leave none that deforms (then nothing changes).
void apply_automatic(const std::vector<LeftOutJoint>& marked, DeformJoints& d) {
  std::vector<char> trial = d.deform;
  for (const LeftOutJoint& m : marked) trial[m.joint] = 0;
  if (marked.empty() || deforming_count(trial) == 0) return;
  d.deform = std::move(trial);
  d.left_out.insert(d.left_out.end(), marked.begin(), marked.end());
}

// The skeleton indices of `names`, in their order; an unknown or empty name is an Error naming
// `option` and the closest joint.
std::vector<int> joints_named(const Skeleton& skeleton, const std::vector<std::string>& names,
                              const std::string& option) {
  std::vector<std::string> ids;
  for (const Joint& j : skeleton.joints()) ids.push_back(j.id);
  std::vector<int> out;
  for (const std::string& name : names) {
    if (const std::optional<int> j = skeleton.find(name)) {
      out.push_back(*j);
      continue;
    }
    std::string message =
        name.empty() ? "an empty joint name" : fmt::format("the rig has no joint named '{}'", name);
    const std::string near = name.empty() ? "" : closest(name, ids);
    if (!near.empty()) message += fmt::format(" (did you mean '{}'?)", near);
    throw Error("", option, message);
  }
  return out;
}

void apply_options(const Skeleton& skeleton, const DeformJointOptions& o, DeformJoints& d) {
  const std::vector<int> only = joints_named(skeleton, o.only, o.only_option);
  const std::vector<int> never = joints_named(skeleton, o.never, o.never_option);
  for (int j : never)
    if (std::find(only.begin(), only.end(), j) != only.end())
      throw Error("", o.never_option,
                  fmt::format("joint '{}' is also in {}: it cannot both deform and not",
                              skeleton[j].id, o.only_option));
  std::vector<char> listed(skeleton.size(), 0);
  for (int j : only) listed[j] = 1;
  for (std::size_t j = 0; j < skeleton.size() && !only.empty(); ++j) {
    if (!listed[j] && d.deform[j])
      d.left_out.push_back(
          {static_cast<int>(j), LeftOutRule::only_option, fmt::format("not in {}", o.only_option)});
    d.deform[j] = listed[j];
  }
  for (int j : never)
    if (d.deform[j]) {
      d.deform[j] = 0;
      d.left_out.push_back({j, LeftOutRule::never_option, o.never_option});
    }
  if (!skeleton.empty() && deforming_count(d.deform) == 0)
    throw Error("", o.only.empty() ? o.never_option : o.only_option,
                "no joint would deform: every shell needs a joint that moves it");
}

}  // namespace

std::vector<std::string> name_tokens(const std::string& name) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (char_class(name[i]) == CharClass::other) continue;
    if (starts_word(name, i) || out.empty()) out.emplace_back();
    out.back() += name[i];
  }
  return out;
}

std::string non_deforming_token(const std::string& name) {
  for (const std::string& token : name_tokens(name))
    if (is_control_word(token)) return token;
  return "";
}

Box mesh_box(const Mesh& mesh) {
  if (mesh.positions.empty()) return {Vec3::Zero(), Vec3::Zero()};
  Box box{mesh.positions.front().cast<double>(), mesh.positions.front().cast<double>()};
  for (const Vec3f& p : mesh.positions) {
    box.lo = box.lo.cwiseMin(p.cast<double>());
    box.hi = box.hi.cwiseMax(p.cast<double>());
  }
  return box;
}

DeformJoints decide_deform_joints(const Skeleton& skeleton, const Box& box,
                                  const DeformJointOptions& options) {
  DeformJoints d;
  for (const Joint& j : skeleton.joints()) d.deform.push_back(j.deform ? 1 : 0);
  // A list of the joints that deform is the whole answer: no rule adds to it.
  if (options.automatic && options.only.empty()) {
    const std::vector<char> parents_a_bone = parents_deforming_bone(skeleton);
    apply_automatic(imported_matching(skeleton, d.deform, LeftOutRule::name,
                                      [&](const Joint& j, std::string& why) {
                                        const std::string token = non_deforming_token(j.id);
                                        why = "name: " + token;
                                        const int index = *skeleton.find(j.id);
                                        return !token.empty() && !parents_a_bone[index];
                                      }),
                    d);
    if (names_deform_bones(skeleton))
      apply_automatic(imported_matching(skeleton, d.deform, LeftOutRule::name,
                                        [&](const Joint& j, std::string& why) {
                                          why = "name: not a DEF bone";
                                          return !first_word_is_def(j.id);
                                        }),
                      d);
    const double limit = options.outside_fraction * (box.hi - box.lo).norm();
    if (limit > 0)
      apply_automatic(imported_matching(skeleton, d.deform, LeftOutRule::outside,
                                        [&](const Joint& j, std::string& why) {
                                          why = "outside the mesh";
                                          return distance_to_box(box, j.position) > limit;
                                        }),
                      d);
  }
  apply_options(skeleton, options, d);
  std::sort(d.left_out.begin(), d.left_out.end(),
            [](const LeftOutJoint& a, const LeftOutJoint& b) { return a.joint < b.joint; });
  return d;
}

Skeleton with_deform_flags(const Skeleton& skeleton, const DeformJoints& decision) {
  Skeleton out = skeleton;
  for (std::size_t j = 0; j < out.size() && j < decision.deform.size(); ++j)
    out[j].deform = decision.deform[j] != 0;
  return out;
}

std::string left_out_summary(const Skeleton& skeleton, const std::vector<LeftOutJoint>& left_out) {
  if (left_out.empty()) return "";
  std::vector<std::string> parts;
  for (const LeftOutJoint& l : left_out)
    parts.push_back(fmt::format("{} ({})", skeleton[l.joint].id, l.why));
  return fmt::format("left out {} joint{} that do{} not deform: {}", left_out.size(),
                     left_out.size() == 1 ? "" : "s", left_out.size() == 1 ? "es" : "",
                     fmt::join(parts, ", "));
}

const char* rule_name(LeftOutRule rule) {
  switch (rule) {
    case LeftOutRule::name:
      return "name";
    case LeftOutRule::outside:
      return "outside";
    case LeftOutRule::only_option:
      return "deform_joints";
    case LeftOutRule::never_option:
      return "no_deform";
  }
  return "";
}

}  // namespace autorig
