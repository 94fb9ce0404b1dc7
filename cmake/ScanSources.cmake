# cmake -DSOURCE_DIR=... -P ScanSources.cmake
# Source rules that the compiler cannot check:
#  - the on-board stages (vision, control) include nothing of world, sim, scenes, hil or the truth,
#    not even by a relative path;
#  - simulation code uses none of the banned sources of nondeterminism (STYLE.md).
set(problems "")
file(GLOB onboard "${SOURCE_DIR}/vision/*" "${SOURCE_DIR}/control/*")
foreach(f IN LISTS onboard)
  file(STRINGS "${f}" includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS includes)
    if(line MATCHES "\\.\\./|\"(world|sim|scenes|hil)/|truth\\.h")
      string(APPEND problems "${f}: on-board code includes '${line}'\n")
    endif()
  endforeach()
endforeach()
file(GLOB_RECURSE simulation "${SOURCE_DIR}/core/*" "${SOURCE_DIR}/world/*" "${SOURCE_DIR}/sim/*" "${SOURCE_DIR}/scenes/*"
     "${SOURCE_DIR}/vision/*" "${SOURCE_DIR}/control/*")
foreach(f IN LISTS simulation)
  if(NOT f MATCHES "\\.(h|cpp)$")
    continue()
  endif()
  file(STRINGS "${f}" lines)
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "//.*$" "" line "${line}")  # comments may name what is banned
    if(line MATCHES "(^|[^_a-zA-Z:])rand\\(|random_device|::Random\\(|theRNG|system_clock|steady_clock|high_resolution_clock|[^a-z_]time\\(nullptr|normal_distribution")
      string(APPEND problems "${f}: banned in simulation code: '${line}'\n")
    endif()
  endforeach()
endforeach()
if(problems)
  message(FATAL_ERROR "${problems}")
endif()
message(STATUS "source rules hold")
