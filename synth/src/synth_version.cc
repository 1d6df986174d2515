// Placeholder translation unit, removed once synth has sources.
namespace tausynth::synth { int synth_library_anchor = 0; }
