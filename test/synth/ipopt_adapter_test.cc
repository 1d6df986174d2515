#include <gtest/gtest.h>

#include "backends/ipopt_adapter.h"

namespace tausynth::synth {
namespace {

TEST(IpoptAdapter, EveryIpoptCodeMapsToOneOfOurs) {
  const std::pair<IpoptSolverReturn, SolveTermination> expected[] = {
      {IpoptSolverReturn::kSuccess, SolveTermination::kConverged},
      {IpoptSolverReturn::kMaxiterExceeded, SolveTermination::kIterationLimit},
      {IpoptSolverReturn::kCputimeExceeded, SolveTermination::kTimeLimit},
      {IpoptSolverReturn::kStopAtTinyStep, SolveTermination::kNumericalFailure},
      {IpoptSolverReturn::kStopAtAcceptablePoint, SolveTermination::kAcceptable},
      {IpoptSolverReturn::kLocalInfeasibility, SolveTermination::kLocallyInfeasible},
      {IpoptSolverReturn::kUserRequestedStop, SolveTermination::kUserStop},
      {IpoptSolverReturn::kFeasiblePointFound, SolveTermination::kConverged},
      {IpoptSolverReturn::kDivergingIterates, SolveTermination::kDiverging},
      {IpoptSolverReturn::kRestorationFailure, SolveTermination::kNumericalFailure},
      {IpoptSolverReturn::kErrorInStepComputation, SolveTermination::kNumericalFailure},
      {IpoptSolverReturn::kInvalidNumberDetected, SolveTermination::kNumericalFailure},
      {IpoptSolverReturn::kTooFewDegreesOfFreedom, SolveTermination::kInvalidProblem},
      {IpoptSolverReturn::kInvalidOption, SolveTermination::kInvalidProblem},
      {IpoptSolverReturn::kOutOfMemory, SolveTermination::kInternalError},
      {IpoptSolverReturn::kInternalError, SolveTermination::kInternalError},
      {IpoptSolverReturn::kUnassigned, SolveTermination::kInternalError},
  };
  for (const auto& [r, t] : expected) {
    EXPECT_EQ(TerminationFromIpopt(r), t) << ToString(r);
    EXPECT_EQ(IpoptSolverReturnFromString(ToString(r)), r);
    EXPECT_EQ(SolveTerminationFromString(ToString(t)), t);
  }
  EXPECT_THROW(IpoptSolverReturnFromString("x"), std::invalid_argument);
}

// min (x0 − 1)² + (x1 − 2)² s.t. x0 + x1 = 1: solution (0, 1).
PolynomialNlp SmallNlp() {
  Polynomial f = (Polynomial::Variable(0) - Polynomial(1.0)) * (Polynomial::Variable(0) - Polynomial(1.0)) +
                 (Polynomial::Variable(1) - Polynomial(2.0)) * (Polynomial::Variable(1) - Polynomial(2.0));
  return PolynomialNlp(2, {-10, -10}, {10, 10}, f, {Polynomial::Variable(0) + Polynomial::Variable(1)},
                       {1.0}, {1.0});
}

TEST(IpoptAdapter, SolvesASmallQp) {
  Eigen::VectorXd x;
  const NlpSummary s = SolveWithIpopt(SmallNlp(), Eigen::Vector2d(3, 3), IpoptOptions(), &x);
  ASSERT_TRUE(s.IsUsable()) << s.BriefReport();
  EXPECT_NEAR(x[0], 0.0, 1e-7);
  EXPECT_NEAR(x[1], 1.0, 1e-7);
  EXPECT_LT(s.constraint_violation, 1e-9);
  EXPECT_GT(s.iterations, 0);
  EXPECT_EQ(s.details.solver_return, IpoptSolverReturn::kSuccess);
}

TEST(IpoptAdapter, IterationLimitIsAStatus) {
  IpoptOptions o;
  o.max_iterations = 0;
  Eigen::VectorXd x;
  const NlpSummary s = SolveWithIpopt(SmallNlp(), Eigen::Vector2d(3, 3), o, &x);
  EXPECT_EQ(s.termination, SolveTermination::kIterationLimit);
  EXPECT_FALSE(s.IsUsable());
}

TEST(IpoptAdapter, InvalidOptionsThrow) {
  IpoptOptions o;
  o.tolerance = -1;
  Eigen::VectorXd x;
  EXPECT_THROW(SolveWithIpopt(SmallNlp(), Eigen::Vector2d(3, 3), o, &x), std::invalid_argument);
  EXPECT_THROW(SolveWithIpopt(SmallNlp(), Eigen::Vector3d(3, 3, 3), IpoptOptions(), &x),
               std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
