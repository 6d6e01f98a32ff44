// The checks across fields of a robot description (robot_file.hpp).
#include <cmath>
#include <string>

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "robots/robot_file.hpp"
#include "strict_yaml.hpp"

namespace untangle {
namespace robots {

namespace {

/// The shortest thigh or shin (side view) a leg may have: 2 cm, far below any
/// walking robot's, and enough for the reaction's angles to be defined.
constexpr double kMinSagittalLink_m = 0.02;

using detail::num;


class Checker {
 public:
  explicit Checker(const RobotDescription& d) : d_(d) {}

  /// "<file>:<line>: <key>: <rule>"; the line of `key` in the file, or of
  /// its nearest enclosing key that was read (0 when built in).
  [[noreturn]] void fail(const std::string& key, const std::string& rule) const {
    std::string k = key;
    int line = 0;
    while (true) {
      const auto it = d_.key_lines.find(k);
      if (it != d_.key_lines.end()) {
        line = it->second;
        break;
      }
      const std::size_t dot = k.rfind('.');
      if (dot == std::string::npos) break;
      k = k.substr(0, dot);
    }
    throw RobotFileError((d_.file.empty() ? std::string("(built-in ") + d_.name + ")" : d_.file) + ":" +
                         std::to_string(line) + ": " + key + ": " + rule);
  }

  void run() const {
    for (std::size_t c = 0; c < 4; ++c) check_leg(d_.legs[c], corner_name(static_cast<Corner>(c)));
    check_soft_stop(d_.soft_stops.hip_rad, 1, "soft_stops.hip_rad", "hip");
    check_soft_stop(d_.soft_stops.knee_rad, 2, "soft_stops.knee_rad", "knee");
    check_body(d_.body);
  }

 private:
  static bool is_unit(const Eigen::Vector3d& a, int k) {
    return std::fabs(std::fabs(a(k)) - 1.0) == 0.0 && a.squaredNorm() == 1.0;
  }

  void check_leg(const LegParams<double, 3>& p, const std::string& corner) const {
    // The reaction forms its push and retract directions from these axes
    // (the sagittal plane is x-z): ab/ad about +-x, hip and knee about +-y.
    if (!is_unit(p.joints[0].axis, 0))
      fail("leg.abad.axis",
           "the " + corner +
               " ab/ad axis must be +x or -x (the reaction's directions are formed in the x-z plane about it)");
    if (!is_unit(p.joints[1].axis, 1))
      fail("leg.hip.axis",
           "the " + corner +
               " hip axis must be +y or -y (the reaction's directions are formed from the sagittal joints)");
    if (!is_unit(p.joints[2].axis, 1))
      fail("leg.knee.axis",
           "the " + corner +
               " knee axis must be +y or -y (the reaction's directions are formed from the sagittal joints)");
    const char* const joint_keys[] = {"leg.abad", "leg.hip", "leg.knee"};
    for (int i = 0; i < 3; ++i) {
      if (!(p.links[i].mass_kg > 0.0))
        fail(std::string(joint_keys[i]) + ".link.mass_kg",
             "the " + corner + " link has mass " + num(p.links[i].mass_kg) + " kg: it must be positive");
      if (!(p.joints[i].q_min_rad < p.joints[i].q_max_rad))
        fail(std::string(joint_keys[i]) + ".limits", "the " + corner + " joint's q_min_rad " +
                                                         num(p.joints[i].q_min_rad) + " must be below its q_max_rad " +
                                                         num(p.joints[i].q_max_rad));
    }
    for (int i = 0; i < 3; ++i) {
      // A rigid body's principal moments obey the triangle inequality
      // (I_a + I_b >= I_c: each is a sum of two of the three second moments).
      const Eigen::Vector3d& I = p.links[i].inertia_diag_kgm2;
      const double slack = 1e-9 * I.sum();
      if (I.x() + I.y() < I.z() - slack || I.y() + I.z() < I.x() - slack || I.z() + I.x() < I.y() - slack)
        fail(std::string(joint_keys[i]) + ".link.inertia_diag_kgm2",
             "the " + corner + " link's principal inertia [" + num(I.x()) + ", " + num(I.y()) + ", " + num(I.z()) +
                 "] kg m^2 breaks the triangle inequality (I_a + I_b >= I_c): no rigid body has it");
    }
    // The planar models and the reaction work in the x-z plane: the thigh and
    // shin lengths that count are their side-view ones.
    const double thigh_m = std::hypot(p.joints[2].origin_m.x(), p.joints[2].origin_m.z());
    const double shin_m = std::hypot(p.foot_m.x(), p.foot_m.z());
    if (!(thigh_m >= kMinSagittalLink_m) || !(shin_m >= kMinSagittalLink_m))
      fail("leg", "the " + corner + " leg's thigh and shin are " + num(thigh_m) + " and " + num(shin_m) +
                      " m long in the side view (x-z): each must be at least " + num(kMinSagittalLink_m) + " m");
    Spirit3Leg<double> spirit;
    const ParamStatus s3 = spirit.set_params(p);
    if (s3 != ParamStatus::kOk)
      fail("leg", std::string("the spirit3 model refuses the ") + corner + " leg: " + to_string(s3));
    PlanarLeg<double> planar;
    const ParamStatus s2 = planar.set_params(sagittal_leg_params(p));
    if (s2 != ParamStatus::kOk)
      fail("leg", std::string("the planar model refuses the ") + corner + " leg's sagittal part: " + to_string(s2));
  }

  void check_soft_stop(const std::optional<double>& stop, int joint, const std::string& key, const char* name) const {
    if (!stop) return;
    for (std::size_t c = 0; c < 4; ++c) {
      const JointParams<double>& j = d_.legs[c].joints[joint];
      if (!(*stop >= j.q_min_rad && *stop <= j.q_max_rad))
        fail(key, num(*stop) + " rad is outside the " + corner_name(static_cast<Corner>(c)) + " " + name + "'s range [" + num(j.q_min_rad) +
                      ", " + num(j.q_max_rad) + "] rad: a soft stop must lie inside every corner's joint limits");
    }
  }

  void check_body(const RobotBody& b) const {
    if (!(b.torso_mass_kg > 0.0))
      fail("body.torso_mass_kg", num(b.torso_mass_kg) + " kg: the torso's mass must be positive");
    if (!(b.torso_pitch_inertia_kgm2 > 0.0))
      fail("body.torso_pitch_inertia_kgm2",
           num(b.torso_pitch_inertia_kgm2) + " kg m^2: the torso's pitch inertia must be positive");
    if (!(b.hip_pod_mass_kg >= 0.0)) fail("body.hip_pod_mass_kg", num(b.hip_pod_mass_kg) + " kg: must not be negative");
    if (!(b.torso_length_m > 0.0) || !(b.torso_height_m > 0.0))
      fail("body", "the torso's length and height must be positive");
  }

  const RobotDescription& d_;
};

}  // namespace

void check_robot(const RobotDescription& d) { Checker(d).run(); }

}  // namespace robots
}  // namespace untangle
