# A downstream project that uses an installed tausynth through find_package.
cmake_minimum_required(VERSION 3.20)
project(tausynth_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(tausynth REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE tausynth::sim tausynth::synth tausynth::roads)
