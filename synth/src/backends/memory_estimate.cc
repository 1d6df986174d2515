// The memory estimate of a solve (memory_estimate.h).

#include "backends/memory_estimate.h"

#include <algorithm>
#include <unordered_set>

namespace tausynth::synth {

SolveMemory EstimateSolveMemory(const LmiProblem& p, Backend backend) {
  SolveMemory out;
  const double N = static_cast<double>(p.variables().size()) + 1.0;  // with the margin t
  double coefficient_entries = 0.0, work_entries = 0.0, slack = 0.0, jacobian = 0.0;
  for (int k = 0; k < p.num_inequalities(); ++k) {
    const PolyMatrix& G = p.inequality(k);
    const double m = G.rows();
    out.largest_block = std::max<long>(out.largest_block, G.rows());
    std::unordered_set<int> vars;
    double entry_vars = 0.0;
    for (int i = 0; i < G.rows(); ++i)
      for (int j = 0; j <= i; ++j) {
        std::unordered_set<int> here;
        for (const Monomial& mo : G(i, j).monomials())
          for (int d = 0; d < mo.degree; ++d) {
            vars.insert(mo.vars[d]);
            here.insert(mo.vars[d]);
          }
        // Ipopt's row (i, j): its variables, the margin, and the slack entries of rows i and j.
        entry_vars += static_cast<double>(here.size()) + 1.0 + 2.0 * (i + 1);
      }
    coefficient_entries += (static_cast<double>(vars.size()) + 1.0) * m * m;
    work_entries += 6.0 * m * m;
    slack += 0.5 * m * (m + 1);
    jacobian += entry_vars;
  }
  if (backend == Backend::kIpopt) {
    const double n = N + slack;
    // Jacobian and Lagrangian Hessian entries (value and two indices each), the KKT matrix and
    // MUMPS's factor, and a few vectors of the NLP's size.
    const double kkt = 2.0 * jacobian + n;
    out.bytes = 16.0 * (2.0 * jacobian) + 16.0 * kkt * 11.0 + 8.0 * 20.0 * (n + slack);
    out.variables = static_cast<long>(n);
  } else {
    out.bytes = 8.0 * (coefficient_entries + work_entries + 3.0 * N * N);
    out.variables = static_cast<long>(N);
  }
  return out;
}

}  // namespace tausynth::synth
