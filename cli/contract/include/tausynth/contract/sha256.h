#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex. Used for the config hash that every
// JSON result carries, so that a result can be matched to the exact config that produced it.

#include <string>

namespace tausynth::contract {

std::string Sha256Hex(const std::string& bytes);

}  // namespace tausynth::contract
