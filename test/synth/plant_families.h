#pragma once
// Seeded random plants of several families, for the campaigns (campaign_test.cc, and the full
// campaign in test/bench/campaign_bench.cc). Each plant is drawn from its own seed, so a plant
// is a function of (family, index) alone.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth::testing {

enum class Family {
  kStable,                 // Hurwitz A
  kUnstable,               // A with eigenvalues in the right half plane
  kLightlyDamped,          // oscillators with damping ratios 0.005–0.05
  kBadlyScaled,            // states rescaled by 10^±3
  kNearlyUncontrollable,   // one mode that B2 reaches only by 1e-3
  kIntegratorChain,        // A nilpotent (chains of integrators)
  kCheapControl,           // D12 = 0: the infimum of γ needs unbounded gains
};
inline const char* ToString(Family f) {
  switch (f) {
    case Family::kStable: return "stable";
    case Family::kUnstable: return "unstable";
    case Family::kLightlyDamped: return "lightly_damped";
    case Family::kBadlyScaled: return "badly_scaled";
    case Family::kNearlyUncontrollable: return "nearly_uncontrollable";
    case Family::kIntegratorChain: return "integrator_chain";
    case Family::kCheapControl: return "cheap_control";
  }
  return "?";
}
inline std::vector<Family> AllFamilies() {
  return {Family::kStable,      Family::kUnstable,        Family::kLightlyDamped, Family::kBadlyScaled,
          Family::kNearlyUncontrollable, Family::kIntegratorChain, Family::kCheapControl};
}

struct FamilyPlant {
  Family family;
  int index;
  Plant plant;
  std::string name() const { return std::string(ToString(family)) + "_" + std::to_string(index); }
};

inline FamilyPlant DrawPlant(Family f, int index) {
  std::mt19937_64 rng(1000003ull * (static_cast<int>(f) + 1) + 7919ull * index);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_int_distribution<int> Un(1, 5), Um(1, 2);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = N(rng);
    return M;
  };
  int n = Un(rng);
  const int m = std::min(Um(rng), n);
  if (f == Family::kLightlyDamped && n < 2) n = 2;
  Eigen::MatrixXd A = rnd(n, n);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  const double re = es.eigenvalues().real().maxCoeff();
  switch (f) {
    case Family::kStable: A -= (re + 0.2 + std::abs(N(rng))) * Eigen::MatrixXd::Identity(n, n); break;
    case Family::kUnstable: A += (0.3 - re + std::abs(N(rng))) * Eigen::MatrixXd::Identity(n, n); break;
    case Family::kLightlyDamped: {
      A.setZero();
      for (int i = 0; i + 1 < n; i += 2) {
        const double w = 0.5 + 3.0 * std::abs(N(rng)), z = 0.005 + 0.045 * std::abs(std::tanh(N(rng)));
        A(i, i + 1) = 1.0;
        A(i + 1, i) = -w * w;
        A(i + 1, i + 1) = -2.0 * z * w;
      }
      if (n % 2) A(n - 1, n - 1) = -0.1;
      break;
    }
    case Family::kIntegratorChain:
      A.setZero();
      for (int i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
      break;
    default: break;
  }
  Plant p;
  p.A = A;
  p.B2 = rnd(n, m);
  p.B1 = rnd(n, 1 + (n > 2 ? 1 : 0));
  if (f == Family::kIntegratorChain) {
    p.B2.setZero();
    for (int j = 0; j < m; ++j) p.B2(n - 1 - j, j) = 1.0;
  }
  if (f == Family::kNearlyUncontrollable) {
    // Make the first eigenvector direction of Aᵀ almost orthogonal to B2's range.
    Eigen::EigenSolver<Eigen::MatrixXd> et(A.transpose());
    int k = 0;
    for (int i = 0; i < n; ++i)
      if (std::abs(et.eigenvalues()[i].imag()) < 1e-12) k = i;
    if (std::abs(et.eigenvalues()[k].imag()) < 1e-12) {
      const Eigen::VectorXd v = et.eigenvectors().col(k).real().normalized();
      p.B2 -= v * (v.transpose() * p.B2);
      p.B2 += 1e-3 * v * Eigen::RowVectorXd::Ones(m);
    }
  }
  const int q = std::min(n, 2) + m;
  p.C1 = Eigen::MatrixXd::Zero(q, n);
  p.C1.topRows(std::min(n, 2)) = rnd(std::min(n, 2), n);
  p.D12 = Eigen::MatrixXd::Zero(q, m);
  if (f != Family::kCheapControl) p.D12.bottomRows(m) = Eigen::MatrixXd::Identity(m, m) + 0.3 * rnd(m, m);
  if (f == Family::kBadlyScaled) {
    // x = T x̃ with T = diag(10^±3): the same system in badly balanced coordinates.
    Eigen::VectorXd t(n);
    for (int i = 0; i < n; ++i) t[i] = std::pow(10.0, (i % 2 ? 3.0 : -3.0) * std::abs(std::tanh(N(rng))));
    const Eigen::MatrixXd T = t.asDiagonal(), Ti = t.cwiseInverse().asDiagonal();
    p.A = Ti * p.A * T;
    p.B1 = Ti * p.B1;
    p.B2 = Ti * p.B2;
    p.C1 = p.C1 * T;
  }
  return {f, index, p};
}

// `per_family` plants of every family.
inline std::vector<FamilyPlant> Campaign(int per_family) {
  std::vector<FamilyPlant> v;
  for (Family f : AllFamilies())
    for (int i = 0; i < per_family; ++i) v.push_back(DrawPlant(f, i));
  return v;
}

}  // namespace tausynth::synth::testing
