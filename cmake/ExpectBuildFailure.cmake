# cmake -DBUILD_DIR=... -DTARGET=... -DEXPECT=regex -P ExpectBuildFailure.cmake
# Passes only when building TARGET fails with output matching EXPECT (so an unrelated
# failure cannot pass the test), or, with EXPECT=SUCCESS, when the build succeeds.
execute_process(COMMAND ${CMAKE_COMMAND} --build "${BUILD_DIR}" --target "${TARGET}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(EXPECT STREQUAL "SUCCESS")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "expected ${TARGET} to build, it failed:\n${out}${err}")
  endif()
  return()
endif()
if(rc EQUAL 0)
  message(FATAL_ERROR "expected ${TARGET} to fail to build, it built")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "${TARGET} failed, but not with '${EXPECT}':\n${out}${err}")
endif()
message(STATUS "${TARGET} failed as expected ('${EXPECT}')")
