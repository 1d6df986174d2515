# The tausynth executable: config parsing, subcommands, JSON/CSV output.
file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(FILTER _cli_src EXCLUDE REGEX ".*/main\\.cc$")
# Everything but main() is a library so that the CLI tests can call it in-process.
add_library(tausynth_cli_core STATIC ${_cli_src})
target_include_directories(tausynth_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tausynth_cli_core PUBLIC tausynth::synth tausynth::sim tausynth::roads
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
target_compile_definitions(tausynth_cli_core PUBLIC
  TAUSYNTH_VERSION="${PROJECT_VERSION}"
  TAUSYNTH_IPOPT_VERSION="${TAUSYNTH_IPOPT_VERSION}"
  TAUSYNTH_NLOPT_VERSION="${TAUSYNTH_NLOPT_VERSION}"
  TAUSYNTH_CERES_VERSION="${TAUSYNTH_CERES_VERSION}"
  TAUSYNTH_EIGEN_VERSION="${TAUSYNTH_EIGEN_VERSION}"
  TAUSYNTH_FFTW_VERSION="${TAUSYNTH_FFTW_VERSION}"
  TAUSYNTH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(tausynth_cli_core PRIVATE -Wall -Wextra)
add_executable(tausynth ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cc)
target_link_libraries(tausynth PRIVATE tausynth_cli_core)
install(TARGETS tausynth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
