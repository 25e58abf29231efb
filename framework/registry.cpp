#include "framework/registry.h"

#include <stdexcept>

#include <fmt/format.h>

#include "framework/error.h"

namespace autorig {

ModuleRegistry& ModuleRegistry::instance() {
  static ModuleRegistry registry;
  return registry;
}

void ModuleRegistry::add(ModuleType type) {
  std::string name = type.name;
  if (!types_.emplace(name, std::move(type)).second)
    throw std::logic_error("module type '" + name + "' is registered twice");
}

const ModuleType* ModuleRegistry::find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> ModuleRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, type] : types_) out.push_back(name);
  return out;
}

const ModuleType& ModuleRegistry::get(const std::string& name, const std::string& file,
                                      const std::string& pointer) const {
  if (const ModuleType* type = find(name)) return *type;
  std::vector<std::string> known = names();
  std::string hint = closest(name, known);
  throw Error(
      file, pointer,
      fmt::format("unknown module type '{}'{}; known types: {}", name,
                  hint.empty() ? "" : " (did you mean '" + hint + "'?)", fmt::join(known, ", ")));
}

std::unique_ptr<ModuleBase> create_module(const std::string& type, const std::string& name,
                                          Side side, const nlohmann::json& options,
                                          const std::string& parent, const Naming& naming) {
  const ModuleType& t = ModuleRegistry::instance().get(type);
  std::map<std::string, nlohmann::json> given;
  std::map<std::string, std::string> pointers;
  for (const auto& [key, value] : options.items()) {
    given[key] = value;
    pointers[key] = "/options/" + key;
  }
  ModuleSpec spec;
  spec.type = type;
  spec.name = name;
  spec.side = side;
  spec.parent = parent;
  spec.options = parse_options(t.options, given, pointers, "", "", type);
  return t.create(std::move(spec), naming);
}

}  // namespace autorig
