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
# A directory given as the scenario: refused by name, nothing written.
execute_process(COMMAND ${SIM_HOST} run ${WORK} --out ${out}
  RESULT_VARIABLE status ERROR_VARIABLE stderr)
if(NOT status EQUAL 2 OR NOT stderr STREQUAL "sim_host run: ${WORK}: is a directory, not a scenario file\n" OR EXISTS ${out})
  message(FATAL_ERROR "directory as scenario: status ${status}, stderr ${stderr}")
endif()
# A stiffness the plant step cannot integrate: the limit and its derivation.
file(WRITE ${scenario} "controller: {strategy: default}\nobstacles:\n  - {type: bungee, x: 0.6, stiffness: 1e8}\n")
execute_process(COMMAND ${SIM_HOST} run ${scenario} --out ${out}
  RESULT_VARIABLE status ERROR_VARIABLE stderr)
if(NOT status EQUAL 2 OR NOT stderr MATCHES "bad.yaml:3: obstacles\\[0\\]\\.stiffness: 1e\\+08 N/m is above 3\\.48[0-9]*e\\+06 N/m, the stiffest contact the 0\\.333333 ms plant step integrates \\(omega dt <= 1 on the 0\\.387[0-9]* kg lightest contact mass" OR EXISTS ${out})
  message(FATAL_ERROR "stiffness: status ${status}, stderr ${stderr}")
endif()
# An --out that cannot be created (its parent is a file): a clear error naming
# the path and the OS reason, exit status 2, not an internal error.
file(WRITE ${scenario} "controller: {strategy: default}\nsim: {duration: 0.5, course_length: 0.3}\n")
file(WRITE ${WORK}/afile "x")
execute_process(COMMAND ${SIM_HOST} run ${scenario} --out ${WORK}/afile/out
  RESULT_VARIABLE status ERROR_VARIABLE stderr)
if(NOT status EQUAL 2 OR NOT stderr MATCHES "afile: cannot create the directory for --out .*: Not a directory\n$" OR stderr MATCHES "internal error")
  message(FATAL_ERROR "unwritable --out: status ${status}, stderr ${stderr}")
endif()
