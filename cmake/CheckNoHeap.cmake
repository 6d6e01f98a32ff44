# A build step that fails if a core library references the heap, the
# exception runtime or the unwinder (docs/METHOD.md section 8). It inspects the
# undefined symbols of each static library with the cross nm.
function(untangle_check_no_heap)
  set(libs "")
  foreach(t IN LISTS ARGN)
    list(APPEND libs $<TARGET_FILE:${t}>)
  endforeach()
  add_custom_target(check_no_heap ALL
    COMMAND ${CMAKE_COMMAND} -D NM=${CMAKE_NM} "-D LIBS=${libs}"
            -P ${PROJECT_SOURCE_DIR}/cmake/NoHeapScan.cmake
    DEPENDS ${ARGN}
    COMMENT "Checking core libraries for heap, exceptions and unwinder"
    VERBATIM)
endfunction()
