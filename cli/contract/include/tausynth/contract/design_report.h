#pragma once
/// \file design_report.h
/// The design file of one design (what `tausynth design -o` writes and Python's save()): the
/// envelope, the embedded plant, the design's fields (design_file.h), its validation in the
/// simulator and the true figures of the gain (validation_policy.h), the margin target and the
/// warnings (design_warnings.h).

#include <cstdint>

#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::contract {

struct DesignReportOptions {
  std::uint64_t seed = 1;    ///< the seed of the random starts (the envelope's "seeds")
  bool validate = true;      ///< validate in sim and attach the conservatism figures
  bool min_gamma = false;    ///< the design minimised gamma (for the warnings)
  double min_margin = 0.0;   ///< the margin target (> 0: "margin_target" is attached)
  /// [robust] split into cells: each cell's certificate (problem_results.h); null otherwise.
  nlohmann::json cells;
  /// A plant-set min-γ design: at which τ̄ its gain was designed (DesignMinGammaOverCells); null otherwise.
  nlohmann::json gain_design;
  /// The design's stop token: under a deadline (--time-limit) the validation's bump run gets
  /// what is left of it (AttachValidation).
  synth::StopToken stop;
};

struct DesignReport {
  nlohmann::json file;       ///< the whole design file
  /// False when a certified design fails its validation (a bug, printed on stderr).
  bool consistent = true;
  /// Certified, but its certificate margin is below the target.
  bool below_target = false;
};

/// The fields a design of a [controller] / [robust] problem carries beside DesignToJson's, in a
/// design file and in a search's or a sweep point's design alike: `controller`, `worst_case`,
/// `robust` and `cells` (problem_results.h, AttachProblem), the simulator's validation of the
/// nominal loop u = K x(t - tau) (K = F C2 for a static output feedback; a dynamic controller's
/// loop is not a gain: `validation` null, its true figures are synth's) and, certified, the true
/// figures (`conservatism`). Without those sections: `worst_case` of the plain state feedback, the
/// validation and the true figures. Returns false when a certified design fails its validation.
bool AttachDesignFields(const Config& config, const synth::DesignResult& r, const nlohmann::json& cells, bool validate,
                        nlohmann::json* design, const nlohmann::json& gain_design = nullptr,
                        const synth::StopToken& stop = {});

/// The design file of `r`, designed on `config`'s plant.
DesignReport MakeDesignReport(const Config& config, const synth::DesignResult& r, const DesignReportOptions& options);

}  // namespace tausynth::contract
