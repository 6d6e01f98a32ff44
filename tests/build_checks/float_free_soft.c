/* Deliberately breaks the fixed-point rule: float math on an FPU-less core.
   Built for the Cortex-M3 (soft-float) the check must name the helpers
   (__aeabi_fmul, __aeabi_fadd, ...) and sqrtf reached control_tick -> scale;
   built for the Cortex-M4F it must name the FP instructions instead. */
#include <math.h>

__attribute__((noinline)) float scale(float x, float k) { return x * k + 0.5f; }

__attribute__((noinline)) float root_of(float x) { return sqrtf(x); }

float control_tick(float x, int n) { return scale(x, 3.0f) + root_of((float)n); }
