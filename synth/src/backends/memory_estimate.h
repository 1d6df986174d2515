#pragma once
// The memory a backend solve of an LmiProblem needs, estimated from the problem's structure
// before the solve (DesignOptions::memory_limit_bytes refuses a problem that would not fit,
// instead of the machine swapping or the process ending in std::bad_alloc).

#include "modelling/lmi_problem.h"
#include "tausynth/synth/solver_types.h"

namespace tausynth::synth {

// What a solve of `problem` needs beyond the problem itself, in bytes.
//  - An interior-point method on the LMIs (barrier, and the dense SDP solvers): per inequality of
//    size m touched by v variables, v dense m × m coefficient matrices; the N × N Newton (Schur
//    complement) matrix, its scaled copy and its factor; per block the few m × m work matrices of
//    a step.
//  - Ipopt's slack-factor NLP: the slack factors (m(m+1)/2 variables and equalities per block),
//    the Jacobian and Hessian entries of G_k + t I + S_k S_kᵀ = 0 (each entry of a block
//    couples its variables and the 2(i+1) slack entries of rows i, j), with MUMPS's factor taken
//    as ten times the KKT matrix's entries.
struct SolveMemory {
  double bytes = 0.0;
  long variables = 0;      // N: the scalars of the solve (and Ipopt's slack entries)
  long largest_block = 0;  // the largest inequality's size m
};
SolveMemory EstimateSolveMemory(const LmiProblem& problem, Backend backend);

}  // namespace tausynth::synth
