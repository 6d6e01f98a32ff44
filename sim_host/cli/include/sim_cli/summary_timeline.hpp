// The contact part of a trial in summary.json and under the run's table: the
// contact timeline, the contact that held a stalled or timed-out trial, and the
// raw missed-detection count (definitions in sim_runner/metrics.hpp).
#pragma once

#include <string>
#include <vector>

#include "sim_cli/json_writer.hpp"
#include "sim_runner/metrics.hpp"

namespace sim_cli {

/// Inside a trial's object: "missed_detections_raw", "contact_timeline" (an
/// array of episodes: obstacle, type, leg, feature, start_s, end_s,
/// peak_force_N, phase, swing_share), "contact_timeline_omitted" (episodes past
/// sim_runner::kContactTimelineCap) and "held_by" (one episode, or null).
void write_trial_contacts(JsonWriter& w, const sim_runner::TrialMetrics& m);

/// One episode as a JSON object.
void write_contact_episode(JsonWriter& w, const sim_runner::ContactEpisode& e);

/// "trial 1 stalled: held by obstacle 2 (bungee) on the torso from 3.100 s, 24.0 N"
/// for a stall or timeout ("timed out"; "no obstacle contact in the last 2 s"
/// when nothing held it); empty for the other outcomes.
std::string held_by_line(const sim_runner::TrialMetrics& m);

/// held_by_line of every trial that has one, each ending in a newline.
std::string held_by_lines(const std::vector<sim_runner::TrialMetrics>& trials);

}  // namespace sim_cli
