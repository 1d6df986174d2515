#include "tausynth/sim/delayed_plant.h"

#include <sstream>

namespace tausynth::sim {
namespace {

bool Fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

std::string Shape(const Eigen::MatrixXd& M) {
  std::ostringstream s;
  s << M.rows() << "x" << M.cols();
  return s.str();
}

}  // namespace

bool DelayedPlant::IsValid(std::string* why) const {
  if (A.rows() < 1 || A.rows() != A.cols()) return Fail(why, "A must be square and non-empty, is " + Shape(A));
  if (B1.rows() != A.rows() || B1.cols() < 1)
    return Fail(why, "B1 must have " + std::to_string(A.rows()) + " rows and at least one column, is " + Shape(B1));
  if (B2.rows() != A.rows() || B2.cols() < 1)
    return Fail(why, "B2 must have " + std::to_string(A.rows()) + " rows and at least one column, is " + Shape(B2));
  if (!A.allFinite()) return Fail(why, "A has a non-finite entry");
  if (!B1.allFinite()) return Fail(why, "B1 has a non-finite entry");
  if (!B2.allFinite()) return Fail(why, "B2 has a non-finite entry");
  return true;
}

bool PlantOutputs::IsValid(const DelayedPlant& plant, std::string* why) const {
  if (C.rows() < 1 || C.cols() != plant.n())
    return Fail(why, "C must be q x " + std::to_string(plant.n()) + ", is " + Shape(C));
  if (D.rows() != C.rows() || D.cols() != plant.m())
    return Fail(why, "D must be " + std::to_string(C.rows()) + "x" + std::to_string(plant.m()) + ", is " + Shape(D));
  if (E.rows() != C.rows() || E.cols() != plant.p())
    return Fail(why, "E must be " + std::to_string(C.rows()) + "x" + std::to_string(plant.p()) + ", is " + Shape(E));
  if (static_cast<int>(names.size()) != C.rows()) return Fail(why, "names must have one entry per output row");
  if (!units.empty() && static_cast<int>(units.size()) != C.rows())
    return Fail(why, "units must be empty or have one entry per output row");
  if (!C.allFinite() || !D.allFinite() || !E.allFinite()) return Fail(why, "an output matrix has a non-finite entry");
  return true;
}

PlantOutputs PlantOutputs::Select(const std::vector<int>& rows) const {
  PlantOutputs out;
  const int k = static_cast<int>(rows.size());
  out.C.resize(k, C.cols());
  out.D.resize(k, D.cols());
  out.E.resize(k, E.cols());
  for (int i = 0; i < k; ++i) {
    out.C.row(i) = C.row(rows[i]);
    out.D.row(i) = D.row(rows[i]);
    out.E.row(i) = E.row(rows[i]);
    out.names.push_back(names.at(rows[i]));
    if (!units.empty()) out.units.push_back(units.at(rows[i]));
  }
  return out;
}

}  // namespace tausynth::sim
