/* Integer-only code, as the fixed-point loop must be: the check must accept
   it, including libgcc's integer helpers (a 64-bit division calls
   __aeabi_ldivmod) and a tail call. */
#include <stdint.h>

__attribute__((noinline)) int32_t q_mul(int32_t a, int32_t b) { return (int32_t)(((int64_t)a * b) >> 20); }

__attribute__((noinline)) int32_t q_div(int32_t a, int32_t b) {
  return b == 0 ? 0 : (int32_t)(((int64_t)a << 20) / b);
}

__attribute__((noinline)) int32_t saturate(int32_t x) { return x > 1000000 ? 1000000 : (x < -1000000 ? -1000000 : x); }

int32_t control_tick(int32_t a, int32_t b) { return saturate(q_div(q_mul(a, b), b + 1)); }
