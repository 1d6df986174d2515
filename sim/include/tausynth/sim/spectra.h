#pragma once
/// \file spectra.h
/// Eigenvalues and singular values of dense matrices, instantiated once. Eigen's eigenvalue and
/// SVD solvers are header templates that cost each translation unit using them 10-15 s of
/// compilation; every library calls these functions instead, so the templates compile in
/// spectra.cc alone. Each function is the Eigen solver named in its comment with its default
/// options, so results are those of the solver itself.

#include <Eigen/Core>

namespace tausynth::sim {

/// Eigenvalues of a real square matrix (Eigen::EigenSolver, no vectors; the same as
/// A.eigenvalues()). An empty matrix has none.
Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& A);
/// Eigenvalues of a complex square matrix (Eigen::ComplexEigenSolver, no vectors).
Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXcd& A);

/// The spectral radius max |λ_i(A)| (0 for an empty matrix).
double SpectralRadius(const Eigen::MatrixXd& A);

/// The generalised eigenvalues λ = α/β of the real pencil (P, Q), P v = λ Q v
/// (Eigen::GeneralizedEigenSolver, real QZ, no vectors). β = 0 is an infinite eigenvalue.
struct PencilEigenvalues {
  Eigen::VectorXcd alphas;
  Eigen::VectorXd betas;
};
PencilEigenvalues GeneralizedEigenvalues(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q);

/// The eigenvalues of a symmetric matrix, ascending (Eigen::SelfAdjointEigenSolver, values only;
/// the lower triangle is read).
Eigen::VectorXd SymmetricEigenvalues(const Eigen::MatrixXd& S);
/// The eigenvalues (ascending) and orthonormal eigenvectors (columns) of a symmetric matrix
/// (Eigen::SelfAdjointEigenSolver); ok is false where the solver did not converge.
struct SymmetricEigen {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  bool ok = true;
};
SymmetricEigen SymmetricEigendecomposition(const Eigen::MatrixXd& S);

/// Singular values, descending (Eigen::JacobiSVD, no vectors).
Eigen::VectorXd SingularValues(const Eigen::MatrixXd& M);
Eigen::VectorXd SingularValues(const Eigen::MatrixXcd& M);
/// M = U diag(s) Vᴴ with full U and V, s descending (Eigen::JacobiSVD, ComputeFullU | ComputeFullV).
struct ComplexSvd {
  Eigen::MatrixXcd U, V;
  Eigen::VectorXd s;
};
ComplexSvd FullSvd(const Eigen::MatrixXcd& M);

}  // namespace tausynth::sim
