# cmake -DHELI_HIL=... -DREFERENCE=docs/configuration.md -DOUT=... -P ReferenceCurrent.cmake
# The configuration reference is the program's own account of its keys: regenerated, it must be
# what docs/configuration.md holds (a key added, renamed or given another bound changes it).
execute_process(COMMAND "${HELI_HIL}" config-reference OUTPUT_FILE "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "heli-hil config-reference failed (${rc})")
endif()
file(READ "${OUT}" generated)
file(READ "${REFERENCE}" committed)
if(NOT generated STREQUAL committed)
  execute_process(COMMAND diff -u "${REFERENCE}" "${OUT}" OUTPUT_VARIABLE difference)
  message(FATAL_ERROR "${REFERENCE} is not current:\n${difference}\n"
                      "regenerate it: build/release/heli-hil config-reference > docs/configuration.md")
endif()
message(STATUS "${REFERENCE} is current")
