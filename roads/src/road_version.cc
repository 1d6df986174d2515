// Placeholder translation unit, removed once roads has sources.
namespace tausynth::roads { int road_library_anchor = 0; }
