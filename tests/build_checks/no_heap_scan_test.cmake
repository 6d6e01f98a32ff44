# Script mode: proves the no-heap scan (cmake/NoHeapScan.cmake) works, by
# cross-compiling one object that allocates and one that does not.
#   cmake -D SRC=<dir> -D SCAN=<NoHeapScan.cmake> -D WORK=<dir> -P no_heap_scan_test.cmake
# A check that cannot run fails: a missing cross compiler is an error.
cmake_minimum_required(VERSION 3.25)
find_program(CROSS_CXX arm-none-eabi-g++)
find_program(CROSS_NM arm-none-eabi-nm)
if(NOT CROSS_CXX OR NOT CROSS_NM)
  message(FATAL_ERROR "arm-none-eabi-g++ / arm-none-eabi-nm not found: run `make deps`")
endif()
file(MAKE_DIRECTORY ${WORK})
foreach(name uses_heap clean)
  execute_process(COMMAND ${CROSS_CXX} -mcpu=cortex-m4 -mthumb -O2 -fno-exceptions -c ${SRC}/${name}.cpp -o ${WORK}/${name}.o
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cross compile of ${name}.cpp failed: ${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -D NM=${CROSS_NM} -D LIBS=${WORK}/${name}.o -P ${SCAN}
                  RESULT_VARIABLE scan_rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(scan_${name} ${scan_rc})
  set(msg_${name} "${out}${err}")
endforeach()
if(scan_uses_heap EQUAL 0)
  message(FATAL_ERROR "the scan accepted an object that calls malloc and operator new")
endif()
if(NOT msg_uses_heap MATCHES "malloc" OR NOT msg_uses_heap MATCHES "_Znwj")
  message(FATAL_ERROR "the scan's message does not name malloc and operator new: ${msg_uses_heap}")
endif()
if(NOT scan_clean EQUAL 0)
  message(FATAL_ERROR "the scan rejected a clean object: ${msg_clean}")
endif()
message(STATUS "no-heap scan: rejects malloc/new, accepts clean code")
