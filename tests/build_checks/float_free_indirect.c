/* Calls through a function pointer. The pointers come from the literal pool,
   so the check sees every possible target as referenced (reachable): with
   --allow-indirect the integer targets pass, a float target still fails. */
#include <stdint.h>

__attribute__((noinline)) int32_t twice(int32_t x) { return 2 * x; }
__attribute__((noinline)) int32_t thrice(int32_t x) { return 3 * x; }
__attribute__((noinline)) int32_t scaled(int32_t x) { return (int32_t)((float)x * 1.5f); }

typedef int32_t (*op_t)(int32_t);

int32_t control_tick(int32_t x, int sel) {
  op_t op = sel ? twice : thrice;
  __asm__ volatile("" : "+r"(op));  /* keep the call indirect */
  return op(x);
}

int32_t float_tick(int32_t x, int sel) {
  op_t op = sel ? twice : scaled;
  __asm__ volatile("" : "+r"(op));
  return op(x);
}
