# Flags for motor-board (core) code. The core is C++17 without exceptions or
# RTTI and is compiled with every conversion warning as an error; third-party
# headers (Eigen, CppUTest) come in as SYSTEM includes so they are exempt.
function(untangle_core_flags target)
  target_compile_options(${target} PRIVATE
    -fno-exceptions -fno-rtti
    -Wall -Wextra -Werror -Wdouble-promotion -Wconversion
    -Wshadow -Wcast-align -Wnull-dereference)
  # The core never touches errno-setting libm entry points; say so to the
  # compiler so a stray call would at least not hide behind errno handling.
  target_compile_options(${target} PRIVATE -fno-math-errno)
endfunction()

# Warnings (not the no-exception rule) for host-only code: sim_host, tests.
function(untangle_host_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wdouble-promotion -Wshadow)
endfunction()
