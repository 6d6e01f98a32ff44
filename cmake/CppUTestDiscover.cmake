# Script mode, run after a CppUTest executable is built:
#   cmake -D EXE=path -D OUT=file -D PREFIX=name -P CppUTestDiscover.cmake
# Asks the executable for its groups (-lg) and writes one CTest test per group,
# so `ctest -N` lists the suites group by group.
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${EXE} -lg OUTPUT_VARIABLE groups RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} -lg failed (${rc})")
endif()
string(STRIP "${groups}" groups)
separate_arguments(groups UNIX_COMMAND "${groups}")
list(SORT groups)
set(text "# generated from ${EXE} -lg\n")
foreach(g IN LISTS groups)
  string(APPEND text "add_test(\"${PREFIX}.${g}\" \"${EXE}\" -sg \"${g}\")\n")
endforeach()
file(WRITE "${OUT}" "${text}")
