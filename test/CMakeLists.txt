# One gtest executable per *_test.cc, mirroring the library folders.
find_package(GTest REQUIRED)
include(GoogleTest)

function(tausynth_add_tests folder)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  foreach(_t ${_tests})
    get_filename_component(_name ${_t} NAME_WE)
    set(_exe ${folder}_${_name})
    add_executable(${_exe} ${_t})
    target_link_libraries(${_exe} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    # White-box tests of synth's private parts (backends, modelling) include them from synth/src.
    target_include_directories(${_exe} PRIVATE ${PROJECT_SOURCE_DIR}/synth/src)
    target_compile_definitions(${_exe} PRIVATE
      TAUSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TAUSYNTH_BINARY="$<TARGET_FILE:tausynth>")
    gtest_discover_tests(${_exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endforeach()
endfunction()

# sim tests link sim (and roads) only: the validator is tested without the synthesizer.
tausynth_add_tests(roads tausynth::roads)
tausynth_add_tests(sim tausynth::sim)
# synth tests take the published gains from sim (sim::PaperControllerI); the library does not.
tausynth_add_tests(synth tausynth::synth tausynth::sim)
tausynth_add_tests(cli tausynth_cli_core)

if(TAUSYNTH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
  foreach(_b ${_benches})
    get_filename_component(_name ${_b} NAME_WE)
    add_executable(${_name} ${_b})
    target_link_libraries(${_name} PRIVATE tausynth_cli_core benchmark::benchmark)
    target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/synth/src)
    target_compile_definitions(${_name} PRIVATE TAUSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# The installable package: install into a scratch prefix, then configure, build and run a
# downstream project against it.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600)

# A real Slurm: a single-node cluster on localhost (munged, slurmctld, slurmd in a temporary
# folder), a 3-shard sweep through scripts/sweep_slurm.sh, merged, checked and compared with one
# process; then GNU parallel. Fails (never skips) when Slurm cannot start.
add_test(NAME cluster_sweep_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/sweep_slurm_test.sh $<TARGET_FILE:tausynth> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_sweep_slurm PROPERTIES LABELS cluster TIMEOUT 900)

# The CI examples of data/examples/ci/: YAML structure (PyYAML), shell syntax, and their gate run
# against this build. Debian's python3 has the python3-yaml that scripts/setup installs; an
# interpreter earlier on PATH may not.
if(EXISTS /usr/bin/python3)
  set(_tausynth_python3 /usr/bin/python3)
else()
  set(_tausynth_python3 python3)
endif()
add_test(NAME ci_examples
  COMMAND ${_tausynth_python3} ${CMAKE_CURRENT_SOURCE_DIR}/ci/ci_examples_test.py $<TARGET_FILE:tausynth> ${PROJECT_SOURCE_DIR})
set_tests_properties(ci_examples PROPERTIES TIMEOUT 300)

# The vehicle example plants of data/examples/ are what scripts/make_vehicle_plants.py writes
# (numpy: Debian's python3-numpy, in scripts/setup).
add_test(NAME vehicle_plants_up_to_date
  COMMAND ${_tausynth_python3} ${PROJECT_SOURCE_DIR}/scripts/make_vehicle_plants.py --check)
set_tests_properties(vehicle_plants_up_to_date PROPERTIES TIMEOUT 60)

# The Python module's tests (test/python/test_*.py, pytest from Debian's python3-pytest), one ctest
# per test function (python_<file>.<function>), against the package in build/python and this
# build's `tausynth` (for the comparisons with the command line).
if(TAUSYNTH_BUILD_PYTHON)
  file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(_t ${_py_tests})
    get_filename_component(_name ${_t} NAME_WE)
    file(STRINGS ${_t} _defs REGEX "^def test_[A-Za-z0-9_]+\\(")
    foreach(_d ${_defs})
      string(REGEX REPLACE "^def (test_[A-Za-z0-9_]+)\\(.*" "\\1" _fn "${_d}")
      add_test(NAME python_${_name}.${_fn}
        COMMAND ${_tausynth_python3} -m pytest -q -p no:cacheprovider ${_t}::${_fn})
      set_tests_properties(python_${_name}.${_fn} PROPERTIES TIMEOUT 300 LABELS python
        ENVIRONMENT "PYTHONPATH=${TAUSYNTH_PYTHON_DIR};TAUSYNTH_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};TAUSYNTH_BINARY=$<TARGET_FILE:tausynth>;TAUSYNTH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  endforeach()
endif()
