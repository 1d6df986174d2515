cmake_minimum_required(VERSION 3.20)
project(tausynth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TAUSYNTH_BUILD_TESTS "Build the gtest suites" ON)
option(TAUSYNTH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TAUSYNTH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

# The user's four packages (DESIGN.md, "CMake").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Threads REQUIRED)
# Optional SDP solvers behind synth's backend interface (--solver csdp | dsdp | sdpa): each
# found or not, reported; a build without one refuses that choice with a clear message.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h)
find_library(CSDP_LIBRARY sdp)
find_path(DSDP_INCLUDE_DIR dsdp/dsdp5.h)
find_library(DSDP_LIBRARY dsdp)
find_path(SDPA_INCLUDE_DIR sdpa_call.h)
find_library(SDPA_LIBRARY sdpa)
find_library(SDPA_MUMPS_LIBRARY NAMES dmumps_seq dmumps)
find_library(SDPA_MUMPS_COMMON_LIBRARY NAMES mumps_common_seq mumps_common)
find_library(SDPA_MPISEQ_LIBRARY NAMES mpiseq_seq mpiseq)
find_package(LAPACK)
set(TAUSYNTH_HAVE_CSDP OFF)
set(TAUSYNTH_HAVE_DSDP OFF)
set(TAUSYNTH_HAVE_SDPA OFF)
if(CSDP_INCLUDE_DIR AND CSDP_LIBRARY)
  set(TAUSYNTH_HAVE_CSDP ON)
endif()
if(DSDP_INCLUDE_DIR AND DSDP_LIBRARY AND LAPACK_FOUND)
  set(TAUSYNTH_HAVE_DSDP ON)
endif()
if(SDPA_INCLUDE_DIR AND SDPA_LIBRARY AND SDPA_MUMPS_LIBRARY AND LAPACK_FOUND)
  set(TAUSYNTH_HAVE_SDPA ON)
endif()
message(STATUS "SDP backends: csdp ${TAUSYNTH_HAVE_CSDP} (libsdp-dev), dsdp ${TAUSYNTH_HAVE_DSDP} (libdsdp-dev), "
               "sdpa ${TAUSYNTH_HAVE_SDPA} (libsdpa-dev)")
# Around them: config, output and command line.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

include(GNUInstallDirs)
include(cmake/TausynthLibrary.cmake)

# Versions of the backends, baked in so that every JSON result can name them.
set(TAUSYNTH_IPOPT_VERSION "${IPOPT_VERSION}")
set(TAUSYNTH_NLOPT_VERSION "${NLopt_VERSION}")
set(TAUSYNTH_CERES_VERSION "${Ceres_VERSION}")
set(TAUSYNTH_EIGEN_VERSION "${Eigen3_VERSION}")
set(TAUSYNTH_FFTW_VERSION "${FFTW3_VERSION}")

add_subdirectory(roads)
add_subdirectory(sim)
add_subdirectory(synth)
add_subdirectory(cli)

if(TAUSYNTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# Installable package config: find_package(tausynth) gives tausynth::synth, ::sim, ::roads.
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)
install(EXPORT tausynthTargets NAMESPACE tausynth:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tausynth)
configure_package_config_file(cmake/tausynthConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tausynthConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tausynth)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tausynthConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tausynthConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tausynthConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tausynth)
