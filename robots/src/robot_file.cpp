// Robot files (docs/ROBOT_FILE.md): YAML -> RobotDescription, strictly, with
// an optional URDF (urdf_import.cpp) for the geometry and inertia.
#include "robots/robot_file.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "leg_model/spirit40_params.hpp"
#include "reaction/swing_reaction.hpp"
#include "strict_yaml.hpp"
#include "urdf_import.hpp"

namespace untangle {
namespace robots {

namespace {

using detail::num;
using detail::Range;
using detail::StrictYaml;
using Field = StrictYaml::Field;

constexpr Corner kCorners[] = {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight};
const char* const kJointKeys[] = {"abad", "hip", "knee"};

// The accepted ranges; the bounds are the leg model's own (leg_params.hpp,
// check_common) where it has one, so a file the reader takes the model takes.
const Range kPosition{-4.0, 4.0, "m", "a position must be within +-4 m (the leg model's bound)"};
const Range kAxis{-1.0, 1.0, "", "an axis component must be in [-1, 1]"};
const Range kAngle{-8.0, 8.0, "rad", "a joint limit must be within +-8 rad (the leg model's bound)"};
const Range kSpeed{0.01, 1000.0, "rad/s", "a speed limit must be in [0.01, 1000] rad/s"};
const Range kTorque{0.01, 1000.0, "N m", "a torque limit must be in [0.01, 1000] N m"};
const Range kMass{0.0, 1000.0, "kg", "a mass must be in (0, 1000] kg", true};
const Range kPodMass{0.0, 1000.0, "kg", "a hip pod's mass must be in [0, 1000] kg"};
const Range kInertia{0.0, 100.0, "kg m^2", "an inertia must be in [0, 100] kg m^2"};
const Range kBodyInertia{0.0, 100.0, "kg m^2", "the torso's pitch inertia must be in (0, 100] kg m^2", true};
const Range kRotor{0.0, 1.0, "kg m^2", "a rotor's inertia (motor side) must be in [0, 1] kg m^2"};
const Range kGear{1.0, 1000.0, "", "a gear ratio (motor turns per joint turn) must be in [1, 1000]"};
const Range kTorqueConstant{0.0, 1000.0, "N m/A", "a torque constant (joint side) must be in (0, 1000] N m/A", true};
const Range kCoulomb{0.0, 100.0, "N m", "a Coulomb friction must be in [0, 100] N m"};
const Range kViscous{0.0, 100.0, "N m s/rad", "a viscous friction must be in [0, 100] N m s/rad"};
const Range kResistance{0.0, 100.0, "ohm", "a winding resistance must be in [0, 100] ohm"};
const Range kRadius{0.0, 0.5, "m", "a radius must be in (0, 0.5] m", true};
const Range kSize{0.0, 10.0, "m", "a body size must be in (0, 10] m", true};
const Range kGravity{-100.0, 100.0, "m/s^2", "a gravity component must be within +-100 m/s^2"};
const Range kSmoothing{1e-4, 100.0, "rad/s", "the friction smoothing speed must be in [0.0001, 100] rad/s"};
const Range kSoftStop{-8.0, 8.0, "rad", "a soft stop must be within +-8 rad"};

/// A joint's limits as the file gives them; each may be missing (the URDF's
/// range then stands, or the key was required and is already refused).
struct LimitSpec {
  std::optional<double> q_min_rad, q_max_rad, qd_max_radps, tau_max_Nm;
  std::string path;  ///< "leg.hip.limits", for messages
};

struct MotorSpec {
  double rotor_inertia_motor_kgm2 = 0, gear_ratio = 1, torque_constant_NmpA = 0, coulomb_Nm = 0, viscous_Nms = 0,
         resistance_ohm = 0;
};

/// One joint of the front-left leg in the YAML description (YAML mode only: axis, origin, link).
struct JointSpec {
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  LimitSpec limits;
  MotorSpec motor;
  LinkParams<double> link{};
};

struct UrdfSpec {
  std::string file, base, foot;
  std::vector<std::string> joints;
  std::optional<std::array<std::string, 4>> prefixes;  ///< corner_prefixes, Corner order
};

struct FileSpec {
  bool urdf_mode = false;
  std::string name;
  UrdfSpec urdf;
  JointSpec joints[3];
  Eigen::Vector3d foot_m = Eigen::Vector3d::Zero();
  double foot_radius_m = 0, shin_radius_m = 0, thigh_radius_m = 0;
  std::optional<double> toe_mass_kg;
  LimitSpec end_limits[2][3];  ///< overrides.front / overrides.back, per joint
  RobotBody body{};
  std::optional<double> torso_length_m, torso_height_m, hip_pod_radius_m;  ///< URDF mode: when the URDF has no shape
  RobotSoftStops soft_stops;
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.81};  // spirit40_params' defaults
  double friction_smoothing_radps = 0.1;
};

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

class RobotReader {
 public:
  explicit RobotReader(const std::string& path) : y_(path) {}

  FileSpec read() {
    const YAML::Node root = y_.load();
    if (!root.IsMap()) y_.fail(root, "", "a robot file is a mapping of keys (name, leg, body, ...)");
    // Through a const node: a non-const operator[] may add the key it looks for.
    const YAML::Node& const_root = root;
    spec_.urdf_mode = static_cast<bool>(const_root["urdf"]);
    std::vector<Field> fields = {
        {"name", [&](const YAML::Node& v, const std::string& p) { spec_.name = y_.name(v, p); }, true},
        {"leg", [&](const YAML::Node& v, const std::string& p) { read_leg(v, p); }, true},
        {"overrides", [&](const YAML::Node& v, const std::string& p) { read_overrides(v, p); }},
        {"body", [&](const YAML::Node& v, const std::string& p) { read_body(v, p); }, !spec_.urdf_mode},
        {"soft_stops", [&](const YAML::Node& v, const std::string& p) { read_soft_stops(v, p); }},
        {"gravity_mps2",
         [&](const YAML::Node& v, const std::string& p) { spec_.gravity_mps2 = y_.vec3(v, p, kGravity); }},
        {"friction_smoothing_radps",
         [&](const YAML::Node& v, const std::string& p) {
           spec_.friction_smoothing_radps = y_.number_in(v, p, kSmoothing);
         }},
    };
    if (spec_.urdf_mode)
      fields.push_back({"urdf", [&](const YAML::Node& v, const std::string& p) { read_urdf(v, p); }, true});
    y_.read_map(root, "", fields);
    return spec_;
  }

  const StrictYaml& yaml() const { return y_; }

 private:
  void read_urdf(const YAML::Node& n, const std::string& path) {
    UrdfSpec& u = spec_.urdf;
    y_.read_map(n, path,
                {{"file", [&](const YAML::Node& v, const std::string& p) { u.file = y_.name(v, p); }, true},
                 {"base", [&](const YAML::Node& v, const std::string& p) { u.base = y_.name(v, p); }, true},
                 {"joints", [&](const YAML::Node& v, const std::string& p) { u.joints = y_.names(v, p, 3); }, true},
                 {"foot", [&](const YAML::Node& v, const std::string& p) { u.foot = y_.name(v, p); }, true},
                 {"corner_prefixes", [&](const YAML::Node& v, const std::string& p) { read_prefixes(v, p); }}});
  }

  void read_prefixes(const YAML::Node& n, const std::string& path) {
    std::array<std::string, 4> pre;
    std::vector<Field> fields;
    for (std::size_t c = 0; c < 4; ++c)
      fields.push_back({corner_name(static_cast<Corner>(c)),
                        [&pre, c, this](const YAML::Node& v, const std::string& p) { pre[c] = y_.name(v, p); }, true});
    y_.read_map(n, path, fields);
    spec_.urdf.prefixes = pre;
  }

  void read_leg(const YAML::Node& n, const std::string& path) {
    std::vector<Field> fields;
    for (int i = 0; i < 3; ++i)
      fields.push_back({kJointKeys[i],
                        [this, i](const YAML::Node& v, const std::string& p) { read_joint(v, p, spec_.joints[i]); },
                        true});
    fields.push_back(
        {"shin_radius_m",
         [&](const YAML::Node& v, const std::string& p) { spec_.shin_radius_m = y_.number_in(v, p, kRadius); }, true});
    fields.push_back(
        {"thigh_radius_m",
         [&](const YAML::Node& v, const std::string& p) { spec_.thigh_radius_m = y_.number_in(v, p, kRadius); }, true});
    if (spec_.urdf_mode) {
      for (const char* k : {"foot_m", "foot_radius_m", "toe"})
        fields.push_back({k, [this](const YAML::Node& v, const std::string& p) {
                            y_.fail(v, p, "given by the URDF (the foot link's fixed joint and its sphere collision)");
                          }});
    } else {
      fields.push_back({"foot_m",
                        [&](const YAML::Node& v, const std::string& p) { spec_.foot_m = y_.vec3(v, p, kPosition); },
                        true});
      fields.push_back(
          {"foot_radius_m",
           [&](const YAML::Node& v, const std::string& p) { spec_.foot_radius_m = y_.number_in(v, p, kRadius); },
           true});
      fields.push_back({"toe", [&](const YAML::Node& v, const std::string& p) {
                          y_.read_map(v, p,
                                      {{"mass_kg",
                                        [&](const YAML::Node& m, const std::string& q) {
                                          spec_.toe_mass_kg = y_.number_in(m, q, kMass);
                                        },
                                        true}});
                        }});
    }
    y_.read_map(n, path, fields);
  }

  void read_joint(const YAML::Node& n, const std::string& path, JointSpec& j) {
    std::vector<Field> fields = {
        {"motor", [&](const YAML::Node& v, const std::string& p) { read_motor(v, p, j.motor); }, true},
        {"limits", [&](const YAML::Node& v, const std::string& p) { read_limits(v, p, j.limits, !spec_.urdf_mode); },
         !spec_.urdf_mode},
    };
    if (spec_.urdf_mode) {
      for (const char* k : {"axis", "origin_m", "link"})
        fields.push_back({k, [this](const YAML::Node& v, const std::string& p) {
                            y_.fail(v, p, "given by the URDF (the joint's axis and origin, the child link's inertial)");
                          }});
    } else {
      fields.push_back(
          {"axis", [&](const YAML::Node& v, const std::string& p) { j.axis = y_.vec3(v, p, kAxis); }, true});
      fields.push_back({"origin_m",
                        [&](const YAML::Node& v, const std::string& p) { j.origin_m = y_.vec3(v, p, kPosition); },
                        true});
      fields.push_back({"link", [&](const YAML::Node& v, const std::string& p) { read_link(v, p, j.link); }, true});
    }
    j.limits.path = path + ".limits";
    y_.read_map(n, path, fields);
  }

  void read_limits(const YAML::Node& n, const std::string& path, LimitSpec& l, bool all_required) {
    l.path = path;
    y_.read_map(
        n, path,
        {{"q_min_rad", [&](const YAML::Node& v, const std::string& p) { l.q_min_rad = y_.number_in(v, p, kAngle); },
          all_required},
         {"q_max_rad", [&](const YAML::Node& v, const std::string& p) { l.q_max_rad = y_.number_in(v, p, kAngle); },
          all_required},
         {"qd_max_radps",
          [&](const YAML::Node& v, const std::string& p) { l.qd_max_radps = y_.number_in(v, p, kSpeed); },
          all_required},
         {"tau_max_Nm", [&](const YAML::Node& v, const std::string& p) { l.tau_max_Nm = y_.number_in(v, p, kTorque); },
          all_required}});
  }

  void read_motor(const YAML::Node& n, const std::string& path, MotorSpec& m) {
    y_.read_map(
        n, path,
        {{"rotor_inertia_kgm2",
          [&](const YAML::Node& v, const std::string& p) { m.rotor_inertia_motor_kgm2 = y_.number_in(v, p, kRotor); },
          true},
         {"gear_ratio", [&](const YAML::Node& v, const std::string& p) { m.gear_ratio = y_.number_in(v, p, kGear); },
          true},
         {"torque_constant_NmpA",
          [&](const YAML::Node& v, const std::string& p) {
            m.torque_constant_NmpA = y_.number_in(v, p, kTorqueConstant);
          },
          true},
         {"coulomb_friction_Nm",
          [&](const YAML::Node& v, const std::string& p) { m.coulomb_Nm = y_.number_in(v, p, kCoulomb); }, true},
         {"viscous_friction_Nms",
          [&](const YAML::Node& v, const std::string& p) { m.viscous_Nms = y_.number_in(v, p, kViscous); }, true},
         {"winding_resistance_ohm",
          [&](const YAML::Node& v, const std::string& p) { m.resistance_ohm = y_.number_in(v, p, kResistance); },
          true}});
  }

  void read_link(const YAML::Node& n, const std::string& path, LinkParams<double>& l) {
    y_.read_map(
        n, path,
        {{"mass_kg", [&](const YAML::Node& v, const std::string& p) { l.mass_kg = y_.number_in(v, p, kMass); }, true},
         {"com_m", [&](const YAML::Node& v, const std::string& p) { l.com_m = y_.vec3(v, p, kPosition); }, true},
         {"inertia_diag_kgm2",
          [&](const YAML::Node& v, const std::string& p) { l.inertia_diag_kgm2 = y_.vec3(v, p, kInertia); }, true}});
  }

  void read_overrides(const YAML::Node& n, const std::string& path) {
    std::vector<Field> ends;
    for (int e = 0; e < 2; ++e) {
      ends.push_back({e == 0 ? "front" : "back", [this, e](const YAML::Node& v, const std::string& p) {
                        std::vector<Field> joints;
                        for (int i = 0; i < 3; ++i)
                          joints.push_back({kJointKeys[i], [this, e, i](const YAML::Node& w, const std::string& q) {
                                              read_limits(w, q, spec_.end_limits[e][i], false);
                                            }});
                        y_.read_map(v, p, joints);
                      }});
    }
    y_.read_map(n, path, ends);
  }

  void read_body(const YAML::Node& n, const std::string& path) {
    RobotBody& b = spec_.body;
    const bool urdf = spec_.urdf_mode;
    auto from_urdf = [this](const char* what) {
      return [this, what](const YAML::Node& v, const std::string& p) {
        y_.fail(v, p, std::string("given by the URDF (") + what + ")");
      };
    };
    auto shape = [this](std::optional<double>& slot, const Range& r) {
      return [this, &slot, &r](const YAML::Node& v, const std::string& p) { slot = y_.number_in(v, p, r); };
    };
    if (urdf) {
      y_.read_map(n, path,
                  {{"torso_mass_kg", from_urdf("the base link and the links fixed to it")},
                   {"torso_pitch_inertia_kgm2", from_urdf("the base link and the links fixed to it")},
                   {"hip_pod_mass_kg", from_urdf("the ab/ad link and the links fixed to it")},
                   {"hip_pod_pitch_inertia_kgm2", from_urdf("the ab/ad link and the links fixed to it")},
                   {"torso_length_m", shape(spec_.torso_length_m, kSize)},
                   {"torso_height_m", shape(spec_.torso_height_m, kSize)},
                   {"hip_pod_radius_m", shape(spec_.hip_pod_radius_m, kRadius)}});
      return;
    }
    auto set = [this](double& slot, const Range& r) {
      return [this, &slot, &r](const YAML::Node& v, const std::string& p) { slot = y_.number_in(v, p, r); };
    };
    y_.read_map(n, path,
                {{"torso_mass_kg", set(b.torso_mass_kg, kMass), true},
                 {"torso_pitch_inertia_kgm2", set(b.torso_pitch_inertia_kgm2, kBodyInertia), true},
                 {"torso_length_m", set(b.torso_length_m, kSize), true},
                 {"torso_height_m", set(b.torso_height_m, kSize), true},
                 {"hip_pod_mass_kg", set(b.hip_pod_mass_kg, kPodMass), true},
                 {"hip_pod_pitch_inertia_kgm2", set(b.hip_pod_pitch_inertia_kgm2, kInertia), true},
                 {"hip_pod_radius_m", set(b.hip_pod_radius_m, kRadius), true}});
  }

  void read_soft_stops(const YAML::Node& n, const std::string& path) {
    y_.read_map(n, path,
                {{"hip_rad", [&](const YAML::Node& v,
                                 const std::string& p) { spec_.soft_stops.hip_rad = y_.number_in(v, p, kSoftStop); }},
                 {"knee_rad", [&](const YAML::Node& v, const std::string& p) {
                    spec_.soft_stops.knee_rad = y_.number_in(v, p, kSoftStop);
                  }}});
  }

  StrictYaml y_;
  FileSpec spec_;
};

// ------------------------------------------------------------ assembling

/// The corner's copy of the front-left leg: the ab/ad joint's origin and the
/// ab/ad link's COM take the x sign of the end (front +, back -) and the y
/// sign of the side (left +, right -); every position below the ab/ad (hip
/// and knee origins, their links' COMs, the foot) takes the y sign of the
/// side only: the legs are copies, not mirror images, front to back, as on
/// Spirit-40 and Go1 (knees all point back). Axes are unchanged (a URDF
/// whose legs share their axes); inertias and limits carry over.
LegParams<double, 3> mirrored_leg(const LegParams<double, 3>& fl, Corner c) {
  const double side = is_left(c) ? 1.0 : -1.0;
  const double end = is_front(c) ? 1.0 : -1.0;
  LegParams<double, 3> p = fl;
  for (int i = 0; i < 3; ++i) {
    const double x_sign = i == 0 ? end : 1.0;
    p.joints[i].origin_m = Eigen::Vector3d(x_sign * fl.joints[i].origin_m.x(), side * fl.joints[i].origin_m.y(),
                                           fl.joints[i].origin_m.z());
    p.links[i].com_m =
        Eigen::Vector3d(x_sign * fl.links[i].com_m.x(), side * fl.links[i].com_m.y(), fl.links[i].com_m.z());
  }
  p.foot_m.y() = side * fl.foot_m.y();
  return p;
}

void apply_motor(JointParams<double>& j, const MotorSpec& m) {
  j.gear_ratio = m.gear_ratio;
  // Reflected to the joint: the rotor turns N times as fast, so N^2 J.
  j.rotor_inertia_kgm2 = m.gear_ratio * m.gear_ratio * m.rotor_inertia_motor_kgm2;
  j.torque_constant_NmpA = m.torque_constant_NmpA;
  j.coulomb_friction_Nm = m.coulomb_Nm;
  j.viscous_friction_Nms = m.viscous_Nms;
  j.winding_resistance_ohm = m.resistance_ohm;
}

class Assembler {
 public:
  Assembler(const FileSpec& s, const StrictYaml& y) : s_(s), y_(y) {}

  /// The line of `key`, or of its nearest enclosing key that was read.
  int line(std::string key) const {
    while (true) {
      const auto it = y_.key_lines().find(key);
      if (it != y_.key_lines().end()) return it->second;
      const std::size_t cut = key.find_last_of(".[");
      if (cut == std::string::npos) return 0;
      key = key.substr(0, cut);
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& rule) const {
    y_.fail_at_line(line(key), key, rule);
  }

  /// Overrides the limits by `l`; with `urdf` given, each value must lie inside the URDF's range.
  void apply_limits(JointParams<double>& j, const LimitSpec& l, const detail::UrdfJointLimits* urdf) const {
    auto check = [&](const char* key, double v, bool inside, const std::string& range) {
      if (urdf != nullptr && !inside)
        fail(l.path + "." + key, num(v) + " is outside the URDF's " + range + ": a hardware limit can only tighten it");
    };
    if (l.q_min_rad) {
      if (urdf)
        check("q_min_rad", *l.q_min_rad, *l.q_min_rad >= urdf->lower_rad && *l.q_min_rad <= urdf->upper_rad,
              "range [" + num(urdf->lower_rad) + ", " + num(urdf->upper_rad) + "] rad");
      j.q_min_rad = *l.q_min_rad;
    }
    if (l.q_max_rad) {
      if (urdf)
        check("q_max_rad", *l.q_max_rad, *l.q_max_rad >= urdf->lower_rad && *l.q_max_rad <= urdf->upper_rad,
              "range [" + num(urdf->lower_rad) + ", " + num(urdf->upper_rad) + "] rad");
      j.q_max_rad = *l.q_max_rad;
    }
    if (l.qd_max_radps) {
      if (urdf)
        check("qd_max_radps", *l.qd_max_radps, *l.qd_max_radps <= urdf->velocity_radps,
              "velocity limit " + num(urdf->velocity_radps) + " rad/s");
      j.qd_max_radps = *l.qd_max_radps;
    }
    if (l.tau_max_Nm) {
      if (urdf)
        check("tau_max_Nm", *l.tau_max_Nm, *l.tau_max_Nm <= urdf->effort_Nm,
              "effort limit " + num(urdf->effort_Nm) + " N m");
      j.tau_max_Nm = *l.tau_max_Nm;
    }
  }

  RobotDescription build() const {
    RobotDescription d;
    d.name = s_.name;
    d.file = y_.file();
    d.soft_stops = s_.soft_stops;
    d.body = s_.body;
    if (s_.urdf_mode) {
      build_from_urdf(d);
    } else {
      build_from_yaml(d);
    }
    for (std::size_t c = 0; c < 4; ++c) {
      LegParams<double, 3>& p = d.legs[c];
      p.gravity_mps2 = s_.gravity_mps2;
      p.friction_smoothing_radps = s_.friction_smoothing_radps;
      p.shin_radius_m = s_.shin_radius_m;
      for (int i = 0; i < 3; ++i) apply_motor(p.joints[i], s_.joints[i].motor);
    }
    d.thigh_radius_m = s_.thigh_radius_m;
    d.key_lines = y_.key_lines();
    return d;
  }

 private:
  void apply_end_overrides(LegParams<double, 3>& p, Corner c, const detail::UrdfLeg* urdf) const {
    const int e = is_front(c) ? 0 : 1;
    for (int i = 0; i < 3; ++i)
      apply_limits(p.joints[i], s_.end_limits[e][i], urdf ? &urdf->limits[static_cast<std::size_t>(i)] : nullptr);
  }

  void build_from_yaml(RobotDescription& d) const {
    LegParams<double, 3> fl{};
    for (int i = 0; i < 3; ++i) {
      const JointSpec& j = s_.joints[i];
      fl.joints[i].axis = j.axis;
      fl.joints[i].origin_m = j.origin_m;
      apply_limits(fl.joints[i], j.limits, nullptr);
      fl.links[i] = j.link;
    }
    fl.foot_m = s_.foot_m;
    fl.foot_radius_m = s_.foot_radius_m;
    for (std::size_t c = 0; c < 4; ++c) {
      LegParams<double, 3> p = mirrored_leg(fl, kCorners[c]);
      // The toe is folded in after mirroring, at the corner's own foot.
      if (s_.toe_mass_kg) p.links[2] = with_point_mass(p.links[2], *s_.toe_mass_kg, p.foot_m, p.foot_radius_m);
      apply_end_overrides(p, kCorners[c], nullptr);
      d.legs[c] = p;
    }
  }

  std::array<detail::UrdfLegNames, 4> leg_names() const {
    std::array<detail::UrdfLegNames, 4> names;
    for (std::size_t c = 0; c < 4; ++c) {
      names[c].corner = corner_name(static_cast<Corner>(c));
      for (std::size_t i = 0; i < 3; ++i) names[c].joints[i] = s_.urdf.joints[i];
      names[c].foot = s_.urdf.foot;
    }
    if (!s_.urdf.prefixes) return names;
    const std::array<std::string, 4>& pre = *s_.urdf.prefixes;
    auto renamed = [&](const std::string& fl_name, std::size_t c, const std::string& key) {
      if (fl_name.compare(0, pre[0].size(), pre[0]) != 0)
        fail(key, "\"" + fl_name + "\" does not begin with the front-left prefix \"" + pre[0] +
                      "\" (urdf.corner_prefixes.FL)");
      return pre[c] + fl_name.substr(pre[0].size());
    };
    for (std::size_t c = 0; c < 4; ++c) {
      for (std::size_t i = 0; i < 3; ++i)
        names[c].joints[i] = renamed(s_.urdf.joints[i], c, "urdf.joints[" + std::to_string(i) + "]");
      names[c].foot = renamed(s_.urdf.foot, c, "urdf.foot");
    }
    return names;
  }

  LegParams<double, 3> urdf_leg_params(const detail::UrdfLeg& u) const {
    LegParams<double, 3> p{};
    for (std::size_t i = 0; i < 3; ++i) {
      JointParams<double>& j = p.joints[i];
      j.axis = u.axis[i];
      j.origin_m = u.origin_m[i];
      j.q_min_rad = u.limits[i].lower_rad;
      j.q_max_rad = u.limits[i].upper_rad;
      j.qd_max_radps = u.limits[i].velocity_radps;
      j.tau_max_Nm = u.limits[i].effort_Nm;
      apply_limits(j, s_.joints[i].limits, &u.limits[i]);
      p.links[i] = u.links[i];
    }
    p.foot_m = u.foot_m;
    p.foot_radius_m = u.foot_radius_m;
    return p;
  }

  void build_from_urdf(RobotDescription& d) const {
    const std::string path = directory_of(y_.file()) + s_.urdf.file;
    detail::UrdfRobot r;
    try {
      r = detail::import_urdf(path, s_.urdf.base, leg_names());
    } catch (const detail::UrdfImportError& e) {
      fail(e.key, e.rule);
    }
    for (std::size_t c = 0; c < 4; ++c) {
      // Without corner prefixes only the front-left chain is read; the others mirror it.
      const detail::UrdfLeg& u = s_.urdf.prefixes ? r.legs[c] : r.legs[0];
      LegParams<double, 3> p = urdf_leg_params(u);
      if (!s_.urdf.prefixes) p = mirrored_leg(p, kCorners[c]);
      apply_end_overrides(p, kCorners[c], &u);
      d.legs[c] = p;
    }
    RobotBody& b = d.body;
    b.torso_mass_kg = r.body.mass_kg;
    b.torso_pitch_inertia_kgm2 = r.body.pitch_inertia_kgm2;
    b.hip_pod_mass_kg = d.legs[0].links[0].mass_kg;
    b.hip_pod_pitch_inertia_kgm2 = d.legs[0].links[0].inertia_diag_kgm2.y();
    // The shapes: the URDF's where it has one, the sidecar's otherwise, never both.
    shape(b.torso_length_m, s_.torso_length_m,
          r.body.box_size_m ? std::optional<double>(r.body.box_size_m->x()) : std::nullopt, "body.torso_length_m",
          "the base link's box collision");
    shape(b.torso_height_m, s_.torso_height_m,
          r.body.box_size_m ? std::optional<double>(r.body.box_size_m->z()) : std::nullopt, "body.torso_height_m",
          "the base link's box collision");
    shape(b.hip_pod_radius_m, s_.hip_pod_radius_m, r.legs[0].abad_cylinder_radius_m, "body.hip_pod_radius_m",
          "the ab/ad link's cylinder collision");
  }

  void shape(double& slot, const std::optional<double>& sidecar, const std::optional<double>& urdf,
             const std::string& key, const char* source) const {
    if (sidecar && urdf)
      fail(key, std::string("given by the URDF (") + source + ", " + num(*urdf) + " m): remove it here");
    if (!sidecar && !urdf) y_.fail_at_line(line("urdf"), key, std::string("required: the URDF has no ") + source);
    slot = sidecar ? *sidecar : *urdf;
  }

  const FileSpec& s_;
  const StrictYaml& y_;
};

}  // namespace

RobotDescription spirit40_robot() {
  RobotDescription d;
  d.name = "spirit40";
  for (std::size_t c = 0; c < 4; ++c) d.legs[c] = spirit40_leg_params<double>(kCorners[c]);
  const ReactionParams<double> published;  // the paper's soft stops are ReactionParams' defaults
  d.soft_stops.hip_rad = published.hip_soft_stop_rad;
  d.soft_stops.knee_rad = published.knee_soft_stop_rad;
  return d;
}

namespace {

/// A message as one printable line: bytes outside printable ASCII (a newline
/// a YAML error quotes from the file, a control byte in a name) as \xNN.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(c));
      out += buf;
    }
  }
  return out;
}

}  // namespace

RobotDescription load_robot_file(const std::string& path) {
  try {
    RobotReader reader(path);
    const FileSpec spec = reader.read();
    RobotDescription d = Assembler(spec, reader.yaml()).build();
    check_robot(d);
    return d;
  } catch (const RobotFileError& e) {
    throw RobotFileError(one_line(e.what()));
  }
}

}  // namespace robots
}  // namespace untangle
