// Controllers, their closed loops as augmented state feedback, and their parameters
// (controller.h).

#include "tausynth/synth/controller.h"

#include <cmath>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

bool Fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

std::string Size(const MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); }

bool IsMask(const MatrixXd& M) {
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j)
      if (M(i, j) != 0.0 && M(i, j) != 1.0) return false;
  return true;
}

// A mask (empty: all ones) of r×c.
MatrixXd MaskOr(const MatrixXd& mask, int r, int c) { return mask.size() ? mask : MatrixXd::Ones(r, c); }

bool CheckMask(const MatrixXd& mask, int r, int c, const std::string& name, std::string* why) {
  if (mask.size() == 0) return true;
  if (mask.rows() != r || mask.cols() != c)
    return Fail(why, "controller." + name + " must be " + std::to_string(r) + "x" + std::to_string(c) + ", got " + Size(mask));
  if (!IsMask(mask)) return Fail(why, "controller." + name + " must hold 0 and 1 only");
  return true;
}

bool Zero(const MatrixXd& M, const MatrixXd& mask) {
  if (mask.size() == 0) return true;
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j)
      if (mask(i, j) == 0.0 && M(i, j) != 0.0) return false;
  return true;
}

}  // namespace

std::string ToString(ControllerType t) {
  switch (t) {
    case ControllerType::kState: return "state";
    case ControllerType::kStaticOutput: return "static_output";
    case ControllerType::kDynamicOutput: return "dynamic_output";
  }
  return "state";
}

ControllerType ControllerTypeFromString(const std::string& s) {
  return roads::EnumFromString(
      s, {ControllerType::kState, ControllerType::kStaticOutput, ControllerType::kDynamicOutput}, ToString,
      "controller type");
}

bool ControllerSpec::IsValid(const Plant& plant, std::string* why) const {
  const int n = plant.n(), m = plant.m(), p = plant.py();
  if (type == ControllerType::kDynamicOutput) {
    if (order < 1) return Fail(why, "controller.order must be >= 1 for a dynamic output-feedback controller");
  } else if (order != 0) {
    return Fail(why, "controller.order applies to dynamic output feedback only");
  }
  if (type != ControllerType::kDynamicOutput && (mask_Ac.size() || mask_Bc.size() || mask_Cc.size()))
    return Fail(why, "controller.structure_Ac/Bc/Cc apply to dynamic output feedback only");
  if (type == ControllerType::kState) return CheckMask(mask, m, n, "structure", why);
  if (!CheckMask(mask, m, p, "structure", why)) return false;
  if (type == ControllerType::kDynamicOutput) {
    const int k = order;
    return CheckMask(mask_Ac, k, k, "structure_Ac", why) && CheckMask(mask_Bc, k, p, "structure_Bc", why) &&
           CheckMask(mask_Cc, m, k, "structure_Cc", why);
  }
  return true;
}

Controller Controller::State(const MatrixXd& K) {
  Controller c;
  c.type = ControllerType::kState;
  c.K = K;
  return c;
}

Controller Controller::StaticOutput(const MatrixXd& F) {
  Controller c;
  c.type = ControllerType::kStaticOutput;
  c.F = F;
  return c;
}

Controller Controller::DynamicOutput(const MatrixXd& Ac, const MatrixXd& Bc, const MatrixXd& Cc, const MatrixXd& Dc) {
  Controller c;
  c.type = ControllerType::kDynamicOutput;
  c.Ac = Ac;
  c.Bc = Bc;
  c.Cc = Cc;
  c.Dc = Dc;
  return c;
}

bool Controller::IsValid(const Plant& plant, std::string* why, const ControllerSpec* spec) const {
  const int n = plant.n(), m = plant.m(), p = plant.py();
  if (spec && spec->type != type) return Fail(why, "controller type " + ToString(type) + " is not the spec's " + ToString(spec->type));
  switch (type) {
    case ControllerType::kState:
      if (K.rows() != m || K.cols() != n) return Fail(why, "controller K must be m x n = " + std::to_string(m) + "x" + std::to_string(n) + ", got " + Size(K));
      if (!K.allFinite()) return Fail(why, "controller K has a non-finite entry");
      if (spec && !Zero(K, spec->mask)) return Fail(why, "controller K is nonzero outside its structure");
      return true;
    case ControllerType::kStaticOutput:
      if (F.rows() != m || F.cols() != p) return Fail(why, "controller F must be m x p = " + std::to_string(m) + "x" + std::to_string(p) + ", got " + Size(F));
      if (!F.allFinite()) return Fail(why, "controller F has a non-finite entry");
      if (spec && !Zero(F, spec->mask)) return Fail(why, "controller F is nonzero outside its structure");
      return true;
    case ControllerType::kDynamicOutput: {
      const long k = Ac.rows();
      if (k < 1 || Ac.cols() != k) return Fail(why, "controller Ac must be k x k with k >= 1, got " + Size(Ac));
      if (Bc.rows() != k || Bc.cols() != p) return Fail(why, "controller Bc must be k x p = " + std::to_string(k) + "x" + std::to_string(p) + ", got " + Size(Bc));
      if (Cc.rows() != m || Cc.cols() != k) return Fail(why, "controller Cc must be m x k = " + std::to_string(m) + "x" + std::to_string(k) + ", got " + Size(Cc));
      if (Dc.rows() != m || Dc.cols() != p) return Fail(why, "controller Dc must be m x p = " + std::to_string(m) + "x" + std::to_string(p) + ", got " + Size(Dc));
      if (!Ac.allFinite() || !Bc.allFinite() || !Cc.allFinite() || !Dc.allFinite())
        return Fail(why, "controller Ac, Bc, Cc, Dc must be finite");
      if (spec) {
        if (spec->order != k) return Fail(why, "controller order " + std::to_string(k) + " is not the spec's " + std::to_string(spec->order));
        if (!Zero(Dc, spec->mask) || !Zero(Ac, spec->mask_Ac) || !Zero(Bc, spec->mask_Bc) || !Zero(Cc, spec->mask_Cc))
          return Fail(why, "controller matrices are nonzero outside their structure");
      }
      return true;
    }
  }
  return Fail(why, "unknown controller type");
}

MatrixXd Controller::StateGain(const Plant& plant) const { return CloseLoop(plant, *this).K; }

ClosedLoop CloseLoop(const Plant& plant, const Controller& c) {
  std::string why;
  if (!c.IsValid(plant, &why)) throw std::invalid_argument(why);
  ClosedLoop cl;
  cl.plant = plant;
  cl.plant.C2.resize(0, 0);
  const MatrixXd C2 = plant.MeasuredOutput();
  switch (c.type) {
    case ControllerType::kState: cl.K = c.K; return cl;
    case ControllerType::kStaticOutput: cl.K = c.F * C2; return cl;
    case ControllerType::kDynamicOutput: break;
  }
  // x̄ = (x, x_c): Ā = [A 0; Bc C2 Ac], B̄1 = [B1; 0], B̄2 = [B2; 0], C̄1 = [C1 0], K̄ = [Dc C2, Cc].
  const int n = plant.n(), k = c.order(), m = plant.m();
  Plant& a = cl.plant;
  a.A = MatrixXd::Zero(n + k, n + k);
  a.A.topLeftCorner(n, n) = plant.A;
  a.A.bottomLeftCorner(k, n) = c.Bc * C2;
  a.A.bottomRightCorner(k, k) = c.Ac;
  a.B1 = MatrixXd::Zero(n + k, plant.B1.cols());
  if (plant.B1.size()) a.B1.topRows(n) = plant.B1;
  a.B2 = MatrixXd::Zero(n + k, m);
  a.B2.topRows(n) = plant.B2;
  a.C1 = MatrixXd::Zero(plant.C1.rows(), n + k);
  if (plant.C1.size()) a.C1.leftCols(n) = plant.C1;
  a.D12 = plant.D12;
  cl.K = MatrixXd::Zero(m, n + k);
  cl.K.leftCols(n) = c.Dc * C2;
  cl.K.rightCols(k) = c.Cc;
  return cl;
}

std::vector<ClosedLoop> CloseLoops(const std::vector<Plant>& plants, const Controller& c) {
  std::vector<ClosedLoop> loops;
  for (const Plant& p : plants) loops.push_back(CloseLoop(p, c));
  return loops;
}

ControllerParameters::ControllerParameters(const Plant& plant, const ControllerSpec& spec)
    : plant_(plant), spec_(spec), C2_(plant.MeasuredOutput()) {
  std::string why;
  if (!spec.IsValid(plant, &why)) throw std::invalid_argument(why);
  const int n = plant.n(), m = plant.m(), p = plant.py(), k = spec.order;
  auto add = [&](int matrix, const MatrixXd& mask) {
    for (int j = 0; j < mask.cols(); ++j)
      for (int i = 0; i < mask.rows(); ++i)
        if (mask(i, j) != 0.0) entries_.push_back({matrix, i, j});
  };
  if (spec.type == ControllerType::kState) {
    add(0, MaskOr(spec.mask, m, n));
  } else {
    add(0, MaskOr(spec.mask, m, p));
  }
  if (spec.type == ControllerType::kDynamicOutput) {
    add(1, MaskOr(spec.mask_Ac, k, k));
    add(2, MaskOr(spec.mask_Bc, k, p));
    add(3, MaskOr(spec.mask_Cc, m, k));
  }
}

Eigen::VectorXd ControllerParameters::Theta(const Controller& c) const {
  Eigen::VectorXd t(size());
  for (int e = 0; e < size(); ++e) {
    const Entry& x = entries_[e];
    const MatrixXd& M = x.matrix == 1 ? c.Ac
                        : x.matrix == 2 ? c.Bc
                        : x.matrix == 3 ? c.Cc
                        : spec_.type == ControllerType::kState ? c.K
                        : spec_.type == ControllerType::kStaticOutput ? c.F
                                                                      : c.Dc;
    t[e] = M(x.row, x.col);
  }
  return t;
}

Controller ControllerParameters::FromTheta(const Eigen::VectorXd& theta) const {
  if (theta.size() != size()) throw std::invalid_argument("ControllerParameters: theta has the wrong size");
  const int n = plant_.n(), m = plant_.m(), p = plant_.py(), k = spec_.order;
  Controller c;
  c.type = spec_.type;
  MatrixXd G = MatrixXd::Zero(m, spec_.type == ControllerType::kState ? n : p);
  if (spec_.type == ControllerType::kDynamicOutput) {
    c.Ac = MatrixXd::Zero(k, k);
    c.Bc = MatrixXd::Zero(k, p);
    c.Cc = MatrixXd::Zero(m, k);
  }
  for (int e = 0; e < size(); ++e) {
    const Entry& x = entries_[e];
    MatrixXd& M = x.matrix == 1 ? c.Ac : x.matrix == 2 ? c.Bc : x.matrix == 3 ? c.Cc : G;
    M(x.row, x.col) = theta[e];
  }
  if (spec_.type == ControllerType::kState) c.K = G;
  else if (spec_.type == ControllerType::kStaticOutput) c.F = G;
  else c.Dc = G;
  return c;
}

Eigen::VectorXd ControllerParameters::Chain(const MatrixXd& dK, const MatrixXd& dA) const {
  // K̄ = [G C2, Cc] (G = F or Dc; state: K̄ = K) and Ā's lower blocks [Bc C2, Ac]:
  // ∂J/∂G = (∂J/∂K̄)_left C2ᵀ, ∂J/∂Cc = (∂J/∂K̄)_right, ∂J/∂Bc = (∂J/∂Ā)_lower-left C2ᵀ,
  // ∂J/∂Ac = (∂J/∂Ā)_lower-right.
  const int n = plant_.n(), k = spec_.order;
  MatrixXd dG, dAc, dBc, dCc;
  if (spec_.type == ControllerType::kState) {
    dG = dK;
  } else {
    dG = dK.leftCols(n) * C2_.transpose();
  }
  if (spec_.type == ControllerType::kDynamicOutput) {
    dCc = dK.rightCols(k);
    dAc = dA.bottomRightCorner(k, k);
    dBc = dA.bottomLeftCorner(k, n) * C2_.transpose();
  }
  Eigen::VectorXd g(size());
  for (int e = 0; e < size(); ++e) {
    const Entry& x = entries_[e];
    const MatrixXd& M = x.matrix == 1 ? dAc : x.matrix == 2 ? dBc : x.matrix == 3 ? dCc : dG;
    g[e] = M(x.row, x.col);
  }
  return g;
}

}  // namespace tausynth::synth
