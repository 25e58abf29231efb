#include "framework/controls.h"

#include <algorithm>

namespace autorig {
namespace {

template <class E, std::size_t N>
std::optional<E> from_name(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

constexpr std::array<std::string_view, 8> kControlKinds = {"world", "root", "cog",      "fk",
                                                           "ik",    "pole", "settings", "head"};
constexpr std::array<std::string_view, 7> kControlShapes = {"circle",  "square", "box", "sphere",
                                                            "diamond", "arrows", "gear"};
constexpr std::array<std::string_view, 3> kConstraintKinds = {"fk", "ik", "orient"};
constexpr std::array<std::string_view, 2> kDriverKinds = {"twist", "orient"};

}  // namespace

std::string_view control_kind_name(ControlKind kind) {
  return kControlKinds[static_cast<std::size_t>(kind)];
}
std::string_view control_shape_name(ControlShape shape) {
  return kControlShapes[static_cast<std::size_t>(shape)];
}
std::string_view constraint_kind_name(ConstraintKind kind) {
  return kConstraintKinds[static_cast<std::size_t>(kind)];
}
std::string_view driver_kind_name(DriverKind kind) {
  return kDriverKinds[static_cast<std::size_t>(kind)];
}
std::optional<ControlKind> control_kind_from(std::string_view name) {
  return from_name<ControlKind>(kControlKinds, name);
}
std::optional<ControlShape> control_shape_from(std::string_view name) {
  return from_name<ControlShape>(kControlShapes, name);
}
std::optional<ConstraintKind> constraint_kind_from(std::string_view name) {
  return from_name<ConstraintKind>(kConstraintKinds, name);
}
std::optional<DriverKind> driver_kind_from(std::string_view name) {
  return from_name<DriverKind>(kDriverKinds, name);
}

const Control* ControlRig::find(const std::string& name) const {
  auto it = std::find_if(controls.begin(), controls.end(),
                         [&](const Control& c) { return c.name == name; });
  return it == controls.end() ? nullptr : &*it;
}

std::array<double, 3> control_colour(const std::string& side, ControlKind kind) {
  // The usual convention of rigging tools (Maya's, mGear's, Rigify's): blue left, red right,
  // yellow centre; the IK side of a limb (and its pole and switch) a lighter tint of the same.
  std::array<double, 3> base = side == "left"    ? std::array<double, 3>{0.05, 0.35, 1.0}
                               : side == "right" ? std::array<double, 3>{1.0, 0.1, 0.1}
                                                 : std::array<double, 3>{1.0, 0.8, 0.05};
  const bool light =
      kind == ControlKind::ik || kind == ControlKind::pole || kind == ControlKind::settings;
  if (light)
    for (double& c : base) c = c + 0.5 * (1 - c);
  return base;
}

}  // namespace autorig
