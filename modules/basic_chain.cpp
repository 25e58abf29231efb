// basic_chain: a plain chain of any length, for parts that have no module of their own (an antenna,
// a strap, a quadruped's ear). Its length has no default: the rigger always says how long it is.
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig {

AUTORIG_REGISTER_MODULE(
    ModuleBasic, "basic_chain",
    "a chain of any length with an end joint, for parts without a module of their own",
    {integer_option("length", nullptr, "number of joints, not counting the end joint", 1, 1000)});

}  // namespace autorig
