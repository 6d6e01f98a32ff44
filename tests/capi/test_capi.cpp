// The C API (capi/include/untangle/untangle.h): refusals map to the right
// status, and a step's outputs and status frame are bit for bit those of a
// C++ BoardSupervisor<PlanarLeg<float>, 4> configured from the C++ defaults
// (firmware/target/board_defaults.hpp) and fed the same inputs.
#include <cstdint>
#include <cstring>

#include "firmware/board_defaults.hpp"
#include "firmware/board_supervisor.hpp"
#include "hal/link/link_codec.hpp"
#include "untangle/untangle.h"

#include <CppUTest/TestHarness.h>

namespace {

using namespace untangle;
using Board = BoardSupervisor<PlanarLeg<float>, 4>;

alignas(UNTANGLE_BOARD_STORAGE_ALIGN) unsigned char g_storage[UNTANGLE_BOARD_STORAGE_SIZE];
Board g_ref;  // the C++ board the C API is compared with
untangle_board_config g_cfg;

untangle_status init_status(const untangle_board_config& cfg) {
  untangle_status s = UNTANGLE_OK;
  untangle_board* b = untangle_board_init(g_storage, sizeof g_storage, &cfg, &s);
  CHECK_EQUAL(s == UNTANGLE_OK, b != nullptr);
  return s;
}

}  // namespace

TEST_GROUP(Config){void setup() override{untangle_spirit40_planar_defaults(&g_cfg);
}
}
;

TEST(Config, DefaultsConfigure) { LONGS_EQUAL(UNTANGLE_OK, init_status(g_cfg)); }

TEST(Config, BadLegParams) {
  g_cfg.legs[2].links[1].mass_kg = -1.0f;
  LONGS_EQUAL(UNTANGLE_BAD_LEG_PARAMS, init_status(g_cfg));
}

TEST(Config, BadObserverConfig) {
  g_cfg.observer.gain_per_s[0] = -5.0f;
  LONGS_EQUAL(UNTANGLE_BAD_OBSERVER_CONFIG, init_status(g_cfg));
}

TEST(Config, BadDetectorConfig) {
  g_cfg.detector.t_up_s = -1.0f;
  LONGS_EQUAL(UNTANGLE_BAD_DETECTOR_CONFIG, init_status(g_cfg));
}

TEST(Config, BadSensorConfig) {
  g_cfg.sensors[1][0].counts_per_rev = 0;
  LONGS_EQUAL(UNTANGLE_BAD_SENSOR_CONFIG, init_status(g_cfg));
  untangle_spirit40_planar_defaults(&g_cfg);
  g_cfg.damping_speed_window_ticks = 0;
  LONGS_EQUAL(UNTANGLE_BAD_SENSOR_CONFIG, init_status(g_cfg));
}

TEST(Config, BadReactionConfig) {
  g_cfg.reaction.retract_vel_radps = -1.0f;
  LONGS_EQUAL(UNTANGLE_BAD_REACTION_CONFIG, init_status(g_cfg));
}

// Spirit's own stops come back for Spirit; a leg hanging straight down with a
// Go1-like knee ([-2.721, -0.837] rad) gets stops its joints can reach, and the
// board then takes the configuration it refused with Spirit's.
TEST(Config, DerivedSoftStops) {
  untangle_reaction_params r = g_cfg.reaction;
  LONGS_EQUAL(UNTANGLE_OK, untangle_derive_soft_stops(&g_cfg.legs[0], 0, &r));
  DOUBLES_EQUAL(-0.5, r.hip_soft_stop_rad, 1e-5);
  DOUBLES_EQUAL(0.3, r.knee_soft_stop_rad, 1e-5);
  for (int i = 0; i < UNTANGLE_NUM_LEGS; ++i) {
    untangle_planar_leg_params& leg = g_cfg.legs[i];
    for (int j = 0; j < UNTANGLE_LEG_DOF; ++j) leg.joints[j].axis[1] = 1.0f;
    leg.joints[1].origin_m[0] = 0.0f;
    leg.joints[1].origin_m[2] = -0.206f;
    leg.foot_m[0] = 0.0f;
    leg.foot_m[2] = -0.206f;
    leg.links[1].com_m[0] = 0.0f;
    leg.links[1].com_m[2] = -0.09f;
    leg.joints[0].q_min_rad = -0.663f;
    leg.joints[0].q_max_rad = 2.966f;
    leg.joints[1].q_min_rad = -2.721f;
    leg.joints[1].q_max_rad = -0.837f;
  }
  LONGS_EQUAL(UNTANGLE_SOFT_STOP_OUTSIDE_JOINT_RANGE, init_status(g_cfg));
  LONGS_EQUAL(UNTANGLE_OK, untangle_derive_soft_stops(&g_cfg.legs[0], 0, &g_cfg.reaction));
  DOUBLES_EQUAL(1.5707963 + 0.5, g_cfg.reaction.hip_soft_stop_rad, 1e-5);  // thigh 0.5 rad above the back horizontal
  DOUBLES_EQUAL(-2.721 + 0.05, g_cfg.reaction.knee_soft_stop_rad, 1e-5);   // 0.05 rad inside the fold limit
  LONGS_EQUAL(UNTANGLE_OK, init_status(g_cfg));
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, untangle_derive_soft_stops(nullptr, 0, &r));
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, untangle_derive_soft_stops(&g_cfg.legs[0], 0, nullptr));
  g_cfg.legs[0].links[0].mass_kg = -1.0f;
  LONGS_EQUAL(UNTANGLE_BAD_LEG_PARAMS, untangle_derive_soft_stops(&g_cfg.legs[0], 0, &r));
}

TEST(Config, SoftStopOutsideJointRange) {
  // Spirit's knee turns in [0, pi]: a stop at -0.2 rad is never reached.
  g_cfg.reaction.knee_soft_stop_rad = -0.2f;
  LONGS_EQUAL(UNTANGLE_SOFT_STOP_OUTSIDE_JOINT_RANGE, init_status(g_cfg));
  STRCMP_CONTAINS("soft stop", untangle_status_string(UNTANGLE_SOFT_STOP_OUTSIDE_JOINT_RANGE));
}

TEST(Config, BadArgumentAndStorage) {
  untangle_status s = UNTANGLE_OK;
  POINTERS_EQUAL(nullptr, untangle_board_init(g_storage, sizeof g_storage, nullptr, &s));
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, s);
  POINTERS_EQUAL(nullptr, untangle_board_init(nullptr, sizeof g_storage, &g_cfg, &s));
  LONGS_EQUAL(UNTANGLE_BAD_STORAGE, s);
  POINTERS_EQUAL(nullptr, untangle_board_init(g_storage, 16, &g_cfg, &s));
  LONGS_EQUAL(UNTANGLE_BAD_STORAGE, s);
  POINTERS_EQUAL(nullptr, untangle_board_init(g_storage + 1, sizeof g_storage - 1, &g_cfg, &s));
  LONGS_EQUAL(UNTANGLE_BAD_STORAGE, s);
  g_cfg.strategy = 9;
  POINTERS_EQUAL(nullptr, untangle_board_init(g_storage, sizeof g_storage, &g_cfg, &s));
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, s);

  untangle_spirit40_planar_defaults(&g_cfg);
  untangle_board* b = untangle_board_init(g_storage, sizeof g_storage, &g_cfg, &s);
  CHECK(b != nullptr);
  untangle_tick_input in{};
  untangle_tick_output out{};
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, untangle_board_step(b, nullptr, &out));
  in.planner_byte_count = UNTANGLE_MAX_PLANNER_BYTES + 1;
  uint8_t bytes[UNTANGLE_MAX_PLANNER_BYTES + 1] = {};
  in.planner_bytes = bytes;
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, untangle_board_step(b, &in, &out));
  in.planner_byte_count = 4;
  in.planner_bytes = nullptr;
  LONGS_EQUAL(UNTANGLE_BAD_ARGUMENT, untangle_board_step(b, &in, &out));
  // A failed init leaves no usable handle behind.
  g_cfg.sensors[0][0].counts_per_rev = 0;
  CHECK(untangle_board_init(g_storage, sizeof g_storage, &g_cfg, &s) == nullptr);
  in.planner_byte_count = 0;
  LONGS_EQUAL(UNTANGLE_NOT_CONFIGURED, untangle_board_step(b, &in, &out));
  uint8_t frame[UNTANGLE_MAX_STATUS_FRAME];
  LONGS_EQUAL(0, untangle_board_status_frame(b, frame, sizeof frame));
}

TEST(Config, StatusStrings) {
  STRCMP_EQUAL("ok", untangle_status_string(UNTANGLE_OK));
  STRCMP_EQUAL("bad sensor configuration", untangle_status_string(UNTANGLE_BAD_SENSOR_CONFIG));
  // 31: no status, but inside the enum's range (its values fit 5 bits), so the cast is defined.
  STRCMP_EQUAL("unknown status", untangle_status_string(static_cast<untangle_status>(31)));
}

TEST_GROUP(BitExact){};

// 400 ticks: a moving pose, planner frames (stand, then walk with legs in
// stance and swing) from tick 50, a repeated and a late tick, then the planner
// going silent until the link times out.
TEST(BitExact, StepMatchesBoardSupervisor) {
  untangle_spirit40_planar_defaults(&g_cfg);
  untangle_status s = UNTANGLE_OK;
  untangle_board* b = untangle_board_init(g_storage, sizeof g_storage, &g_cfg, &s);
  LONGS_EQUAL(UNTANGLE_OK, s);
  Board* ref = &g_ref;
  CHECK(ref->configure(default_planar_board_config<4, float>(), 0.5f) == BoardConfigStatus::kOk);

  static Board::Input rin;
  static Board::Output rout;
  link::LinkTransmitter planner, ref_tx;
  LoopTiming ref_timing;
  untangle_tick_input in{};
  untangle_tick_output out{};
  uint8_t bytes[link::kMaxWireFrameSize];
  uint32_t tick = 0;
  int nonzero = 0;
  for (int k = 0; k < 400; ++k) {
    tick = k == 120 ? tick : k == 200 ? tick + 3 : tick + 1;  // a repeat, a gap
    in.tick = rin.tick = tick;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 2; ++j) {
        const int32_t base = j == 0 ? (i == 1 || i == 3 ? -6259 : 7301) : 14602;
        const int32_t wobble = ((k * (3 + i + j)) % 40) - 20;
        in.joints[i][j].encoder_counts = rin.joints[i][j].encoder_counts = base + wobble * 4;
        in.joints[i][j].current_counts = rin.joints[i][j].current_counts = static_cast<int16_t>(wobble * 7 - j);
        in.joints[i][j].sample_tick = rin.joints[i][j].sample_tick = tick;
      }
    size_t n = 0;
    if (k >= 50 && k < 300) {
      link::PlannerCommand cmd{};
      cmd.mode = k < 100 ? link::BoardMode::kStand : link::BoardMode::kWalk;
      for (int i = 0; i < link::kNumLegs; ++i) {
        link::LegCommand& leg = cmd.legs[i];
        const bool swing = k >= 100 && ((k / 60 + i) % 2 == 0);
        leg.mode = swing ? link::LegMode::kSwing : link::LegMode::kStance;
        leg.time_to_touchdown_ms = 150;
        leg.swing_duration_ms = 200;
        leg.foothold_x_m = 0.05f;
        leg.foothold_z_m = -0.3f;
        leg.clearance_m = 0.08f;
        for (int j = 1; j < link::kJointsPerLeg; ++j) {
          leg.joints[j].q_des_rad = j == 1 ? 0.7f : 1.4f;
          leg.joints[j].kp_Nmprad = 20.0f;
          leg.joints[j].kd_Nmsprad = 0.5f;
          leg.joints[j].tau_ff_Nm = 0.25f * static_cast<float>(i - j);
        }
      }
      n = planner.send(cmd, bytes, sizeof bytes).length;
    }
    in.planner_bytes = bytes;
    in.planner_byte_count = n;
    rin.planner_byte_count = static_cast<uint16_t>(n);
    std::memcpy(rin.planner_bytes, bytes, n);

    LONGS_EQUAL(UNTANGLE_OK, untangle_board_step(b, &in, &out));
    ref->tick(rin, rout);
    ++ref_timing.ticks;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) {
        MEMCMP_EQUAL(&rout.tau_command_Nm[i][j], &out.tau_command_Nm[i][j], sizeof(float));
        MEMCMP_EQUAL(&rout.core.residual_Nm[i][j], &out.legs[i].residual_Nm[j], sizeof(float));
        if (out.tau_command_Nm[i][j] != 0.0f) ++nonzero;
      }
      LONGS_EQUAL(rout.core.stuck[i], out.legs[i].stuck);
      LONGS_EQUAL(rout.core.in_swing[i], out.legs[i].in_swing);
      LONGS_EQUAL(static_cast<int>(rout.core.reaction_state[i]), out.legs[i].reaction_state);
      LONGS_EQUAL(rout.core.entrapped[i], out.legs[i].entrapped);
      LONGS_EQUAL(rout.core.sensor_faults[i], out.legs[i].sensor_faults);
    }
    UNSIGNED_LONGS_EQUAL(rout.board_faults, out.board_faults);
    LONGS_EQUAL(rout.tick_faults, out.tick_faults);
    if (k % 10 == 0) {
      uint8_t a[UNTANGLE_MAX_STATUS_FRAME], e[UNTANGLE_MAX_STATUS_FRAME];
      const size_t la = untangle_board_status_frame(b, a, sizeof a);
      const size_t le = ref_tx.send(ref->status(ref_timing, 1u), e, sizeof e).length;
      CHECK(la > 0);
      LONGS_EQUAL(le, la);
      MEMCMP_EQUAL(e, a, la);
    }
  }
  CHECK(nonzero > 100);                               // the comparison saw real torques
  CHECK(out.board_faults & link::kFaultLinkTimeout);  // and the planner's silence at the end
}

TEST(BitExact, StorageFits) {
  // The header's constants bound the object on this build (the .cpp's static_assert).
  CHECK(UNTANGLE_BOARD_STORAGE_SIZE >= sizeof(Board));
}
