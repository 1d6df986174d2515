namespace tausynth::cli { int cli_anchor = 0; }
