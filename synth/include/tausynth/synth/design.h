#pragma once
/// \file design.h
/// The public design API of synth: delay-dependent H∞ state feedback for an actuator delay
/// τ ∈ [0, τ̄] by one of the registered methods (MethodNames(): "theorem1", the paper's Theorem 1,
/// Eqs. 7, 8 ⇔ 27, 19; "brl", the delay-free bounded real lemma, the paper's Controller II;
/// "bessel_legendre", a gain found on the true delayed-loop norm and certified by the
/// Bessel–Legendre hierarchy), and the certificate of a given gain ("fixed_gain", Theorem 1 with
/// K fixed, an LMI; or "bessel_legendre").
///
/// Each call models its condition in balanced coordinates (the plant's states and inputs scaled
/// by powers of two), solves it from several starts with the backend of DesignOptions::backend,
/// maps the result back to the original coordinates and certifies it independently
/// (certificate.h). `certified` is the certificate's verdict, never a solver's.
///
/// Two modes:
///  - max margin at fixed γ (Design, Certify): maximise the margin t;
///  - min γ at fixed τ̄ (DesignMinGamma, CertifyMinGamma): the smallest certified γ, to
///    min_gamma_tolerance.
///
/// Limits. DesignOptions::time_limit_s and DesignOptions::stop (stop_token.h) end a call within
/// one backend iteration; the result is then the best point so far, termination kTimeLimit
/// (or kUserStop), never kConverged. DesignOptions::progress receives one "solve" event per
/// backend solve (as many as summary.solves counts) and events of the long stages.
///
/// Pure stability (B1 = 0 and C1 = D12 = 0, e.g. ẋ = A x + A_d x(t − h) as B2 = I, K = A_d): the
/// disturbance and output blocks are dropped and the inequalities are homogeneous, so the
/// Lyapunov variables are normalised (trace bounds). γ is then ignored.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/backend_options.h"
#include "tausynth/synth/certificate.h"
#include "tausynth/synth/controller.h"
#include "tausynth/synth/plant_set.h"
#include "tausynth/synth/plant.h"
#include "tausynth/synth/solver_types.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

/// What a method is and what it may claim (the registry's entry; design.cc, MethodNames()).
struct MethodInfo {
  std::string name;     ///< "theorem1", "brl", "fixed_gain", "bessel_legendre"
  std::string summary;  ///< one line, for help texts
  /// Design() and DesignMinGamma() find the gain (false: the method only certifies a given one).
  bool designs_gain = false;
  /// The method that certifies a given gain for this one (Certify with this name): itself, or
  /// "fixed_gain" for "theorem1"; empty when there is none ("brl").
  std::string given_gain_method;
  /// A design claims τ̄ > 0 (false: τ̄ = 0 only, the delay-free "brl").
  bool delay_dependent = true;
  /// The condition is convex in its variables (with the gain fixed where it is given): one
  /// optimum, so the searches spend no multi-start rounds.
  bool convex = false;
  /// The method takes DesignOptions::order and pieces (the Bessel–Legendre hierarchy).
  bool has_order_and_pieces = false;
  /// The frontier's point at τ̄ = 0 for a design by this method: the delay-free optimum of this
  /// registered method ("brl"; NOTES.md item 10: Theorem 1 at τ̄ → 0 is not the BRL).
  std::string delay_free_method;
  /// The names of the certificate's matrices ("piece<i>.P" for each piece i).
  std::vector<std::string> matrices;
  /// The backend capabilities the method's problems need: "convex LMI", or "bilinear" (Theorem 1
  /// with K free: the alternation, or Ipopt's NLP).
  std::string needs;
  /// The controllers the method designs or certifies (controller.h), and whether it takes a set
  /// of plants and structure masks (plant_set.h, ControllerSpec).
  std::vector<ControllerType> controllers = {ControllerType::kState};
  bool plant_sets = false;
  bool structure = false;
};

/// What a design serves: one plant or a set of plants (plant_set.h; its first vertex is the
/// nominal plant), and the controller's shape (controller.h). Problem::Of(plant) is the paper's:
/// state feedback, every entry free, one plant.
struct Problem {
  PlantSet set;
  ControllerSpec controller;

  const Plant& nominal() const { return set.vertices.front(); }
  /// One plant, state feedback without a structure mask.
  bool IsPlainStateFeedback() const;
  /// Plant set and controller spec valid together (and with `method`'s capabilities when given).
  bool IsValid(std::string* why, const MethodInfo* method = nullptr) const;
  static Problem Of(const Plant& plant);
};

/// The largest H∞ level γ the entry points take (they throw std::invalid_argument above it, as
/// for γ ≤ 0). The conditions put γ (and γ², or 1/γ) beside the plant's O(1) entries: far above
/// the plant's own norms the blocks lose every digit of the stability part and a solve reports
/// infeasible where any stabilising gain would do. A plant whose norms are this large is better
/// rescaled (its w or z units).
constexpr double kMaxGamma = 1e12;

/// The registered methods, in the registry's order.
std::vector<std::string> MethodNames();
/// The entry of a method; throws std::invalid_argument naming the known methods for an unknown one.
const MethodInfo& GetMethodInfo(const std::string& name);

struct DesignResult;
/// Options of the bessel_legendre design's gain search on the true delayed-loop norm
/// (true_norm_design.h).
struct TrueNormOptions {
  /// Delays of the norm constraints: this many equally spaced points on [0, τ̄] (≥ 2), plus the
  /// worst delays found by refinement.
  int tau_points = 5;
  /// After each local solve the worst delays are sought on a grid 8 times finer, refined by golden
  /// section around its largest local maxima; those whose norm exceeds the constraint grid's by
  /// more than refine_tolerance (relative) join it and the solve is repeated, up to
  /// max_refinements times.
  int max_refinements = 6;
  double refine_tolerance = 1e-3;
  /// NLopt evaluations per local solve (≥ 10), and its relative tolerance on the gain and the norm.
  int max_evaluations = 200;
  double relative_tolerance = 1e-5;
  /// ω grid of sim's norm during the search (HinfNormOptions::grid_points, ≥ 50); the reported
  /// figures use sim's default grid.
  int omega_grid_points = 400;
  /// Certification: the order is raised from DesignOptions::order up to max_order until the
  /// certified value is within the tolerance of the gain's true value (γ / true norm − 1 ≤
  /// gamma_tolerance; 1 − τ̄ / true limit ≤ tau_tolerance); a min-γ design that still does not
  /// certify at J (1 + gamma_tolerance) tries J (1 + 2 gamma_tolerance), J (1 + 4 …), ….
  double gamma_tolerance = 0.01;
  double tau_tolerance = 0.005;
  int max_order = 4;
  /// Also start from the best Theorem 1 design at the same (γ, τ̄) (one Theorem 1 design).
  bool theorem1_start = true;
  /// Min-γ design: certify the gain found (false: the gain search alone, the result uncertified
  /// with its true figures, for a caller that certifies it its own way, e.g. cell by cell over a
  /// plant set).
  bool certify = true;

  bool IsValid(std::string* why) const;
};

/// Options of every entry point.
/// The default memory limit of a solve: 4 GiB or half the machine's physical memory, whichever
/// is smaller (the limit `tausynth simulate` uses for its runs).
double DefaultMemoryLimitBytes();

/// A solve whose estimated memory exceeds DesignOptions::memory_limit_bytes (a bad input: the
/// problem is too large for the limit, exit 2 in the CLI). what() gives both figures in GB.
class MemoryLimitError : public std::invalid_argument {
 public:
  MemoryLimitError(double needed_bytes, double limit_bytes, const std::string& what)
      : std::invalid_argument(what), needed_bytes_(needed_bytes), limit_bytes_(limit_bytes) {}
  double needed_bytes() const { return needed_bytes_; }
  double limit_bytes() const { return limit_bytes_; }

 private:
  double needed_bytes_, limit_bytes_;
};

struct DesignOptions {
  /// The backend the user chose: kBarrier (the default: the LMIs by the log-barrier method, a
  /// bilinear condition by alternating its convex halves), kIpopt (the slack-factor NLP over
  /// Cholesky factors), or an SDP library, kCsdp, kDsdp, kSdpa (the LMIs as a block SDP, a
  /// bilinear condition by alternating its convex halves, each solved by the library). A factory builds each problem's solver from it (backend_options.h).
  Backend backend = Backend::kBarrier;
  /// The barrier method of the convex conditions (fixed gain, BRL, Bessel–Legendre pieces).
  BarrierOptions barrier;
  /// The alternation of a bilinear condition (Theorem 1 with K free; its own barrier options for
  /// each half-step).
  AlternationOptions alternation;
  /// The Ipopt backend (backend = kIpopt): its settings, the slack-factor diagonals and the
  /// Cholesky factors' lower bound (in balanced coordinates).
  IpoptBackendOptions ipopt;
  /// The SDP-library backends (backend = kCsdp, kDsdp or kSdpa): iteration limit and tolerances
  /// of each convex solve (Theorem 1's half-steps included).
  SdpOptions sdp;
  /// The independent check.
  CertificateOptions certificate;
  /// Balance states and inputs before solving (strongly recommended; false for tests).
  bool balance = true;
  /// Min-γ mode: the margin floor t ≥ t_min (the block-scaled LMI, where the output block is −I).
  /// Larger values leave more room for the certificate, at a slightly larger γ. > 0.
  double min_gamma_margin = 1e-5;
  /// Min-γ mode: the certified γ is found to this relative accuracy above the smallest γ the
  /// min-γ solve reached (bisection on certified max-margin solves). > 0.
  double min_gamma_tolerance = 1e-3;
  /// The certificate margin a design must reach (CertificateMargin: the margin `check
  /// --min-margin` gates on, recomputed from the matrices). 0 = certified is enough. In min-γ
  /// mode the answer is the smallest γ (to min_gamma_tolerance) whose max-margin design reaches
  /// it; at fixed γ the caller compares (MeetsMarginTarget). ≥ 0, finite.
  double min_certificate_margin = 0.0;
  /// Min-γ mode: γ of the first (max-margin) phase that provides the start; if its margin is not
  /// positive, γ is multiplied by 10 (up to 4 times). 0 = the warm start's γ, else 10.
  double min_gamma_start = 0.0;
  /// Theorem 1 starts: gains (m×n, original coordinates) tried after the warm start, e.g. the
  /// paper's Controller I.
  std::vector<Eigen::MatrixXd> seed_gains;
  /// Theorem 1: also start from the BRL design at the same γ (solved only when the warm start
  /// and the seed gains give no certificate).
  bool brl_seed = true;
  /// Number of seeded random starts tried after the others (perturbed BRL gain, random P).
  int random_starts = 2;
  /// Seed of the random starts.
  std::uint64_t random_seed = 1;
  /// Stop at the first start that gives a certificate (else try all and keep the best).
  bool stop_at_first_certified = true;
  /// Wall-clock limit of one call in s (every start, phase and backend solve gets what is left;
  /// the call then ends with termination kTimeLimit and the best point so far, certified or not);
  /// 0 = none. ≥ 0.
  double time_limit_s = 0.0;
  /// Cancellation (and a deadline of its own) for the call; time_limit_s narrows it.
  StopToken stop;
  /// Memory a single backend solve may need, in bytes (> 0): each solve's need is estimated
  /// from its problem's structure before it runs (the coefficient matrices of its blocks and its
  /// Newton matrix; for Ipopt the slack-factor NLP and its factor), and a larger one throws
  /// MemoryLimitError instead of swapping or ending in std::bad_alloc. Default
  /// DefaultMemoryLimitBytes().
  double memory_limit_bytes = DefaultMemoryLimitBytes();
  /// Called after every start's solve with its label and result (progress of long designs). May
  /// be empty.
  std::function<void(const std::string& start, const DesignResult& result)> on_start;
  /// Progress events (stop_token.h): one "solve" event per backend solve, and the events of the
  /// long stages. May be empty.
  ProgressSink progress;
  /// Bessel–Legendre: the order N ≥ 0 of the hierarchy (0 = Jensen, 1 = Wirtinger-based). Each
  /// order adds n rows and (N+1)n(n+1)/2-ish variables; N = 3 certifies within 0.5 % of the true
  /// limit on the quarter car at ~10 ms a piece.
  int order = 3;
  /// Bessel–Legendre: the number of pieces of [0, τ̄], each with its own functional. 0 =
  /// automatic: as few as certify (max-margin), the greedy longest pieces (max τ̄), or the worst
  /// piece split until γ stops improving (min γ), up to max_pieces. ≥ 0.
  int pieces = 0;
  /// Bessel–Legendre, pieces = 0: at most this many pieces. ≥ 1.
  int max_pieces = 8;
  /// The bessel_legendre design (K free): the gain search on the true norm.
  TrueNormOptions true_norm;

  /// Names the first invalid field ("options.barrier.gap_tolerance must be > 0").
  bool IsValid(std::string* why) const;
};

/// Feasibility margin t of the problem at the returned point (balanced, block-scaled coordinates).
struct Margin {
  double raw = std::numeric_limits<double>::quiet_NaN();       ///< t
  double relative = std::numeric_limits<double>::quiet_NaN();  ///< t / max |entry of any LMI block|
};

/// What one entry point did, whichever backend ran.
struct DesignSummary {
  SolveTermination termination = SolveTermination::kNotRun;  ///< of the returned solve
  std::string message;
  Backend backend = Backend::kBarrier;  ///< the backend of the returned solve
  /// The solver of the returned solve: "barrier", "ipopt" or "alternation" (solver_types.h).
  std::string solver = "barrier";
  /// Iterations of the returned solve, of its backend's kind (Newton steps or Ipopt iterations).
  int iterations = 0;
  int solves = 0;            ///< backend solves over the call (starts, BRL seed, phases)
  /// Interior-point iterations over every solve (alternation, BRL seed, re-weighting): barrier
  /// Newton steps, or the SDP library's iterations (backends csdp, dsdp, sdpa).
  int newton_steps = 0;
  int ipopt_iterations = 0;  ///< Ipopt iterations over every solve
  double wall_time_s = 0.0;  ///< the whole call
  std::string start;         ///< which start gave the result: "warm", "seed 0", "brl", "random 1", …
  /// Min-γ calls: the smallest γ the min-γ solve reached (its point has a positive margin but
  /// may be too close to the boundary for the certificate, which is then sought at a slightly
  /// larger γ: result.gamma). NaN otherwise.
  double solver_min_gamma = std::numeric_limits<double>::quiet_NaN();
  /// Ipopt's details of the returned solve, when Ipopt ran it.
  std::optional<IpoptDetails> ipopt;

  /// The returned solve converged (or was acceptable).
  bool IsUsable() const;
  /// Adds the counts of another call (solves, Newton steps, Ipopt iterations).
  void Accumulate(const DesignSummary& other);
  /// Replaces the counts by another call's (solves, Newton steps, Ipopt iterations).
  void SetCounts(const DesignSummary& other);
  /// One line: termination, backend, start, iterations, solves, time.
  std::string BriefReport() const;
  /// Several lines: every field.
  std::string FullReport() const;
};

/// What a gain truly achieves on the delayed loop, from sim's exact delay margin and H∞ norm
/// (true_norm.h). The design search of the bessel_legendre method steers by it; the
/// certificate never uses it. The ratios are the conservatism of the certificate.
struct TrueNormFigures {
  double gamma = std::numeric_limits<double>::quiet_NaN();      ///< γ of the result
  double tau_bar_s = std::numeric_limits<double>::quiet_NaN();  ///< τ̄ of the result, s
  /// max over τ ∈ [0, τ̄] of ‖T_τ‖∞ (+∞ if the loop is unstable somewhere on [0, τ̄]).
  double max_norm = std::numeric_limits<double>::quiet_NaN();
  double tau_at_max_s = std::numeric_limits<double>::quiet_NaN();
  double delay_margin_s = std::numeric_limits<double>::quiet_NaN();  ///< exact; +∞: every delay
  /// The gain's true limit at γ: the largest τ' with max over [0, τ'] of ‖T_τ‖∞ ≤ γ, s (NaN if
  /// not computed; +∞ if the norm stays below γ for every delay examined).
  double tau_limit_s = std::numeric_limits<double>::quiet_NaN();
  /// τ̄ / tau_limit_s (≤ 1 for a sound certificate) and γ / max_norm (≥ 1).
  double tau_ratio = std::numeric_limits<double>::quiet_NaN();
  double gamma_ratio = std::numeric_limits<double>::quiet_NaN();
};

/// A design or an analysis. All matrices in the original coordinates.
struct DesignResult {
  DesignSummary summary;
  bool certified = false;  ///< the independent check passed (certificate.h)
  std::string method = "theorem1";  ///< the registered method (MethodNames())
  double gamma = std::numeric_limits<double>::quiet_NaN();      ///< the γ certified (or tried)
  double tau_bar_s = std::numeric_limits<double>::quiet_NaN();  ///< s; 0 for the BRL
  Eigen::MatrixXd K;  ///< m×n gain, u = K x
  Margin margin;
  /// Theorem 1 / fixed gain: P, X, Y, Z, Q and L, R, W, M, N, V. BRL: L, V (and P = L⁻¹).
  MatrixMap certificate;
  std::vector<CertificateCheck> checks;
  double gain_consistency = std::numeric_limits<double>::quiet_NaN();  ///< ‖K − V L⁻¹‖/max(1,‖K‖)
  std::string certificate_message;  ///< why not certified (empty when certified)
  /// Why no design can be certified, found from the plant before any solve (Diagnose: a mode no
  /// gain moves); then no solve ran and summary.termination is kNotRun. Empty otherwise.
  std::string diagnosis;
  /// Bessel–Legendre: the order N (−1 for the other methods) and the breakpoints
  /// 0 = τ_0 < τ_1 < … < τ_P = τ̄ of the pieces, s (certificate matrices "piece<i>.P/S/R").
  int order = -1;
  std::vector<double> breakpoints_s;
  int pieces() const { return breakpoints_s.empty() ? 0 : static_cast<int>(breakpoints_s.size()) - 1; }
  /// What the gain truly does (sim's exact norm), when the method computed it (the
  /// bessel_legendre design); never part of the certificate.
  std::optional<TrueNormFigures> true_norm;
  /// The controller (controller.h): for state feedback K itself; for output feedback F or
  /// (A_c, B_c, C_c, D_c), with K the gain of its closed loop (F C2, or K̄ of the augmented loop).
  Controller controller;
  /// A plant set (plant_set.h): what the certificate proves ("hull" or "vertices"), and the
  /// true worst case of the controller over the set's plants. Empty / none for one plant.
  std::string set_claim;
  std::optional<WorstCase> worst_case;
};

/// The certificate margin of a result: −max λ_max(D G D) over the required checks (Jacobi
/// scaled, as `check` recomputes it from the stored matrices); NaN without checks.
double CertificateMargin(const DesignResult& r);
/// Certified, with CertificateMargin(r) ≥ min_certificate_margin.
bool MeetsMarginTarget(const DesignResult& r, double min_certificate_margin);
/// What the plant allows before any solve, for every entry point and method: the modes with
/// Re λ ≥ 0 that no controller of the problem's kind moves at some plant of the set (plant.h's PBH
/// test: uncontrollable from u, or unseen by the measured output y = C2 x of an output feedback),
/// and, for a given controller, those it does not see (K v = 0: they stay in its loop for every
/// delay). One sentence per mode, naming the plant of a set; empty when the test finds none
/// (which proves nothing). Each entry point below returns, when it is not empty, an uncertified
/// result with it as DesignResult::diagnosis (and certificate_message), without a solve.
std::string Diagnose(const Problem& problem, const Controller* given = nullptr);

/// Designs K by `method` (a registered method that designs gains: "theorem1" with τ̄ > 0,
/// "brl" with τ̄ = 0, "bessel_legendre" with τ̄ > 0) at γ > 0, maximising the margin. warm_start
/// (may be null) is a previous result (of any method) whose K and matrices start the first
/// solve: pass the last result of a τ̄ or γ continuation. Throws std::invalid_argument for an
/// unknown method or one that does not design gains, an invalid plant, options, γ or τ̄.
DesignResult Design(const Plant& plant, const std::string& method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start = nullptr);

/// The smallest certified γ at τ̄ by `method` (as Design). result.gamma is the γ found
/// (certified or not: see result.certified).
DesignResult DesignMinGamma(const Plant& plant, const std::string& method, double tau_bar_s,
                            const DesignOptions& options, const DesignResult* warm_start = nullptr);

/// Which (τ̄, γ) does `method` certify for the given gain K (m×n)? "theorem1" or "fixed_gain":
/// Theorem 1's (27), (19) with K fixed (an LMI); "bessel_legendre": the hierarchy of order
/// options.order over options.pieces pieces. Max margin at γ (ignored for a pure-stability
/// plant), τ̄ > 0. Throws std::invalid_argument as Design, and for a method without a
/// certificate for a given gain ("brl").
DesignResult Certify(const Plant& plant, const std::string& method, const Eigen::MatrixXd& K, double gamma,
                     double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start = nullptr);

/// The smallest γ `method` certifies for the gain K at τ̄ > 0. gamma_floor (≥ 0): a γ known
/// not to be certifiable, e.g. K's true worst-case norm on [0, τ̄], the lower end of the
/// search; 0 = none.
DesignResult CertifyMinGamma(const Plant& plant, const std::string& method, const Eigen::MatrixXd& K,
                             double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start = nullptr,
                             double gamma_floor = 0.0);

/// The same for a Problem: a set of plants, output feedback, structure masks (methods whose
/// MethodInfo says they take them: "bessel_legendre"; Theorem 1 and the BRL stay state feedback
/// on one plant, and refuse others with std::invalid_argument). result.controller holds the
/// controller, result.set_claim and result.worst_case what the certificate proves over the set.
DesignResult Design(const Problem& problem, const std::string& method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start = nullptr);
DesignResult DesignMinGamma(const Problem& problem, const std::string& method, double tau_bar_s,
                            const DesignOptions& options, const DesignResult* warm_start = nullptr);
DesignResult Certify(const Problem& problem, const std::string& method, const Controller& controller, double gamma,
                     double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start = nullptr);
DesignResult CertifyMinGamma(const Problem& problem, const std::string& method, const Controller& controller,
                             double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start = nullptr,
                             double gamma_floor = 0.0);

}  // namespace tausynth::synth
