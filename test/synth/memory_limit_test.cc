// The memory limit of a solve (DesignOptions::memory_limit_bytes, backends/memory_estimate.h):
// a solve whose estimated need exceeds it is refused before it runs, with both figures; the
// estimate grows with the problem as its dense storage does.
#include <cmath>

#include <gtest/gtest.h>

#include "backends/memory_estimate.h"
#include "modelling/lmi_problem.h"
#include "quarter_car_plant.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

TEST(MemoryLimit, ASolveOverTheLimitIsRefusedWithItsFigures) {
  DesignOptions o;
  o.memory_limit_bytes = 1e3;
  for (const char* method : {"brl", "theorem1", "bessel_legendre"}) {
    try {
      Design(testing::QuarterCarPlant(), method, 11.0, 0.026, o);
      FAIL() << method << ": no refusal";
    } catch (const MemoryLimitError& e) {
      EXPECT_GT(e.needed_bytes(), e.limit_bytes()) << method;
      EXPECT_EQ(e.limit_bytes(), 1e3);
      EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
    }
  }
}

TEST(MemoryLimit, TheDefaultLimitTakesThePapersProblems) {
  EXPECT_GT(DefaultMemoryLimitBytes(), 1e8);
  EXPECT_LE(DefaultMemoryLimitBytes(), 4.0 * 1024 * 1024 * 1024);
  const DesignResult r = Design(testing::QuarterCarPlant(), "theorem1", 11.0, 0.026, DesignOptions());
  EXPECT_TRUE(r.certified);
  DesignOptions bad;
  bad.memory_limit_bytes = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("memory_limit_bytes"), std::string::npos);
}

// One LMI block of size m in v scalar variables (each entry touched by all of them).
LmiProblem Block(int m, int v) {
  LmiProblem p;
  std::vector<MatrixVariable> xs;
  for (int i = 0; i < v; ++i) xs.push_back(p.variables().AddFull("x" + std::to_string(i), 1, 1));
  PolyMatrix G(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      Polynomial e(i == j ? -1.0 : 0.0);
      for (const MatrixVariable& x : xs) e += Polynomial::Variable(x.offset, 1e-3);
      G(i, j) = e;
    }
  p.AddInequality("G", G);
  p.MaximizeMargin(-1.0, 1.0);
  p.Finalize();
  return p;
}

TEST(MemoryLimit, TheEstimateGrowsAsTheDenseStorage) {
  // The barrier's coefficient matrices: v + 1 dense m x m per block (the margin's too), so
  // doubling m quadruples that part and doubling v doubles it.
  const double a = EstimateSolveMemory(Block(40, 10), Backend::kBarrier).bytes;
  const double b = EstimateSolveMemory(Block(80, 10), Backend::kBarrier).bytes;
  const double c = EstimateSolveMemory(Block(80, 21), Backend::kBarrier).bytes;
  EXPECT_GE(a, 8.0 * 11 * 40 * 40);
  EXPECT_NEAR(b / a, 4.0, 0.2);
  // Eleven more variables: eleven more 80 x 80 coefficient matrices (and a larger Newton matrix).
  EXPECT_NEAR(c - b, 8.0 * (11 * 80 * 80 + 3.0 * (23 * 23 - 12 * 12)), 1e-9 * c);
  // Ipopt's slack factors add m(m+1)/2 unknowns per block: its estimate grows faster in m.
  const double ia = EstimateSolveMemory(Block(40, 10), Backend::kIpopt).bytes;
  const double ib = EstimateSolveMemory(Block(80, 10), Backend::kIpopt).bytes;
  EXPECT_GT(ib / ia, 6.0);
  EXPECT_EQ(EstimateSolveMemory(Block(80, 10), Backend::kBarrier).largest_block, 80);
}

}  // namespace
}  // namespace tausynth::synth
