#include "tausynth/synth/lmi_problem.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tausynth::synth {

LmiProblem::LmiProblem(double cholesky_delta) : vars_(cholesky_delta) {}

int LmiProblem::AddInequality(const std::string& name, PolyMatrix G) {
  if (transcribed_) throw std::invalid_argument("LmiProblem::AddInequality after Transcribe");
  if (G.rows() < 1 || G.rows() != G.cols())
    throw std::invalid_argument("LmiProblem::AddInequality: " + name + " must be square, size >= 1");
  ineq_.push_back({name, std::move(G), MatrixVariable{}});
  return static_cast<int>(ineq_.size()) - 1;
}

void LmiProblem::AddScalarConstraint(const std::string& name, Polynomial g, double lower,
                                     double upper) {
  if (transcribed_) throw std::invalid_argument("LmiProblem::AddScalarConstraint after Transcribe");
  if (!(lower <= upper)) throw std::invalid_argument("LmiProblem: " + name + " has lower > upper");
  scalar_.push_back({name, std::move(g), lower, upper});
}

void LmiProblem::MaximizeMargin(double margin_lower, double margin_upper) {
  if (!(margin_lower <= margin_upper)) throw std::invalid_argument("LmiProblem::MaximizeMargin: lower > upper");
  maximize_margin_ = true;
  t_lower_ = margin_lower;
  t_upper_ = margin_upper;
}

void LmiProblem::Minimize(Polynomial f, double t_min) {
  maximize_margin_ = false;
  objective_ = std::move(f);
  t_lower_ = t_min;
  t_upper_ = std::numeric_limits<double>::infinity();
}

void LmiProblem::Transcribe() {
  if (transcribed_) throw std::invalid_argument("LmiProblem::Transcribe called twice");
  if (ineq_.empty()) throw std::invalid_argument("LmiProblem::Transcribe: no inequality");
  t_ = vars_.AddScalar("margin", t_lower_, t_upper_);
  // diag(S) ≥ 0: removes the sign symmetry of the columns of S (S and S·diag(±1) give the same
  // S Sᵀ), whose branch points S_ii = 0 are exactly where an active inequality ends up; with
  // the bound, an active direction is an active bound that the interior-point method handles.
  for (auto& q : ineq_) q.S = vars_.AddLowerTriangular("slack_" + q.name, q.G.rows(), slack_diag_lower_);

  std::vector<Polynomial> g;
  std::vector<double> gl, gu;
  for (const auto& q : ineq_) {
    const int m = q.G.rows();
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j) {
        // G_ij + t δ_ij + Σ_{l ≤ j} S_il S_jl = 0.
        Polynomial c = q.G(i, j);
        if (i == j) c += Polynomial::Variable(t_.offset);
        for (int l = 0; l <= j; ++l) {
          Monomial mono;
          mono.coef = 1.0;
          mono.degree = 2;
          const int a = q.S.offset + LowerIndex(i, l), b = q.S.offset + LowerIndex(j, l);
          mono.vars[0] = std::min(a, b);
          mono.vars[1] = std::max(a, b);
          c.AppendUnsorted(mono);
        }
        c.Canonicalize();
        g.push_back(std::move(c));
        gl.push_back(0.0);
        gu.push_back(0.0);
      }
  }
  for (const auto& s : scalar_) {
    g.push_back(s.g);
    gl.push_back(s.lower);
    gu.push_back(s.upper);
  }
  const Polynomial f = maximize_margin_ ? Polynomial::Variable(t_.offset, -1.0) : objective_;
  nlp_ = PolynomialNlp(vars_.size(), vars_.lower_bounds(), vars_.upper_bounds(), f, g, gl, gu);
  transcribed_ = true;
}

Eigen::MatrixXd LmiProblem::InequalityValue(int k, const Eigen::VectorXd& x) const {
  return ineq_.at(k).G.Evaluate(x);
}

double LmiProblem::BlockScale(const Eigen::VectorXd& x) const {
  double s = 0.0;
  for (int k = 0; k < num_inequalities(); ++k)
    s = std::max(s, InequalityValue(k, x).cwiseAbs().maxCoeff());
  return s;
}

double LmiProblem::BlockMargin(const Eigen::VectorXd& x) const {
  if (x.size() != vars_.size()) throw std::invalid_argument("LmiProblem::BlockMargin: x size");
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < num_inequalities(); ++k) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(InequalityValue(k, x), Eigen::EigenvaluesOnly);
    worst = std::max(worst, es.eigenvalues().maxCoeff());
  }
  return -worst;
}

void LmiProblem::CompleteStart(Eigen::VectorXd* x, double pad) const {
  if (!transcribed_) throw std::invalid_argument("LmiProblem::CompleteStart before Transcribe");
  if (x->size() != vars_.size()) throw std::invalid_argument("LmiProblem::CompleteStart: x size");
  const double worst = -BlockMargin(*x);
  double t = -worst - pad * (1.0 + std::abs(worst));
  t = std::clamp(t, std::max(t_lower_, -1e20), std::min(t_upper_, 1e20));
  (*x)[t_.offset] = t;
  for (int k = 0; k < num_inequalities(); ++k) {
    const Eigen::MatrixXd G = InequalityValue(k, *x);
    const int m = static_cast<int>(G.rows());
    const Eigen::MatrixXd R = -G - t * Eigen::MatrixXd::Identity(m, m);
    // The slack diagonal is free in sign; any factor works. A tiny floor keeps it defined when
    // t was clipped and R is indefinite.
    const Eigen::MatrixXd S = CholeskyFactor(R, 1e-12);
    vars_.SetValue(ineq_[k].S, S, x);
  }
}

void LmiProblem::SetMarginAndSlacks(double t, Eigen::VectorXd* x) const {
  if (!transcribed_) throw std::invalid_argument("LmiProblem::SetMarginAndSlacks before Transcribe");
  if (x->size() != vars_.size()) throw std::invalid_argument("LmiProblem::SetMarginAndSlacks: x size");
  (*x)[t_.offset] = t;
  for (int k = 0; k < num_inequalities(); ++k) {
    const Eigen::MatrixXd G = InequalityValue(k, *x);
    const int m = static_cast<int>(G.rows());
    const Eigen::MatrixXd R = -G - t * Eigen::MatrixXd::Identity(m, m);
    vars_.SetValue(ineq_[k].S, CholeskyFactor(R, 1e-12), x);
  }
}

}  // namespace tausynth::synth
