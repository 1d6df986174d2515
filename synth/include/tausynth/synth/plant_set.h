#pragma once
/// \file plant_set.h
/// A set of plants that one controller must serve (a payload range, a family of operating
/// points), and what a certificate over it proves.
///
/// The certificate is imposed at the set's vertices with one functional (one P, S, R per piece)
/// common to all of them. Where the closed loop's matrices are affine in the parameters over a
/// convex set (explicit vertex plants: the set is their convex hull), or multi-affine over a box
/// whose corners are the vertices (the quarter car in (1/ms, 1/mu, ks, cs, kt, ct): every entry
/// of A, B1, B2, C1, D12 is a sum of products of distinct parameters, each to the first power),
/// the Bessel–Legendre matrix in its Schur form (bessel_legendre_certificate.h) is affine in the
/// plant data for fixed (P, S, R, τ). Its largest eigenvalue is then convex in each parameter
/// separately, so its maximum over the box (or the hull) is attained at a vertex: the common
/// functional proves every plant of the set, not only the vertices (Claim::kHull). Otherwise the
/// vertices are certified one by one, and only they are claimed (Claim::kVertices).

#include <string>
#include <vector>

#include "tausynth/synth/plant.h"

namespace tausynth::synth {

struct PlantSet {
  /// What a certificate over the set proves.
  enum class Claim {
    kHull,      ///< every plant of the set (the common functional at the vertices, see above)
    kVertices,  ///< the listed vertices only
  };
  /// The plants the certificate is imposed at (≥ 1), with a label each ("ms=777.76").
  std::vector<Plant> vertices;
  std::vector<std::string> vertex_labels;
  Claim claim = Claim::kHull;
  /// More plants of the set for a design's true worst case (a grid inside), with labels.
  std::vector<Plant> interior;
  std::vector<std::string> interior_labels;
  /// "ms in [777.76, 1166.64] kg", for reports.
  std::string description;

  /// Every plant a design looks at: the vertices, then the interior.
  std::vector<Plant> AllPlants() const;
  std::vector<std::string> AllLabels() const;
  /// ≥ 1 vertex, every plant valid and of the same sizes (n, m, p, q, py); labels as many as plants.
  bool IsValid(std::string* why) const;
};

std::string ToString(PlantSet::Claim c);

/// The worst plant and delay of a controller over a set, by the true norm (sim's exact norm).
struct WorstCase {
  std::string label;    ///< the plant's label ("nominal" for one plant)
  int plant = 0;        ///< its index in PlantSet::AllPlants()
  double tau_s = 0.0;   ///< the delay of the worst norm
  double norm = 0.0;    ///< max over [0, τ̄] of ‖T_τ‖∞ at that plant (+∞ if unstable somewhere)
};

}  // namespace tausynth::synth
