#include "backends/barrier_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

#include "backends/affine_terms.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt2 = std::sqrt(2.0);

// F(y) = F0 + Σ_i y[vars[i]] Fi[i] ≻ 0 (symmetric m×m).
struct Block {
  int m = 0;
  MatrixXd F0;
  std::vector<int> vars;
  std::vector<MatrixXd> Fi;
  // Each F_i as a sum of rank-one terms: F_i = Σ_{l ∈ [start[i], start[i+1])} λ_l v_l v_lᵀ, the
  // v_l the columns of V (m × Σ rank F_i). The coefficient matrices of LMIs are low-rank (a
  // variable touches few rows: P_ab in He(Gᵀ P H) is rank ≤ 4), so that L⁻¹ F_i L⁻ᵀ costs one
  // triangular product for all of them and a few outer products each.
  MatrixXd V;
  Eigen::VectorXd lambda;
  std::vector<int> start;
  // Each F_i as its nonzero entries in the lower triangle (the packed index of (row, col), the
  // value, and the value doubled off the diagonal: ⟨F_i, B⟩ = Σ_e weight_e b_e for symmetric B
  // given by its lower triangle). F(y) is
  // assembled from them, and when the F_i are sparse the Hessian is taken with one side sparse:
  // ∂²/∂y_i∂y_j = ⟨F_i, W F_j W⟩ (W = F⁻¹), W F_j W = Σ_l λ_l (W v_l)(W v_l)ᵀ dense and F_i by
  // its entries, which costs nnz · nv instead of the dense ⟨Â_i, Â_j⟩'s nv² m²/4.
  struct Entry {
    int row, col, packed;
    double value, weight;
  };
  std::vector<std::vector<Entry>> entries;
  bool sparse_left = false;
  // Work space of the Hessian, kept between Newton steps (no allocation per step).
  MatrixXd Vhat, M, Hk, Linv, W, U;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Y;

  static int Packed(int row, int col, int m) { return col * m - col * (col - 1) / 2 + (row - col); }

  void Compress() {
    entries.assign(Fi.size(), {});
    double nnz = 0.0;
    for (size_t i = 0; i < Fi.size(); ++i) {
      for (int c = 0; c < m; ++c)
        for (int r = c; r < m; ++r)
          if (Fi[i](r, c) != 0.0)
            entries[i].push_back({r, c, Packed(r, c, m), Fi[i](r, c), (r == c ? 1.0 : 2.0) * Fi[i](r, c)});
      nnz += static_cast<double>(entries[i].size());
    }
    std::vector<Eigen::VectorXd> cols;
    std::vector<double> lams;
    start.assign(1, 0);
    for (size_t i = 0; i < Fi.size(); ++i) {
      std::vector<int> support;
      for (int r = 0; r < m; ++r)
        if (Fi[i].row(r).cwiseAbs().maxCoeff() > 0.0) support.push_back(r);
      const int nr = static_cast<int>(support.size());
      MatrixXd Fc(nr, nr);
      for (int a = 0; a < nr; ++a)
        for (int c = 0; c < nr; ++c) Fc(a, c) = Fi[i](support[a], support[c]);
      if (nr > 0) {
        const sim::SymmetricEigen es = sim::SymmetricEigendecomposition(0.5 * (Fc + Fc.transpose()));
        const double big = es.values.cwiseAbs().maxCoeff();
        for (int l = 0; l < nr; ++l) {
          const double lam = es.values[l];
          if (!(std::abs(lam) > 1e-15 * big)) continue;
          Eigen::VectorXd v = Eigen::VectorXd::Zero(m);
          for (int a = 0; a < nr; ++a) v[support[a]] = es.vectors(a, l);
          cols.push_back(std::move(v));
          lams.push_back(lam);
        }
      }
      start.push_back(static_cast<int>(cols.size()));
    }
    V.resize(m, static_cast<int>(cols.size()));
    lambda.resize(static_cast<int>(cols.size()));
    for (size_t l = 0; l < cols.size(); ++l) {
      V.col(static_cast<int>(l)) = cols[l];
      lambda[static_cast<int>(l)] = lams[l];
    }
    // Multiply-adds of the two Hessians: both build a packed m×m column per rank-one term; the
    // sparse one also forms U = W V and then nnz · nv, the dense one M ᵀM.
    const double nv = static_cast<double>(Fi.size()), r = static_cast<double>(V.cols());
    sparse_left = r * m * m + nnz * nv < 0.25 * nv * nv * m * (m + 1.0);
  }
  void ChooseHessian(BarrierHessian h) {
    if (h != BarrierHessian::kAutomatic) sparse_left = h == BarrierHessian::kSparse;
  }
};

// Adds sign · p to entry (i, j) and (j, i) of block b. p must be affine in the free variables:
// a fixed variable (fixed[v], may be null) is replaced by its value in x0. Coefficients of free
// variables go to per-variable matrices (created on demand).
void AddAffine(const Polynomial& p, double sign, int i, int j, const VectorXd& x0,
               const std::vector<bool>* fixed, FreeVariableMap* vm, Block* b, std::map<int, int>* slot,
               const std::string& what) {
  AffineTerms(p, sign, x0, fixed, vm, "barrier backend: " + what, [&](int y, double coef) {
    if (y < 0) {
      b->F0(i, j) += coef;
      if (i != j) b->F0(j, i) += coef;
      return;
    }
    auto it = slot->find(y);
    int s;
    if (it == slot->end()) {
      s = static_cast<int>(b->vars.size());
      (*slot)[y] = s;
      b->vars.push_back(y);
      b->Fi.push_back(MatrixXd::Zero(b->m, b->m));
    } else {
      s = it->second;
    }
    b->Fi[s](i, j) += coef;
    if (i != j) b->Fi[s](j, i) += coef;
  });
}

}  // namespace

bool BarrierOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_newton_steps < 1) return fail("max_newton_steps must be >= 1");
  if (!(gap_tolerance > 0.0) || !std::isfinite(gap_tolerance)) return fail("gap_tolerance must be > 0");
  if (!(weight_growth > 1.0) || !std::isfinite(weight_growth)) return fail("weight_growth must be > 1");
  if (!(ball_radius_factor > 1.0) || !std::isfinite(ball_radius_factor)) return fail("ball_radius_factor must be > 1");
  if (!(centring_tolerance > 0.0) || !std::isfinite(centring_tolerance)) return fail("centring_tolerance must be > 0");
  if (!(start_backoff > 0.0) || !std::isfinite(start_backoff)) return fail("start_backoff must be > 0");
  return true;
}

BarrierBackend::BarrierBackend(BarrierOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("BarrierOptions: " + why);
}

BackendSummary BarrierBackend::Solve(const LmiProblem& lmi, const VectorXd& x0, VectorXd* x,
                                     const SolveRequest& request) const {
  const BarrierOptions& options = options_;
  const std::vector<VectorXd>* margin_weights = request.margin_weights;
  const std::vector<bool>* fixed = request.fixed;
  const auto t_start = std::chrono::steady_clock::now();
  if (!lmi.finalized()) throw std::invalid_argument("barrier backend: LmiProblem not finalized");
  if (x0.size() != lmi.variables().size()) throw std::invalid_argument("barrier backend: x0 size");
  if (x == nullptr) throw std::invalid_argument("barrier backend: x is null");
  if (fixed && static_cast<int>(fixed->size()) != lmi.variables().size())
    throw std::invalid_argument("barrier backend: fixed must have one flag per variable");
  if (fixed && (*fixed)[lmi.margin_variable().offset])
    throw std::invalid_argument("barrier backend: the margin cannot be fixed");
  BackendSummary sum;
  sum.backend = Backend::kBarrier;
  sum.solver = "barrier";
  sum.convex_solves = 1;
  int centrings = 0;
  *x = x0;
  const bool maxm = lmi.maximizes_margin();
  if (margin_weights) {
    if (!maxm) throw std::invalid_argument("barrier backend: margin_weights need max-margin mode");
    if (static_cast<int>(margin_weights->size()) != lmi.num_inequalities())
      throw std::invalid_argument("barrier backend: margin_weights: one vector per inequality");
    for (int k = 0; k < lmi.num_inequalities(); ++k)
      if ((*margin_weights)[k].size() != lmi.inequality(k).rows() || !((*margin_weights)[k].minCoeff() > 0.0))
        throw std::invalid_argument("barrier backend: margin_weights[" + std::to_string(k) + "] must be positive, of the inequality's size");
  }
  const int t_global = lmi.margin_variable().offset;

  // Blocks F_k = −G_k(x) − t I (t a variable in max-margin mode, t_min otherwise).
  FreeVariableMap vm;
  std::vector<Block> blocks;
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    const PolyMatrix& G = lmi.inequality(k);
    Block b;
    b.m = G.rows();
    b.F0 = MatrixXd::Zero(b.m, b.m);
    std::map<int, int> slot;
    for (int i = 0; i < b.m; ++i)
      for (int j = 0; j <= i; ++j) AddAffine(G(i, j), -1.0, i, j, x0, fixed, &vm, &b, &slot, lmi.inequality_name(k));
    blocks.push_back(std::move(b));
  }
  for (int i = 0; i < lmi.num_scalar_constraints(); ++i) {
    const Polynomial& g = lmi.scalar_constraint(i);
    for (double sign : {1.0, -1.0}) {
      const double bound = sign > 0 ? lmi.scalar_lower(i) : lmi.scalar_upper(i);
      if (!std::isfinite(bound)) continue;
      Block b;  // sign (g − bound) > 0
      b.m = 1;
      b.F0 = MatrixXd::Constant(1, 1, -sign * bound);
      std::map<int, int> slot;
      AddAffine(g, sign, 0, 0, x0, fixed, &vm, &b, &slot, "scalar constraint " + lmi.scalar_constraint_name(i));
      blocks.push_back(std::move(b));
    }
  }
  // Finite simple bounds of the variables that appear (not t, whose bounds are the mode).
  {
    const auto& lo = lmi.variables().lower_bounds();
    const auto& up = lmi.variables().upper_bounds();
    const std::vector<int> present = vm.globals();
    for (int yi = 0; yi < static_cast<int>(present.size()); ++yi) {
      const int gi = present[yi];
      for (double sign : {1.0, -1.0}) {
        const double bound = sign > 0 ? lo[gi] : up[gi];
        if (!std::isfinite(bound)) continue;
        Block b;
        b.m = 1;
        b.F0 = MatrixXd::Constant(1, 1, -sign * bound);
        b.vars.push_back(yi);
        b.Fi.push_back(MatrixXd::Constant(1, 1, sign));
        blocks.push_back(std::move(b));
      }
    }
  }
  // Objective c (and the t column).
  int ty = -1;
  if (maxm) {
    ty = vm.Index(t_global);
    for (int k = 0; k < lmi.num_inequalities(); ++k) {
      Block& b = blocks[k];
      b.vars.push_back(ty);
      if (margin_weights) {
        b.Fi.push_back(-MatrixXd((*margin_weights)[k].asDiagonal()));
      } else {
        b.Fi.push_back(-MatrixXd::Identity(b.m, b.m));
      }
    }
  } else {
    for (int k = 0; k < lmi.num_inequalities(); ++k)
      blocks[k].F0 -= lmi.margin_lower() * MatrixXd::Identity(blocks[k].m, blocks[k].m);
  }
  // Objective terms may name variables that appear nowhere else (then the problem is unbounded
  // but for the ball); register them before sizing y.
  std::vector<std::pair<int, double>> obj;
  if (maxm) {
    obj.push_back({ty, -1.0});
  } else {
    for (const Monomial& mo : lmi.objective().monomials()) {
      double coef = mo.coef;
      int free_var = -1, free_count = 0;
      for (int d = 0; d < mo.degree; ++d) {
        if (fixed && (*fixed)[mo.vars[d]]) {
          coef *= x0[mo.vars[d]];
        } else {
          free_var = mo.vars[d];
          ++free_count;
        }
      }
      if (free_count == 0) continue;
      if (free_count != 1) throw std::invalid_argument("barrier backend: the objective is not affine in the free variables");
      obj.push_back({vm.Index(free_var), coef});
    }
  }
  for (Block& b : blocks) {
    b.Compress();
    b.ChooseHessian(options.hessian);
  }
  const int N = static_cast<int>(vm.globals().size());
  VectorXd c = VectorXd::Zero(N);
  for (auto& [i, v] : obj) c[i] += v;
  int total_m = 0;
  for (const auto& b : blocks) total_m += b.m;

  // Start.
  VectorXd y(N);
  for (int i = 0; i < N; ++i) y[i] = x0[vm.globals()[i]];
  auto value = [&](const Block& b, const VectorXd& yy) {
    MatrixXd F = b.F0;
    for (size_t i = 0; i < b.vars.size(); ++i) {
      const double yi = yy[b.vars[i]];
      for (const Block::Entry& e : b.entries[i]) {
        F(e.row, e.col) += yi * e.value;
        if (e.row != e.col) F(e.col, e.row) += yi * e.value;
      }
    }
    return F;
  };
  if (maxm) {
    // t below every −λ_max(G_k) (blocks with t have it set to 0 in the evaluation).
    y[ty] = 0.0;
    double worst = -kInf;
    for (int k = 0; k < lmi.num_inequalities(); ++k) {
      double w = 1.0;
      if (margin_weights) w = (*margin_weights)[k].minCoeff();
      worst = std::max(worst, -sim::SymmetricEigenvalues(value(blocks[k], y)).minCoeff() / w);  // λ_max(G_k) / min w
    }
    y[ty] = -worst - options.start_backoff * (1.0 + std::abs(worst));
  }
  const VectorXd yc = y;
  const double R = options.ball_radius_factor * (1.0 + y.norm());
  const double R2 = R * R;

  // f_s(y) = s cᵀy − Σ log det F_k − log(R² − ‖y − yc‖²); +∞ outside the domain.
  std::vector<Eigen::LLT<MatrixXd>> llt(blocks.size());
  auto barrier = [&](const VectorXd& yy, double s) {
    const double r2 = (yy - yc).squaredNorm();
    if (!(r2 < R2)) return kInf;
    double f = s * c.dot(yy) - std::log(R2 - r2);
    for (size_t k = 0; k < blocks.size(); ++k) {
      llt[k].compute(value(blocks[k], yy));
      if (llt[k].info() != Eigen::Success) return kInf;
      const auto d = llt[k].matrixLLT().diagonal();
      for (int i = 0; i < d.size(); ++i) {
        if (!(d[i] > 0.0)) return kInf;
        f -= 2.0 * std::log(d[i]);
      }
    }
    return std::isfinite(f) ? f : kInf;
  };

  double s = 1.0;
  double f = barrier(y, s);
  // With weights the first guess of t may be too high: lower it until the start is interior.
  for (int k = 0; maxm && !std::isfinite(f) && k < 60; ++k) {
    y[ty] -= 1.0 + std::abs(y[ty]);
    f = barrier(y, s);
  }
  if (!std::isfinite(f)) {
    sum.termination = SolveTermination::kLocallyInfeasible;
    sum.message = "the start is not strictly feasible";
    sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return sum;
  }
  // Weight: balances the objective against the barrier at the start.
  s = std::max(1e-6, static_cast<double>(total_m) / (1.0 + std::abs(c.dot(y))));
  f = barrier(y, s);

  VectorXd g(N), dy(N);
  MatrixXd H(N, N);
  // Gradient and Hessian of f_s at y (the LLTs of the last barrier() call must be at y).
  auto derivatives = [&](double weight) {
    g = weight * c;
    H.setZero();
    for (size_t k = 0; k < blocks.size(); ++k) {
      Block& b = blocks[k];
      const int m = b.m, nv = static_cast<int>(b.vars.size());
      if (nv == 0) continue;
      if (b.sparse_left) {
        // ∂(−log det F)/∂y_i = −⟨F_i, W⟩, ∂² = ⟨F_i, W F_j W⟩, W = F⁻¹; column j of Y is W F_j W
        // packed.
        b.W.setIdentity(m, m);
        llt[k].solveInPlace(b.W);
        b.U.noalias() = b.W * b.V;
        b.Y.setZero(m * (m + 1) / 2, nv);
        for (int j = 0; j < nv; ++j)
          for (int l = b.start[j]; l < b.start[j + 1]; ++l) {
            const double lam = b.lambda[l];
            const double* u = b.U.col(l).data();
            int row = 0;
            for (int col = 0; col < m; ++col) {
              const double lu = lam * u[col];
              for (int rr = col; rr < m; ++rr) b.Y(row++, j) += lu * u[rr];
            }
          }
        b.Hk.setZero(nv, nv);
        for (int i = 0; i < nv; ++i) {
          double tr = 0.0;
          for (const Block::Entry& e : b.entries[i]) {
            tr += e.weight * b.W(e.row, e.col);
            b.Hk.row(i) += e.weight * b.Y.row(e.packed);
          }
          g[b.vars[i]] -= tr;
        }
        for (int j = 0; j < nv; ++j)
          for (int i = 0; i < nv; ++i) H(b.vars[i], b.vars[j]) += 0.5 * (b.Hk(i, j) + b.Hk(j, i));
        continue;
      }
      // A_i = L⁻¹ F_i L⁻ᵀ = Σ_l λ_l v̂_l v̂_lᵀ with v̂ = L⁻¹ v: ∂(−log det F)/∂y_i = −tr A_i,
      // ∂² = tr(A_i A_j) = ⟨A_i, A_j⟩; the inner products use the lower triangles,
      // off-diagonals × √2, one column of M per variable.
      b.Linv.setIdentity(m, m);
      llt[k].matrixL().solveInPlace(b.Linv);
      b.Vhat.noalias() = b.Linv.triangularView<Eigen::Lower>() * b.V;
      b.M.setZero(m * (m + 1) / 2, nv);
      for (int i = 0; i < nv; ++i) {
        double tr = 0.0;
        double* Mi = b.M.col(i).data();
        for (int l = b.start[i]; l < b.start[i + 1]; ++l) {
          const double lam = b.lambda[l];
          const double* v = b.Vhat.col(l).data();
          int row = 0;
          for (int col = 0; col < m; ++col) {
            const double lv = lam * v[col];
            tr += lv * v[col];
            Mi[row++] += lv * v[col];
            const double sv = kSqrt2 * lv;
            for (int rr = col + 1; rr < m; ++rr) Mi[row++] += sv * v[rr];
          }
        }
        g[b.vars[i]] -= tr;
      }
      b.Hk.setZero(nv, nv);
      b.Hk.selfadjointView<Eigen::Lower>().rankUpdate(b.M.transpose());
      for (int j = 0; j < nv; ++j)
        for (int i = j; i < nv; ++i) {
          H(b.vars[i], b.vars[j]) += b.Hk(i, j);
          if (i != j) H(b.vars[j], b.vars[i]) += b.Hk(i, j);
        }
    }
    const VectorXd d = y - yc;
    const double q = R2 - d.squaredNorm();
    g += (2.0 / q) * d;
    H += (2.0 / q) * MatrixXd::Identity(N, N) + (4.0 / (q * q)) * d * d.transpose();
  };
  // H⁻¹ v by a Jacobi-scaled solve: the variables differ in size by orders of magnitude.
  auto solve = [&](const VectorXd& v) -> VectorXd {
    const VectorXd dh = H.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const MatrixXd Hs = dh.asDiagonal() * H * dh.asDiagonal();
    Eigen::LLT<MatrixXd> hl(Hs);
    if (hl.info() == Eigen::Success) return dh.asDiagonal() * hl.solve(dh.asDiagonal() * v);
    return dh.asDiagonal() * Hs.ldlt().solve(dh.asDiagonal() * v);
  };
  if (options.fit_initial_weight) {
    // The weight for which y is closest to the central path: s minimising the Newton decrement
    // of s c + ∇φ(y) (φ the barrier terms), s = −cᵀH⁻¹∇φ / cᵀH⁻¹c. A warm start near the
    // previous optimum then resumes the path where it is instead of at the analytic centre.
    derivatives(0.0);
    const VectorXd hc = solve(c);
    const double chc = c.dot(hc);
    if (chc > 0.0 && std::isfinite(chc)) {
      const double fitted = -hc.dot(g) / chc;
      if (std::isfinite(fitted) && fitted > s) {
        s = fitted;
        f = barrier(y, s);
      }
    }
  }
  bool done = false, hessian_at_y = false;
  sum.termination = SolveTermination::kIterationLimit;
  while (!done && sum.iterations < options.max_newton_steps) {
    // One centring.
    hessian_at_y = false;
    for (int it = 0; it < 100 && sum.iterations < options.max_newton_steps; ++it) {
      if (request.stop.StopRequested()) {
        const bool cancelled = request.stop.reason() == StopReason::kCancelled;
        sum.termination = cancelled ? SolveTermination::kUserStop : SolveTermination::kTimeLimit;
        sum.message = cancelled ? "stopped on request" : "time limit";
        done = true;
        break;
      }
      derivatives(s);
      hessian_at_y = true;
      dy = -solve(g);
      if (!dy.allFinite()) {
        sum.termination = SolveTermination::kNumericalFailure;
        sum.message = "singular Newton system";
        done = true;
        break;
      }
      const double dec = -g.dot(dy);  // λ²
      ++sum.iterations;
      if (dec / 2.0 <= options.centring_tolerance) break;
      // Backtracking into the domain with Armijo's condition.
      double alpha = 1.0, fn = kInf;
      VectorXd yn;
      for (int ls = 0; ls < 60; ++ls) {
        yn = y + alpha * dy;
        fn = barrier(yn, s);
        if (std::isfinite(fn) && fn <= f - 0.25 * alpha * dec) break;
        alpha *= 0.5;
        fn = kInf;
      }
      if (!std::isfinite(fn)) {
        f = barrier(y, s);  // restore the factorizations at y
        break;
      }
      y = yn;
      f = fn;
      hessian_at_y = false;
    }
    if (done) break;
    ++centrings;
    if (static_cast<double>(total_m) / s < options.gap_tolerance * (1.0 + std::abs(c.dot(y)))) {
      sum.termination = SolveTermination::kConverged;
      break;
    }
    if (maxm && request.stop_when_infeasible && y[ty] + 2.0 * (total_m + 1.0) / s < 0.0) {
      sum.termination = SolveTermination::kLocallyInfeasible;
      sum.message = "the gap bound proves the margin negative";
      break;
    }
    if (request.progress) {
      ProgressEvent ev;
      ev.kind = "iteration";
      ev.detail = "barrier centring " + std::to_string(centrings) + ", " + std::to_string(sum.iterations) + " Newton steps";
      ev.done = sum.iterations;
      ev.total = options.max_newton_steps;
      ev.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      request.progress(ev);
    }
    if (maxm && request.accept) {
      VectorXd xa = *x;
      for (int i = 0; i < N; ++i) xa[vm.globals()[i]] = y[i];
      double wm = 1.0;
      if (margin_weights)
        for (const auto& w : *margin_weights) wm = std::min(wm, w.minCoeff());
      xa[t_global] = y[ty] * (y[ty] > 0.0 ? wm : 1.0);
      if (request.accept(xa)) {
        sum.termination = SolveTermination::kConverged;
        sum.message = "accepted";
        break;
      }
    }
    const double s_next = s * options.weight_growth;
    if (hessian_at_y) {
      // Predictor: the tangent of the central path s c + ∇φ(y) = 0 is dy/ds = −H⁻¹c, so the
      // centre at s_next is about y − (s_next − s) H⁻¹c. Taken as far as it stays interior and
      // lowers f at s_next; the centring then corrects it.
      const VectorXd dp = -(s_next - s) * solve(c);
      const double f0 = barrier(y, s_next);
      double alpha = 1.0;
      for (int ls = 0; ls < 30 && dp.allFinite(); ++ls, alpha *= 0.5) {
        const VectorXd yn = y + alpha * dp;
        const double fn = barrier(yn, s_next);
        if (std::isfinite(fn) && fn < f0) {
          y = yn;
          break;
        }
      }
    }
    s = s_next;
    f = barrier(y, s);
  }
  for (int i = 0; i < N; ++i) (*x)[vm.globals()[i]] = y[i];
  double wmin = margin_weights ? kInf : 1.0;
  if (margin_weights)
    for (const auto& w : *margin_weights) wmin = std::min(wmin, w.minCoeff());
  const double t = maxm ? y[ty] * (y[ty] > 0.0 ? wmin : 1.0) : lmi.margin_lower();
  (*x)[t_global] = t;
  sum.margin = t;
  sum.objective = maxm ? -t : lmi.objective().Evaluate(*x);
  if (sum.message.empty()) sum.message = sum.termination == SolveTermination::kConverged ? "converged" : "Newton step limit";
  sum.message += " (" + std::to_string(centrings) + " centrings)";
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return sum;
}

}  // namespace tausynth::synth
