#include "sim_plant/sim_port.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "firmware/board_config_cast.hpp"
#include "firmware/board_loop.hpp"
#include "leg_model/fixed_point.hpp"

namespace untangle {
namespace sim {

/// The port's drivers for BoardLoop: the raw samples the port prepared, the
/// planner bytes delivered this tick, the motors' torque registers, and the
/// status bytes out. Scalar S is the board's.
template <typename S> struct SimDrivers {
  const RawJointSample (*raw)[kLegJoints] = nullptr;
  std::vector<uint8_t>* planner = nullptr;  ///< the UART's receive FIFO: what is read leaves it
  std::vector<uint8_t>* status_out = nullptr;
  std::array<Vec2d, kLegCount> tau_Nm{};

  void read_joints(uint32_t, RawJointSample (&joints)[kLegCount][kLegJoints]) {
    for (int i = 0; i < kLegCount; ++i)
      for (int j = 0; j < kLegJoints; ++j) joints[i][j] = raw[i][j];
  }
  uint16_t read_planner(uint8_t* bytes, uint16_t capacity) {
    const std::size_t n = std::min<std::size_t>(planner->size(), capacity);
    std::copy_n(planner->begin(), n, bytes);
    planner->erase(planner->begin(), planner->begin() + static_cast<std::ptrdiff_t>(n));  // the rest waits
    return static_cast<uint16_t>(n);
  }
  void write_torques(const S (&tau)[kLegCount][kLegJoints]) {
    for (int i = 0; i < kLegCount; ++i)
      for (int j = 0; j < kLegJoints; ++j) tau_Nm[static_cast<size_t>(i)](j) = static_cast<double>(static_cast<float>(tau[i][j]));
  }
  void send_status(const uint8_t* bytes, std::size_t length) { status_out->insert(status_out->end(), bytes, bytes + length); }
};

class SimPort::Board {
 public:
  virtual ~Board() = default;
  /// Runs one tick through the board's loop and fills `out` and `call` (float).
  virtual void tick(uint32_t board_tick, SimBoardTick& out, BoardCall& call) = 0;
  virtual const SimBoardInput& input() const = 0;
};

namespace {

template <typename S> class ScalarBoard final : public SimPort::Board {
 public:
  using Model = PlanarLeg<S>;
  using Supervisor = BoardSupervisor<Model, kLegCount>;
  using Loop = BoardLoop<Supervisor, SimDrivers<S>>;

  ScalarBoard(const BoardConfig<Model, kLegCount>& cfg, float hold_kd, const RawJointSample (*raw)[kLegJoints],
              std::vector<uint8_t>* planner, std::vector<uint8_t>* status_out)
      : loop_(supervisor_, drivers_, 1, 1) {
    drivers_.raw = raw;
    drivers_.planner = planner;
    drivers_.status_out = status_out;
    const BoardConfigStatus s = supervisor_.configure(cfg, static_cast<S>(hold_kd));
    if (s != BoardConfigStatus::kOk) throw std::invalid_argument(std::string("board: ") + to_string(s));
  }

  void tick(uint32_t board_tick, SimBoardTick& out, BoardCall& call) override {
    loop_.tick(board_tick, timing_);
    const typename Supervisor::Output& o = loop_.output();
    call.input = loop_.input();
    cast_tick_output(o.core, call.core);
    for (int i = 0; i < kLegCount; ++i) {
      for (int j = 0; j < kLegJoints; ++j) call.tau_command_Nm[i][j] = static_cast<float>(o.tau_command_Nm[i][j]);
      call.actuator_faults[i] = o.actuator_faults[i];
    }
    call.tick_faults = o.tick_faults;
    call.board_faults = o.board_faults;
    call.core_ran = (o.tick_faults & kTickRepeated) == 0;
    if constexpr (std::is_same<S, float>::value) {
      out.core = o.core;
    } else {
      cast_tick_output(o.core, out.core);
    }
    out.tau_command_Nm = drivers_.tau_Nm;
    for (int i = 0; i < kLegCount; ++i)
      for (int j = 0; j < kLegJoints; ++j)
        out.damping_speed_radps[static_cast<size_t>(i)](j) =
            static_cast<double>(static_cast<float>(supervisor_.damping_speed(i, j)));
    for (int i = 0; i < kLegCount; ++i) out.actuator_faults[static_cast<size_t>(i)] = o.actuator_faults[i];
    out.tick_faults = o.tick_faults;
    out.board_faults = o.board_faults;
    out.rejected_frames = supervisor_.core().link_stats().rejected_total();
    out.ran = true;
  }
  const SimBoardInput& input() const override { return loop_.input(); }

 private:
  Supervisor supervisor_;
  SimDrivers<S> drivers_;
  LoopTiming timing_{};  // the simulator has no wall clock: no overruns
  Loop loop_;
};

}  // namespace

SimPort::SimPort(const BoardSettings& settings, const Plant& plant, double control_period_s, const FaultSchedule& faults)
    : settings_(settings), faults_(faults), rng_(settings.sensors.seed) {
  if (settings.sensors.encoder_bits < 8 || settings.sensors.encoder_bits > 24)
    throw std::invalid_argument("sensors.encoder_bits must be in [8, 24]");
  if (!(settings.sensors.current_noise_A >= 0.0 && settings.sensors.current_noise_A <= 10.0))
    throw std::invalid_argument("sensors.current_noise must be in [0, 10] A");
  // The reader holds the bias within the ADC's range; here only what the port itself needs.
  if (!std::isfinite(settings.sensors.current_bias_A))
    throw std::invalid_argument("sensors' current bias must be finite");
  core_config_.observer = settings.observer;
  core_config_.observer.period_s = static_cast<float>(control_period_s);
  core_config_.detector = settings.detector;
  core_config_.detector.period_s = static_cast<float>(control_period_s);
  core_config_.travel = settings.travel;
  core_config_.reaction = settings.reaction;
  core_config_.strategy = settings.strategy;
  core_config_.link_timeout_ticks = settings.link_timeout_ticks;
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    // The board knows the robot's legs as the model has them (in float): the
    // plant's own legs unless the scenario sets a mismatch.
    const LegParams<double, 2>& model = plant.model_leg(i).params();
    core_config_.legs[i] = cast_leg_params<float>(model);
    for (int j = 0; j < kLegJoints; ++j) {
      const JointParams<double>& jp = model.joints[j];
      const double saturation_A = jp.tau_max_Nm / jp.torque_constant_NmpA;
      if (kCurrentAdcFullScaleCounts * settings.sensors.current_lsb_A < kCurrentAdcHeadroom * saturation_A)
        throw std::invalid_argument("sensors: a current ADC of " + std::to_string(settings.sensors.current_lsb_A) +
                                    " A per count spans " + std::to_string(kCurrentAdcFullScaleCounts * settings.sensors.current_lsb_A) +
                                    " A, below 1.1 x the " + std::to_string(saturation_A) +
                                    " A a saturated joint draws (every saturated command would read as a fault)");
      JointSensorConfig<float>& s = core_config_.sensors[i][j];
      s.counts_per_rev = 1 << settings.sensors.encoder_bits;
      s.current_lsb_A = static_cast<float>(settings.sensors.current_lsb_A);
      s.torque_constant_NmpA = static_cast<float>(jp.torque_constant_NmpA);
      s.period_s = static_cast<float>(control_period_s);
      s.max_speed_radps = 2.0f * static_cast<float>(jp.qd_max_radps);
      encoders_[k][static_cast<size_t>(j)].configure(s);
    }
  }
  if (settings.scalar == BoardScalar::kQ20) {
    // The same configuration through the fixed-point build's own conversion
    // (what the FPU-less image does with a replay header).
    board_ = std::make_unique<ScalarBoard<Q20>>(cast_board_config<PlanarLeg<Q20>>(core_config_), settings.hold_kd_Nmsprad,
                                                raw_, &rx_fifo_, &to_planner_);
  } else {
    board_ = std::make_unique<ScalarBoard<float>>(core_config_, settings.hold_kd_Nmsprad, raw_, &rx_fifo_, &to_planner_);
  }
}

SimPort::~SimPort() = default;

const SimBoardInput& SimPort::last_input() const { return board_->input(); }

void SimPort::sample_joints(const Plant& plant, uint32_t tick) {
  for (int i = 0; i < kLegCount; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Leg& leg = plant.leg(i);  // the true motor: the current that flows
    for (int j = 0; j < kLegJoints; ++j) {
      RawJointSample& raw = raw_[i][j];
      previous_raw_[i][j] = raw;
      raw.encoder_counts = encoders_[k][static_cast<size_t>(j)].counts_at(static_cast<float>(plant.leg_state(i).q(j)));
      const double current_A = plant.applied_torque(i)(j) / leg.params().joints[j].torque_constant_NmpA +
                               settings_.sensors.current_noise_A * noise_(rng_) + settings_.sensors.current_bias_A;
      const double counts = std::round(current_A / settings_.sensors.current_lsb_A);
      raw.current_counts = static_cast<int16_t>(std::fmax(-32767.0, std::fmin(32767.0, counts)));
      raw.sample_tick = tick;
    }
  }
}

void SimPort::inject_sensor_faults(int64_t tick) {
  for (int i = 0; i < kLegCount; ++i) {
    for (int j = 0; j < kLegJoints; ++j) {
      RawJointSample& raw = raw_[i][j];
      const RawJointSample before = previous_raw_[i][j];
      if (faults_.sensor_event(FaultKind::kSensorDropout, tick, i, j)) {
        // Nothing sampled: the driver's buffer is empty, its stamp not renewed.
        raw = RawJointSample{0, 0, before.sample_tick};
      } else if (faults_.sensor_event(FaultKind::kStaleEncoder, tick, i, j)) {
        raw = before;  // the previous sample, handed over again
      } else if (const FaultEvent* e = faults_.sensor_event(FaultKind::kCountJump, tick, i, j)) {
        raw.encoder_counts += e->counts;
      } else if (faults_.sensor_event(FaultKind::kCurrentSpike, tick, i, j)) {
        raw.current_counts = 32767;
      } else if (faults_.sensor_event(FaultKind::kInvalidRaw, tick, i, j)) {
        raw.encoder_counts = std::numeric_limits<int32_t>::min();
        raw.current_counts = std::numeric_limits<int16_t>::min();
      }
    }
  }
}

void SimPort::deliver_frames(int64_t tick) {
  // What was sent arrives in the board's receive FIFO; a lost link delivers nothing.
  if (!faults_.active(FaultKind::kLinkLoss, tick)) rx_fifo_.insert(rx_fifo_.end(), to_board_.begin(), to_board_.end());
  to_board_.clear();
}

void SimPort::send_to_board(const uint8_t* bytes, std::size_t length, int64_t tick) {
  if (faults_.active(FaultKind::kLinkLoss, tick) || faults_.active(FaultKind::kFrameDrop, tick)) {
    held_frame_.clear();
    return;
  }
  std::vector<uint8_t> frame(bytes, bytes + length);
  if (faults_.active(FaultKind::kFrameCorrupt, tick) && length > 4) frame[length / 2] ^= 0x5Au;
  const bool duplicate = faults_.active(FaultKind::kFrameDuplicate, tick);
  if (faults_.active(FaultKind::kFrameReorder, tick) && held_frame_.empty()) {
    held_frame_ = frame;  // goes after the next frame
    return;
  }
  to_board_.insert(to_board_.end(), frame.begin(), frame.end());
  if (duplicate) to_board_.insert(to_board_.end(), frame.begin(), frame.end());
  if (!held_frame_.empty()) {
    to_board_.insert(to_board_.end(), held_frame_.begin(), held_frame_.end());
    held_frame_.clear();
  }
}

std::vector<uint8_t> SimPort::take_status_bytes() {
  std::vector<uint8_t> out;
  out.swap(to_planner_);
  return out;
}

void SimPort::run_board(uint32_t board_tick) {
  calls_.emplace_back();
  board_->tick(board_tick, last_, calls_.back());
}

void SimPort::tick(const Plant& plant, int64_t tick) {
  calls_.clear();
  const uint32_t board_tick = static_cast<uint32_t>(tick);
  for (int k = 0; k < kFaultKindCount; ++k)
    if (faults_.active(static_cast<FaultKind>(k), tick)) ++counts_.injected_ticks[static_cast<size_t>(k)];
  sample_joints(plant, board_tick);
  const uint32_t rejected_before = last_.rejected_frames;
  if (faults_.active(FaultKind::kLateTick, tick)) {
    // The board misses this tick: the motors keep the last torque, the
    // planner's bytes wait in the UART buffer, no status goes out.
    last_.ran = false;
    last_.tick_faults = 0;
    calls_.clear();
    deliver_frames(tick);  // the bytes wait in the FIFO
    account(tick, rejected_before);
    return;
  }
  inject_sensor_faults(tick);
  deliver_frames(tick);
  run_board(board_tick);
  if (faults_.active(FaultKind::kRepeatedTick, tick)) run_board(board_tick);  // a timer that fired twice
  if (faults_.active(FaultKind::kLinkLoss, tick)) to_planner_.clear();
  account(tick, rejected_before);
}

int64_t SimPort::first_visible_tick(const FaultEvent& e) const {
  switch (e.kind) {
    case FaultKind::kFrameDrop:
    case FaultKind::kFrameCorrupt:
    case FaultKind::kFrameDuplicate: return e.start_tick + 1;  // the frame arrives in the next tick
    case FaultKind::kFrameReorder: return e.start_tick + 2;    // the held frame comes after the next one
    // The last frame arrived in start - 1 and the receiver counts that tick
    // as the timeout's first: the hold begins in start + timeout - 2.
    case FaultKind::kLinkLoss: return e.start_tick + static_cast<int64_t>(settings_.link_timeout_ticks) - 2;
    case FaultKind::kLateTick: return e.start_tick + e.ticks;  // the first tick the board runs again
    default: return e.start_tick;                              // sensor kinds, repeated tick: their own tick
  }
}

void SimPort::account(int64_t tick, uint32_t rejected_before) {
  const SimBoardTick& b = last_;
  if (b.ran && b.core.link_timed_out) ++counts_.safe_mode_ticks;
  for (int i = 0; i < kLegCount; ++i)
    if (b.ran && b.core.sensor_faults[i] != 0) ++counts_.zero_torque_leg_ticks;
  counts_.rejected_frames = b.rejected_frames;
  for (const FaultEvent& e : faults_.events) {
    const size_t k = static_cast<size_t>(e.kind);
    if (tick == e.start_tick) ++counts_.events[k];
    if (tick != first_visible_tick(e)) continue;
    bool flagged = false;
    switch (e.kind) {
      case FaultKind::kSensorDropout:
      case FaultKind::kStaleEncoder:
      case FaultKind::kCountJump:
      case FaultKind::kCurrentSpike:
      case FaultKind::kInvalidRaw: flagged = b.core.sensor_faults[e.leg] != 0; break;
      case FaultKind::kFrameDrop: flagged = false; break;  // a missing frame is only ever seen as a timeout
      case FaultKind::kFrameCorrupt:
      case FaultKind::kFrameDuplicate: flagged = b.rejected_frames > rejected_before; break;
      case FaultKind::kFrameReorder: flagged = b.rejected_frames > rejected_before; break;
      case FaultKind::kLinkLoss: flagged = b.core.link_timed_out; break;
      case FaultKind::kLateTick: flagged = (b.tick_faults & kTickLate) != 0; break;
      case FaultKind::kRepeatedTick: flagged = (b.tick_faults & kTickRepeated) != 0; break;
    }
    if (flagged) ++counts_.flagged[k];
  }
}

}  // namespace sim
}  // namespace untangle
