# Script mode: cmake -D NM=... -D LIBS=a;b [-D NO_LIBM=ON [-D LIBM_ARCHIVE=libm.a]] -P NoHeapScan.cmake
# Fails (FATAL_ERROR) when any library or image names a forbidden symbol:
# the heap, operator new/delete, the exception runtime, the unwinder, stdio.
# With NO_LIBM (the linked images: the core carries its own sin/cos, exp,
# atan2 and sqrt, so no libm function may be in an image) also every C99
# <math.h> function in its float, double and long double forms, and, with
# LIBM_ARCHIVE, every function the multilib's libm.a defines.
cmake_minimum_required(VERSION 3.25)
set(forbidden
  malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
  _Znwj _Znaj _Znwm _Znam _ZdlPv _ZdaPv _ZdlPvj _ZdlPvm _ZdaPvj _ZdaPvm
  _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t
  __cxa_throw __cxa_allocate_exception __cxa_begin_catch __cxa_rethrow
  __gxx_personality_v0 _Unwind_Resume __aeabi_unwind_cpp_pr0 __aeabi_unwind_cpp_pr1
  printf puts fprintf sprintf snprintf)
set(what "heap, exception or stdio")
if(NO_LIBM)
  set(math_functions
    sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh sincos
    exp exp2 expm1 log log2 log10 log1p logb pow sqrt cbrt hypot
    fmod remainder remquo floor ceil trunc round lround llround rint lrint llrint nearbyint
    modf frexp ldexp scalbn fma fmin fmax fdim copysign nextafter erf erfc tgamma lgamma)
  foreach(f IN LISTS math_functions)
    list(APPEND forbidden ${f} ${f}f ${f}l)
  endforeach()
  if(LIBM_ARCHIVE)
    execute_process(COMMAND ${NM} --defined-only ${LIBM_ARCHIVE} OUTPUT_VARIABLE libm_out RESULT_VARIABLE rc
                    ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "NoHeapScan: ${NM} failed on ${LIBM_ARCHIVE}: ${err}")
    endif()
    string(REGEX MATCHALL "[0-9a-f]+ [TW] [^\n]+" libm_defs "${libm_out}")
    foreach(d IN LISTS libm_defs)
      string(REGEX REPLACE "^[0-9a-f]+ [TW] " "" s "${d}")
      list(APPEND forbidden ${s})
    endforeach()
  endif()
  list(REMOVE_DUPLICATES forbidden)
  set(what "heap, exception, stdio or libm")
endif()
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
  message(FATAL_ERROR "Core code links forbidden symbols (${what}):\n  ${bad_text}")
endif()
list(LENGTH LIBS n)
message(STATUS "no ${what} symbols in ${n} core file(s)")
