#include "flag_checks.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>

#include <CLI/CLI.hpp>

#include "tausynth/contract/errors.h"

namespace tausynth::cli {

bool GivenFlags::operator()(const std::string& flag) const {
  if (!app_) return false;
  try {
    return app_->count(flag) > 0;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

std::string GivenFlags::AnyOf(std::initializer_list<const char*> flags) const {
  for (const char* f : flags)
    if ((*this)(f)) return f;
  return "";
}

void GivenFlags::RefuseUnless(bool allowed, std::initializer_list<const char*> flags, const std::string& why) const {
  if (allowed) return;
  for (const char* f : flags)
    if ((*this)(f)) throw UsageError(std::string(f) + ": has no effect " + why);
}

void GivenFlags::RefuseBoth(const char* a, const char* b, const std::string& why) const {
  if ((*this)(a) && (*this)(b)) throw UsageError(std::string(a) + " and " + b + ": " + why);
}

CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& v) {
        const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) std::strtoull(v.c_str(), nullptr, 10);
        return digits && errno != ERANGE ? std::string() : "must be a whole number in [0, 2^64), got '" + v + "'";
      },
      "");  // no text beside the type name: the help says ">= 0"
}

}  // namespace tausynth::cli
