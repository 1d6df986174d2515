#include "tausynth/synth/plant.h"

#include "modelling/plant_scaling.h"
#include "tausynth/sim/spectra.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Eigenvalues>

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
  if (C2.size() > 0 && (C2.cols() != n_ || C2.rows() < 1)) return Fail(why, "plant.C2 must be py x n with py >= 1");
  if (!C2.allFinite()) return Fail(why, "plant.C2 has a non-finite entry");
  return true;
}

bool Plant::IsPureStability() const {
  const bool no_w = B1.size() == 0 || B1.isZero(0.0);
  const bool no_z = (C1.size() == 0 || C1.isZero(0.0)) && (D12.size() == 0 || D12.isZero(0.0));
  return no_w && no_z;
}

namespace {

// σ_min of [A − λI, B] (right = true) or [A − λI; C] (false), complex.
double SmallestSingular(const Eigen::MatrixXd& A, std::complex<double> lambda, const Eigen::MatrixXd& BC, bool right) {
  using Cd = std::complex<double>;
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXcd M0 = A.cast<Cd>() - lambda * Eigen::MatrixXcd::Identity(n, n);
  Eigen::MatrixXcd M;
  if (right) {
    M.resize(n, n + BC.cols());
    M << M0, BC.cast<Cd>();
  } else {
    M.resize(n + BC.rows(), n);
    M << M0, BC.cast<Cd>();
  }
  return sim::SingularValues(M).minCoeff();
}

}  // namespace

std::vector<FixedMode> UnstabilisableModes(const Plant& plant, double tol) {
  return FixedModes(plant, Eigen::MatrixXd(0, plant.n()), tol);
}

std::vector<FixedMode> FixedModes(const Plant& original, const Eigen::MatrixXd& seen_original, double tol) {
  ThrowIfInvalid(original);
  if (seen_original.rows() > 0 && (seen_original.cols() != original.n() || !seen_original.allFinite()))
    throw std::invalid_argument("FixedModes: the feedback's matrix must be finite with n columns");
  // In balanced coordinates (x = T x̃, u = S ũ: a similarity, so the eigenvalues and the ranks of
  // the PBH matrices are those of the plant): a relative tolerance on σ_min means the same on a
  // plant whose states are scaled by 10^±3 as on a well-scaled one.
  const PlantScaling sc = PlantScaling::Balance(original);
  const Plant plant = sc.ToScaled(original);
  const Eigen::MatrixXd seen =
      seen_original.rows() > 0 ? Eigen::MatrixXd(seen_original * sc.state.asDiagonal()) : seen_original;
  std::vector<FixedMode> out;
  const int n = plant.n();
  const Eigen::VectorXcd eig = sim::Eigenvalues(plant.A);
  const double scale = std::max({1.0, plant.A.norm(), plant.B2.norm()});
  const double scale_seen = std::max({1.0, plant.A.norm(), seen.rows() ? seen.norm() : 0.0});
  const double axis = 1e-9 * std::max(1.0, plant.A.norm());
  std::vector<std::complex<double>> seen_modes;
  for (int i = 0; i < n; ++i) {
    const std::complex<double> lambda = eig[i];
    if (lambda.imag() < 0.0) continue;  // one of each conjugate pair
    bool repeat = false;
    for (const auto& s : seen_modes) repeat = repeat || std::abs(s - lambda) <= 1e-12 * std::max(1.0, std::abs(lambda));
    if (repeat) continue;
    seen_modes.push_back(lambda);
    if (lambda.real() < -axis) continue;  // stable modes need no feedback
    const double c = SmallestSingular(plant.A, lambda, plant.B2, true) / scale;
    const double o = seen.rows() ? SmallestSingular(plant.A, lambda, seen, false) / scale_seen : 1.0;
    if (c > tol && o > tol) continue;
    FixedMode f;
    f.eigenvalue = lambda;
    f.controllability = c;
    f.unstable = true;
    f.unseen = c > tol;
    if (!f.unseen && std::abs(lambda.real()) <= axis && plant.B1.size() && plant.C1.size()) {
      const double sw = SmallestSingular(plant.A, lambda, plant.B1, true) / std::max({1.0, plant.A.norm(), plant.B1.norm()});
      const double sz = SmallestSingular(plant.A, lambda, plant.C1, false) / std::max({1.0, plant.A.norm(), plant.C1.norm()});
      f.infinite_norm = sw > tol && sz > tol;
    }
    out.push_back(f);
  }
  return out;
}

std::string DescribeUnstabilisable(const std::vector<FixedMode>& modes, const std::string& seen_name) {
  std::string s;
  for (const FixedMode& m : modes) {
    char b[400];
    char lam[96];
    if (m.eigenvalue.imag() == 0.0)
      std::snprintf(lam, sizeof lam, "%.6g", m.eigenvalue.real());
    else
      std::snprintf(lam, sizeof lam, "%.6g +/- %.6gj", m.eigenvalue.real(), m.eigenvalue.imag());
    if (m.unseen)
      std::snprintf(b, sizeof b,
                    "mode lambda = %s (Re >= 0) is unseen by %s (zero on its eigenvector): it stays in the loop for "
                    "every delay",
                    lam, seen_name.c_str());
    else
      std::snprintf(b, sizeof b,
                    "mode lambda = %s (Re >= 0) is uncontrollable from u (sigma_min[A - lambda I, B2] = %.2g relative): "
                    "no gain stabilises it%s",
                    lam, m.controllability,
                    m.infinite_norm ? "; on the imaginary axis, excited by w and seen by z, it makes every H-inf norm "
                                      "infinite"
                                    : "");
    s += (s.empty() ? "" : "; ") + std::string(b);
  }
  return s;
}

void ThrowIfInvalid(const Plant& plant) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument(why);
}

}  // namespace tausynth::synth
