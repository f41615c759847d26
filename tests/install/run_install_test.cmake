# Script mode: install to a prefix, MOVE the installed tree elsewhere (the package must
# find its data relative to itself), then configure, build and run the consumers against
# the moved tree with find_package(romrl CONFIG REQUIRED). Any failing step fails the test.
file(REMOVE_RECURSE "${WORK_DIR}")
set(staged "${WORK_DIR}/staged")
set(prefix "${WORK_DIR}/moved/opt-romrl")
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
step(${CMAKE_COMMAND} --install "${ROMRL_BINARY_DIR}" --prefix "${staged}")
file(MAKE_DIRECTORY "${WORK_DIR}/moved")
file(RENAME "${staged}" "${prefix}")
step(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
step(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
step("${WORK_DIR}/build/romrl_consumer")
if(SIM_CONSUMER)
  # Without ROMRL_DATA_DIR in the environment: the URDF must come from the moved tree.
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=ROMRL_DATA_DIR "${WORK_DIR}/build/romrl_sim_consumer"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0 OR NOT out MATCHES "moved/opt-romrl/share/romrl/cassie/cassie.urdf")
    message(FATAL_ERROR "the Simbody consumer did not load the moved package's URDF (exit ${rc}):\n${out}${err}")
  endif()
endif()
