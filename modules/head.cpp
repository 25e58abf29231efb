// head: the head joint and an end at the top of the skull, with an optional jaw (jaw, jaw_end) and
// eyes (head_L_eye, head_R_eye) hanging from the head joint. The left eye comes from the guide
// point "eye"; the right one is its mirror image across X = 0 unless it has a position of its own.
#include "framework/orientation.h"
#include "framework/registry.h"

namespace autorig {
namespace {

class Head : public ModuleBase {
 public:
  using ModuleBase::ModuleBase;

  std::vector<ChainDef> chains() const override {
    std::vector<ChainDef> out = {make_chain("", {"", naming().end_label})};
    if (options().boolean("jaw"))
      out.push_back(make_chain("jaw", {"jaw", "jaw_" + naming().end_label}, id("")));
    if (options().boolean("eyes")) {
      out.push_back(eye_chain(Side::left));
      out.push_back(eye_chain(Side::right));
    }
    return out;
  }

  // FK on the head, jaw and eyes; the head's control has a "follow" attribute: 1 turns with the
  // neck, 0 keeps the rig's orientation (it takes the top joint's rotation instead). The head's
  // chain goes first, so the jaw's and eyes' controls hang from its control by its own name.
  void add_controls(const ControlContext& context, ControlRig& out) const override {
    if (!options().boolean("fk")) return;
    const std::size_t first = out.controls.size();
    add_fk_chain(context, context.chains.front(), out);
    for (std::size_t k = first; k < out.controls.size(); ++k)
      if (Control& c = out.controls[k]; c.joint == id("")) {
        c.kind = ControlKind::head;
        c.name = control_name("");
        c.attributes.push_back({"follow", 1, 0, 1,
                                "1: the head turns with the neck; 0: it keeps "
                                "the rig's orientation"});
        Constraint follow;
        follow.kind = ConstraintKind::orient;
        follow.target.joint = context.top_joint;
        follow.weight = Switch{c.name, "follow", 0};
        c.constraints.push_back(follow);
      }
    for (std::size_t k = 1; k < context.chains.size(); ++k)
      add_fk_chain(context, context.chains[k], out);
  }

  std::vector<std::string> extra_guide_keys() const override {
    if (options().boolean("eyes")) return {"eye"};
    return {};
  }

  std::map<std::string, Vec3> place(const ModuleGuides& guides) const override {
    std::map<std::string, Vec3> out;
    for (const ChainDef& chain : chains())
      if (chain.key == "" || chain.key == "jaw") place_chain(guides, chain, out);
    if (!options().boolean("eyes")) return out;
    // An eye's own guide is a point under its chain's key ("eye_left"); the left one may also be
    // the point "eye", and the right one the left one's mirror image.
    const std::string left = id(name(), Side::left, "eye"), right = id(name(), Side::right, "eye");
    std::optional<Vec3> left_eye = guided_position(
        guides, left, {GuideSource::point(eye_key(Side::left)), GuideSource::point("eye")});
    if (!left_eye) guides.nothing_places(left, "a guide point \"eye\": [x, y, z] (the left eye)");
    out[left] = *left_eye;
    out[right] = guided_position(guides, right, {GuideSource::point(eye_key(Side::right))})
                     .value_or(mirror_position(*left_eye));
    return out;
  }

 private:
  // The guide key of an eye's chain: "eye_left", "eye_right".
  static std::string eye_key(Side eye_side) { return std::string("eye_") + side_name(eye_side); }

  // One eye: a one-joint chain on the head joint, named with the eye's own side.
  ChainDef eye_chain(Side eye_side) const {
    ChainDef chain;
    chain.key = eye_key(eye_side);
    chain.labels = {chain.key};  // "eye_left": unique in the module, so "joints" guides can use it
    chain.ids = {id(name(), eye_side, "eye")};
    chain.attach = id("");
    chain.side = eye_side;
    return chain;
  }
};

std::vector<OptionSpec> head_options() {
  return {
      boolean_option("jaw", true, "add a jaw (jaw, jaw_end) on the head joint, guided by \"jaw\""),
      boolean_option("eyes", true,
                     "add a left and a right eye on the head joint, guided by the point \"eye\"")};
}

}  // namespace

AUTORIG_REGISTER_MODULE(
    Head, "head",
    "a head: the head joint and an end at the top of the skull, with optional jaw and eyes",
    head_options());

}  // namespace autorig
