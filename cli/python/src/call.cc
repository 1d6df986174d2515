// The registry of the module's commands (call.h).

#include "call.h"

#include <map>

namespace tausynth::python {
namespace {

std::map<std::string, Command>& Registry() {
  static std::map<std::string, Command> r;
  return r;
}

}  // namespace

void Register(const std::string& name, Command command) { Registry()[name] = std::move(command); }

const Command* FindCommand(const std::string& name) {
  auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : &it->second;
}

}  // namespace tausynth::python
