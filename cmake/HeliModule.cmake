# heli_module(NAME SEES modules... [ONBOARD] LINKS targets...)
#
# One static library per folder. Its include root is a folder of the build tree holding
# links to just the modules it may see, so `#include "sim/plant.h"` does not even resolve in
# a module that may not use sim. ONBOARD modules are compiled with HELI_ONBOARD, which makes
# core/truth.h an error.

function(heli_sees target)
  set(root "${CMAKE_BINARY_DIR}/include_roots/${target}")
  file(MAKE_DIRECTORY "${root}")
  foreach(module IN LISTS ARGN)
    if(NOT EXISTS "${root}/${module}")
      file(CREATE_LINK "${CMAKE_SOURCE_DIR}/${module}" "${root}/${module}" SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(${target} PRIVATE "${root}")
endfunction()

# The warnings every target of the project is built with (CI makes them errors:
# CMAKE_COMPILE_WARNING_AS_ERROR in the presets).
function(heli_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

function(heli_module name)
  cmake_parse_arguments(ARG "ONBOARD" "" "SEES;LINKS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${name}/*.cpp")
  list(FILTER sources EXCLUDE REGEX ".*/main\\.cpp$")
  if(NOT sources)  # a module still being written: keep the tree configurable
    set(sources "${CMAKE_BINARY_DIR}/empty_${name}.cpp")
    file(WRITE "${sources}" "// no sources yet\n")
  endif()
  add_library(heli_${name} STATIC ${sources})
  target_link_libraries(heli_${name} PUBLIC ${ARG_LINKS})
  heli_sees(heli_${name} ${ARG_SEES})
  heli_warnings(heli_${name})
  if(ARG_ONBOARD)
    target_compile_definitions(heli_${name} PRIVATE HELI_ONBOARD)
  endif()
  set_property(TARGET heli_${name} PROPERTY HELI_SEES ${ARG_SEES})
endfunction()

# heli_probe(NAME MODULE SOURCE): an object library compiled exactly as MODULE's own sources
# (same include root, same definitions), built only on demand by the boundary tests.
function(heli_probe name module source)
  add_library(${name} OBJECT EXCLUDE_FROM_ALL "${source}")
  get_target_property(sees heli_${module} HELI_SEES)
  heli_sees(${name} ${sees})
  get_target_property(defs heli_${module} COMPILE_DEFINITIONS)
  if(defs)
    target_compile_definitions(${name} PRIVATE ${defs})
  endif()
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
endfunction()
