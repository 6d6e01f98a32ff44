# Script mode: proves the no-heap scan (cmake/NoHeapScan.cmake) works, by
# cross-compiling one object that allocates, one that calls libm and one that
# does neither.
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
# The images' scan (NO_LIBM, firmware/target): libm calls are forbidden too,
# by name and, with LIBM_ARCHIVE, as every function the multilib's libm.a
# defines. A hard-float M4F object calling sinf and sqrt must fail (with and
# without the archive), the clean object must pass; without NO_LIBM (the core
# libraries' scan) the libm object passes.
execute_process(COMMAND ${CROSS_CXX} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 -fno-exceptions
                        -c ${SRC}/uses_libm.cpp -o ${WORK}/uses_libm.o
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cross compile of uses_libm.cpp failed: ${err}")
endif()
execute_process(COMMAND ${CROSS_CXX} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -print-file-name=libm.a
                OUTPUT_VARIABLE libm OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT IS_ABSOLUTE "${libm}" OR NOT EXISTS "${libm}")
  message(FATAL_ERROR "the cross compiler names no libm.a (${libm})")
endif()
foreach(archive "" "${libm}")
  execute_process(COMMAND ${CMAKE_COMMAND} -D NM=${CROSS_NM} -D LIBS=${WORK}/uses_libm.o -D NO_LIBM=ON
                          -DLIBM_ARCHIVE=${archive} -P ${SCAN}
                  RESULT_VARIABLE scan_rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(scan_rc EQUAL 0)
    message(FATAL_ERROR "the image scan accepted an object that calls sinf and sqrt (LIBM_ARCHIVE '${archive}')")
  endif()
  if(NOT "${out}${err}" MATCHES "sinf" OR NOT "${out}${err}" MATCHES "sqrt")
    message(FATAL_ERROR "the image scan's message does not name sinf and sqrt: ${out}${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -D NM=${CROSS_NM} -D LIBS=${WORK}/clean.o -D NO_LIBM=ON
                          -DLIBM_ARCHIVE=${archive} -P ${SCAN}
                  RESULT_VARIABLE scan_rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT scan_rc EQUAL 0)
    message(FATAL_ERROR "the image scan rejected a clean object: ${out}${err}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -D NM=${CROSS_NM} -D LIBS=${WORK}/uses_libm.o -P ${SCAN}
                RESULT_VARIABLE scan_rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT scan_rc EQUAL 0)
  message(FATAL_ERROR "the library scan (no NO_LIBM) rejected an object that only calls libm: ${out}${err}")
endif()
message(STATUS "no-heap scan: rejects malloc/new, and with NO_LIBM sinf/sqrt; accepts clean code")
