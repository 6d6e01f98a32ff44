// The motor board's one per-tick entry, the same on every port: the image's
// fixed-rate loop (firmware/target/main_board.cpp) and the simulator's port
// (sim_host/plant/sim_port.hpp) both call BoardLoop::tick(), so the code that
// runs in a scenario is the code that runs on the board (ArduPilot's SITL
// model: the simulator is one more port under the same flight code).
//
// One tick:
//   1. the port's drivers fill the raw joint samples and hand over the planner
//      bytes that arrived since the last tick;
//   2. the supervisor runs the core (link, sensors, observer, detector,
//      reaction) and its actuator policy (board_supervisor.hpp);
//   3. the saturated torque commands go to the port's motor drivers;
//   4. every `status_every_ticks` ticks, the status frame is encoded and
//      handed to the port's link driver.
//
// Io, the port's drivers, is any class with
//   void read_joints(uint32_t tick, RawJointSample (&joints)[NLegs][Dof]);
//   uint16_t read_planner(uint8_t* bytes, uint16_t capacity);   // bytes written
//   void write_torques(const T (&tau_Nm)[NLegs][Dof]);
//   void send_status(const uint8_t* bytes, std::size_t length);
// (static dispatch: no virtual functions on the board).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/board_supervisor.hpp"
#include "hal/clock.hpp"
#include "hal/link/link_codec.hpp"

namespace untangle {

template <typename Board, typename Io> class BoardLoop {
 public:
  using Input = typename Board::Input;
  using Output = typename Board::Output;

  /// `sub_ticks_per_us`: the clock's sub-ticks per microsecond (for the
  /// status frame's worst tick time); `status_every_ticks` >= 1.
  BoardLoop(Board& board, Io& io, uint32_t status_every_ticks, uint32_t sub_ticks_per_us)
      : board_(board),
        io_(io),
        status_every_(status_every_ticks == 0 ? 1u : status_every_ticks),
        sub_ticks_per_us_(sub_ticks_per_us) {}
  BoardLoop(const BoardLoop&) = delete;
  BoardLoop& operator=(const BoardLoop&) = delete;

  /// One control tick numbered `tick` (the port's clock), with the loop's
  /// timing so far (for the status frame).
  void tick(uint32_t tick, const LoopTiming& timing) {
    input_.tick = tick;
    io_.read_joints(tick, input_.joints);
    input_.planner_byte_count = io_.read_planner(input_.planner_bytes, static_cast<uint16_t>(kMaxPlannerBytesPerTick));
    board_.tick(input_, output_);
    io_.write_torques(output_.tau_command_Nm);
    if (tick % status_every_ == 0) send_status(timing);
  }

  const Input& input() const { return input_; }
  const Output& output() const { return output_; }
  uint32_t status_frames() const { return status_frames_; }

 private:
  void send_status(const LoopTiming& timing) {
    const link::BoardStatus st = board_.status(timing, sub_ticks_per_us_);
    const link::EncodeResult r = tx_.send(st, frame_, sizeof frame_);
    if (r.length == 0) return;  // cannot happen: the buffer holds the largest frame
    io_.send_status(frame_, r.length);
    ++status_frames_;
  }

  Board& board_;
  Io& io_;
  uint32_t status_every_;
  uint32_t sub_ticks_per_us_;
  Input input_{};
  Output output_{};
  link::LinkTransmitter tx_{};
  uint8_t frame_[link::kMaxWireFrameSize] = {};
  uint32_t status_frames_ = 0;
};

}  // namespace untangle
