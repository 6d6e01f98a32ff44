# Runs `sim_host run` on a scenario with a misspelt key and checks: exit
# status 2, one stderr line naming the file, the line and the key, and that
# the output directory was not created.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(scenario ${WORK}/bad.yaml)
file(WRITE ${scenario} "robot: spirit40\ncontroller:\n  strategy: default\ngait:\n  period: 0.54\n  perod: 0.5\n")
set(out ${WORK}/out)
execute_process(COMMAND ${SIM_HOST} run ${scenario} --out ${out}
  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT status EQUAL 2)
  message(FATAL_ERROR "exit status ${status}, expected 2 (stderr: ${stderr})")
endif()
if(NOT stderr MATCHES "bad.yaml:6: gait.perod: unknown key")
  message(FATAL_ERROR "unexpected message: ${stderr}")
endif()
string(REGEX MATCHALL "\n" lines "${stderr}")
list(LENGTH lines n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one error line, got ${n}: ${stderr}")
endif()
if(NOT stdout STREQUAL "")
  message(FATAL_ERROR "printed to stdout on an error: ${stdout}")
endif()
if(EXISTS ${out})
  message(FATAL_ERROR "${out} was created although the scenario was refused")
endif()
# An infeasible gait: the same contract.
file(WRITE ${scenario} "controller: {strategy: default}\ngait: {period: 0.25}\n")
execute_process(COMMAND ${SIM_HOST} run ${scenario} --out ${out}
  RESULT_VARIABLE status ERROR_VARIABLE stderr)
if(NOT status EQUAL 2 OR NOT stderr MATCHES "bad.yaml:2: gait.period: 0.25 s is too short" OR EXISTS ${out})
  message(FATAL_ERROR "infeasible gait: status ${status}, stderr ${stderr}")
endif()
