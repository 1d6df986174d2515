#pragma once
// The seeded random-plant campaign over the families of plant_families.h (stable, unstable,
// lightly damped, badly scaled, nearly uncontrollable, integrator chains, cheap control). For
// each plant:
//  1. the BRL min-γ against the independent optimum (Riccati bisection, riccati_reference.h):
//     certified, within 1 %, and never below it;
//  2. Theorem 1 at a random (γ, τ̄) (γ between 1.5 and 3 times the delay-free optimum, τ̄ up to a
//     fifth of the open loop's time scale);
//  3. the fixed-gain max-τ̄ search of a stabilising gain (the BRL design at twice the optimum) at
//     1.3 times its delay-free norm, by Theorem 1 with K fixed;
//  4. the same search by the Bessel–Legendre hierarchy (bessel_legendre.h, order 2, automatic
//     pieces), which must certify at least what Theorem 1 does.
// Every certified result is checked against the truth from sim: the exact delay margin beyond τ̄
// and the true H∞ norm of the delayed loop on a τ grid of [0, τ̄] at most γ. A certified result
// that fails this is a false certificate. The ctest runs a quick subset, the campaign_bench
// executable the whole catalogue. RunOutputFeedbackCampaign (below): output-feedback and
// plant-set cases on the same plants.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "plant_families.h"
#include "riccati_reference.h"
#include "sim_norm.h"
#include "tausynth/sim/hinf_norm.h"
#include "tausynth/synth/true_norm.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/search.h"
#include "methods/true_norm/true_norm_search.h"

namespace tausynth::synth::testing {

struct CampaignCounts {
  int plants = 0;
  int brl_certified = 0, brl_within_1pc = 0, brl_attainable = 0;  // attainable: D12 of full column rank
  int theorem1_tried = 0, theorem1_certified = 0;
  int fixed_gain_tried = 0, fixed_gain_certified = 0;
  int bessel_legendre_tried = 0, bessel_legendre_certified = 0;
  int false_certificates = 0;
  int errors = 0;  // exceptions: each a defect to look at
  std::string Report() const {
    char b[640];
    std::snprintf(b, sizeof b,
                  "%d plants; BRL min-gamma: %d certified, %d of %d attainable within 1 %% of the Riccati optimum; "
                  "Theorem 1: %d of %d certified; fixed-gain max tau_bar: %d of %d certified, by Bessel-Legendre %d of "
                  "%d; %d false certificates; %d errors",
                  plants, brl_certified, brl_within_1pc, brl_attainable, theorem1_certified, theorem1_tried,
                  fixed_gain_certified, fixed_gain_tried, bessel_legendre_certified, bessel_legendre_tried,
                  false_certificates, errors);
    return b;
  }
};

// Whether a certified (K, γ, τ̄) is true: stable beyond τ̄ and ‖T_τ‖∞ ≤ γ on a τ grid of [0, τ̄].
inline bool TrueOnTheGrid(const Plant& p, const Eigen::MatrixXd& K, double gamma, double tau_bar, std::string* why) {
  const TrueNormFigures t = EvaluateTrueNorm(p, K, gamma, tau_bar, 21);
  const bool ok = t.delay_margin_s > tau_bar && t.max_norm <= gamma * (1.0 + 1e-6);
  if (!ok && why) {
    char b[200];
    std::snprintf(b, sizeof b, "gamma %.6g, tau_bar %.6g s: delay margin %.6g s, max norm %.6g", gamma, tau_bar,
                  t.delay_margin_s, t.max_norm);
    *why = b;
  }
  return ok;
}

// Runs plants [first, first + count) of the catalogue (families in turn). verbose: one line each.
inline CampaignCounts RunCampaign(int first, int count, bool verbose) {
  CampaignCounts c;
  const auto families = AllFamilies();
  for (int k = first; k < first + count; ++k) {
    const Family f = families[k % families.size()];
    const FamilyPlant fp = DrawPlant(f, k / static_cast<int>(families.size()));
    const Plant& p = fp.plant;
    ++c.plants;
    std::string line = fp.name() + ":";
    auto fail = [&](const std::string& what, const std::string& why) {
      ++c.false_certificates;
      line += " FALSE " + what + " (" + why + ")";
    };
    try {
      DesignOptions o;
      o.random_starts = 0;
      const double opt = RiccatiOptimalGamma(p);
      const bool attainable = Eigen::FullPivLU<Eigen::MatrixXd>(p.D12).rank() == p.m();
      // 1. BRL min-γ.
      const DesignResult brl = DesignMinGamma(p, "brl", 0.0, o);
      if (brl.certified) {
        ++c.brl_certified;
        // Sound: the loop's delay-free norm is at most γ, and with D12 of full column rank γ is
        // not below the Riccati optimum (with D12 rank-deficient the reference is regularised,
        // √ε I added to D12, and only bounds the infimum from above).
        // The delay-free norm by sim (stability from the roots of A + B2K, the sup on its frequency
        // grid), not through the delay-margin scan, which high-gain loops (K ~ 1e7) overwhelm
        // with crossings.
        const sim::HinfNormResult h = SimHinfNorm(p, brl.K, 0.0);
        if (!(h.stable && h.norm <= brl.gamma * (1.0 + 1e-6)))
          fail("brl", "gamma " + std::to_string(brl.gamma) + " but the delay-free loop's norm " + std::to_string(h.norm));
        if (attainable && brl.gamma < opt * (1.0 - 1e-4))
          fail("brl", "gamma " + std::to_string(brl.gamma) + " below the optimum");
        if (attainable && brl.gamma <= 1.01 * opt) ++c.brl_within_1pc;
      }
      c.brl_attainable += attainable;
      line += " brl " + std::to_string(brl.gamma) + " / opt " + std::to_string(opt);
      // 2. Theorem 1 at a random point.
      std::mt19937_64 rng(77 + k);
      std::uniform_real_distribution<double> U(0.0, 1.0);
      double omega = p.A.eigenvalues().cwiseAbs().maxCoeff();
      if (!(omega > 0.0)) omega = std::max(p.A.norm(), 1e-3);
      // The level the points below are placed at: the Riccati optimum; with D12 rank-deficient
      // that reference only bounds the infimum from above, and where its regularised bisection
      // ends far above the certified BRL optimum (cheap_control_5: 2^60 against 3.44), the BRL's
      // γ is the better bound (and γ stays within the range a design accepts, kMaxGamma).
      const double ref = !attainable && brl.certified && opt > 1e3 * brl.gamma ? brl.gamma : opt;
      const double gamma = ref * (1.5 + 1.5 * U(rng));
      const double tau = (0.02 + 0.18 * U(rng)) / std::max(omega, 0.1);
      ++c.theorem1_tried;
      const DesignResult t1 = Design(p, "theorem1", gamma, tau, o);
      if (t1.certified) {
        ++c.theorem1_certified;
        std::string why;
        if (!TrueOnTheGrid(p, t1.K, gamma, tau, &why)) fail("theorem1", why);
      }
      line += t1.certified ? " t1 certified" : " t1 not certified";
      // 3. A stabilising gain and its fixed-gain max-τ̄ search.
      const DesignResult stab = Design(p, "brl", 2.0 * ref, 0.0, o);
      if (stab.certified) {
        const TrueNormFigures at0 = EvaluateTrueNorm(p, stab.K, 0.0, 0.0, 2);
        if (std::isfinite(at0.max_norm) && at0.max_norm > 0.0 && at0.delay_margin_s > 0.0) {
          const double g = 1.3 * at0.max_norm;
          SearchOptions so;
          so.fixed_gain = stab.K;
          const double dm = std::isfinite(at0.delay_margin_s) ? at0.delay_margin_s : 10.0;
          so.tau_bar_good_s = std::min(1e-3, 0.01 * dm);
          so.tau_bar_bad_s = std::max(2.0 * so.tau_bar_good_s, std::min(dm, 20.0));
          so.tau_bar_limit_s = std::max(so.tau_bar_bad_s, std::min(2.0 * dm, 20.0));
          so.tau_tolerance_s = std::max(1e-5, 0.01 * so.tau_bar_bad_s);
          so.time_limit_s = 60.0;
          ++c.fixed_gain_tried;
          const SearchSummary s = SearchMaxTauBar(p, g, so);
          if (s.has_certified && s.design && s.design->certified) {
            ++c.fixed_gain_certified;
            std::string why;
            if (!TrueOnTheGrid(p, stab.K, g, s.best_certified, &why)) fail("fixed gain", why);
            line += " fixed-gain tau_bar " + std::to_string(s.best_certified) + " (margin " +
                    std::to_string(at0.delay_margin_s) + ")";
          } else {
            line += " fixed-gain none";
          }
          // 4. The same search by the hierarchy.
          SearchOptions bo = so;
          bo.method = "bessel_legendre";
          bo.design.order = 2;
          ++c.bessel_legendre_tried;
          const SearchSummary b = SearchMaxTauBar(p, g, bo);
          if (b.has_certified && b.design && b.design->certified) {
            ++c.bessel_legendre_certified;
            std::string why;
            if (!TrueOnTheGrid(p, stab.K, g, b.best_certified, &why)) fail("bessel-legendre", why);
            line += " bl tau_bar " + std::to_string(b.best_certified);
          } else {
            line += " bl none";
          }
        }
      }
    } catch (const std::exception& e) {
      ++c.errors;
      line += std::string(" ERROR ") + e.what();
    }
    if (verbose) std::printf("%s\n", line.c_str());
  }
  return c;
}

// Output-feedback and plant-set cases (controller.h, plant_set.h) of plants [first, first +
// count): for each plant a stabilising gain K (the BRL design at twice the delay-free level) is
// written as
//  a. static output feedback F = K C2⁻¹ through a random invertible C2 (K̄ = F C2 = K);
//  b. dynamic output feedback of order 1 with D_c = F, a random stable A_c and random B_c, C_c = 0
//     (the controller state is driven by y but does not act: the loop of a, with one more mode);
//  c. the static controller over a plant set: the plant and A perturbed by ±2 % of ‖A‖ along a
//     random direction, the hull of the two claimed;
// each certified at min γ over [0, τ̄] (τ̄ = a third of the gain's delay margin, the hierarchy
// of the options' order) and checked against the truth: sim's true norm at `tau_points` delays of
// [0, τ̄] (refined around the largest), for the set at `set_samples` plants evenly spaced on the
// segment between its vertices (the hull it claims), at most γ. A certified result that fails
// this is a false certificate.
struct OutputFeedbackCounts {
  int plants = 0, skipped = 0, tried = 0, certified = 0, false_certificates = 0, errors = 0;
  std::string Report() const {
    char b[280];
    std::snprintf(b, sizeof b,
                  "%d plants (%d skipped by size); output feedback and plant sets: %d of %d certified; %d false "
                  "certificates; %d errors",
                  plants, skipped, certified, tried, false_certificates, errors);
    return b;
  }
};

struct OutputFeedbackCampaignOptions {
  int order = 2;         ///< of the hierarchy
  int max_pieces = 8;    ///< of its automatic pieces
  int max_states = 5;    ///< plants with more states are skipped (counted in `skipped`)
  int tau_points = 21;   ///< delays of the truth check
  int set_samples = 9;   ///< plants of the set's segment in the truth check (its ends included)
};

inline OutputFeedbackCounts RunOutputFeedbackCampaign(int first, int count, bool verbose,
                                                      const OutputFeedbackCampaignOptions& options = {}) {
  OutputFeedbackCounts c;
  const auto families = AllFamilies();
  for (int k = first; k < first + count; ++k) {
    const Family f = families[k % families.size()];
    const FamilyPlant fp = DrawPlant(f, k / static_cast<int>(families.size()));
    const Plant& p = fp.plant;
    if (p.n() > options.max_states) {
      ++c.skipped;
      continue;
    }
    ++c.plants;
    std::string line = fp.name() + ":";
    try {
      DesignOptions o;
      o.random_starts = 0;
      o.order = options.order;
      o.max_pieces = options.max_pieces;
      const double opt = RiccatiOptimalGamma(p);
      const DesignResult brl = DesignMinGamma(p, "brl", 0.0, o);
      const double ref = brl.certified && !(opt < 1e3 * brl.gamma) ? brl.gamma : opt;
      const DesignResult stab = Design(p, "brl", 2.0 * ref, 0.0, o);
      if (!stab.certified) {
        line += " no stabilising gain";
        if (verbose) std::printf("%s\n", line.c_str());
        continue;
      }
      const TrueNormFigures at0 = EvaluateTrueNorm(p, stab.K, 0.0, 0.0, 2);
      if (!(at0.delay_margin_s > 0.0)) continue;
      const double tau = std::isfinite(at0.delay_margin_s) ? at0.delay_margin_s / 3.0 : 0.1;
      std::mt19937_64 rng(991 + k);
      std::normal_distribution<double> N(0.0, 1.0);
      const int n = p.n();
      Eigen::MatrixXd C2 = Eigen::MatrixXd::Identity(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) C2(i, j) += 0.3 * N(rng);
      if (Eigen::FullPivLU<Eigen::MatrixXd>(C2).rank() < n) C2 = Eigen::MatrixXd::Identity(n, n);
      Plant po = p;
      po.C2 = C2;
      const Eigen::MatrixXd F = stab.K * C2.inverse();
      Eigen::MatrixXd Ac(1, 1), Bc(1, n), Cc = Eigen::MatrixXd::Zero(p.m(), 1);
      Ac(0, 0) = -(0.5 + std::abs(N(rng))) * std::max(at0.delay_margin_s > 0 && std::isfinite(at0.delay_margin_s)
                                                          ? 1.0 / at0.delay_margin_s : 1.0, 1e-3);
      for (int j = 0; j < n; ++j) Bc(0, j) = N(rng);
      Eigen::MatrixXd dA(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) dA(i, j) = N(rng);
      dA *= 0.02 * p.A.norm() / std::max(dA.norm(), 1e-300);
      struct Case {
        std::string name;
        Problem problem;
        Controller controller;
      };
      std::vector<Case> cases;
      {
        Problem a = Problem::Of(po);
        a.controller.type = ControllerType::kStaticOutput;
        cases.push_back({"static", a, Controller::StaticOutput(F)});
        Problem b = Problem::Of(po);
        b.controller.type = ControllerType::kDynamicOutput;
        b.controller.order = 1;
        cases.push_back({"dynamic", b, Controller::DynamicOutput(Ac, Bc, Cc, F)});
        Problem s = a;
        Plant lo = po, hi = po, mid = po;
        lo.A -= dA;
        hi.A += dA;
        s.set.vertices = {lo, hi};
        s.set.vertex_labels = {"lo", "hi"};
        s.set.interior = {mid};
        s.set.interior_labels = {"mid"};
        s.set.claim = PlantSet::Claim::kHull;
        cases.push_back({"set", s, Controller::StaticOutput(F)});
      }
      for (const Case& cs : cases) {
        ++c.tried;
        const DesignResult r = CertifyMinGamma(cs.problem, "bessel_legendre", cs.controller, tau, o);
        if (!r.certified) {
          line += " " + cs.name + " not certified";
          continue;
        }
        ++c.certified;
        // The truth on the whole claim: for the set, a dense sample of the segment between its
        // vertices (its hull), not only the vertices the certificate was imposed at.
        PlantSet truth = cs.problem.set;
        if (truth.vertices.size() == 2) {
          truth.interior.clear();
          truth.interior_labels.clear();
          for (int i = 1; i + 1 < options.set_samples; ++i) {
            const double t = static_cast<double>(i) / (options.set_samples - 1);
            Plant q = truth.vertices[0];
            q.A = (1.0 - t) * truth.vertices[0].A + t * truth.vertices[1].A;
            truth.interior.push_back(q);
            truth.interior_labels.push_back("s=" + std::to_string(t));
          }
        }
        const WorstCase w = EvaluateWorstCase(truth, cs.controller, tau, options.tau_points);
        if (!(w.norm <= r.gamma * (1.0 + 1e-6))) {
          ++c.false_certificates;
          line += " FALSE " + cs.name + " (gamma " + std::to_string(r.gamma) + ", true " + std::to_string(w.norm) + " at " +
                  w.label + ")";
        } else {
          line += " " + cs.name + " " + std::to_string(r.gamma) + " >= " + std::to_string(w.norm);
        }
      }
    } catch (const std::exception& e) {
      ++c.errors;
      line += std::string(" ERROR ") + e.what();
    }
    if (verbose) std::printf("%s\n", line.c_str());
  }
  return c;
}

}  // namespace tausynth::synth::testing
