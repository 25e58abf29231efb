// Rig: the computed side of a character, what skinning and the writers work on (ozz-animation's
// runtime half): its name, the flat Skeleton, the chains through it, the axis convention its joints
// are oriented by, and the controls that move them. A Rig is made by the builder from a template,
// read from a skeleton file, or derived from an imported skeleton; nothing here knows templates,
// modules or their options.
#pragma once

#include <string>

#include "framework/chain.h"
#include "framework/controls.h"
#include "framework/orientation.h"
#include "framework/skeleton.h"

namespace autorig {

struct Rig {
  std::string name;
  Skeleton skeleton;
  ChainSet chains;
  AxisConvention axes;
  // The animator's controls (controls.h): made by the modules of a template, kept by a skeleton
  // file; empty for an imported skeleton.
  ControlRig controls;
};

}  // namespace autorig
