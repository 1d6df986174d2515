// The registry: a method's name to its strategy object (method.h). Adding a method: its folder
// defines the accessor of its instance; here, the accessor's declaration and one entry.

#include <stdexcept>
#include <vector>

#include "methods/method.h"

namespace tausynth::synth {

const Method& Theorem1MethodInstance();        // methods/theorem1/theorem1_method.cc
const Method& BrlMethodInstance();             // methods/brl/brl_method.cc
const Method& FixedGainMethodInstance();       // methods/fixed_gain/fixed_gain_method.cc
const Method& BesselLegendreMethodInstance();  // methods/bessel_legendre/bessel_legendre_method.cc

namespace {

const std::vector<const Method*>& Registry() {
  static const std::vector<const Method*> kMethods = {
      &Theorem1MethodInstance(),
      &BrlMethodInstance(),
      &FixedGainMethodInstance(),
      &BesselLegendreMethodInstance(),
  };
  return kMethods;
}

}  // namespace

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const Method* m : Registry()) names.push_back(m->info().name);
  return names;
}

const Method& FindMethod(const std::string& name) {
  for (const Method* m : Registry())
    if (m->info().name == name) return *m;
  const auto& all = Registry();
  std::string known;
  for (size_t i = 0; i < all.size(); ++i)
    known += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i]->info().name;
  throw std::invalid_argument("'" + name + "' is not a method (expected " + known + ")");
}

const MethodInfo& GetMethodInfo(const std::string& name) { return FindMethod(name).info(); }

const Method& FindGivenGainMethod(const std::string& name) {
  const Method& m = FindMethod(name);
  if (m.info().given_gain_method.empty())
    throw std::invalid_argument("method " + name + " has no certificate for a given gain (use fixed_gain or bessel_legendre)");
  return FindMethod(m.info().given_gain_method);
}

bool MethodCall::Given(Controller* c) const {
  if (controller) {
    *c = *controller;
    return true;
  }
  if (gain) {
    *c = Controller::State(*gain);
    return true;
  }
  return false;
}

}  // namespace tausynth::synth
