# Script mode: cmake -D NM=... -D LIBS=a;b -P NoHeapScan.cmake
# Fails (FATAL_ERROR) when any library or image names a forbidden symbol.
cmake_minimum_required(VERSION 3.25)
set(forbidden
  malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
  _Znwj _Znaj _Znwm _Znam _ZdlPv _ZdaPv _ZdlPvj _ZdlPvm _ZdaPvj _ZdaPvm
  _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t
  __cxa_throw __cxa_allocate_exception __cxa_begin_catch __cxa_rethrow
  __gxx_personality_v0 _Unwind_Resume __aeabi_unwind_cpp_pr0 __aeabi_unwind_cpp_pr1
  printf puts fprintf sprintf snprintf)
if(NOT NM)
  message(FATAL_ERROR "NoHeapScan: no nm given (NM)")
endif()
set(bad "")
foreach(lib IN LISTS LIBS)
  execute_process(COMMAND ${NM} ${lib} OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "NoHeapScan: ${NM} failed on ${lib}: ${err}")
  endif()
  string(REPLACE "\n" ";" lines "${out}")
  foreach(line IN LISTS lines)
    string(REGEX MATCH "[^ ]+$" sym "${line}")
    if(sym IN_LIST forbidden)
      list(APPEND bad "${lib}: ${sym}")
    endif()
  endforeach()
endforeach()
if(bad)
  list(REMOVE_DUPLICATES bad)
  string(REPLACE ";" "\n  " bad_text "${bad}")
  message(FATAL_ERROR "Core code links forbidden symbols (heap, exceptions, stdio):\n  ${bad_text}")
endif()
list(LENGTH LIBS n)
message(STATUS "no heap, exception or stdio symbols in ${n} core file(s)")
