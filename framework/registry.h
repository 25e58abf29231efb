// The module registry: module types by type name. Each module's source file registers its type
// with AUTORIG_REGISTER_MODULE, so adding a type touches no other file of the framework.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/module.h"

namespace autorig {

struct ModuleType {
  std::string name;  // the type name used in templates, e.g. "basic_finger"
  std::string help;  // one line
  std::vector<OptionSpec> options;
  std::function<std::unique_ptr<ModuleBase>(ModuleSpec, const Naming&)> create;
};

class ModuleRegistry {
 public:
  static ModuleRegistry& instance();

  void add(ModuleType type);  // a second type of the same name is a programming error
  const ModuleType* find(const std::string& name) const;
  // Like find, but throws Error listing the known types and suggesting the closest one.
  const ModuleType& get(const std::string& name, const std::string& file = "",
                        const std::string& pointer = "") const;
  std::vector<std::string> names() const;  // sorted
  const std::map<std::string, ModuleType>& types() const { return types_; }

 private:
  std::map<std::string, ModuleType> types_;
};

// Creates a module from loose values, the way a template would: `options` (an object) is checked
// against the type's declaration. For tests, bridges and tools; templates go through the builder.
std::unique_ptr<ModuleBase> create_module(const std::string& type, const std::string& name,
                                          Side side,
                                          const nlohmann::json& options = nlohmann::json::object(),
                                          const std::string& parent = "",
                                          const Naming& naming = {});

// Registers T under `type_name` at static-initialisation time.
template <class T>
struct ModuleRegistrar {
  ModuleRegistrar(const char* type_name, const char* help, std::vector<OptionSpec> options) {
    for (OptionSpec& o : ModuleBase::control_options()) options.push_back(std::move(o));
    ModuleRegistry::instance().add(
        {type_name, help, std::move(options),
         [](ModuleSpec spec, const Naming& naming) -> std::unique_ptr<ModuleBase> {
           return std::make_unique<T>(std::move(spec), naming);
         }});
  }
};

#define AUTORIG_CONCAT_INNER(a, b) a##b
#define AUTORIG_CONCAT(a, b) AUTORIG_CONCAT_INNER(a, b)
// The options may be a braced list: `AUTORIG_REGISTER_MODULE(T, "t", "help", {opt_a, opt_b})`.
#define AUTORIG_REGISTER_MODULE(Class, type_name, help, ...)                                   \
  static const ::autorig::ModuleRegistrar<Class> AUTORIG_CONCAT(autorig_registrar_, __LINE__)( \
      type_name, help, __VA_ARGS__)

}  // namespace autorig
