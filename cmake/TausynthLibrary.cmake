# tausynth_add_library(<name> DEPS <targets...>)
# One library per top-level folder: <name>/include/tausynth/<name>/*.h public (installed),
# <name>/src/**.cc and its headers private (src/ is the private include root: "methods/…").
# Sources are globbed recursively (CONFIGURE_DEPENDS) so that adding a file needs no CMake edit.
function(tausynth_add_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
  add_library(tausynth_${name} ${_src})
  add_library(tausynth::${name} ALIAS tausynth_${name})
  set_target_properties(tausynth_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME tausynth_${name})
  target_include_directories(tausynth_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(tausynth_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(tausynth_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(tausynth_${name} PRIVATE -Wall -Wextra -Wpedantic
    $<$<BOOL:${TAUSYNTH_WARNINGS_AS_ERRORS}>:-Werror>)
  install(TARGETS tausynth_${name} EXPORT tausynthTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
