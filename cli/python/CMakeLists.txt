# The Python module `import tausynth` (a front end like the CLI: it calls synth, sim, roads and
# the file contract, tausynth::contract). pybind11 2.10 and numpy from Debian; Debian's
# /usr/bin/python3 when it exists. The package is assembled in ${PROJECT_BINARY_DIR}/python
# (PYTHONPATH=build/python python3 -c "import tausynth") and installed where the system's python3
# finds it.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(TAUSYNTH_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "The importable package's folder")
file(GLOB _py_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(tausynth_python NO_EXTRAS ${_py_src})  # no LTO: minutes of linking for nothing measurable
target_link_libraries(tausynth_python PRIVATE tausynth::contract)
target_compile_options(tausynth_python PRIVATE -Wall -Wextra ${TAUSYNTH_FRONT_END_RELEASE_FLAGS})
set_target_properties(tausynth_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${TAUSYNTH_PYTHON_DIR}/tausynth)

# The pure-Python part of the package, copied next to the extension.
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tausynth/*.py ${CMAKE_CURRENT_SOURCE_DIR}/tausynth/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/tausynth/py.typed)
foreach(_f ${_py_files})
  get_filename_component(_n ${_f} NAME)
  configure_file(${_f} ${TAUSYNTH_PYTHON_DIR}/tausynth/${_n} COPYONLY)
endforeach()

# Debian's python3 looks in /usr/lib/python3/dist-packages for the system's packages and in
# <prefix>/lib/python3.X/dist-packages for /usr/local and other prefixes.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_py_dest_default lib/python3/dist-packages)
else()
  set(_py_dest_default lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(TAUSYNTH_PYTHON_INSTALL_DIR ${_py_dest_default} CACHE STRING "Where `cmake --install` puts the tausynth package (relative to the prefix)")
install(TARGETS tausynth_python LIBRARY DESTINATION ${TAUSYNTH_PYTHON_INSTALL_DIR}/tausynth)
install(FILES ${_py_files} DESTINATION ${TAUSYNTH_PYTHON_INSTALL_DIR}/tausynth)
