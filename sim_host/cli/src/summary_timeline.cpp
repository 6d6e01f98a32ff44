#include "sim_cli/summary_timeline.hpp"

#include <cstdio>

namespace sim_cli {

using sim_runner::ContactEpisode;
using sim_runner::TrialMetrics;

void write_contact_episode(JsonWriter& w, const ContactEpisode& e) {
  w.begin_object(JsonWriter::Layout::kInline);
  w.key("obstacle").value(e.obstacle);
  w.key("type");
  if (e.type.empty()) {
    w.null_value();
  } else {
    w.value(e.type);
  }
  w.key("leg").value(sim_runner::contact_leg_name(e.leg));
  w.key("feature").value(untangle::sim::contact_feature_name(e.feature));
  w.key("start_s").value(e.start_s);
  w.key("end_s").value(e.end_s);
  w.key("peak_force_N").value(e.peak_force_N);
  w.key("phase");
  if (e.torso()) {
    w.null_value();
  } else {
    w.value(e.swing_at_start ? "swing" : "stance");
  }
  w.key("swing_share");
  if (const std::optional<double> share = e.swing_share()) {
    w.value(*share);
  } else {
    w.null_value();
  }
  w.end_object();
}

void write_trial_contacts(JsonWriter& w, const TrialMetrics& m) {
  w.key("missed_detections_raw").value(m.missed_detections_raw);
  w.key("body_held_flags").value(m.body_held_flags);
  w.key("level4_backups").value(m.level4_backups);
  w.key("contact_timeline").begin_array();
  for (const ContactEpisode& e : m.contact_timeline) write_contact_episode(w, e);
  w.end_array();
  w.key("contact_timeline_omitted").value(m.contact_timeline_omitted);
  w.key("held_by");
  if (m.held_by) {
    write_contact_episode(w, *m.held_by);
  } else {
    w.null_value();
  }
}

std::string held_by_line(const TrialMetrics& m) {
  const char* verb = nullptr;
  if (m.outcome == "stall") verb = "stalled";
  if (m.outcome == "timeout") verb = "timed out";
  if (verb == nullptr) return "";
  char buf[256];
  if (!m.held_by) {
    std::snprintf(buf, sizeof buf, "trial %d %s: no obstacle contact at the end or in the last 2 s\n", m.trial, verb);
    return buf;
  }
  const ContactEpisode& e = *m.held_by;
  const std::string type = e.type.empty() ? "" : " (" + e.type + ")";
  const std::string where = e.torso() ? std::string("the torso")
                                      : std::string(sim_runner::contact_leg_name(e.leg)) + " " + untangle::sim::contact_feature_name(e.feature);
  std::snprintf(buf, sizeof buf, "trial %d %s: held by obstacle %d%s on %s from %.3f s, %.1f N\n", m.trial, verb,
                e.obstacle, type.c_str(), where.c_str(), e.start_s, e.peak_force_N);
  return buf;
}

std::string held_by_lines(const std::vector<TrialMetrics>& trials) {
  std::string out;
  for (const TrialMetrics& m : trials) out += held_by_line(m);
  return out;
}

}  // namespace sim_cli
