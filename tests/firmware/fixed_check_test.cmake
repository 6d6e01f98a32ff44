# Script mode: untangle_fixed_check (Q20 against double) on a simulator recording.
#   cmake -D SIM_HOST=sim_host -D CHECK=untangle_fixed_check -D SCENARIO=file -D WORK=dir -P fixed_check_test.cmake
# Passes when the check exits 0 with a PASS line, fails with the check's
# output otherwise; a bad file must give exit 2 naming the file.
cmake_minimum_required(VERSION 3.25)
foreach(v SIM_HOST CHECK SCENARIO WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "fixed_check_test: ${v} not given")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND ${SIM_HOST} run ${SCENARIO} --record --log none --out ${WORK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: sim_host run --record failed (${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${CHECK} ${WORK}/trial_0.replay RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "PASS")
  message(FATAL_ERROR "FAIL: untangle_fixed_check exit ${rc}")
endif()
file(WRITE "${WORK}/garbage.replay" "not a replay file")
execute_process(COMMAND ${CHECK} ${WORK}/garbage.replay RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "garbage.replay: bad header")
  message(FATAL_ERROR "FAIL: a bad file gave exit ${rc}: ${out}${err}")
endif()
message(STATUS "PASS")
