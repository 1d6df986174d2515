#pragma once
// The inverse of an enum's ToString: the value whose name is s, or std::invalid_argument that
// lists the accepted names. ToString(E) is found by argument-dependent lookup.

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace tausynth::synth {

template <class E>
E EnumFromString(const std::string& s, std::initializer_list<E> values, const char* what) {
  std::string names;
  for (E v : values) {
    if (ToString(v) == s) return v;
    names += (names.empty() ? "" : ", ") + ToString(v);
  }
  throw std::invalid_argument(std::string("unknown ") + what + " '" + s + "' (expected one of: " + names + ")");
}

}  // namespace tausynth::synth
