// hand: several fingers, thumb included, each a chain hanging from the module's parent (the wrist).
// A finger's joints are named after the module and the finger (hand_thumb_L_1 ... hand_thumb_L_end)
// and its guide key is the finger's name: {"thumb": {"start": [...], "end": [...]}, ...}. Under
// "joints" a finger's joint goes by its full ID or by finger and index: "thumb_1", "thumb_end".
#include <set>

#include <fmt/format.h>

#include "framework/error.h"
#include "framework/registry.h"

namespace autorig {
namespace {

class Hand : public ModuleBase {
 public:
  Hand(ModuleSpec spec, const Naming& naming) : ModuleBase(std::move(spec), naming) { check(); }

  std::vector<ChainDef> chains() const override {
    std::vector<std::string> fingers = options().strings("fingers");
    std::vector<int> lengths = finger_lengths();
    std::vector<ChainDef> out;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      ChainDef chain =
          make_chain(fingers[i], numbered_labels(lengths[i]), "", name() + "_" + fingers[i]);
      // Labels unique across the module ("thumb_1", "index_1") let "joints" guides use them.
      for (std::string& label : chain.labels) label = fingers[i] + "_" + label;
      out.push_back(std::move(chain));
    }
    return out;
  }

 private:
  // One length per finger: a single item applies to every finger.
  std::vector<int> finger_lengths() const {
    std::vector<int> lengths = options().integers("finger_lengths");
    if (lengths.size() == 1) lengths.assign(options().strings("fingers").size(), lengths[0]);
    return lengths;
  }

  void check() const {
    std::vector<std::string> fingers = options().strings("fingers");
    std::vector<int> lengths = options().integers("finger_lengths");
    auto fail = [&](const std::string& message) {
      throw Error(spec().file, spec().pointer, message);
    };
    if (fingers.empty()) fail("option 'fingers' of a hand needs at least one finger");
    std::set<std::string> seen;
    for (const std::string& finger : fingers) {
      if (finger.empty()) fail("option 'fingers' holds an empty finger name");
      // These are the keys of a guides object itself; a finger named so could not be guided.
      if (finger == "start" || finger == "end" || finger == "points" || finger == "joints")
        fail(fmt::format("a finger cannot be named '{}': that word is a guides keyword", finger));
      if (!seen.insert(finger).second)
        fail(fmt::format("option 'fingers' names '{}' twice", finger));
    }
    if (lengths.empty()) fail("option 'finger_lengths' needs one length, or one per finger");
    if (lengths.size() != 1 && lengths.size() != fingers.size())
      fail(fmt::format(
          "option 'finger_lengths' has {} items but 'fingers' names {} ({}); give one length "
          "per finger, or a single one for all",
          lengths.size(), fingers.size(), fmt::join(fingers, ", ")));
  }
};

std::vector<OptionSpec> hand_options() {
  return {string_list_option(
              "fingers", nlohmann::json::array({"thumb", "index", "middle", "ring", "pinky"}),
              "the fingers, thumb included, in order; each name is also the finger's guide key"),
          integer_list_option(
              "finger_lengths", nlohmann::json::array({2, 3, 3, 3, 3}),
              "joints of each finger, not counting its end joint: one per finger, or one for all",
              1, 1000)};
}

}  // namespace

AUTORIG_REGISTER_MODULE(Hand, "hand",
                        "a hand: one chain per finger, thumb included, hanging from the wrist",
                        hand_options());

}  // namespace autorig
