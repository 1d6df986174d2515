#pragma once
// The affine terms of a polynomial entry with some variables fixed: how the convex backends
// (barrier_backend.cc, sdp_form.cc) read an LmiProblem's blocks as F0 + Σ y_i F_i.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "modelling/polynomial_matrix.h"

namespace tausynth::synth {

// The compact indices y of the problem's free variables, in order of appearance.
class FreeVariableMap {
 public:
  int Index(int global) {
    auto it = map_.find(global);
    if (it != map_.end()) return it->second;
    const int k = static_cast<int>(globals_.size());
    map_[global] = k;
    globals_.push_back(global);
    return k;
  }
  std::vector<int>& globals() { return globals_; }
  const std::vector<int>& globals() const { return globals_; }

 private:
  std::map<int, int> map_;
  std::vector<int> globals_;
};

// The affine terms of sign · p with the fixed variables (fixed[v], may be null) at their x0
// values: calls add(y index, or −1 for the constant, coefficient). Throws std::invalid_argument
// "<what> is not affine in the free variables" for a monomial in two free variables.
template <class Add>
void AffineTerms(const Polynomial& p, double sign, const Eigen::VectorXd& x0, const std::vector<bool>* fixed,
                 FreeVariableMap* ym, const std::string& what, Add add) {
  for (const Monomial& mo : p.monomials()) {
    double coef = sign * mo.coef;
    int free_var = -1, free_count = 0;
    for (int d = 0; d < mo.degree; ++d) {
      const int v = mo.vars[d];
      if (fixed && (*fixed)[v]) {
        coef *= x0[v];
      } else {
        free_var = v;
        ++free_count;
      }
    }
    if (free_count == 0) {
      add(-1, coef);
    } else if (free_count == 1) {
      add(ym->Index(free_var), coef);
    } else {
      throw std::invalid_argument(what + " is not affine in the free variables");
    }
  }
}

}  // namespace tausynth::synth
