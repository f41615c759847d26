# romrl_expect_exit(<exe> <rc> <regex> [args...]): runs exe with args and checks its exit
# code and that its output (stdout + stderr) matches the regex. ROMRL_EXPECT_TIMEOUT (s,
# default 120) bounds the run. include() it to call the function from another script, or run
# it alone:  cmake -DEXE=... -DARGS=a|b -DEXPECT_RC=... -DEXPECT_OUT=... -P expect_exit.cmake
function(romrl_expect_exit exe rc pattern)
  if(NOT ROMRL_EXPECT_TIMEOUT)
    set(ROMRL_EXPECT_TIMEOUT 120)
  endif()
  execute_process(COMMAND ${exe} ${ARGN} RESULT_VARIABLE got OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT ${ROMRL_EXPECT_TIMEOUT})
  if(NOT got EQUAL rc)
    message(FATAL_ERROR "${exe} ${ARGN}: exit status ${got}, expected ${rc}\n${out}${err}")
  endif()
  if(NOT "${out}${err}" MATCHES "${pattern}")
    message(FATAL_ERROR "${exe} ${ARGN}: output does not match '${pattern}':\n${out}${err}")
  endif()
  message(STATUS "exit ${got}: ${err}")
endfunction()

if(DEFINED EXE AND DEFINED EXPECT_RC)
  string(REPLACE "|" ";" _args "${ARGS}")
  romrl_expect_exit("${EXE}" "${EXPECT_RC}" "${EXPECT_OUT}" ${_args})
endif()
