/* The C API in C: a board with the Spirit-40 defaults in static storage, 100
 * ticks of a still pose and no planner (as firmware/target/main_board.cpp's
 * stub drivers: the link times out and the board holds in damped hold), one
 * line printed. Exit status 0 when every call succeeded.
 *
 * Cross-built for the Cortex-M4F (examples/c_api/CMakeLists.txt against the
 * installed package, test install.CortexM4FConsumer) it must link no heap:
 * newlib's stdio allocates its buffers, so there the report is compiled out
 * (UNTANGLE_EXAMPLE_NO_STDIO) and the exit status is the whole result. */
#include <stdint.h>
#ifndef UNTANGLE_EXAMPLE_NO_STDIO
#include <stdio.h>
#define REPORT(...) printf(__VA_ARGS__)
#else
#define REPORT(...) ((void)0)
#endif

#include "untangle/untangle.h"

static _Alignas(UNTANGLE_BOARD_STORAGE_ALIGN) unsigned char board_storage[UNTANGLE_BOARD_STORAGE_SIZE];

int main(void) {
  static untangle_board_config cfg;
  untangle_spirit40_planar_defaults(&cfg);
  untangle_status status = UNTANGLE_OK;
  untangle_board* board = untangle_board_init(board_storage, sizeof board_storage, &cfg, &status);
  if (board == NULL) {
    REPORT("untangle_board_init: %s\n", untangle_status_string(status));
    return 1;
  }
  untangle_tick_input in = {0};
  untangle_tick_output out;
  float max_abs_tau = 0.0f;
  for (uint32_t tick = 0; tick < 100; ++tick) {
    in.tick = tick;
    for (int i = 0; i < UNTANGLE_NUM_LEGS; ++i) {
      const int back = i == 1 || i == 3;
      for (int j = 0; j < UNTANGLE_LEG_DOF; ++j) {
        in.joints[i][j].encoder_counts = j == 0 ? (back ? -6259 : 7301) : 14602; /* hip -0.6/0.7, knee 1.4 rad */
        in.joints[i][j].current_counts = 0;
        in.joints[i][j].sample_tick = tick;
      }
    }
    status = untangle_board_step(board, &in, &out);
    if (status != UNTANGLE_OK) {
      REPORT("untangle_board_step: %s\n", untangle_status_string(status));
      return 1;
    }
    for (int i = 0; i < UNTANGLE_NUM_LEGS; ++i)
      for (int j = 0; j < UNTANGLE_LEG_DOF; ++j) {
        const float t = out.tau_command_Nm[i][j] < 0.0f ? -out.tau_command_Nm[i][j] : out.tau_command_Nm[i][j];
        if (t > max_abs_tau) max_abs_tau = t;
      }
  }
  uint8_t frame[UNTANGLE_MAX_STATUS_FRAME];
  const size_t frame_length = untangle_board_status_frame(board, frame, sizeof frame);
  REPORT("untangle C API: ticks=100 board_faults=0x%02lx stuck=%d%d%d%d max_abs_tau=%.3f status_frame=%lu bytes\n",
         (unsigned long)out.board_faults, out.legs[0].stuck, out.legs[1].stuck, out.legs[2].stuck, out.legs[3].stuck,
         (double)max_abs_tau, (unsigned long)frame_length);
  return frame_length > 0 ? 0 : 1;
}
