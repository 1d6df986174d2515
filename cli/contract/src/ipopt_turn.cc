// The process-wide turn of the Ipopt backend's calls (ipopt_turn.h).

#include "tausynth/contract/ipopt_turn.h"

namespace tausynth::contract {

std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

}  // namespace tausynth::contract
