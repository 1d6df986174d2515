#include "app.h"

int main(int argc, char** argv) { return tausynth::cli::RunApp(argc, argv); }
