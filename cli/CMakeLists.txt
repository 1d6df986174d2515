# The front ends: the file-contract library (tausynth::contract: config, design files, sweep
# lines, claim rules and check, validation policy, conservatism figures, the sweep engine), used by
# the `tausynth` executable and the Python module alike; and the executable itself.
#
# The file contract and the command line read, check and write; the numerical work they start
# runs in roads, sim and synth. In a Release build they are compiled at TAUSYNTH_FRONT_END_OPT
# (default -O1; GCC takes the last -O it is given, so it wins over CMake's -O3): their units are
# JSON, TOML and CLI11 templates, which compile in about half the time at -O1 (design_command.cc:
# 16.2 s of CPU at -O3, 8.4 s at -O1), and they are half the build of `scripts/reproduce`.
set(TAUSYNTH_FRONT_END_OPT "-O1" CACHE STRING "optimisation of the contract and CLI units in Release builds")
set(TAUSYNTH_FRONT_END_RELEASE_FLAGS $<$<CONFIG:Release>:${TAUSYNTH_FRONT_END_OPT}>)
file(GLOB _contract_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/contract/src/*.cc)
add_library(tausynth_contract STATIC ${_contract_src})
add_library(tausynth::contract ALIAS tausynth_contract)
target_include_directories(tausynth_contract PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/contract/include)
target_link_libraries(tausynth_contract PUBLIC tausynth::synth tausynth::sim tausynth::roads
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(tausynth_contract PUBLIC
  TAUSYNTH_VERSION="${PROJECT_VERSION}"
  TAUSYNTH_IPOPT_VERSION="${TAUSYNTH_IPOPT_VERSION}"
  TAUSYNTH_NLOPT_VERSION="${TAUSYNTH_NLOPT_VERSION}"
  TAUSYNTH_CERES_VERSION="${TAUSYNTH_CERES_VERSION}"
  TAUSYNTH_EIGEN_VERSION="${TAUSYNTH_EIGEN_VERSION}"
  TAUSYNTH_FFTW_VERSION="${TAUSYNTH_FFTW_VERSION}"
  TAUSYNTH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(tausynth_contract PRIVATE -Wall -Wextra ${TAUSYNTH_FRONT_END_RELEASE_FLAGS})

# The command line: everything but main() is a library so that the CLI tests can call it in-process.
file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(FILTER _cli_src EXCLUDE REGEX ".*/main\\.cc$")
add_library(tausynth_cli_core STATIC ${_cli_src})
target_include_directories(tausynth_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tausynth_cli_core PUBLIC tausynth::contract CLI11::CLI11)
target_compile_options(tausynth_cli_core PRIVATE -Wall -Wextra ${TAUSYNTH_FRONT_END_RELEASE_FLAGS})
add_executable(tausynth ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cc)
target_compile_options(tausynth PRIVATE ${TAUSYNTH_FRONT_END_RELEASE_FLAGS})
target_link_libraries(tausynth PRIVATE tausynth_cli_core)
install(TARGETS tausynth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plotting script of `tausynth reproduce`: copied next to the executable in the build folder
# and installed in share/tausynth/, the two places the executable looks (figure_plotter.h).
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_figures.py ${CMAKE_CURRENT_BINARY_DIR}/plot_figures.py COPYONLY)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/tausynth)

# The Python module (cli/python/): `import tausynth`.
option(TAUSYNTH_BUILD_PYTHON "Build the Python module (pybind11, numpy)" ON)
if(TAUSYNTH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
