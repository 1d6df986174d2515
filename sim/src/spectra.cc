// Eigenvalues and singular values of dense matrices (spectra.h): the one translation unit that
// instantiates Eigen's eigenvalue and SVD solvers.

#include "tausynth/sim/spectra.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace tausynth::sim {

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return Eigen::VectorXcd();
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, /*computeEigenvectors=*/false).eigenvalues();
}

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXcd& A) {
  if (A.size() == 0) return Eigen::VectorXcd();
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(A, /*computeEigenvectors=*/false).eigenvalues();
}

double SpectralRadius(const Eigen::MatrixXd& A) {
  return A.size() == 0 ? 0.0 : Eigenvalues(A).cwiseAbs().maxCoeff();
}

PencilEigenvalues GeneralizedEigenvalues(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q) {
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(P, Q, /*computeEigenvectors=*/false);
  return {ges.alphas(), ges.betas()};
}

Eigen::VectorXd SymmetricEigenvalues(const Eigen::MatrixXd& S) {
  if (S.size() == 0) return Eigen::VectorXd();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
}

SymmetricEigen SymmetricEigendecomposition(const Eigen::MatrixXd& S) {
  if (S.size() == 0) return {};
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  return {es.eigenvalues(), es.eigenvectors(), es.info() == Eigen::Success};
}

Eigen::VectorXd SingularValues(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return Eigen::VectorXd();
  return Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
}

Eigen::VectorXd SingularValues(const Eigen::MatrixXcd& M) {
  if (M.size() == 0) return Eigen::VectorXd();
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues();
}

ComplexSvd FullSvd(const Eigen::MatrixXcd& M) {
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return {svd.matrixU(), svd.matrixV(), svd.singularValues()};
}

}  // namespace tausynth::sim
