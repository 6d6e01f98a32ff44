#include "sim_runner/trial_log.hpp"

#include <charconv>
#include <cstdio>

namespace sim_runner {

using untangle::sim::kLegCount;
using untangle::sim::leg_name;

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

void append_integer(std::string& out, long long v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, ",%lld", v);
  out.append(buf, static_cast<std::size_t>(n));
}

constexpr std::size_t kFlushBytes = 1u << 20;

}  // namespace

std::string csv_header() {
  std::string h = "time_s";
  const char* pairs[] = {"q", "qd", "tau_cmd", "tau_meas", "r"};
  for (int i = 0; i < kLegCount; ++i) {
    const std::string l = leg_name(i);
    for (const char* p : pairs) h += "," + l + "_" + p + "_hip," + l + "_" + p + "_knee";
    h += "," + l + "_phase," + l + "_reaction," + l + "_tau_ext_hip," + l + "_tau_ext_knee," + l + "_stuck," + l +
         "_obstacle_links";
  }
  h += ",body_x_m,body_v_mps\n";
  return h;
}

void append_csv_row(std::string& out, const untangle::sim::TickState& s, const LegReaction& reaction) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", s.time_s);
  out.append(buf, static_cast<std::size_t>(n));
  for (int i = 0; i < kLegCount; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const untangle::sim::LegTickState& l = s.legs[k];
    const untangle::sim::Vec2d* pairs[] = {&l.q, &l.qd, &l.tau_command_Nm, &l.tau_measured_Nm, &l.residual_Nm};
    for (const untangle::sim::Vec2d* v : pairs) {
      append_number(out, (*v)(0));
      append_number(out, (*v)(1));
    }
    append_number(out, l.phase);
    append_integer(out, static_cast<long long>(reaction[k]));
    append_number(out, l.obstacle_torque_Nm(0));
    append_number(out, l.obstacle_torque_Nm(1));
    append_integer(out, l.stuck ? 1 : 0);
    append_integer(out, static_cast<long long>(l.obstacle_links));
  }
  append_number(out, s.body_position_m.x());
  append_number(out, s.body_velocity_mps.x());
  out += '\n';
}

CsvTrialLog::CsvTrialLog(const std::string& path) : file_(path) {
  buffer_ = csv_header();
  buffer_.reserve(kFlushBytes + 4096);
}

void CsvTrialLog::tick(const untangle::sim::TickState& s, const LegReaction& reaction) {
  append_csv_row(buffer_, s, reaction);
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
