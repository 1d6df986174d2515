// The BRL's starts and certificate for the multi-start driver (brl_formulation.h).

#include "methods/brl/brl_formulation.h"

#include <cmath>
#include <limits>
#include <random>

#include "methods/brl/brl_condition.h"
#include "methods/theorem1/theorem1_starts.h"
#include "tausynth/synth/certificate.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
constexpr double kInf = std::numeric_limits<double>::infinity();
MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }
MatrixXd Eye(int n) { return MatrixXd::Identity(n, n); }

}  // namespace

const std::string& BrlFormulation::name() const {
  static const std::string kName = "brl";
  return kName;
}

std::unique_ptr<LmiCondition> BrlFormulation::Build(const Plant& balanced, const ConditionSpec& spec) const {
  return std::make_unique<BrlCondition>(balanced, spec);
}

bool BrlFormulation::StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                                     Start* s) const {
  const int n = cond.plant().n(), m = cond.plant().m();
  if (r.K.rows() != m || r.K.cols() != n) return false;
  s->label = "warm";
  s->warm = true;
  s->gamma = r.gamma;
  const auto& c = r.certificate;
  auto has = [&](const char* k) { return c.count(k) && c.at(k).rows() == n; };
  if (has("L") && c.count("V")) {
    s->m["L"] = sc.InverseFormToScaled(c.at("L"));
    s->m["V"] = sc.VToScaled(c.at("V"));
  } else if (has("P")) {
    s->m["L"] = sc.InverseFormToScaled(c.at("P").inverse());
    s->m["V"] = sc.GainToScaled(r.K) * s->m["L"];
  } else {
    return false;
  }
  return true;
}

void BrlFormulation::Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
                             DesignResult* r) const {
  r->certificate["P"] = Sym(r->certificate.at("L").inverse());
  const CertificateReport rep = CheckBrl(plant, r->K, r->gamma, r->certificate, o);
  r->checks = rep.checks;
  r->gain_consistency = rep.gain_consistency;
  r->certified = rep.certified;
  r->certificate_message = rep.message;
  if (!r->certified && std::isfinite(r->margin.raw) && r->margin.raw <= 0.0)
    r->certificate_message = "margin " + std::to_string(r->margin.raw) + " <= 0 (infeasible at this point); " + rep.message;
  (void)spec;
}

std::vector<Start> BrlFormulation::EarlyStarts(const LmiCondition& cond, const PlantScaling& sc,
                                               const DesignOptions& o, const DesignResult* warm) const {
  std::vector<Start> starts;
  Start w;
  if (warm && StartFromResult(*warm, sc, cond, &w)) starts.push_back(w);
  const int n = cond.plant().n(), m = cond.plant().m();
  // L = c L1, V = c V1 with the c of the best starting margin.
  auto scaled = [&](const MatrixXd& L1, const MatrixXd& V1, const std::string& label) {
    double best = -kInf, bc = 1.0;
    Start s;
    s.label = label;
    for (int ic = -6; ic <= 8; ++ic) {
      const double c = std::pow(10.0, 0.5 * ic);
      s.m["L"] = c * L1;
      s.m["V"] = c * V1;
      const double t = cond.StartMargin(s);
      if (t > best) {
        best = t;
        bc = c;
      }
    }
    s.m["L"] = bc * L1;
    s.m["V"] = bc * V1;
    return s;
  };
  starts.push_back(scaled(Eye(n), MatrixXd::Zero(m, n), "identity"));
  std::mt19937_64 rng(o.random_seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < o.random_starts; ++k) {
    MatrixXd V(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) V(i, j) = N(rng);
    starts.push_back(scaled(RandomSpd(n, &rng), V, "random " + std::to_string(k)));
  }
  return starts;
}

}  // namespace tausynth::synth
