#include "framework/builder.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <unordered_set>

#include <fmt/format.h>

#include "framework/error.h"
#include "framework/input_limits.h"
#include "framework/registry.h"
#include "framework/skeleton_json.h"

namespace autorig {

using nlohmann::json;

namespace {

struct Instance {
  std::unique_ptr<ModuleBase> module;
  std::vector<ChainDef> chains;
  int source = -1;             // for a mirror twin: the instance it mirrors
  int twin = -1;               // for a mirrored module: its twin
  std::string parent;          // the joint it attaches to; a twin's maps onto mirrored modules
  std::string parent_pointer;  // where the parent was written (the source's, for a twin)
};

struct JointRef {
  int instance, chain, position;
};

std::string describe(const ModuleSpec& s) {
  return fmt::format("module '{}' ({}, {})", s.name, side_name(s.side), s.pointer);
}

class Builder {
 public:
  Builder(const RigTemplate& t, const GuideFile* guides, bool require_positions)
      : t_(t), guides_(guides), require_positions_(require_positions) {}

  // Runs once per Builder. The warnings about positions hold only when every module was placed
  // from its guides; with no guides anywhere none is (every module type's place() needs a guide
  // point or line), so placed_all_ is false then.
  Rig run() {
    instantiate();
    order_joints();
    place();
    orient();
    Rig rig = assemble();
    add_controls(rig);
    warn_second_roots();
    if (placed_all_) {
      const double size = rig_size();
      warn_wrong_side(size);
      warn_far_from_parent(size);
    }
    return rig;
  }

 private:
  const RigTemplate& t_;
  const GuideFile* guides_;
  bool require_positions_;
  std::vector<Instance> instances_;
  std::map<std::string, JointRef> joints_;        // by ID
  std::vector<std::string> order_;                // joint IDs, parents first
  std::map<std::string, std::string> parent_of_;  // joint ID -> parent joint ID ("" for roots)
  std::map<std::string, Vec3> positions_;
  std::map<std::string, Quat> orientations_;
  bool placed_all_ = true;  // false where validation without guides left joints unplaced

 public:
  // What the run found built but probably wrong.
  std::vector<std::string> warnings_;

 private:
  static std::string warning(const std::string& file, const std::string& pointer,
                             const std::string& message) {
    return Error(file, pointer, message).what();
  }

  // Every parentless module after the first is a second root of the skeleton.
  void warn_second_roots() {
    const Instance* first = nullptr;
    for (const Instance& inst : instances_) {
      if (inst.source >= 0 || !inst.parent.empty()) continue;
      const ModuleSpec& s = inst.module->spec();
      if (!first) {
        first = &inst;
        continue;
      }
      const ModuleSpec& root = first->module->spec();
      warnings_.push_back(warning(
          s.file, s.pointer,
          fmt::format("module '{}' has no \"parent\", so it is a second root of the skeleton "
                      "beside module '{}' ({}); give it a parent (a joint ID or "
                      "\"module.joint\")",
                      s.name, root.name, root.pointer)));
    }
  }

  // The diagonal of the box around every joint: the rig's size, which the warnings' rules scale by.
  double rig_size() const {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& [id, p] : positions_) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return positions_.empty() ? 0.0 : (hi - lo).norm();
  }

  // A left module whose joints lie at negative X (the left side is +X), or a right one at +X.
  // Only written modules are checked: a twin mirrors its source's mistake.
  void warn_wrong_side(double size) {
    if (size <= 0) return;
    for (const Instance& inst : instances_) {
      const ModuleSpec& s = inst.module->spec();
      if (inst.source >= 0 || s.side == Side::center) continue;
      double sum = 0;
      int count = 0;
      for (const ChainDef& ch : inst.chains) {
        if (ch.side.value_or(s.side) != s.side) continue;
        for (const std::string& id : ch.ids) {
          sum += positions_.at(id).x();
          ++count;
        }
      }
      if (count == 0) continue;
      double mean = sum / count;
      double wrong = s.side == Side::left ? -mean : mean;
      if (wrong <= kWrongSideTolerance * size) continue;
      warnings_.push_back(warning(
          s.file, s.pointer,
          fmt::format("module '{}' is on the {} side but its joints are guided on the {} (their "
                      "mean X is {:.4g}; the left side is +X, the character facing +Z); guide it "
                      "at {}X, or give it \"side\": \"{}\"",
                      s.name, side_name(s.side), side_name(opposite(s.side)), mean,
                      s.side == Side::left ? "+" : "-", side_name(opposite(s.side)))));
    }
  }

  // A module whose nearest first joint is far from the joint it hangs from.
  void warn_far_from_parent(double size) {
    if (size <= 0) return;
    for (const Instance& inst : instances_) {
      const ModuleSpec& s = inst.module->spec();
      if (inst.source >= 0 || inst.parent.empty()) continue;
      const Vec3& parent = positions_.at(inst.parent);
      double gap = std::numeric_limits<double>::infinity();
      for (const ChainDef& ch : inst.chains)
        if (ch.attach.empty()) gap = std::min(gap, (positions_.at(ch.ids.front()) - parent).norm());
      if (!(gap > kFarFromParent * size)) continue;
      warnings_.push_back(warning(
          s.file, s.pointer,
          fmt::format("module '{}' starts {:.4g} units from its parent joint '{}': {:.2f} of the "
                      "rig's size ({:.4g}, the diagonal of the box around its joints), more than "
                      "{}; check its guides",
                      s.name, gap, inst.parent, gap / size, size, kFarFromParent)));
    }
  }

  // "leg_L": a module name with a side label, as instance names are made.
  std::string naming_with_side(const std::string& name, Side side) const {
    return t_.naming.format(name, side, "");
  }

  // The keys a module answers to in a guides file, in the order they are looked up: its instance
  // name ("leg1_L"), its name ("leg1") and, for a copy of a module with a count, its group's name
  // with the side label ("leg_L") and without it ("leg"). None is empty: a name never is.
  std::vector<std::string> guide_keys(const Instance& inst) const {
    const ModuleSpec& s = inst.module->spec();
    std::vector<std::string> keys = {inst.module->instance_name(), s.name};
    if (!s.group.empty()) {
      keys.push_back(naming_with_side(s.group, s.side));
      keys.push_back(s.group);
    }
    return keys;
  }

  const ChainDef& chain(const JointRef& r) const { return instances_[r.instance].chains[r.chain]; }

  void add_instance(ModuleSpec spec, int source) {
    const ModuleType& type =
        ModuleRegistry::instance().get(spec.type, spec.file, spec.pointer + "/type");
    Instance inst;
    inst.parent_pointer = spec.pointer + "/parent";
    inst.parent = spec.parent;
    inst.module = type.create(std::move(spec), t_.naming);
    inst.chains = inst.module->chains();
    inst.source = source;
    const ModuleSpec& s = inst.module->spec();
    std::size_t made = 0;
    for (const ChainDef& ch : inst.chains) made += ch.ids.size();
    if (joints_.size() + made > max_rig_joints)
      throw Error(
          s.file, s.pointer,
          fmt::format("the rig would have more than {} joints: {} makes {} on top of the {} "
                      "of the modules before it (a count or a length too large?)",
                      max_rig_joints, describe(s), made, joints_.size()));
    int index = static_cast<int>(instances_.size());
    for (std::size_t c = 0; c < inst.chains.size(); ++c) {
      const ChainDef& ch = inst.chains[c];
      if (ch.ids.empty())
        throw Error(s.file, s.pointer, fmt::format("module type '{}' made an empty chain", s.type));
      for (std::size_t k = 0; k < ch.ids.size(); ++k) {
        const std::string& id = ch.ids[k];
        auto [it, fresh] =
            joints_.emplace(id, JointRef{index, static_cast<int>(c), static_cast<int>(k)});
        if (!fresh) {
          const ModuleSpec& other = instances_[it->second.instance].module->spec();
          throw Error(
              s.file, s.pointer,
              fmt::format("duplicate joint ID '{}': made by {} and again by {}; give the modules "
                          "different names or sides, or a naming pattern with {{name}}, {{side}} "
                          "and {{index}}",
                          id, describe(other), describe(s)));
        }
      }
    }
    instances_.push_back(std::move(inst));
  }

  // The twin's joint for a joint of a mirrored module; the ID itself otherwise.
  std::string mirrored_id(const std::string& id) const {
    auto it = joints_.find(id);
    if (it == joints_.end()) return id;
    const Instance& owner = instances_[it->second.instance];
    if (owner.twin < 0) return id;
    const Instance& twin = instances_[owner.twin];
    return twin.chains[it->second.chain].ids[it->second.position];
  }

  // The instances a parent's module name can mean: the modules of that name, on `side` if given.
  std::vector<int> modules_named(const std::string& name, std::optional<Side> side) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      const ModuleSpec& s = instances_[i].module->spec();
      if (s.name == name && (!side || s.side == *side)) out.push_back(static_cast<int>(i));
    }
    return out;
  }

  // The joint ID of a parent given as a joint ID, "module.label" or {"module", "joint", "side"}.
  std::string resolve_parent(Instance& inst) const {
    const ModuleSpec& s = inst.module->spec();
    ParentRef ref = s.parent_ref;
    std::string at = inst.parent_pointer;
    if (ref.module.empty()) {
      if (s.parent.empty() || joints_.count(s.parent)) return s.parent;
      auto dot = s.parent.find('.');
      if (dot == std::string::npos) throw unknown_parent(inst, s.parent);
      ref.module = s.parent.substr(0, dot);
      ref.joint = s.parent.substr(dot + 1);
    } else {
      at += "/module";
    }
    std::vector<int> named = modules_named(ref.module, ref.side);
    if (named.size() > 1) {
      // A module on both sides: the one on this module's side, else the side must be said.
      std::vector<int> same_side = modules_named(ref.module, s.side);
      if (same_side.size() == 1) {
        named = same_side;
      } else {
        throw Error(s.file, at,
                    fmt::format("parent module '{}' of module '{}' is on both sides; say which, "
                                "e.g. {{\"module\": \"{}\", \"side\": \"left\", \"joint\": "
                                "\"{}\"}}",
                                ref.module, s.name, ref.module, ref.joint));
      }
    }
    if (named.empty()) {
      std::vector<std::string> names;
      for (const Instance& other : instances_) names.push_back(other.module->name());
      std::string hint = closest(ref.module, names);
      throw Error(
          s.file, at,
          fmt::format("parent module '{}' of module '{}' is not a module of this rig{}{}",
                      ref.module, s.name,
                      ref.side ? std::string(" on the ") + side_name(*ref.side) + " side" : "",
                      hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
    const Instance& parent = instances_[static_cast<std::size_t>(named.front())];
    if (ref.joint.empty()) return parent.chains.front().ids.front();
    std::map<std::string, std::string> labels = label_map(parent);
    auto it = labels.find(ref.joint);
    // A number names the same joint whatever the naming's padding: "spine.5" is spine_C_05.
    for (auto l = labels.begin(); it == labels.end() && l != labels.end(); ++l)
      if (same_index_label(l->first, ref.joint)) it = l;
    if (it != labels.end()) return it->second;
    std::vector<std::string> known;
    for (const ChainDef& ch : parent.chains)
      for (const std::string& label : ch.labels)
        if (labels.count(label) && !label.empty()) known.push_back(label);
    std::string hint = closest(ref.joint, known);
    throw Error(
        s.file, s.parent_ref.module.empty() ? at : inst.parent_pointer + "/joint",
        fmt::format("module '{}' ({}) has no joint '{}'{}; its joints are: {}",
                    parent.module->name(), parent.module->type(), ref.joint,
                    hint.empty() ? "" : " (did you mean '" + hint + "'?)", fmt::join(known, ", ")));
  }

  Error unknown_parent(const Instance& inst, const std::string& parent) const {
    const ModuleSpec& s = inst.module->spec();
    std::vector<std::string> ids;
    for (const auto& [id, ref] : joints_) ids.push_back(id);
    std::string hint = closest(parent, ids);
    return Error(
        s.file, inst.parent_pointer,
        fmt::format("parent '{}' of module '{}' is not a joint of this rig{}; a parent is "
                    "a joint ID or \"module.joint\" (a module's name and a joint label)",
                    parent, s.name, hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }

  void instantiate() {
    for (const ModuleSpec& spec : t_.modules) {
      if (spec.mirror && spec.side == Side::center)
        throw Error(spec.file, spec.pointer + "/mirror",
                    fmt::format("module '{}' is on the center side and cannot be mirrored; give it "
                                "\"side\": \"left\" "
                                "or \"right\", or remove \"mirror\"",
                                spec.name));
      add_instance(spec, -1);
    }
    // Twins come after every written module, so a twin's parent can map to any mirrored module.
    std::size_t written = instances_.size();
    for (std::size_t i = 0; i < written; ++i) {
      if (!instances_[i].module->spec().mirror) continue;
      instances_[i].twin = static_cast<int>(instances_.size());
      ModuleSpec spec = instances_[i].module->spec();
      spec.side = opposite(spec.side);
      spec.mirror = false;
      add_instance(spec, static_cast<int>(i));
    }
    // Parents by module and label are resolved on the written modules; a twin hangs from the
    // mirror image of its source's parent.
    for (auto& inst : instances_)
      if (inst.source < 0) inst.parent = resolve_parent(inst);
    for (auto& inst : instances_)
      if (inst.source >= 0) inst.parent = mirrored_id(instances_[inst.source].parent);
    // Every joint's parent: the chain's attach (or the module's parent) for a first joint.
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      const Instance& inst = instances_[i];
      const ModuleSpec& s = inst.module->spec();
      if (!inst.parent.empty() && !joints_.count(inst.parent))
        throw unknown_parent(inst, inst.parent);
      for (const ChainDef& ch : inst.chains) {
        std::string attach = ch.attach.empty() ? inst.parent : ch.attach;
        if (!ch.attach.empty()) {
          auto it = joints_.find(ch.attach);
          if (it == joints_.end() || it->second.instance != static_cast<int>(i))
            throw Error(
                s.file, s.pointer,
                fmt::format(
                    "module type '{}' attaches a chain to '{}', which is not one of its joints",
                    s.type, ch.attach));
        }
        for (std::size_t k = 0; k < ch.ids.size(); ++k)
          parent_of_[ch.ids[k]] = k == 0 ? attach : ch.ids[k - 1];
      }
    }
  }

  void order_joints() {
    // Depth-first from each joint in the order the modules made them: a parent is emitted first.
    enum State { unseen, visiting, done };
    std::map<std::string, State> state;
    std::vector<std::string> declared;
    for (const Instance& inst : instances_)
      for (const ChainDef& ch : inst.chains)
        for (const std::string& id : ch.ids) declared.push_back(id);
    // Keep each twin next to its source in the listing.
    std::vector<std::string> listing;
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      const Instance& inst = instances_[i];
      if (inst.source >= 0) continue;
      for (const ChainDef& ch : inst.chains)
        listing.insert(listing.end(), ch.ids.begin(), ch.ids.end());
      if (inst.twin >= 0)
        for (const ChainDef& ch : instances_[inst.twin].chains)
          listing.insert(listing.end(), ch.ids.begin(), ch.ids.end());
    }
    std::vector<std::string> path;
    std::function<void(const std::string&)> visit = [&](const std::string& id) {
      State& st = state[id];
      if (st == done) return;
      if (st == visiting) {
        auto from = std::find(path.begin(), path.end(), id);
        std::vector<std::string> modules;
        for (auto it = from; it != path.end(); ++it) {
          const ModuleSpec& s = instances_[joints_.at(*it).instance].module->spec();
          std::string m = fmt::format("'{}' ({})", s.name, s.pointer);
          if (modules.empty() || modules.back() != m) modules.push_back(m);
        }
        const JointRef& r = joints_.at(id);
        const Instance& inst = instances_[r.instance];
        throw Error(
            inst.module->spec().file, inst.parent_pointer,
            fmt::format("parent cycle: joint '{}' ends up as its own ancestor through modules {}",
                        id, fmt::join(modules, " -> ")));
      }
      st = visiting;
      path.push_back(id);
      const std::string& parent = parent_of_.at(id);
      if (!parent.empty()) visit(parent);
      path.pop_back();
      st = done;
      order_.push_back(id);
    };
    for (const std::string& id : listing) visit(id);
  }

  static std::map<std::string, std::string> label_map(const Instance& inst) {
    std::map<std::string, std::string> label_to_id;
    std::map<std::string, int> seen;
    for (const ChainDef& ch : inst.chains)
      for (std::size_t k = 0; k < ch.ids.size(); ++k) ++seen[ch.labels[k]];
    for (const ChainDef& ch : inst.chains)
      for (std::size_t k = 0; k < ch.ids.size(); ++k) {
        // A label shared by several chains is only usable as a full ID.
        if (seen[ch.labels[k]] == 1) label_to_id[ch.labels[k]] = ch.ids[k];
        label_to_id[ch.ids[k]] = ch.ids[k];
      }
    return label_to_id;
  }

  ModuleGuides guides_for(const Instance& inst) const {
    const ModuleSpec& s = inst.module->spec();
    std::map<std::string, std::string> label_to_id = label_map(inst);
    ModuleGuides g;
    // The template's own guides, at their place; the guides file's entry (below) overrides them.
    // Nothing given yet: the guides are expected in the guides file when there is one.
    const std::string own = s.guides_pointer.empty() ? s.pointer + "/guides" : s.guides_pointer;
    g.file = guides_ ? guides_->file : s.file;
    g.pointer = guides_ ? "/modules/" + s.name : own;
    parse_guides(s.guides, s.file, own, label_to_id, g);
    if (guides_) {
      // A copy of a module with a count is also guided by its group's entry: a list with one
      // guides object per copy, or one object for all.
      for (const std::string& key : guide_keys(inst)) {
        if (!guides_->modules.contains(key)) continue;
        const json& entry = guides_->modules[key];
        std::string at = "/modules/" + key;
        bool group_key =
            !s.group.empty() && (key == s.group || key == naming_with_side(s.group, s.side));
        if (group_key && entry.is_array()) {
          if (static_cast<int>(entry.size()) != s.copy_count)
            throw Error(
                guides_->file, at,
                fmt::format("module '{}' has {} copies but {} guides objects here; give one "
                            "per copy, or one object for all",
                            s.group, s.copy_count, entry.size()));
          std::size_t k = static_cast<std::size_t>(s.copy - 1);
          parse_guides(entry[k], guides_->file, at + "/" + std::to_string(k), label_to_id, g);
        } else {
          parse_guides(entry, guides_->file, at, label_to_id, g);
        }
        break;
      }
    }
    check_guide_keys(inst, g);
    return g;
  }

  void check_guide_keys(const Instance& inst, const ModuleGuides& g) const {
    std::vector<std::string> keys = inst.module->extra_guide_keys();
    for (const ChainDef& ch : inst.chains)
      if (!ch.key.empty()) keys.push_back(ch.key);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    auto check = [&](const std::string& key, const GuidePlace& place) {
      if (key.empty() || std::binary_search(keys.begin(), keys.end(), key)) return;
      std::string hint = closest(key, keys);
      throw Error(
          place.file, place.pointer,
          fmt::format(
              "unknown guide '{}' for module type '{}'{}; it reads start/end, points, joints{}{}",
              key, inst.module->type(), hint.empty() ? "" : " (did you mean '" + hint + "'?)",
              keys.empty() ? "" : ", ", fmt::join(keys, ", ")));
    };
    for (const auto& [key, line] : g.lines) check(key, line.place);
    for (const auto& [key, point] : g.points) check(key, g.point_places.at(key));
  }

  // The twin's guides: the source's, mirrored across X = 0, with joint keys renamed.
  ModuleGuides mirrored_guides(const ModuleGuides& src, const Instance& source,
                               const Instance& twin) const {
    ModuleGuides g = src;
    for (auto& [key, line] : g.lines)
      for (Vec3& p : line.points) p = mirror_position(p);
    for (auto& [key, p] : g.points) p = mirror_position(p);
    g.joints.clear();
    g.joint_pointers.clear();
    for (std::size_t c = 0; c < source.chains.size(); ++c)
      for (std::size_t k = 0; k < source.chains[c].ids.size(); ++k) {
        auto it = src.joints.find(source.chains[c].ids[k]);
        if (it == src.joints.end()) continue;
        g.joints[twin.chains[c].ids[k]] = mirror_position(it->second);
      }
    return g;
  }

  void place() {
    // Per-joint positions of the guides file, by the module that owns each joint.
    std::map<int, std::map<std::string, Vec3>> file_joints;
    if (guides_) {
      for (const auto& [id, value] : guides_->joints.items()) {
        std::string at = guides_->joints_pointer + "/" + id;
        Vec3 p = read_point(value, guides_->file, at);
        auto it = joints_.find(id);
        if (it == joints_.end()) {
          std::vector<std::string> ids;
          for (const auto& [known, ref] : joints_) ids.push_back(known);
          std::string hint = closest(id, ids);
          throw Error(guides_->file, at,
                      fmt::format("guide for an unknown joint '{}'{}", id,
                                  hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
        }
        file_joints[it->second.instance][id] = p;
      }
      for (const auto& item : guides_->modules.items()) {
        // Not a structured binding: clang 14 cannot capture one in a lambda.
        const std::string& key = item.key();
        bool used = std::any_of(instances_.begin(), instances_.end(), [&](const Instance& inst) {
          std::vector<std::string> keys = guide_keys(inst);
          return std::find(keys.begin(), keys.end(), key) != keys.end();
        });
        if (!used) {
          std::vector<std::string> names;
          for (const Instance& inst : instances_) {
            names.push_back(inst.module->name());
            names.push_back(inst.module->instance_name());
            if (!inst.module->spec().group.empty()) names.push_back(inst.module->spec().group);
          }
          std::string hint = closest(key, names);
          throw Error(guides_->file, "/modules/" + key,
                      fmt::format("guides for an unknown module '{}'{}", key,
                                  hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
        }
      }
    }
    std::map<int, ModuleGuides> resolved;
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      const Instance& inst = instances_[i];
      ModuleGuides g = inst.source >= 0 ? mirrored_guides(resolved.at(inst.source),
                                                          instances_[inst.source], inst)
                                        : guides_for(inst);
      // A twin can be guided on its own by its instance name ("arm_R") in the guides file.
      if (inst.source >= 0 && guides_ && guides_->modules.contains(inst.module->instance_name())) {
        const std::string key = inst.module->instance_name();
        parse_guides(guides_->modules[key], guides_->file, "/modules/" + key, label_map(inst), g);
      }
      for (const auto& [id, p] : file_joints[static_cast<int>(i)]) g.joints[id] = p;
      resolved[static_cast<int>(i)] = g;
      std::map<std::string, Vec3> placed;
      try {
        placed = inst.module->place(g);
      } catch (const Error& e) {
        placed_all_ = false;
        if (!require_positions_)
          continue;  // validation without guides: positions are the guides file's business
        const ModuleSpec& s = inst.module->spec();
        if (!guides_ && s.guides.is_null())
          throw Error(
              s.file, s.pointer,
              e.message() +
                  "; the module has no \"guides\": give it some, or pass a guides file (--guides)");
        throw;
      }
      for (const ChainDef& ch : inst.chains)
        for (const std::string& id : ch.ids) {
          auto it = placed.find(id);
          if (it == placed.end())
            throw Error(inst.module->spec().file, inst.module->spec().pointer,
                        fmt::format("module type '{}' placed no position for its joint '{}'",
                                    inst.module->type(), id));
          if (!it->second.allFinite())
            throw Error(
                g.file, g.pointer,
                fmt::format("the guides give joint '{}' a position that is not finite", id));
          positions_[id] = it->second;
        }
    }
    for (const std::string& id : order_)
      if (!positions_.count(id)) positions_[id] = Vec3::Zero();
  }

  void orient() {
    std::map<std::string, bool> oriented;
    for (const std::string& id : order_) {
      if (oriented[id]) continue;
      const JointRef& r = joints_.at(id);
      const Instance& inst = instances_[r.instance];
      const ChainDef& ch = chain(r);
      const std::string& attach = parent_of_.at(ch.ids.front());
      Quat parent = attach.empty() ? Quat::Identity() : orientations_.at(attach);
      std::vector<Vec3> pts;
      for (const std::string& j : ch.ids) pts.push_back(positions_.at(j));
      std::vector<int> plane;
      for (const std::string& j : ch.plane) {
        auto at = std::find(ch.ids.begin(), ch.ids.end(), j);
        if (at == ch.ids.end() || ch.plane.size() != 3)
          throw Error(
              inst.module->spec().file, inst.module->spec().pointer,
              fmt::format(
                  "module type '{}' gives a bend plane that is not three of its chain's joints",
                  inst.module->type()));
        plane.push_back(static_cast<int>(at - ch.ids.begin()));
      }
      // The module's own axis convention where it has one ("orientation" on the module).
      const AxisConvention& axes = inst.module->spec().axes.value_or(t_.axes);
      AxisConvention mirrored_axes = axes;
      mirrored_axes.up_vector = mirror_position(axes.up_vector);
      std::vector<Quat> q;
      if (ch.side.value_or(inst.module->side()) == Side::right) {
        // The right side is oriented as the mirror image of a left one (behaviour mirroring), so a
        // right module orients the same whether it is a twin or written out by hand.
        for (Vec3& p : pts) p = mirror_position(p);
        q = orient_chain(pts, mirrored_axes, mirror_behavior(parent), plane);
        for (Quat& o : q) o = mirror_behavior(o);
      } else {
        q = orient_chain(pts, axes, parent, plane);
      }
      for (std::size_t k = 0; k < ch.ids.size(); ++k) {
        orientations_[ch.ids[k]] = q[k];
        oriented[ch.ids[k]] = true;
      }
    }
  }

  // Every module's controls, in module order, then checked: unique names, and every control and
  // joint they name present.
  void add_controls(Rig& rig) const {
    const Skeleton& s = rig.skeleton;
    const double placed = rig_size(), size = placed > 0 ? placed : 1.0;
    std::unordered_set<std::string> names;
    for (const Instance& inst : instances_) {
      int top = s.index(inst.chains.front().ids.front());
      while (s[static_cast<std::size_t>(top)].parent >= 0)
        top = s[static_cast<std::size_t>(top)].parent;
      const ControlContext context{s, inst.chains, s[static_cast<std::size_t>(top)].id, size,
                                   inst.module->spec().axes.value_or(t_.axes)};
      const std::size_t first = rig.controls.controls.size(),
                        first_driver = rig.controls.drivers.size();
      inst.module->add_controls(context, rig.controls);
      check_controls(rig, inst, first, names);
      for (std::size_t d = first_driver; d < rig.controls.drivers.size(); ++d)
        for (const std::string* id :
             {&rig.controls.drivers[d].joint, &rig.controls.drivers[d].source})
          if (!s.find(*id))
            throw Error(inst.module->spec().file, inst.module->spec().pointer,
                        fmt::format("module type '{}' drives a joint the rig has not: '{}'",
                                    inst.module->type(), *id));
    }
  }

  // A module's controls name only what exists (a fault of the module's code otherwise); `names`
  // holds every control name so far and takes this module's.
  void check_controls(const Rig& rig, const Instance& inst, std::size_t first,
                      std::unordered_set<std::string>& names) const {
    const ModuleSpec& spec = inst.module->spec();
    auto fail = [&](const std::string& what) {
      throw Error(spec.file, spec.pointer,
                  fmt::format("module type '{}' made a control that {}", spec.type, what));
    };
    auto joint = [&](const std::string& id) {
      if (!id.empty() && !rig.skeleton.find(id)) fail("names no joint of the rig: '" + id + "'");
    };
    auto control = [&](const std::string& name) {
      if (!name.empty() && !names.count(name)) fail("names no control: '" + name + "'");
    };
    const std::vector<Control>& all = rig.controls.controls;
    for (std::size_t k = first; k < all.size(); ++k)
      if (!names.insert(all[k].name).second)
        fail("has the name of another: '" + all[k].name + "' (rename one of the modules)");
    for (std::size_t k = first; k < all.size(); ++k) {
      const Control& c = all[k];
      joint(c.joint);
      joint(c.parent.joint);
      control(c.parent.control);
      for (const Constraint& x : c.constraints) {
        for (const std::string& j : x.joints) joint(j);
        joint(x.tip);
        joint(x.target.joint);
        control(x.target.control);
        control(x.pole);
        if (x.weight) control(x.weight->control);
      }
    }
  }

  Rig assemble() {
    Rig rig;
    rig.name = t_.name;
    rig.axes = t_.axes;
    for (const std::string& id : order_) {
      const JointRef& r = joints_.at(id);
      const Instance& inst = instances_[r.instance];
      Joint j;
      j.id = id;
      const std::string& parent = parent_of_.at(id);
      j.parent = parent.empty() ? -1 : rig.skeleton.index(parent);
      j.module = inst.module->instance_name();
      j.side = side_name(chain(r).side.value_or(inst.module->side()));
      j.position = positions_.at(id);
      j.orientation = orientations_.at(id);
      j.deform = inst.module->deforms(chain(r).labels[r.position]);
      rig.skeleton.add(std::move(j));
    }
    rig.skeleton.validate();
    std::vector<Chain> chains;
    // Chains listed in the order of their first joint in the skeleton.
    std::map<std::string, bool> listed;
    for (const std::string& id : order_) {
      const JointRef& r = joints_.at(id);
      if (r.position != 0) continue;
      const Instance& inst = instances_[r.instance];
      const ChainDef& ch = chain(r);
      Chain c;
      c.module = inst.module->instance_name();
      c.name = ch.key.empty() ? c.module : c.module + "_" + ch.key;
      for (const std::string& j : ch.ids) c.joints.push_back(rig.skeleton.index(j));
      const std::string& attach = parent_of_.at(ch.ids.front());
      c.attach = attach.empty() ? -1 : rig.skeleton.index(attach);
      chains.push_back(std::move(c));
    }
    rig.chains = ChainSet(rig.skeleton, std::move(chains));
    mark_chain_end_markers(rig.skeleton, rig.chains);
    return rig;
  }
};

}  // namespace

Rig build_rig(const RigTemplate& rig_template, const GuideFile* guides,
              std::vector<std::string>* warnings) {
  if (rig_template.modules.empty())
    throw Error(rig_template.file, "/modules", "the template has no modules");
  Builder builder(rig_template, guides, true);
  Rig rig = builder.run();
  if (warnings) *warnings = std::move(builder.warnings_);
  return rig;
}

std::vector<std::string> validate_rig(const RigTemplate& rig_template, const GuideFile* guides) {
  if (rig_template.modules.empty())
    throw Error(rig_template.file, "/modules", "the template has no modules");
  Builder builder(rig_template, guides, guides != nullptr);
  builder.run();
  return std::move(builder.warnings_);
}

Rig load_rig(const std::string& path, const std::string& guides_path,
             std::vector<std::string>* warnings) {
  nlohmann::json document = read_json_file(path);
  if (document.is_object() && document.contains("format") &&
      document["format"] == "autorig-skeleton") {
    if (!guides_path.empty())
      throw Error(guides_path, "",
                  "guides place the joints of a rig template, but " + path +
                      " is a skeleton file (its joints are already placed)");
    return rig_from_skeleton_json(document, path);
  }
  RigTemplate rig_template = load_template_json(document, path);
  std::optional<GuideFile> guides;
  if (!guides_path.empty()) guides = load_guides(guides_path);
  return build_rig(rig_template, guides ? &*guides : nullptr, warnings);
}

}  // namespace autorig
