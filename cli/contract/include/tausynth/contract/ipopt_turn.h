#pragma once
/// \file ipopt_turn.h
/// Ipopt, with Debian's MUMPS as its linear solver, is not re-entrant: two solves at once in one
/// process crash (measured: a segfault within a second with `sweep --jobs 2`). Every front end
/// that runs work concurrently (the sweep's threads, Python threads) lets the Ipopt backend's
/// calls take turns on this one mutex; the barrier backend (the default) and the validation run
/// concurrently.

#include <mutex>

namespace tausynth::contract {

/// The process-wide turn of the Ipopt backend's calls.
std::mutex& IpoptMutex();

}  // namespace tausynth::contract
