#pragma once
// The grid of a sweep and what one point computes. A point's JSON line is a function of the point
// and the config (and the command-line options that change a result) alone: no warm start from
// another point, so that the answer does not depend on the number of threads, the shard layout,
// resuming, or the order in which points run.
//
// Grid order: the quarter-car parameter axes (ms, mu, ks, cs, kt, ct, those given as lists), then
// alpha, beta, gamma, tau_bar; the last axis varies fastest. A point's index is its position in
// that order (for the paper's sweep.toml, index = 2 i_gamma + i_tau_bar).
//
// Two hashes identify a sweep, and every line carries both:
//  - grid_hash: the grid and every config setting that changes a result (mode, method, fixed
//    gain, the plant and weights not swept, [gain] K, search tolerances). It is rebuilt from the
//    config alone, so `check -c` and `merge -c` can tell a foreign point.
//  - options_hash: the command-line options that change a result (--solver, --seed,
//    --random-starts, --max-iter, --no-paper-seeds, --no-validate). `--resume` requires both to
//    match; `check` and `merge` require every line to share one.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/synth/stop_token.h"
#include "tausynth/contract/design_file.h"

namespace tausynth::contract {

/// --shard I/N: the points whose index is I mod N.
struct Shard {
  int index = 0, count = 1;
  bool Contains(long point) const { return point % count == index; }
};
/// Parse "I/N" (0 <= I < N). Throws UsageError naming `option`.
Shard ParseShard(const std::string& text, const std::string& option = "--shard");

/// One axis: its name in a line's "point" object ("ms", …, "alpha", "beta", "gamma",
/// "tau_bar_s") and its values.
struct SweepAxis {
  std::string name;
  std::vector<double> values;
};

/// The grid of a config's [sweep] section (a missing list takes the single value of [design],
/// [weights] or [plant]).
class SweepGrid {
 public:
  /// Throws InputError for a config whose [sweep] cannot make a grid.
  explicit SweepGrid(const Config& config);

  long size() const { return size_; }
  const std::vector<SweepAxis>& axes() const { return axes_; }
  const Config& config() const { return config_; }
  /// "design", "max_tau_bar" or "min_gamma".
  const std::string& mode() const { return mode_; }
  /// The condition: "theorem1", "brl", "bessel_legendre", or "fixed_gain" (Theorem 1 with K fixed).
  const std::string& method() const { return method_; }
  /// The config's method (what Design or Certify is called with): "theorem1", "brl" or
  /// "bessel_legendre".
  const std::string& design_method() const { return design_method_; }
  /// A fixed-gain sweep ([sweep] fixed_gain): method() is "fixed_gain" (Theorem 1 with K fixed)
  /// or "bessel_legendre" (the hierarchy with K fixed).
  bool fixed_gain() const { return fixed_gain_; }
  /// "sha256:…" of Identity().
  const std::string& grid_hash() const { return grid_hash_; }
  /// What grid_hash hashes: {"schema", "mode", "method", "axes", "plant", "gain", tolerances}.
  const nlohmann::json& Identity() const { return identity_; }

  /// {"index": i, <axis name>: value, …}: the coordinates of point i (0 <= i < size()).
  nlohmann::json Point(long index) const;
  /// The value of one axis at point i.
  double Value(long index, const std::string& axis) const;
  /// The config of point i: plant parameters and weights set, its plant rebuilt.
  Config PointConfig(long index) const;
  /// "gamma=11 tau_bar_s=0.026 …": the coordinates for messages and test names.
  std::string Describe(long index) const;
  /// The coordinates of a line's "point" (without "index") as a canonical string: equal for the
  /// same point of two sweeps whatever its index (used to match a baseline).
  static std::string Key(const nlohmann::json& point);

 private:
  Config config_;
  std::string mode_, method_, design_method_;
  bool fixed_gain_ = false;
  std::vector<SweepAxis> axes_;
  long size_ = 1;
  nlohmann::json identity_;
  std::string grid_hash_;
};

/// The command-line options that change a point's result.
struct SweepRunOptions {
  SolverSettings solver;
  bool validate = true;
  /// Cancellation (Python's Ctrl-C): the running points end within one backend iteration and
  /// their lines are dropped (a stopped point is not finished); no further point starts.
  synth::StopToken stop;
  /// Progress events of every point's solves (may be empty; called from the points' threads):
  /// the command's heartbeat. Not part of a result.
  synth::ProgressSink progress;
};
/// {"solver", "max_iterations", "random_starts", "seed", "brl_seed", "paper_seeds", "validate"}.
nlohmann::json OptionsJson(const SweepRunOptions& o);
/// "sha256:…" of a canonical JSON text (nlohmann's dump: sorted keys, round-trip numbers).
std::string JsonHash(const nlohmann::json& j);

/// Everything a line carries besides the point's own result: the envelope (schema
/// tausynth.sweep/2, versions, config, config_hash, seeds), grid_hash, options_hash, options, mode.
nlohmann::json SweepLineHeader(const SweepGrid& grid, const SweepRunOptions& o);

/// Solve point `index`: the line = header + "point" + "plant" (self-contained, as a design file)
/// + the design fields (certified, method, gamma, tau_bar_s, K, margin, certificate, validation,
/// …) + "search" in the search modes + "timing" (every wall-clock field, and nothing else that
/// varies between runs). A point the condition rejects (e.g. Theorem 1 at tau_bar = 0) is a line
/// with certified = false and "error". Thread-safe: points may be solved concurrently.
nlohmann::json SolveSweepPoint(const SweepGrid& grid, long index, const SweepRunOptions& o,
                               const nlohmann::json& header);

/// Solve the points `indices` on `jobs` threads (each takes the next unsolved point; jobs >= 1).
/// `on_line(index, line)` is called under one lock as each point finishes, in the order they
/// finish. The first exception (from a point or from on_line) stops the other threads after their
/// current point and is rethrown.
void SolveSweepPoints(const SweepGrid& grid, const std::vector<long>& indices, const SweepRunOptions& o,
                      const nlohmann::json& header, int jobs,
                      const std::function<void(long, const nlohmann::json&)>& on_line);

}  // namespace tausynth::contract
