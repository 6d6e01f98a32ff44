#include "sim_cli/dynamics_command.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "sim_cli/args.hpp"
#include "sim_cli/json_eigen.hpp"
#include "sim_cli/json_writer.hpp"

namespace sim_cli {

using untangle::Corner;

namespace {

const char* const kPlanarJoints[] = {"hip", "knee"};
const char* const kSpirit3Joints[] = {"abad", "hip", "knee"};
const char* const kPlanarLinks[] = {"upper", "lower"};
const char* const kSpirit3Links[] = {"hip_pod", "upper", "lower"};

const char* const kUnitsNote =
    "SI units. q rad, qd rad/s; M and inertia kg m^2; G, Cqd, CTqd, beta, tau_max and coulomb N m; "
    "viscous N m s/rad; smoothing rad/s; gravity m/s^2; lengths m; mass kg. Frames: base x forward, "
    "y left, z up; every joint frame is parallel to the base at q = 0. The lower link includes the toe. "
    "Planar foot_position is [x, z].";

const char* const kUsage =
    "usage: sim_host dynamics --leg planar|spirit3 [--corner FL|BL|FR|BR] [--robot FILE] --q a,b[,c] --qd a,b[,c]\n"
    "\n"
    "Prints the dynamics terms of one leg (Spirit-40's, or --robot's) at (q, qd) as one JSON object:\n"
    "M (rows), G, Cqd = C(q,qd) qd, CTqd = C(q,qd)^T qd, beta = G - C^T qd, the foot\n"
    "position, and the model parameters used. Numbers have 17 significant digits.\n"
    "\n"
    "options:\n"
    "  --leg planar|spirit3   planar: hip, knee (2 values); spirit3: abad, hip, knee (3 values)\n"
    "  --corner FL|BL|FR|BR   the leg's corner (default FL)\n"
    "  --robot FILE           a robot file (docs/ROBOT_FILE.md, e.g. robots/go1/go1.yaml);\n"
    "                         default the built-in Spirit-40\n"
    "  --q a,b[,c]            joint angles in rad, within the joint limits\n"
    "  --qd a,b[,c]           joint velocities in rad/s, within the speed limits\n"
    "  -h, --help             print this help and exit\n"
    "\n"
    "exit status: 0 success, 2 bad command line, 1 internal error\n";

int joint_count(LegKind leg) { return leg == LegKind::kPlanar ? 2 : 3; }

const char* joint_name(LegKind leg, int i) { return leg == LegKind::kPlanar ? kPlanarJoints[i] : kSpirit3Joints[i]; }

LegKind parse_leg(const std::string& text) {
  if (text == "planar") return LegKind::kPlanar;
  if (text == "spirit3") return LegKind::kSpirit3;
  throw UsageError("--leg: unknown leg \"" + text + "\" (expected planar or spirit3)");
}

Corner parse_corner(const std::string& text) {
  for (const Corner c : {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight}) {
    if (text == corner_name(c)) return c;
  }
  throw UsageError("--corner: unknown corner \"" + text + "\" (expected FL, BL, FR or BR)");
}

const std::string& required(const ScannedOptions& opts, const std::string& name) {
  const auto it = opts.values.find(name);
  if (it == opts.values.end()) throw UsageError(name + ": required option missing");
  return it->second;
}

std::vector<double> parse_joint_values(const ScannedOptions& opts, const std::string& option, LegKind leg) {
  std::vector<double> v = parse_number_list(required(opts, option), option);
  const int n = joint_count(leg);
  if (static_cast<int>(v.size()) != n) {
    throw UsageError(option + ": expected " + std::to_string(n) + " comma-separated numbers for " + to_string(leg) +
                     ", got " + std::to_string(v.size()));
  }
  return v;
}

/// The parameter set decides what is in range, so the check is against the
/// same numbers the model will use, not a copy of the table in docs/METHOD.md.
template <int N> void check_ranges(const untangle::LegParams<double, N>& p, const DynamicsRequest& r) {
  const std::string leg = std::string(to_string(r.leg)) + " " + corner_name(r.corner);
  for (int i = 0; i < N; ++i) {
    const untangle::JointParams<double>& j = p.joints[i];
    const double q = r.q[static_cast<std::size_t>(i)];
    const double qd = r.qd[static_cast<std::size_t>(i)];
    if (!(q >= j.q_min_rad && q <= j.q_max_rad)) {
      throw UsageError("--q: " + std::string(joint_name(r.leg, i)) + " angle " + format_short(q) +
                       " rad is outside the joint limits [" + format_short(j.q_min_rad) + ", " +
                       format_short(j.q_max_rad) + "] rad of the " + leg + " leg");
    }
    // Beyond the speed limit the numbers would describe a leg that cannot
    // exist, and a huge qd would overflow C qd to infinity.
    if (!(std::fabs(qd) <= j.qd_max_radps)) {
      throw UsageError("--qd: " + std::string(joint_name(r.leg, i)) + " speed " + format_short(qd) +
                       " rad/s is beyond the speed limit +-" + format_short(j.qd_max_radps) + " rad/s of the " +
                       leg + " leg");
    }
  }
}

const untangle::LegParams<double, 3>& leg_of(const DynamicsRequest& r) {
  return r.robot.legs[static_cast<std::size_t>(r.corner)];
}

void check_ranges(const DynamicsRequest& r) {
  if (r.leg == LegKind::kPlanar) {
    check_ranges(untangle::sagittal_leg_params(leg_of(r)), r);
  } else {
    check_ranges(leg_of(r), r);
  }
}

/// --robot's file, read and checked; a bad file is one line naming file, line and key.
untangle::robots::RobotDescription read_robot(const std::string& path) {
  try {
    return untangle::robots::load_robot_file(path);
  } catch (const untangle::robots::RobotFileError& e) {
    throw UsageError(std::string("--robot: ") + e.what());
  }
}

// ---------------------------------------------------------------- JSON

template <int N>
void write_joints(JsonWriter& w, const untangle::LegParams<double, N>& p, const char* const* names) {
  w.key("joints").begin_array();
  for (int i = 0; i < N; ++i) {
    w.begin_object(JsonWriter::Layout::kInline);
    w.key("name").value(names[i]);
    w.key("axis");
    write_vector(w, p.joints[i].axis);
    w.key("origin");
    write_vector(w, p.joints[i].origin_m);
    w.end_object();
  }
  w.end_array();
}

template <int N>
void write_links(JsonWriter& w, const untangle::LegParams<double, N>& p, const char* const* names) {
  w.key("links").begin_array();
  for (int i = 0; i < N; ++i) {
    const untangle::LinkParams<double>& link = p.links[i];
    w.begin_object();
    w.key("name").value(names[i]);
    w.key("mass").value(link.mass_kg);
    w.key("com");
    write_vector(w, link.com_m);
    w.key("inertia");  // about the COM; the parameter set holds principal axes parallel to the joint frame
    write_matrix(w, Eigen::Matrix3d(link.inertia_diag_kgm2.asDiagonal()));
    w.end_object();
  }
  w.end_array();
}

/// One number per joint, taken from the joint parameters by `field`.
template <int N, typename Field>
void write_per_joint(JsonWriter& w, const char* key, const untangle::LegParams<double, N>& p, Field field) {
  w.key(key).begin_array(JsonWriter::Layout::kInline);
  for (int i = 0; i < N; ++i) w.value(p.joints[i].*field);
  w.end_array();
}

/// The model it used: the documented keys, then friction and limits.
template <int N>
void write_model(JsonWriter& w, const untangle::LegParams<double, N>& p, const char* const* joint_names,
                 const char* const* link_names) {
  using J = untangle::JointParams<double>;
  w.key("gravity");
  write_vector(w, p.gravity_mps2);
  write_joints(w, p, joint_names);
  write_links(w, p, link_names);
  w.key("foot");
  write_vector(w, p.foot_m);
  write_per_joint(w, "rotor_inertia", p, &J::rotor_inertia_kgm2);
  w.key("friction").begin_object();
  write_per_joint(w, "coulomb", p, &J::coulomb_friction_Nm);
  write_per_joint(w, "viscous", p, &J::viscous_friction_Nms);
  w.key("smoothing").value(p.friction_smoothing_radps);
  w.end_object();
  w.key("limits").begin_object();
  write_per_joint(w, "q_min", p, &J::q_min_rad);
  write_per_joint(w, "q_max", p, &J::q_max_rad);
  write_per_joint(w, "qd_max", p, &J::qd_max_radps);
  write_per_joint(w, "tau_max", p, &J::tau_max_Nm);
  w.end_object();
}

template <typename Model>
std::string leg_json(const DynamicsRequest& r, const typename Model::Params& params, const char* const* joint_names,
                     const char* const* link_names) {
  constexpr int n = Model::kDof;
  using Vector = typename Model::Vector;
  if (r.q.size() != static_cast<std::size_t>(n) || r.qd.size() != static_cast<std::size_t>(n))
    throw std::logic_error("dynamics_json: request not checked (wrong number of joint values)");
  Model model;
  const untangle::ParamStatus status = model.set_params(params);
  if (status != untangle::ParamStatus::kOk)
    throw std::logic_error("the model refused the " + r.robot.name + " parameter set: " + untangle::to_string(status));
  const Vector q = Eigen::Map<const Vector>(r.q.data());
  const Vector qd = Eigen::Map<const Vector>(r.qd.data());
  typename Model::Dynamics d;
  model.dynamics(q, qd, d);

  JsonWriter w;
  w.begin_object();
  w.key("robot").value(r.robot.name);
  w.key("leg").value(to_string(r.leg));
  w.key("corner").value(corner_name(r.corner));
  w.key("units").value(kUnitsNote);
  w.key("q");
  write_vector(w, q);
  w.key("qd");
  write_vector(w, qd);
  w.key("M");
  write_matrix(w, d.mass);
  w.key("G");
  write_vector(w, d.gravity);
  w.key("Cqd");
  write_vector(w, d.coriolis);
  w.key("CTqd");
  write_vector(w, d.coriolis_transpose);
  w.key("beta");
  write_vector(w, d.beta());
  w.key("foot_position");
  write_vector(w, model.foot_position(q));
  write_model(w, model.params(), joint_names, link_names);  // the model's own copy: what it used
  w.end_object();
  return w.str() + "\n";
}

}  // namespace

const char* to_string(LegKind leg) { return leg == LegKind::kPlanar ? "planar" : "spirit3"; }

const char* dynamics_usage() { return kUsage; }

DynamicsArgs parse_dynamics_args(const std::vector<std::string>& args) {
  const ScannedOptions opts = scan_options(args, {"--leg", "--corner", "--robot", "--q", "--qd"});
  DynamicsArgs out;
  if (opts.help) {
    out.help = true;
    return out;
  }
  if (!opts.positionals.empty()) throw UsageError("unexpected argument \"" + opts.positionals.front() + "\"");
  DynamicsRequest& r = out.request;
  r.leg = parse_leg(required(opts, "--leg"));
  const auto corner = opts.values.find("--corner");
  if (corner != opts.values.end()) r.corner = parse_corner(corner->second);
  const auto robot = opts.values.find("--robot");
  if (robot != opts.values.end()) r.robot = read_robot(robot->second);
  r.q = parse_joint_values(opts, "--q", r.leg);
  r.qd = parse_joint_values(opts, "--qd", r.leg);
  check_ranges(r);
  return out;
}

std::string dynamics_json(const DynamicsRequest& r) {
  if (r.leg == LegKind::kPlanar) {
    return leg_json<untangle::PlanarLeg<double>>(r, untangle::sagittal_leg_params(leg_of(r)), kPlanarJoints, kPlanarLinks);
  }
  return leg_json<untangle::Spirit3Leg<double>>(r, leg_of(r), kSpirit3Joints, kSpirit3Links);
}

int run_dynamics(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  const DynamicsArgs parsed = parse_dynamics_args(args);
  if (parsed.help) {
    out << kUsage;
    return kExitOk;
  }
  // Computed in full before anything is printed: a failure leaves stdout empty.
  const std::string text = dynamics_json(parsed.request);
  out << text;
  return kExitOk;
}

}  // namespace sim_cli
