#pragma once
/// \file stored_design.h
/// A design as a file stores it, and its re-verification from the stored matrices alone: the
/// certificate of the method that made it, with that method's claim rules (a "brl" certificate
/// is delay-free and proves nothing for τ̄ > 0; Theorem 1's needs τ̄ > 0; a "bessel_legendre"
/// design's pieces must cover [0, τ̄]). No solver runs. The file format itself (JSON) is the
/// contract library's business (cli/contract); this is what it hands to synth.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/certificate.h"
#include "tausynth/synth/controller.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

/// The fields of a stored design that its certificate is rebuilt from.
struct StoredDesign {
  std::string method;  ///< a registered method (MethodNames())
  Plant plant;
  Eigen::MatrixXd K;   ///< m×n
  double gamma = std::numeric_limits<double>::quiet_NaN();
  /// The delay bound the design claims, s; absent (nullopt) only a delay-free design may be.
  std::optional<double> tau_bar_s;
  MatrixMap matrices;  ///< the certificate's matrices by name
  std::optional<int> order;                    ///< Bessel–Legendre: the order N
  std::optional<std::vector<double>> breakpoints_s;  ///< Bessel–Legendre: the pieces' ends, s
  /// The controller, when it is not state feedback by K (controller.h): the certificate is of its
  /// closed loop. Methods that do not take it refuse it.
  std::optional<Controller> controller;
  /// A plant set (plant_set.h): the vertices the common certificate was imposed at (plant is then
  /// the first), and what the design claims over them ("hull" or "vertices"). Empty: one plant.
  std::vector<Plant> vertices;
  std::string set_claim;
};

/// A stored design whose fields cannot make its method's certificate: field() names the field
/// ("method", "tau_bar_s", "order", "breakpoints_s", "certificate", …).
class StoredDesignError : public std::invalid_argument {
 public:
  StoredDesignError(std::string field, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// The certificate of d by its method, from its matrices alone, with the method's claim rules:
/// a claim the certificate does not prove makes the report uncertified (with the reason in its
/// message). Throws StoredDesignError for an unknown method, a missing or mis-sized field, or a
/// claim the method can never make (a "theorem1" design at τ̄ = 0).
CertificateReport CheckStoredDesign(const StoredDesign& d, const CertificateOptions& options);

}  // namespace tausynth::synth
