#pragma once
/// \file enum_string.h
/// The FromString side of the `kName` enums' ToString / FromString pairs: one loop over the
/// values, shared by every library.

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace tausynth::roads {

namespace internal {
template <class T>
struct NonDeduced {
  using type = T;
};
}  // namespace internal

/// The value among `values` whose to_string(value) is s. Throws std::invalid_argument
/// "<what>: unknown name '<s>' (expected a, b or c)" when there is none.
/// Example: `EnumFromString(s, {Detrend::kNone, Detrend::kMean}, ToString, "Detrend")`; the
/// overloaded ToString resolves to the one taking Enum.
template <class Enum>
Enum EnumFromString(const std::string& s, std::initializer_list<Enum> values,
                    std::string (*to_string)(typename internal::NonDeduced<Enum>::type), const std::string& what) {
  for (Enum v : values)
    if (to_string(v) == s) return v;
  std::string expected;
  std::size_t i = 0;
  for (Enum v : values) {
    if (i > 0) expected += (i + 1 == values.size()) ? " or " : ", ";
    expected += to_string(v);
    ++i;
  }
  throw std::invalid_argument(what + ": unknown name '" + s + "' (expected " + expected + ")");
}

}  // namespace tausynth::roads
