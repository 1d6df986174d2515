# tausynth::sim: physics, delay-differential simulation, frequency-domain validation.
# It must never depend on synth: the validator stays independent of what it checks.
tausynth_add_library(sim DEPS tausynth::roads Eigen3::Eigen Threads::Threads)
