// basic_tail: a tail from its root at the pelvis to its tip.
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig {

AUTORIG_REGISTER_MODULE(ModuleBasic, "basic_tail",
                        "a tail from its root at the pelvis, with an end joint at the tip",
                        ModuleBasic::basic_options(8, "tail"));

}  // namespace autorig
