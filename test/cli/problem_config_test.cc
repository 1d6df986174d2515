// [plant] C2, [controller] and [robust]: what they build (synth's Problem, the plant set's
// vertices and cells), and every bad input an InputError naming the file, the line and the key.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/problem_config.h"

namespace tausynth::contract {
namespace {

Config Load(const std::string& toml) {
  const test_support::TestTempDir dir;
  const std::string path = dir.File("c.toml");
  std::ofstream(path) << toml;
  return LoadConfig(path);
}

void ExpectInputError(const std::string& toml, int line, const std::string& key, const std::string& fragment) {
  const test_support::TestTempDir dir;
  const std::string path = dir.File("bad.toml");
  std::ofstream(path) << toml;
  try {
    LoadConfig(path);
    FAIL() << "no error for:\n" << toml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

const char kQuarterCar[] = "[plant]\ntype = \"quarter_car\"\n";  // lines 1-2

TEST(ProblemConfig, StaticOutputFeedbackFromStrokeAndBodySpeed) {
  const Config c = Load(std::string(kQuarterCar) +
                        "C2 = [[1, 0, 0, 0], [0, 0, 1, 0]]\n[controller]\ntype = \"static_output\"\n"
                        "structure = [[1, 0]]\n");
  const synth::Problem p = ProblemOf(c);
  EXPECT_EQ(p.controller.type, synth::ControllerType::kStaticOutput);
  ASSERT_EQ(p.nominal().py(), 2);
  EXPECT_DOUBLE_EQ(p.nominal().C2(1, 2), 1.0);
  ASSERT_EQ(p.controller.mask.rows(), 1);
  EXPECT_DOUBLE_EQ(p.controller.mask(0, 1), 0.0);
  EXPECT_EQ(p.set.vertices.size(), 1u);
  EXPECT_TRUE(p.IsValid(nullptr));
}

TEST(ProblemConfig, DynamicControllerGivenInFull) {
  const Config c = Load(std::string(kQuarterCar) +
                        "C2 = [[1, 0, 0, 0], [0, 0, 1, 0]]\n[controller]\ntype = \"dynamic_output\"\norder = 1\n"
                        "Ac = [[-10]]\nBc = [[1, 0]]\nCc = [[5]]\nDc = [[-1000, -2000]]\n");
  ASSERT_TRUE(c.controller.given.has_value());
  EXPECT_EQ(c.controller.given->order(), 1);
  EXPECT_DOUBLE_EQ(c.controller.given->Dc(0, 1), -2000.0);
}

TEST(ProblemConfig, MassIntervalIsABoxWithCells) {
  const Config c = Load(std::string(kQuarterCar) + "[robust]\nms = { min = 777.76, max = 1166.64 }\ngrid = 5\ncells = 4\n");
  const synth::PlantSet whole = BuildPlantSet(c);
  ASSERT_EQ(whole.vertices.size(), 2u);
  EXPECT_EQ(whole.interior.size(), 3u);  // the grid of 5 less its 2 ends
  EXPECT_EQ(whole.claim, synth::PlantSet::Claim::kHull);
  // Eq. (3): A(2, 0) = -ks / ms at the two ends.
  EXPECT_NEAR(whole.vertices[0].A(2, 0), -42719.6 / 777.76, 1e-9);
  EXPECT_NEAR(whole.vertices[1].A(2, 0), -42719.6 / 1166.64, 1e-9);
  EXPECT_NEAR(whole.vertices[1].D12(0, 0), 1.0 / 1166.64, 1e-15);
  ASSERT_EQ(CellCount(c), 4);
  const synth::PlantSet cell1 = BuildPlantSet(c, 1);
  EXPECT_NEAR(cell1.vertices[0].B2(2, 0), 1.0 / (777.76 + 97.22), 1e-12);
  EXPECT_NEAR(cell1.vertices[1].B2(2, 0), 1.0 / (777.76 + 2 * 97.22), 1e-12);
  EXPECT_EQ(BuildPlantSet(c, 3).vertex_labels[1], "ms=1166.64");
  EXPECT_EQ(c.robust.max_cells, 32);
}

// A cell is split at the midpoint of 1/ms (the coordinate the loop is affine in): the harmonic
// mean of its ends; ks at its arithmetic mean; the widest interval (relative to its whole width
// in those coordinates) first.
TEST(ProblemConfig, CellsSplitAtTheMidpointOfTheAffineCoordinate) {
  const Config c = Load(std::string(kQuarterCar) +
                        "[robust]\nms = { min = 800, max = 1200 }\nks = { min = 40000, max = 44000 }\nmax_cells = 8\n");
  ASSERT_EQ(UniformCells(c).size(), 1u);
  const CellBox whole = UniformCells(c)[0];
  auto [a, b] = SplitCell(c, whole);  // both coordinates are at full relative width: the first, ms
  EXPECT_NEAR(a.hi[0], 2.0 / (1.0 / 800 + 1.0 / 1200), 1e-9);
  EXPECT_DOUBLE_EQ(b.lo[0], a.hi[0]);
  EXPECT_DOUBLE_EQ(a.lo[1], 40000.0);
  EXPECT_DOUBLE_EQ(a.hi[1], 44000.0);
  auto [a1, a2] = SplitCell(c, a);  // now ks is the wider one
  EXPECT_DOUBLE_EQ(a1.hi[1], 42000.0);
  EXPECT_DOUBLE_EQ(a2.lo[1], 42000.0);
  EXPECT_DOUBLE_EQ(a1.hi[0], a.hi[0]);
  // The box's plant set: its four corners, the loop's data at them.
  const synth::PlantSet s = BuildPlantSetBox(c, a1);
  ASSERT_EQ(s.vertices.size(), 4u);
  EXPECT_NEAR(s.vertices[3].A(2, 0), -42000.0 / a.hi[0], 1e-9);
  EXPECT_EQ(CellBoxToJson(c, a1)["ks"][1], 42000.0);
}

TEST(ProblemConfig, ExplicitVerticesClaimTheHullOnlyWithOneC2) {
  const std::string base =
      "[plant]\ntype = \"matrices\"\nA = [[0, 1], [-1, -1]]\nB1 = [[0], [1]]\nB2 = [[0], [1]]\nC1 = [[1, 0]]\n"
      "D12 = [[0]]\nC2 = [[1, 0]]\n[controller]\ntype = \"static_output\"\n[[robust.plant]]\nA = [[0, 1], [-2, -1]]\n";
  const synth::PlantSet hull = BuildPlantSet(Load(base));
  EXPECT_EQ(hull.vertices.size(), 2u);
  EXPECT_EQ(hull.claim, synth::PlantSet::Claim::kHull);
  EXPECT_NEAR(hull.interior.at(0).A(1, 0), -1.5, 1e-15);  // the centroid
  const synth::PlantSet two = BuildPlantSet(Load(base + "C2 = [[1, 0.5]]\n"));
  EXPECT_EQ(two.claim, synth::PlantSet::Claim::kVertices);
  EXPECT_TRUE(two.interior.empty());
}

TEST(ProblemConfig, BadInputNamesLineAndKey) {
  const std::string qc = kQuarterCar;
  ExpectInputError(qc + "C2 = [[1, 0, 0]]\n[controller]\ntype = \"static_output\"\n", 3, "plant.C2", "4 columns");
  ExpectInputError(qc + "C2 = [[1, 0, 0, 0]]\nD21 = [[0]]\n", 4, "plant.D21", "feedthrough");
  ExpectInputError(qc + "C2 = [[1, 0, 0, 0]]\n", 3, "plant.C2", "output-feedback controller");
  ExpectInputError(qc + "[controller]\ntype = \"observer\"\n", 4, "controller.type", "unknown controller type");
  ExpectInputError(qc + "[controller]\ntype = \"dynamic_output\"\n", 3, "controller.order", "order k >= 1");
  ExpectInputError(qc + "[controller]\ntype = \"state\"\norder = 2\n", 5, "controller.order", "has none");
  ExpectInputError(qc + "[controller]\nstructure = [[1, 0, 2, 1]]\n", 4, "controller.structure", "0 (held at zero) or 1");
  ExpectInputError(qc + "[controller]\nstructure = [[1, 0]]\n", 4, "controller.structure", "m x n");
  ExpectInputError(qc + "[controller]\ntype = \"static_output\"\nstructure_Ac = [[1]]\n", 5, "controller.structure_Ac",
                   "dynamic_output");
  ExpectInputError(qc + "C2 = [[1, 0, 0, 0]]\n[controller]\ntype = \"dynamic_output\"\norder = 1\nAc = [[-1]]\n", 4,
                   "controller.Bc", "all of Ac, Bc, Cc and Dc");
  ExpectInputError(qc + "C2 = [[1, 0, 0, 0]]\n[controller]\ntype = \"static_output\"\nF = [[1, 2]]\n", 6,
                   "controller.F", "m x py");
  ExpectInputError(qc + "C2 = [[1, 0, 0, 0]]\n[gain]\nK = [[1, 2, 3, 4]]\n[controller]\ntype = \"static_output\"\n", 4,
                   "gain.K", "state-feedback gain");
  ExpectInputError(qc + "[robust]\nms = 900\n", 4, "robust.ms", "interval");
  ExpectInputError(qc + "[robust]\nms = { min = 900, max = 800 }\n", 4, "robust.ms", "min < max");
  ExpectInputError(qc + "[robust]\nms = { min = 800, mx = 900 }\n", 4, "robust.ms.max", "");
  ExpectInputError(qc + "ms = 972.2\n[robust]\nms = { min = 800, max = 900 }\n", 5, "robust.ms", "also given in [plant]");
  ExpectInputError(qc + "[robust]\nms = { min = 800, max = 900 }\ncells = 0\n", 5, "robust.cells", ">= 1");
  ExpectInputError(qc + "[robust]\nms = { min = 800, max = 900 }\ncells = 4\nmax_cells = 3\n", 6, "robust.max_cells",
                   "[cells^intervals, 256]");
  ExpectInputError(qc + "[robust]\nms = { min = 800, max = 900 }\nmax_cells = 257\n", 5, "robust.max_cells", "256");
  ExpectInputError(qc + "[robust]\nmass = { min = 800, max = 900 }\n", 4, "robust.mass", "");
  ExpectInputError(qc + "[robust]\nms = { min = 800, max = 900 }\n[sweep]\nms = [800, 900]\n", 4, "robust.ms",
                   "also swept");
}

TEST(ProblemConfig, TheoremOneAndBrlRefuseOtherControllersAndSets) {
  const Config out = Load(std::string(kQuarterCar) + "C2 = [[1, 0, 0, 0]]\n[controller]\ntype = \"static_output\"\n");
  for (const char* m : {"theorem1", "brl"}) {
    try {
      CheckProblemMethod(out, m, true);
      FAIL() << m;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "controller.type");
      EXPECT_EQ(e.line(), 5);
      EXPECT_NE(std::string(e.what()).find("--method " + std::string(m)), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(CheckProblemMethod(out, "bessel_legendre", false));
  const Config set = Load(std::string(kQuarterCar) + "[robust]\nms = { min = 800, max = 900 }\n");
  try {
    CheckProblemMethod(set, "theorem1", false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "robust");
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_THROW(RefuseProblemSections(set, "sweep"), InputError);
}

TEST(ProblemConfig, ControllerJsonRoundTrip) {
  const synth::Controller c = synth::Controller::DynamicOutput(Eigen::MatrixXd::Constant(1, 1, -3.0),
                                                               Eigen::MatrixXd::Constant(1, 2, 1.0),
                                                               Eigen::MatrixXd::Constant(1, 1, 2.0),
                                                               Eigen::MatrixXd::Constant(1, 2, -5.0));
  synth::ControllerSpec spec;
  spec.type = synth::ControllerType::kDynamicOutput;
  spec.order = 1;
  const synth::Controller back = ControllerFromJson(ControllerToJson(c, spec), "f.json");
  EXPECT_EQ(back.type, synth::ControllerType::kDynamicOutput);
  EXPECT_DOUBLE_EQ(back.Ac(0, 0), -3.0);
  EXPECT_DOUBLE_EQ(back.Dc(0, 1), -5.0);
  EXPECT_THROW(ControllerFromJson(nlohmann::json{{"type", "static_output"}, {"matrices", nlohmann::json::object()}}, "f"),
               InputError);
}

}  // namespace
}  // namespace tausynth::contract
