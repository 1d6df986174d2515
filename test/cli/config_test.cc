// Config loading: every bad input is an InputError that names the file, the line and the key.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/gain_source.h"
#include "tausynth/contract/sha256.h"

namespace tausynth::contract {
namespace {

// Expect an InputError at `line` whose key is `key`. The config is a file in the test's own
// folder (removed on return).
void ExpectInputError(const std::string& toml, int line, const std::string& key,
                      const std::string& fragment) {
  const test_support::TestTempDir dir;
  const std::string path = dir.File("bad.toml");
  std::ofstream(path) << toml;
  try {
    LoadConfig(path);
    FAIL() << "no error for:\n" << toml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line)), std::string::npos) << e.what();
  }
}

TEST(Config, PaperConfigLoadsWithTheCorrectedA) {
  const Config c = LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/quarter_car.toml");
  EXPECT_EQ(c.plant.type, "quarter_car");
  EXPECT_EQ(c.plant.dynamics.n(), 4);
  // ../shared/paper/NOTES.md item 1: row 4 of A is over m_u.
  EXPECT_NEAR(c.plant.dynamics.A(3, 1), -101115.0 / 113.6, 1e-9);
  EXPECT_NEAR(c.plant.dynamics.A(3, 3), -(1095.0 + 14.6) / 113.6, 1e-12);
  ASSERT_TRUE(c.gain.has_value());
  EXPECT_DOUBLE_EQ((*c.gain)(0, 2), -10125.0);
  EXPECT_EQ(c.design.method, "theorem1");
  EXPECT_DOUBLE_EQ(c.design.tau_bar_s, 0.026);
  // The hash of the file's bytes (Sha256Hex is checked on known vectors below).
  std::ifstream in(std::string(TAUSYNTH_SOURCE_DIR) + "/data/quarter_car.toml", std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  EXPECT_EQ(c.sha256, Sha256Hex(bytes.str()));
  EXPECT_NE(c.sha256, Sha256Hex(""));
  // Eq. (5): C1 row 2 is alpha e1', row 3 beta e2'; D12 = [1/ms; 0; 0].
  EXPECT_DOUBLE_EQ(c.plant.performance.C(1, 0), 21.0);
  EXPECT_DOUBLE_EQ(c.plant.performance.C(2, 1), 42.0);
  EXPECT_NEAR(c.plant.performance.D(0, 0), 1.0 / 972.2, 1e-15);
}

TEST(Config, MatrixPlantKeepsItsSizes) {
  const Config c = LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/two_input_matrices.toml");
  EXPECT_EQ(c.plant.dynamics.n(), 3);
  EXPECT_EQ(c.plant.dynamics.m(), 2);
  EXPECT_EQ(c.plant.performance.q(), 3);
  std::string why;
  EXPECT_TRUE(c.plant.physical.IsValid(c.plant.dynamics, &why)) << why;
  EXPECT_TRUE(c.plant.performance.IsValid(c.plant.dynamics, &why)) << why;
}

TEST(Config, MissingKey) {
  ExpectInputError("[plant]\nms = 900.0\n", 1, "plant.type", "missing required key");
  ExpectInputError("[plant]\ntype = \"matrices\"\nB2 = [[0.0], [1.0]]\n", 1, "plant.A", "missing");
}

TEST(Config, WrongType) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\nms = \"heavy\"\n", 3, "plant.ms", "expected a number");
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[design]\ngamma = [1, 2]\n", 4, "design.gamma",
                   "expected a number");
}

TEST(Config, NegativeMass) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n\nmu = -113.6\n", 4, "plant.mu", "> 0");
}

TEST(Config, WrongMatrixSizes) {
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0, 3.0]]\nB2 = [[0.0], [1.0], [2.0]]\n",
                   4, "plant.B2", "must have n = 2 rows");
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0]]\nB2 = [[0.0], [1.0]]\n", 3,
                   "plant.A", "row 2 has 1 entries");
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[gain]\nK = [[1.0, 2.0, 3.0]]\n", 4, "gain.K",
                   "must be m x n = 1x4");
}

TEST(Config, MatricesAreUsedAsWrittenNeverTransposedOrDefaulted) {
  // A 1 x n row for an n x 1 column is refused with the way to write a column.
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0, 3.0]]\nB2 = [[0.0, 1.0]]\n", 4, "plant.B2",
                   "a column is written");
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0, 3.0]]\nB2 = [[0.0], [1.0]]\n"
                   "B1 = [[1.0, 0.0]]\nC1 = [[1.0, 0.0]]\nD12 = [[0.0]]\n",
                   5, "plant.B1", "a column is written");
  // With C1 (an H-infinity channel), B1 and D12 are required: no silent zeros.
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0, 3.0]]\nB2 = [[0.0], [1.0]]\n"
                   "C1 = [[1.0, 0.0]]\nD12 = [[0.0]]\n",
                   1, "plant.B1", "missing");
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0, 3.0]]\nB2 = [[0.0], [1.0]]\n"
                   "B1 = [[1.0], [0.0]]\nC1 = [[1.0, 0.0]]\n",
                   1, "plant.D12", "missing");
  // D12 as a 1 x q row for a q x 1 column is refused too.
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [2.0, 3.0]]\nB2 = [[0.0], [1.0]]\n"
                   "B1 = [[1.0], [0.0]]\nC1 = [[1.0, 0.0], [0.0, 1.0]]\nD12 = [[0.0, 1.0]]\n",
                   7, "plant.D12", "must be q x m = 2x1");
}

TEST(Config, UnknownRoadType) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[road]\ntype = \"cobbles\"\n", 4, "road.type",
                   "unknown road type");
}

TEST(Config, NonFiniteNumber) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\nks = nan\n", 3, "plant.ks", "finite");
  ExpectInputError("[plant]\ntype = \"matrices\"\nA = [[0.0, inf], [0.0, 0.0]]\nB2 = [[0.0], [1.0]]\n", 3,
                   "plant.A", "finite");
}

TEST(Config, UnknownKeyIsATypoNotADefault) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[design]\ngama = 11.0\n", 4, "design.gama", "unknown key");
}

TEST(Config, SyntaxErrorHasItsLine) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\nms = = 3\n", 3, "", "TOML syntax error");
}

TEST(Config, SweepSectionKeys) {
  const test_support::TestTempDir dir;
  const std::string path = dir.File("sweep.toml");
  std::ofstream(path) << "[plant]\ntype = \"quarter_car\"\n[gain]\nK = [[-3292.0, -6361.0, -10125.0, -20.0]]\n"
                         "[sweep]\nmode = \"max_tau_bar\"\nfixed_gain = true\nks = [40000.0, 45000]\nms = [900.0]\n"
                         "gamma = [11.0]\ntau_bar_tol = 2e-4\n";
  const Config c = LoadConfig(path);
  EXPECT_EQ(c.sweep.mode, "max_tau_bar");
  EXPECT_TRUE(c.sweep.fixed_gain);
  EXPECT_DOUBLE_EQ(c.sweep.tau_bar_tol_s, 2e-4);
  EXPECT_DOUBLE_EQ(c.sweep.gamma_rel_tol, 1e-3);
  // Plant axes in the fixed order ms, mu, ks, cs, kt, ct, whatever the order in the file.
  ASSERT_EQ(c.sweep.plant.size(), 2u);
  EXPECT_EQ(c.sweep.plant[0].first, "ms");
  EXPECT_EQ(c.sweep.plant[1].first, "ks");
  EXPECT_EQ(c.sweep.plant[1].second, (std::vector<double>{40000.0, 45000.0}));
}

TEST(Config, SweepListsAreSets) {
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[sweep]\ntau_bar = [0.01, 0.02, 0.010]\n", 4, "sweep.tau_bar",
                   "duplicate value 0.01 (entries 1 and 3)");
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[sweep]\nkt = [1e5, 100000]\n", 4, "sweep.kt", "duplicate value");
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[sweep]\nmode = \"min_gamma\"\ngamma = [9.0]\n", 5, "sweep.gamma",
                   "give no gamma list");
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[sweep]\nmode = \"max_tau_bar\"\nmethod = \"brl\"\n", 5, "sweep.method",
                   "searches with theorem1 or bessel_legendre");
  ExpectInputError("[plant]\ntype = \"quarter_car\"\n[sweep]\ngama = [9.0]\n", 4, "sweep.gama", "unknown key");
}

TEST(GainString, ParsesRowsAndRejectsGarbage) {
  const Eigen::MatrixXd K = ParseGainString("1, 2; 3 4");
  ASSERT_EQ(K.rows(), 2);
  ASSERT_EQ(K.cols(), 2);
  EXPECT_DOUBLE_EQ(K(1, 1), 4.0);
  EXPECT_THROW(ParseGainString("1,2;3"), UsageError);
  EXPECT_THROW(ParseGainString("1,abc"), UsageError);
  EXPECT_THROW(ParseGainString(""), UsageError);
  EXPECT_THROW(ParseGainString("1,inf"), UsageError);
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(std::string(1000, 'a')),
            "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

}  // namespace
}  // namespace tausynth::contract
