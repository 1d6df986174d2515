// The re-verification of a stored design (stored_design.h): its method's certificate and claim
// rules, found in the registry.

#include "tausynth/synth/stored_design.h"

#include <cmath>

#include "methods/method.h"

namespace tausynth::synth {

CertificateReport CheckStoredDesign(const StoredDesign& d, const CertificateOptions& options) {
  const Method* m = nullptr;
  try {
    m = &FindMethod(d.method);
  } catch (const std::invalid_argument& e) {
    throw StoredDesignError("method", e.what());
  }
  std::string why;
  if (!d.plant.IsValid(&why)) throw StoredDesignError("plant", why);
  if (d.K.rows() != d.plant.m() || d.K.cols() != d.plant.n())
    throw StoredDesignError("K", "does not fit the design's plant (m x n = " + std::to_string(d.plant.m()) + "x" +
                                     std::to_string(d.plant.n()) + ")");
  if (!d.K.allFinite()) throw StoredDesignError("K", "a non-finite entry");
  if (!(d.gamma > 0.0) || !std::isfinite(d.gamma)) throw StoredDesignError("gamma", "must be a finite number > 0");
  if (d.tau_bar_s && (!(*d.tau_bar_s >= 0.0) || !std::isfinite(*d.tau_bar_s)))
    throw StoredDesignError("tau_bar_s", "must be a delay >= 0 (s)");
  if (!d.tau_bar_s && m->info().delay_dependent)
    throw StoredDesignError("tau_bar_s", "missing in the design (the delay bound its " + d.method + " certificate is for)");
  return m->Check(d, options);
}

}  // namespace tausynth::synth
