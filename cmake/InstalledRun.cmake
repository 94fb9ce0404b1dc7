# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... [-DCHECK_PATHS=OFF] -P InstalledRun.cmake
#
# Installs the build into a prefix, moves the prefix elsewhere (an installed copy depends on no
# path of the build, the sources or the prefix it was installed to), and runs the installed
# hover from an unrelated working directory with HELI_DATA_DIR unset: it must pass its criteria.
# The installed programs must not hold the source tree's path either (their debug information
# aside).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${WORK}/prefix"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${out}\n${err}")
endif()
file(RENAME "${WORK}/prefix" "${WORK}/moved")
set(prefix "${WORK}/moved")
foreach(program heli-hil heli-hil-onboard)
  if(NOT EXISTS "${prefix}/bin/${program}")
    message(FATAL_ERROR "${program} is not installed in bin/")
  endif()
  # What the program holds, its debug information aside (a RelWithDebInfo build names its
  # sources there, for a debugger): strip's copy. A sanitized build's instrumentation names
  # them too, for its reports (CHECK_PATHS OFF there).
  set(source_paths "")
  if(NOT CHECK_PATHS STREQUAL "OFF")
    execute_process(COMMAND strip -o "${WORK}/${program}.stripped" "${prefix}/bin/${program}" RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "strip ${program} failed (${rc})")
    endif()
    file(STRINGS "${WORK}/${program}.stripped" source_paths REGEX "${SOURCE_DIR}")
  endif()
  if(source_paths)
    message(FATAL_ERROR "${program} holds the source tree's path: ${source_paths}")
  endif()
endforeach()
foreach(file hil/defaults.yaml sim/bo105.yaml scenes/camera.yaml scenes/grass.yaml scenes/images/test_pattern.png
             vision/vision.yaml control/control.yaml scenarios/hover.yaml scenarios/full/hover_10min.yaml
             campaigns/figure5_dispersed.yaml analysis/reference/helisim_bo105.json)
  if(NOT EXISTS "${prefix}/share/heli-hil/${file}")
    message(FATAL_ERROR "share/heli-hil/${file} is not installed")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=HELI_DATA_DIR
                        "${prefix}/bin/heli-hil" run "${prefix}/share/heli-hil/scenarios/hover.yaml" --quiet --out run
                WORKING_DIRECTORY "${WORK}/elsewhere" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed heli-hil run of hover.yaml exited ${rc}:\n${out}\n${err}")
endif()
if(NOT EXISTS "${WORK}/elsewhere/run/metrics.json")
  message(FATAL_ERROR "the installed run wrote no run folder in its working directory")
endif()
# The on-board program beside it is the installed one: the link's lockstep run finds it there.
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=HELI_DATA_DIR
                        "${prefix}/bin/heli-hil" run "${prefix}/share/heli-hil/scenarios/hover.yaml" --quiet
                        --onboard lockstep --set duration_s=5 --set "criteria=[]" --out run_link
                WORKING_DIRECTORY "${WORK}/elsewhere" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed heli-hil with heli-hil-onboard behind the link exited ${rc}:\n${out}\n${err}")
endif()
file(REMOVE_RECURSE "${WORK}")
message(STATUS "installed, moved and run from elsewhere: pass")
