#pragma once
/// \file method_rules.h
/// What the registered methods (synth's registry, design.h MethodNames()) allow, as the config
/// and the flags check it: no method is named here, so a new method needs no edit.

#include <string>

#include "tausynth/synth/design.h"

namespace tausynth::contract {

/// The registered method's entry, or null for an unknown name.
const synth::MethodInfo* FindMethodInfo(const std::string& name);

/// Which methods a list is of.
enum class MethodRole {
  kDesign,   ///< designs a gain (design, sweep)
  kSearch,   ///< designs a gain and has a τ̄ to search (search --max-tau-bar, sweep search modes)
  kCertify,  ///< has a certificate for a given gain (analyze --certify, fixed-gain sweeps)
};
/// The method is registered and can play the role.
bool MethodHasRole(const std::string& name, MethodRole role);
/// The methods of a role for messages: `theorem1, brl or bessel_legendre`, each in double quotes
/// when quoted (`"theorem1", "brl" or "bessel_legendre"`).
std::string MethodList(MethodRole role, bool quoted = false);

/// One line per method of a role, "  name: summary" (for --help).
std::string MethodHelp(MethodRole role);

}  // namespace tausynth::contract
