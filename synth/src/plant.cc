#include "tausynth/synth/plant.h"

#include <stdexcept>

namespace tausynth::synth {
namespace {
bool Fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}
}  // namespace

bool Plant::IsValid(std::string* why) const {
  const auto n_ = A.rows();
  if (n_ < 1 || A.cols() != n_) return Fail(why, "plant.A must be square with n >= 1");
  if (B2.rows() != n_ || B2.cols() < 1) return Fail(why, "plant.B2 must be n x m with m >= 1");
  if (B1.size() > 0 && B1.rows() != n_) return Fail(why, "plant.B1 must have n rows");
  if (C1.size() > 0 && C1.cols() != n_) return Fail(why, "plant.C1 must have n columns");
  if (C1.rows() > 0) {
    if (D12.rows() != C1.rows() || D12.cols() != B2.cols())
      return Fail(why, "plant.D12 must be q x m (q = rows of C1, m = columns of B2)");
  } else if (D12.size() > 0) {
    return Fail(why, "plant.D12 is given but plant.C1 has no rows");
  }
  if (!A.allFinite()) return Fail(why, "plant.A has a non-finite entry");
  if (!B1.allFinite()) return Fail(why, "plant.B1 has a non-finite entry");
  if (!B2.allFinite()) return Fail(why, "plant.B2 has a non-finite entry");
  if (!C1.allFinite()) return Fail(why, "plant.C1 has a non-finite entry");
  if (!D12.allFinite()) return Fail(why, "plant.D12 has a non-finite entry");
  return true;
}

bool Plant::IsPureStability() const {
  const bool no_w = B1.size() == 0 || B1.isZero(0.0);
  const bool no_z = (C1.size() == 0 || C1.isZero(0.0)) && (D12.size() == 0 || D12.isZero(0.0));
  return no_w && no_z;
}

void ThrowIfInvalid(const Plant& plant) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument(why);
}

}  // namespace tausynth::synth
