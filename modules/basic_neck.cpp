// basic_neck: a neck from the top of the spine to the base of the skull.
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig {

AUTORIG_REGISTER_MODULE(
    ModuleBasic, "basic_neck",
    "a neck from the top of the spine, with an end joint at the base of the skull",
    ModuleBasic::basic_options(2, "neck"));

}  // namespace autorig
