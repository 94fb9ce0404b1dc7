# cmake -DHELI_HIL=... -DSCENARIO=... -DOUT=... [-DDURATION_S=20] -P RenderIdentity.cmake
#
# Runs a scenario with its fields drawn as the vision sensor asks for them (the default) and
# whole (--render full), and fails unless telemetry.csv, features.csv, events.csv and
# metrics.json are byte-identical. The runs' own verdicts do not matter here (exit 0 or 1):
# the scenario.* tests judge them.
foreach(mode IN ITEMS windowed full)
  set(args run "${SCENARIO}" --quiet --render ${mode} --out "${OUT}/${mode}")
  if(DEFINED DURATION_S)
    list(APPEND args --set duration_s=${DURATION_S})
  endif()
  execute_process(COMMAND "${HELI_HIL}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)
    message(FATAL_ERROR "heli-hil ${args} exited ${rc}:\n${out}\n${err}")
  endif()
endforeach()
foreach(file IN ITEMS telemetry.csv features.csv events.csv metrics.json)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUT}/windowed/${file}" "${OUT}/full/${file}"
                  RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${SCENARIO}: ${file} differs between --render windowed and --render full")
  endif()
endforeach()
message(STATUS "${SCENARIO}: windowed and full byte-identical")
