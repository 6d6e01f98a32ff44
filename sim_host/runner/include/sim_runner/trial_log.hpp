// The per-trial CSV log: one row per control tick, fixed formatting (%.9g),
// so the same scenario and seed give the same bytes.
//   time_s, then per leg L in FL BL FR BR:
//     L_q_hip L_q_knee            joint angles, rad (true)
//     L_qd_hip L_qd_knee          joint speeds, rad/s (true)
//     L_tau_cmd_hip L_tau_cmd_knee     controller's saturated command, N m
//     L_tau_meas_hip L_tau_meas_knee   board's measured torque (from current), N m
//     L_r_hip L_r_knee            observer estimate of tau_ext, N m
//     L_phase                     gait phase 0..1 (0 = touchdown)
//     L_reaction                  reaction state (0 nominal, 1 retract, 2 extend-advance, 3 extend-descend)
//     L_tau_ext_hip L_tau_ext_knee     true obstacle joint torque (ground truth), N m
//     L_stuck                     detector's decision (0/1)
//     L_obstacle_links            ground truth: bit 0 upper, bit 1 lower link touched
//   then body_x_m, body_v_mps (world x).
#pragma once

#include <string>

#include "sim_plant/simulation.hpp"
#include "sim_runner/atomic_file.hpp"
#include "sim_runner/trial.hpp"

namespace sim_runner {

std::string csv_header();
void append_csv_row(std::string& out, const untangle::sim::TickState& s, const LegReaction& reaction);

/// Writes the log through an AtomicFile, in blocks (a 20 s trial is ~10 MB).
class CsvTrialLog : public TickSink {
 public:
  explicit CsvTrialLog(const std::string& path);
  void tick(const untangle::sim::TickState& s, const LegReaction& reaction) override;
  /// Flushes and renames the file into place.
  void commit();

 private:
  AtomicFile file_;
  std::string buffer_;
};

}  // namespace sim_runner
