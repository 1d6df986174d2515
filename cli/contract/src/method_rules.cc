// What the registered methods allow (method_rules.h).

#include "tausynth/contract/method_rules.h"

#include <vector>

namespace tausynth::contract {

const synth::MethodInfo* FindMethodInfo(const std::string& name) {
  for (const std::string& n : synth::MethodNames())
    if (n == name) return &synth::GetMethodInfo(n);
  return nullptr;
}

bool MethodHasRole(const std::string& name, MethodRole role) {
  const synth::MethodInfo* m = FindMethodInfo(name);
  if (!m) return false;
  switch (role) {
    case MethodRole::kDesign: return m->designs_gain;
    case MethodRole::kSearch: return m->designs_gain && m->delay_dependent;
    case MethodRole::kCertify: return m->designs_gain && !m->given_gain_method.empty();
  }
  return false;
}

std::string MethodList(MethodRole role, bool quoted) {
  std::vector<std::string> names;
  for (const std::string& n : synth::MethodNames())
    if (MethodHasRole(n, role)) names.push_back(quoted ? "\"" + n + "\"" : n);
  std::string s;
  for (size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

std::string MethodHelp(MethodRole role) {
  std::string s;
  for (const std::string& n : synth::MethodNames())
    if (MethodHasRole(n, role)) s += (s.empty() ? "" : "\n") + std::string("  ") + n + ": " + synth::GetMethodInfo(n).summary;
  return s;
}

}  // namespace tausynth::contract
