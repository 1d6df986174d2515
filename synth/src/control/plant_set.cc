// A set of plants for one controller (plant_set.h).

#include "tausynth/synth/plant_set.h"

namespace tausynth::synth {

std::string ToString(PlantSet::Claim c) { return c == PlantSet::Claim::kHull ? "hull" : "vertices"; }

std::vector<Plant> PlantSet::AllPlants() const {
  std::vector<Plant> all = vertices;
  all.insert(all.end(), interior.begin(), interior.end());
  return all;
}

std::vector<std::string> PlantSet::AllLabels() const {
  std::vector<std::string> all = vertex_labels;
  all.insert(all.end(), interior_labels.begin(), interior_labels.end());
  return all;
}

bool PlantSet::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (vertices.empty()) return fail("plant set: no vertex");
  if (vertex_labels.size() != vertices.size() || interior_labels.size() != interior.size())
    return fail("plant set: one label per plant");
  const Plant& a = vertices.front();
  std::string sub;
  for (const Plant& p : AllPlants()) {
    if (!p.IsValid(&sub)) return fail("plant set: " + sub);
    if (p.n() != a.n() || p.m() != a.m() || p.p() != a.p() || p.q() != a.q() || p.py() != a.py())
      return fail("plant set: every plant must have the sizes of the first (n, m, p, q and the measured outputs)");
  }
  return true;
}

}  // namespace tausynth::synth
