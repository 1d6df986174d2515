#pragma once
// FFTW's planner is not thread-safe (only fftw_execute is). Every plan creation and destruction in
// this library holds this mutex, so that profiles can be generated and fitted from several threads.
#include <mutex>

namespace tausynth::roads::internal {
std::mutex& FftwPlannerMutex();
}  // namespace tausynth::roads::internal
