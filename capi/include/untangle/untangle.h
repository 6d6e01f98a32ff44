/* untangle C API: one motor board (four planar legs, BoardSupervisor<PlanarLeg<float>, 4>)
 * behind an opaque handle in caller-provided static storage. No heap, no
 * exceptions; one untangle_board_step() call per control tick (docs/C_API.md). */
#ifndef UNTANGLE_UNTANGLE_H
#define UNTANGLE_UNTANGLE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define UNTANGLE_NUM_LEGS 4
#define UNTANGLE_LEG_DOF 2 /* hip, knee */
/* Most planner bytes one step takes (two whole command frames and their flush bytes). */
#define UNTANGLE_MAX_PLANNER_BYTES 492
/* Largest status frame untangle_board_status_frame() writes. */
#define UNTANGLE_MAX_STATUS_FRAME 245

/* Storage for one board: at least this many bytes, aligned to this. The
 * object holds pointers, so its size depends on the pointer width (6840 B on
 * x86-64, 6728 B on the Cortex-M4F; rounded up to 64 B, checked at compile
 * time in capi/src/untangle_c.cpp). */
#if UINTPTR_MAX > 0xFFFFFFFFu
#define UNTANGLE_BOARD_STORAGE_SIZE 6848
#else
#define UNTANGLE_BOARD_STORAGE_SIZE 6784
#endif
#define UNTANGLE_BOARD_STORAGE_ALIGN 8

typedef enum untangle_status {
  UNTANGLE_OK = 0,
  /* BoardConfigStatus, one to one */
  UNTANGLE_BAD_LEG_PARAMS = 1,
  UNTANGLE_BAD_OBSERVER_CONFIG = 2,
  UNTANGLE_BAD_DETECTOR_CONFIG = 3,
  UNTANGLE_BAD_SENSOR_CONFIG = 4,
  UNTANGLE_BAD_REACTION_CONFIG = 5,
  UNTANGLE_SOFT_STOP_OUTSIDE_JOINT_RANGE = 6, /* a reaction soft stop a leg's joint cannot reach */
  /* the C API's own refusals */
  UNTANGLE_BAD_ARGUMENT = 16,  /* a null pointer, an enum out of range, too many planner bytes */
  UNTANGLE_BAD_STORAGE = 17,   /* null, smaller than UNTANGLE_BOARD_STORAGE_SIZE or misaligned */
  UNTANGLE_NOT_CONFIGURED = 18 /* a handle that untangle_board_init() did not return */
} untangle_status;

const char* untangle_status_string(untangle_status status);

/* Leg parameters (leg_model/leg_params.hpp, LegParams<float, 2>): SI units. */
typedef struct untangle_joint_params {
  float axis[3];
  float origin_m[3];
  float rotor_inertia_kgm2;
  float coulomb_friction_Nm;
  float viscous_friction_Nms;
  float q_min_rad;
  float q_max_rad;
  float qd_max_radps;
  float tau_max_Nm;
  float gear_ratio;
  float torque_constant_NmpA;
  float winding_resistance_ohm;
} untangle_joint_params;

typedef struct untangle_link_params {
  float mass_kg;
  float com_m[3];
  float inertia_diag_kgm2[3];
} untangle_link_params;

typedef struct untangle_planar_leg_params {
  untangle_joint_params joints[UNTANGLE_LEG_DOF];
  untangle_link_params links[UNTANGLE_LEG_DOF];
  float foot_m[3];
  float foot_radius_m;
  float shin_radius_m;
  float gravity_mps2[3];
  float friction_smoothing_radps;
} untangle_planar_leg_params;

typedef struct untangle_observer_config {
  float gain_per_s[UNTANGLE_LEG_DOF]; /* K_O per joint */
  float reset_window_s;               /* hold window after lift-off; 0: no re-initialisation */
} untangle_observer_config;

typedef struct untangle_detector_config {
  float tau_contact_start_Nm;
  float tau_contact_end_Nm;
  float t_up_s;
  uint8_t free_on_knee_only;
} untangle_detector_config;

/* The swing reaction (reaction/swing_reaction.hpp, Quad-SDK names). */
typedef struct untangle_reaction_params {
  float retract_vel_radps;
  float tau_push_Nm;
  float min_switch_s;
  float t_down_s;
  float retract_kd_Nms;
  float extend_kp_Nm;
  float extend_kd_Nms;
  float soft_stop_kp_Nm;
  float hip_soft_stop_rad;
  float knee_soft_stop_rad;
  float advance_share;
  float over_foothold_m;
  float reach_margin;
  uint8_t entrapped_after;
  uint8_t plus_parts; /* ours_plus's additions (PlusPart): bit 0 free by load, bit 1 retract again, bit 2 localise, bit
                         3 body hold (the planner's; the board ignores it), bit 4 held load */
} untangle_reaction_params;

typedef struct untangle_sensor_config {
  int32_t counts_per_rev;
  float zero_offset_rad;
  float current_lsb_A;
  float torque_constant_NmpA;
  float max_speed_radps;
  int16_t current_rail_counts;
} untangle_sensor_config;

typedef enum untangle_strategy {
  UNTANGLE_STRATEGY_OURS = 0,
  UNTANGLE_STRATEGY_DEFAULT = 1,
  UNTANGLE_STRATEGY_HIGH_STEP = 2,
  UNTANGLE_STRATEGY_KNEE_FORWARD = 3,
  UNTANGLE_STRATEGY_ALWAYS_RETRACT = 4,
  UNTANGLE_STRATEGY_OURS_PLUS = 5 /* ours with the additions reaction.plus_parts switches on */
} untangle_strategy;

typedef struct untangle_board_config {
  untangle_planar_leg_params legs[UNTANGLE_NUM_LEGS]; /* FL, BL, FR, BR */
  untangle_observer_config observer;
  untangle_detector_config detector;
  untangle_reaction_params reaction;
  untangle_sensor_config sensors[UNTANGLE_NUM_LEGS][UNTANGLE_LEG_DOF];
  float control_period_s; /* observer, detector, sensors, reaction */
  uint32_t link_timeout_ticks;
  int32_t damping_speed_window_ticks; /* 1..8 */
  float hold_kd_Nmsprad;              /* the safe mode's damping */
  uint8_t strategy;                   /* untangle_strategy */
  uint8_t walk_backward;              /* 0: forward */
} untangle_board_config;

/* Spirit-40 planar legs, default observer, detector and reaction, 16-bit
 * encoders, 10 mA current LSB, 1 kHz, 100-tick link timeout. */
void untangle_spirit40_planar_defaults(untangle_board_config* cfg);

/* The retraction's soft stops for a leg other than Spirit-40's
 * (reaction/soft_stops.hpp): the published stops' geometric meaning (thigh
 * 0.5 rad above the horizontal against travel, 0.3 rad between thigh and
 * shin) on this leg, inside its joint limits. Writes reaction->hip_soft_stop_rad
 * and knee_soft_stop_rad; UNTANGLE_BAD_ARGUMENT for a null pointer,
 * UNTANGLE_BAD_LEG_PARAMS for a leg the model refuses (nothing written). The
 * Spirit-40 defaults' stops (-0.5, 0.3 rad) are what it gives for Spirit-40. */
untangle_status untangle_derive_soft_stops(const untangle_planar_leg_params* leg, uint8_t walk_backward,
                                           untangle_reaction_params* reaction);

typedef struct untangle_board untangle_board;

/* Constructs and configures a board in `storage` (placement). Returns NULL
 * and sets *status (if non-null) on any refusal. */
untangle_board* untangle_board_init(void* storage, size_t size, const untangle_board_config* cfg,
                                    untangle_status* status);

typedef struct untangle_joint_sample {
  int32_t encoder_counts;
  int16_t current_counts;
  uint32_t sample_tick;
} untangle_joint_sample;

typedef struct untangle_tick_input {
  uint32_t tick;
  untangle_joint_sample joints[UNTANGLE_NUM_LEGS][UNTANGLE_LEG_DOF];
  const uint8_t* planner_bytes; /* may be NULL when planner_byte_count is 0 */
  size_t planner_byte_count;    /* <= UNTANGLE_MAX_PLANNER_BYTES */
} untangle_tick_input;

typedef struct untangle_leg_output {
  uint8_t stuck;
  uint8_t in_swing;
  uint8_t reaction_state; /* ReactionState */
  uint8_t entrapped;
  uint8_t sensor_faults; /* JointSensorFault bits */
  float residual_Nm[UNTANGLE_LEG_DOF];
} untangle_leg_output;

typedef struct untangle_tick_output {
  float tau_command_Nm[UNTANGLE_NUM_LEGS][UNTANGLE_LEG_DOF];
  untangle_leg_output legs[UNTANGLE_NUM_LEGS];
  uint32_t board_faults; /* link FaultBit */
  uint8_t tick_faults;   /* 1: repeated tick, 2: late tick */
} untangle_tick_output;

untangle_status untangle_board_step(untangle_board* board, const untangle_tick_input* in, untangle_tick_output* out);

/* Encodes the board -> planner status frame of the last step into out.
 * Returns the frame's length, 0 if cap is too small or an argument is null. */
size_t untangle_board_status_frame(untangle_board* board, uint8_t* out, size_t cap);

#ifdef __cplusplus
}
#endif

#endif /* UNTANGLE_UNTANGLE_H */
