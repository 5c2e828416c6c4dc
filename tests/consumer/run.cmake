# Builds and runs tests/consumer against vigil, either installed (find_package) or as a
# subdirectory. Invoked by CTest with -DVIGIL_SOURCE -DWORK -DMODE -DCXX, and for find_package
# optionally -DCOMPONENTS="io;eigen" (required components) and -DEXPECT_FAILURE=<regex>: then the
# consumer's configure step must fail with a message matching it (a missing or unknown component),
# and -DCONSUMER_ARGS=... passes extra arguments to that configure step.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
if(MODE STREQUAL "find_package")
  run(${CMAKE_COMMAND} -S "${VIGIL_SOURCE}" -B "${WORK}/vigil" -DCMAKE_CXX_COMPILER=${CXX}
      -DVIGIL_TESTS=OFF -DVIGIL_EXAMPLES=OFF -DVIGIL_TOOLS=OFF -DCMAKE_INSTALL_PREFIX=${WORK}/prefix)
  run(${CMAKE_COMMAND} --install "${WORK}/vigil")
  set(configure ${CMAKE_COMMAND} -S "${VIGIL_SOURCE}/tests/consumer" -B "${WORK}/build" -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${WORK}/prefix -DVIGIL_CONSUMER_MODE=find_package "-DVIGIL_CONSUMER_COMPONENTS=${COMPONENTS}"
      ${CONSUMER_ARGS})
  if(DEFINED EXPECT_FAILURE)
    execute_process(COMMAND ${configure} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "${EXPECT_FAILURE}")
      message(FATAL_ERROR "expected the configure step to fail with '${EXPECT_FAILURE}', got (${rc}):\n${out}\n${err}")
    endif()
    message(STATUS "consumer (${MODE}, components ${COMPONENTS}) failed as expected")
    return()
  endif()
  run(${configure})
else()
  run(${CMAKE_COMMAND} -S "${VIGIL_SOURCE}/tests/consumer" -B "${WORK}/build" -DCMAKE_CXX_COMPILER=${CXX}
      -DVIGIL_CONSUMER_MODE=add_subdirectory -DVIGIL_SOURCE=${VIGIL_SOURCE})
endif()
run(${CMAKE_COMMAND} --build "${WORK}/build")
run("${WORK}/build/consumer")
# the engines compiled once must give what the header-only build gives
foreach(program engines_header_only engines_compiled)
  execute_process(COMMAND "${WORK}/build/${program}" RESULT_VARIABLE rc OUTPUT_VARIABLE ${program})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${program} failed (${rc}):\n${${program}}")
  endif()
endforeach()
if(NOT engines_header_only STREQUAL engines_compiled)
  message(FATAL_ERROR "vigil::compiled differs from header-only:\n${engines_compiled}\nvs\n${engines_header_only}")
endif()
string(SUBSTRING "${engines_compiled}" 0 160 start)
message(STATUS "consumer (${MODE}) built and ran; engines header-only = compiled: ${start}...")
