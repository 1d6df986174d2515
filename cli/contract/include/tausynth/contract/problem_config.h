#pragma once
/// \file problem_config.h
/// What a design serves beyond the paper's state feedback on one plant (synth's Problem,
/// design.h): the measured output [plant] C2, the controller of [controller] (type, order,
/// structure masks, given matrices) and the plant set of [robust] (quarter-car parameter
/// intervals, or explicit [[robust.plant]] vertices). The config's side, its JSON form in a
/// design file, and the checks that refuse what a command or method does not use.

#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "tausynth/synth/controller.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/plant_set.h"

namespace tausynth::contract {

struct Config;
struct PlantConfig;

/// [controller].
struct ControllerConfig {
  bool present = false;
  int line = 0;        ///< of the [controller] header
  int type_line = 0;   ///< of its type key (the header's when absent)
  synth::ControllerSpec spec;  ///< type, order, structure masks
  /// A given controller (F, or Ac, Bc, Cc, Dc): analyze and check take it; design refuses it.
  std::optional<synth::Controller> given;
  int given_line = 0;
};

/// One parameter interval of [robust] (a quarter-car key: ms, mu, ks, cs, kt, ct; SI).
struct RobustInterval {
  std::string key;
  double min = 0.0, max = 0.0;
  int line = 0;
};

/// [robust].
struct RobustConfig {
  bool present = false;
  int line = 0;
  std::vector<RobustInterval> intervals;
  /// [[robust.plant]]: explicit vertices (the set is their convex hull when the loop is affine
  /// in the data, see BuildPlantSet).
  std::vector<synth::Plant> vertex_plants;
  /// Points per interval of the design's grid (the ends included, >= 2): the true worst case is
  /// sought at every grid point of the box.
  int grid = 3;
  /// Cells per interval of the certificate: the box is split into cells^k boxes, each with its
  /// own common functional (>= 1).
  int cells = 1;
  /// At most this many cells in all (>= cells^k): a cell whose certificate fails is split in two
  /// (problem_results.h, CertifyCells) while the count allows.
  int max_cells = 32;
  int max_cells_line = 0;
};

/// One cell of the [robust] box: a sub-box, lo and hi per interval (SI, in the order of
/// RobustConfig::intervals).
struct CellBox {
  std::vector<double> lo, hi;
};

/// Reads [controller] and [robust] (and refuses [gain] K where it does nothing). Throws InputError
/// naming file, line and key.
void LoadProblemSections(const std::string& file, const toml::table& root, Config* config);

/// The plant set of [robust] (one cell of it: `cell` in [0, CellCount()), or the whole box with
/// cell = -1), or the config's one plant. Quarter-car intervals: the vertices are the corners of
/// the box; every entry of A, B1, B2, C1, D12 of Eq. (3), (5) is a sum of products of distinct
/// factors among (1/ms, 1/mu, ks, cs, kt, ct), each to the first power, so the closed loop is
/// multi-affine in those coordinates. The box in them is exactly the image of the parameter box
/// (each coordinate a monotone function of one parameter), so no overbounding is needed, and the
/// common functional at the corners proves the whole box (plant_set.h: the certificate's matrix
/// is affine in the plant data for fixed P, S, R, hence convex in each coordinate separately,
/// and its maximum over a box is at a corner). Explicit vertices with one C2: the loop is affine
/// in (A, B1, B2, C1, D12) for a fixed controller, and the hull is claimed; with different C2
/// (B2 F C2 is bilinear) only the vertices are.
synth::PlantSet BuildPlantSet(const Config& config, int cell = -1);
/// Number of cells of the [robust] box (1 without [robust] or for explicit vertices).
int CellCount(const Config& config);
/// The uniform cells of the box (CellCount(config) of them, in BuildPlantSet's order).
std::vector<CellBox> UniformCells(const Config& config);
/// The plant set of one box of [robust]'s quarter-car intervals: its corners as vertices, the
/// grid inside as interior plants (BuildPlantSet's cells are such boxes).
synth::PlantSet BuildPlantSetBox(const Config& config, const CellBox& box);
/// A box split in two at the midpoint of its widest interval, measured in the coordinate the loop
/// is affine in (1/ms, 1/mu: the midpoint is the harmonic mean of the ends; ks, cs, kt, ct
/// themselves), relative to the whole interval's width in that coordinate.
std::pair<CellBox, CellBox> SplitCell(const Config& config, const CellBox& box);
/// The quarter car of `plant` with the parameters `keys` (ms, mu, ks, cs, kt, ct) set to `values`.
synth::Plant QuarterCarPlantAt(const PlantConfig& plant, const std::vector<std::string>& keys,
                               const std::vector<double>& values);
/// {"ms": [lo, hi], ...} of a box.
nlohmann::json CellBoxToJson(const Config& config, const CellBox& box);
/// The synth problem of the config: plant set and controller spec.
synth::Problem ProblemOf(const Config& config, int cell = -1);
/// The config asks for more than state feedback on one plant.
bool HasProblemSections(const Config& config);

/// Refuses [controller] / [robust] for a method that cannot take them (Theorem 1 and the BRL:
/// state feedback on one plant): InputError at the key. `method_flag`: the method came from
/// --method (the message names it).
void CheckProblemMethod(const Config& config, const std::string& method, bool method_flag);
/// Refuses [controller] / [robust] in a config given to a command that does not use them.
void RefuseProblemSections(const Config& config, const std::string& command);

/// JSON of a controller: {type, order, matrices {K | F | Ac, Bc, Cc, Dc}, structure {...}}.
nlohmann::json ControllerToJson(const synth::Controller& c, const synth::ControllerSpec& spec);
/// Back; InputError naming `where` and the key for a malformed object.
synth::Controller ControllerFromJson(const nlohmann::json& j, const std::string& where);
/// {claim, description, vertices [{label, A, B1, B2, C1, D12, C2}]}.
nlohmann::json PlantSetToJson(const synth::PlantSet& set, const std::string& claim);
/// The vertices back (with the design plant's shape checked by synth's re-verification).
std::vector<synth::Plant> VerticesFromJson(const nlohmann::json& j, const std::string& where);
/// {label, plant, tau_s, norm} (null norm when unstable).
nlohmann::json WorstCaseToJson(const synth::WorstCase& w);

}  // namespace tausynth::contract
