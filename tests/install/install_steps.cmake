# The steps the install tests share (included by install_test.cmake and
# subdirectory/subdirectory_test.cmake): run a command or fail with its output,
# and check a compile command carries the flags bit-exactness needs.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()
function(expect_flags what text)
  foreach(flag -ffp-contract=off -DEIGEN_DONT_VECTORIZE -DEIGEN_MPL2_ONLY)
    string(FIND "${text}" "${flag}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${what} lacks ${flag}:\n${text}")
    endif()
  endforeach()
  message(STATUS "${what}: -ffp-contract=off -DEIGEN_DONT_VECTORIZE -DEIGEN_MPL2_ONLY present")
endfunction()
