// The re-verification of a stored design (stored_design.h): its method's certificate and claim
// rules, found in the registry.

#include "tausynth/synth/stored_design.h"

#include <algorithm>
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
  const MethodInfo& info = m->info();
  if (d.controller) {
    if (std::find(info.controllers.begin(), info.controllers.end(), d.controller->type) == info.controllers.end())
      throw StoredDesignError("controller", "method " + d.method + " does not certify " + ToString(d.controller->type) +
                                                " controllers");
    if (!d.controller->IsValid(d.plant, &why)) throw StoredDesignError("controller", why);
  } else {
    if (d.K.rows() != d.plant.m() || d.K.cols() != d.plant.n())
      throw StoredDesignError("K", "does not fit the design's plant (m x n = " + std::to_string(d.plant.m()) + "x" +
                                       std::to_string(d.plant.n()) + ")");
    if (!d.K.allFinite()) throw StoredDesignError("K", "a non-finite entry");
  }
  if (!d.vertices.empty()) {
    if (!info.plant_sets) throw StoredDesignError("robust", "method " + d.method + " does not certify plant sets");
    if (d.set_claim != "hull" && d.set_claim != "vertices")
      throw StoredDesignError("robust.claim", "must be \"hull\" or \"vertices\", got '" + d.set_claim + "'");
    for (const Plant& v : d.vertices) {
      if (!v.IsValid(&why)) throw StoredDesignError("robust.vertices", why);
      if (v.n() != d.plant.n() || v.m() != d.plant.m() || v.py() != d.plant.py())
        throw StoredDesignError("robust.vertices", "every vertex must have the design plant's sizes");
      if (d.controller && !d.controller->IsValid(v, &why)) throw StoredDesignError("robust.vertices", why);
    }
  }
  if (!(d.gamma > 0.0) || !std::isfinite(d.gamma)) throw StoredDesignError("gamma", "must be a finite number > 0");
  if (d.tau_bar_s && (!(*d.tau_bar_s >= 0.0) || !std::isfinite(*d.tau_bar_s)))
    throw StoredDesignError("tau_bar_s", "must be a delay >= 0 (s)");
  if (!d.tau_bar_s && m->info().delay_dependent)
    throw StoredDesignError("tau_bar_s", "missing in the design (the delay bound its " + d.method + " certificate is for)");
  return m->Check(d, options);
}

}  // namespace tausynth::synth
