#include "sim_runner/trial_log.hpp"

#include <charconv>
#include <cstdio>

#include "sim_obstacles/obstacle_field.hpp"

// Defined by CMake when sim_host/obstacles is built.
#ifndef SIM_RUNNER_HAVE_OBSTACLE_FIELD
#define SIM_RUNNER_HAVE_OBSTACLE_FIELD 0
#endif

namespace sim_runner {

using untangle::sim::kLegCount;
using untangle::sim::leg_name;
using untangle::sim::LegTickState;
using untangle::sim::TickState;

namespace {

// Nine significant digits (printf's %.9g, written by std::to_chars, which
// is several times faster than snprintf and just as fixed: the same double
// always gives the same bytes).
void append_number(std::string& out, double v) {
  char buf[32];
  buf[0] = ',';
  const std::to_chars_result r = std::to_chars(buf + 1, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

// The same bytes as printf's %lld, without its format parsing (a row has 27 of them).
void append_integer(std::string& out, long long v) {
  char buf[32];
  buf[0] = ',';
  const std::to_chars_result r = std::to_chars(buf + 1, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

constexpr std::size_t kFlushBytes = 1u << 20;

// ---- the one column list

/// What a row is made from.
struct RowSource {
  const TickState& s;
  const LegReaction& reaction;
  const untangle::sim::TickTruth* truth;  ///< null without obstacles
};

enum class Kind { kNumber, kInteger };

struct Column {
  const char* name;  ///< per-leg columns: the part after "L_"
  Kind kind;
  double (*value)(const RowSource& r, std::size_t leg);
};

const LegTickState& leg_of(const RowSource& r, std::size_t k) { return r.s.legs[k]; }

const untangle::sim::HeldCord* held_of(const RowSource& r, std::size_t k) {
  return r.truth != nullptr ? &r.truth->held[k] : nullptr;
}
const untangle::sim::HeldCord* torso_held_of(const RowSource& r) { return r.truth != nullptr ? &r.truth->torso_held : nullptr; }
double cord_index(const untangle::sim::HeldCord* h) { return h != nullptr ? static_cast<double>(h->strand) : -1.0; }
double cord_coordinate(const untangle::sim::HeldCord* h, int axis) {
  return h != nullptr && h->strand >= 0 ? h->point_m(axis) : 0.0;
}

const Column kTimeColumns[] = {
    {"time_s", Kind::kNumber, [](const RowSource& r, std::size_t) { return r.s.time_s; }},
};

const Column kLegColumns[] = {
    {"q_hip", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).q(0); }},
    {"q_knee", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).q(1); }},
    {"qd_hip", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).qd(0); }},
    {"qd_knee", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).qd(1); }},
    {"tau_cmd_hip", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).tau_command_Nm(0); }},
    {"tau_cmd_knee", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).tau_command_Nm(1); }},
    {"tau_meas_hip", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).tau_measured_Nm(0); }},
    {"tau_meas_knee", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).tau_measured_Nm(1); }},
    {"r_hip", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).residual_Nm(0); }},
    {"r_knee", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).residual_Nm(1); }},
    {"phase", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).phase; }},
    {"reaction", Kind::kInteger, [](const RowSource& r, std::size_t k) { return static_cast<double>(r.reaction[k]); }},
    {"tau_ext_hip", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).obstacle_torque_Nm(0); }},
    {"tau_ext_knee", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).obstacle_torque_Nm(1); }},
    {"stuck", Kind::kInteger, [](const RowSource& r, std::size_t k) { return leg_of(r, k).stuck ? 1.0 : 0.0; }},
    {"obstacle_links", Kind::kInteger,
     [](const RowSource& r, std::size_t k) { return static_cast<double>(leg_of(r, k).obstacle_links); }},
};

const Column kBodyColumns[] = {
    {"body_x_m", Kind::kNumber, [](const RowSource& r, std::size_t) { return r.s.body_position_m.x(); }},
    {"body_v_mps", Kind::kNumber, [](const RowSource& r, std::size_t) { return r.s.body_velocity_mps.x(); }},
    // Added after the first release's columns, so positional readers of those still work.
    {"body_z_m", Kind::kNumber, [](const RowSource& r, std::size_t) { return r.s.body_position_m.y(); }},
    {"body_pitch_rad", Kind::kNumber, [](const RowSource& r, std::size_t) { return r.s.body_pitch_rad; }},
    {"tick_faults", Kind::kInteger, [](const RowSource& r, std::size_t) { return static_cast<double>(r.s.tick_faults); }},
    {"board_faults", Kind::kInteger, [](const RowSource& r, std::size_t) { return static_cast<double>(r.s.board_faults); }},
};

const Column kLegViewColumns[] = {
    {"sensor_faults", Kind::kInteger,
     [](const RowSource& r, std::size_t k) { return static_cast<double>(leg_of(r, k).sensor_faults); }},
    {"observer_faults", Kind::kInteger,
     [](const RowSource& r, std::size_t k) { return static_cast<double>(leg_of(r, k).observer_faults); }},
    {"toe_x_m", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).toe_world_m.x(); }},
    {"toe_z_m", Kind::kNumber, [](const RowSource& r, std::size_t k) { return leg_of(r, k).toe_world_m.y(); }},
    {"cord", Kind::kInteger, [](const RowSource& r, std::size_t k) { return cord_index(held_of(r, k)); }},
    {"cord_x_m", Kind::kNumber, [](const RowSource& r, std::size_t k) { return cord_coordinate(held_of(r, k), 0); }},
    {"cord_z_m", Kind::kNumber, [](const RowSource& r, std::size_t k) { return cord_coordinate(held_of(r, k), 1); }},
};

const Column kTorsoColumns[] = {
    {"torso_cord", Kind::kInteger, [](const RowSource& r, std::size_t) { return cord_index(torso_held_of(r)); }},
    {"torso_cord_x_m", Kind::kNumber, [](const RowSource& r, std::size_t) { return cord_coordinate(torso_held_of(r), 0); }},
    {"torso_cord_z_m", Kind::kNumber, [](const RowSource& r, std::size_t) { return cord_coordinate(torso_held_of(r), 1); }},
};

struct Section {
  bool per_leg;
  const Column* first;
  std::size_t count;
};

template <std::size_t N>
constexpr Section section(bool per_leg, const Column (&columns)[N]) {
  return {per_leg, columns, N};
}

const Section kCsvSections[] = {section(false, kTimeColumns), section(true, kLegColumns), section(false, kBodyColumns),
                                section(true, kLegViewColumns), section(false, kTorsoColumns)};

template <typename F>
void for_each_column(F&& f) {
  for (const Section& sec : kCsvSections) {
    const int legs = sec.per_leg ? kLegCount : 1;
    for (int i = 0; i < legs; ++i)
      for (std::size_t c = 0; c < sec.count; ++c) f(sec.first[c], sec.per_leg ? i : -1);
  }
}

}  // namespace

std::string csv_header() {
  std::string h;
  for_each_column([&h](const Column& c, int leg) {
    if (!h.empty()) h += ',';
    if (leg >= 0) h += std::string(leg_name(leg)) + "_";
    h += c.name;
  });
  return h + "\n";
}

void append_csv_row(std::string& out, const TickState& s, const LegReaction& reaction,
                    const untangle::sim::ObstacleField* field) {
  const untangle::sim::TickTruth* truth = nullptr;
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  if (field != nullptr) truth = &field->tick_truth();
#else
  (void)field;
#endif
  const RowSource source{s, reaction, truth};
  const std::size_t row_start = out.size();
  for_each_column([&](const Column& c, int leg) {
    const double v = c.value(source, leg >= 0 ? static_cast<std::size_t>(leg) : 0u);
    if (c.kind == Kind::kInteger)
      append_integer(out, static_cast<long long>(v));
    else
      append_number(out, v);
  });
  out.erase(row_start, 1);  // the first column's comma
  out += '\n';
}

std::string geometry_sidecar_path(const std::string& csv_path) {
  const std::string ext = ".csv";
  const bool has_ext = csv_path.size() >= ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0;
  return (has_ext ? csv_path.substr(0, csv_path.size() - ext.size()) : csv_path) + ".geometry.json";
}

TrialGeometry trial_geometry(const Scenario& s, const TrialSimulation& trial) {
  using untangle::sim::Vec2d;
  const untangle::sim::Plant& plant = trial.sim->plant();
  const MetricsSettings metrics = metrics_settings(s, plant);
  TrialGeometry g;
  g.scenario = s.name;
  g.control_period_s = trial.sim->control_period_s();
  g.travel_sign = metrics.travel_sign;
  g.posture = plant.config().posture == untangle::sim::LegPosture::kKneeForward ? "knee_forward" : "knee_backward";
  g.gait_period_s = s.gait.period_s;
  g.gait_duty = s.gait.duty;
  g.tau_contact_start_Nm = s.controller.tau_contact_start_Nm;
  g.tau_contact_end_Nm = s.controller.tau_contact_end_Nm;
  g.ground_height_m = plant.config().contact.ground_height_m;
  const untangle::sim::BodyParams& body = plant.config().body;
  g.torso_length_m = body.torso_length_m;
  g.torso_height_m = body.torso_height_m;
  g.hip_pod_radius_m = body.hip_pod_radius_m;
  untangle::sim::ContactGeometry contact{};
  if (s.robot_description != nullptr) contact.upper_link_radius_m = s.robot_description->thigh_radius_m;
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  if (trial.field != nullptr) contact = trial.field->geometry();
#endif
  g.upper_link_radius_m = contact.upper_link_radius_m;
  for (int i = 0; i < kLegCount; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const untangle::sim::Leg& leg = plant.leg(i);
    const auto& p = leg.params();
    TrialGeometry::Leg& l = g.legs[k];
    l.name = leg_name(i);
    l.hip_m = plant.hip_offset_m(i);
    l.knee_m = Vec2d(p.joints[1].origin_m.x(), p.joints[1].origin_m.z());
    l.foot_m = Vec2d(p.foot_m.x(), p.foot_m.z());
    l.hip_axis_sign = leg.axis_sign(0);
    l.knee_axis_sign = leg.axis_sign(1);
    l.opposing_sign = {metrics.opposing_sign[k](0), metrics.opposing_sign[k](1)};
    l.foot_radius_m = p.foot_radius_m;
    l.shin_radius_m = p.shin_radius_m;
  }
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  if (trial.field != nullptr) {
    const untangle::sim::ObstacleField& f = *trial.field;
    for (int i = 0; i < f.obstacle_count(); ++i) {
      TrialGeometry::Obstacle o;
      o.type = untangle::sim::obstacle_type_name(f.spec(i).type);
      o.x_m = f.spec(i).x_m;
      o.height_m = f.spec(i).height_m;
      o.length_m = f.spec(i).length_m;
      g.obstacles.push_back(o);
    }
    const std::vector<untangle::sim::Strand>& strands = f.strands();
    for (std::size_t j = 0; j < strands.size(); ++j) {
      TrialGeometry::Obstacle& o = g.obstacles[static_cast<std::size_t>(strands[j].obstacle)];
      if (o.strand_count == 0) o.first_strand = static_cast<int>(j);
      ++o.strand_count;
      g.strands.push_back({strands[j].obstacle, strands[j].rest_m});
    }
  }
#endif
  return g;
}

CsvTrialLog::CsvTrialLog(const std::string& path) : path_(path), file_(path) {
  buffer_ = csv_header();
  buffer_.reserve(kFlushBytes + 4096);
}

void CsvTrialLog::start(const Scenario& s, const TrialSimulation& trial) {
  geometry_ = trial_geometry(s, trial);
  field_ = trial.field;
  plant_step_s_ = trial.sim->plant().config().step_s;
}

void CsvTrialLog::note_breaks() {
#if SIM_RUNNER_HAVE_OBSTACLE_FIELD
  if (field_ == nullptr) return;
  for (std::size_t i = 0; i < geometry_.obstacles.size(); ++i) {
    TrialGeometry::Obstacle& o = geometry_.obstacles[i];
    const untangle::sim::ObstacleStatus& st = field_->status(static_cast<int>(i));
    if (!o.broken_at_s && st.broken) o.broken_at_s = static_cast<double>(st.broken_at_step) * plant_step_s_;
  }
#endif
}

void CsvTrialLog::tick(const TickState& s, const LegReaction& reaction) {
  append_csv_row(buffer_, s, reaction, field_);
  note_breaks();
  if (buffer_.size() >= kFlushBytes) {
    file_.write(buffer_);
    buffer_.clear();
  }
}

void CsvTrialLog::commit() {
  file_.write(buffer_);
  buffer_.clear();
  file_.commit();
}

}  // namespace sim_runner
