// The plant alone: masses, the leg-body coupling terms, energy and momentum
// conservation when unactuated and frictionless, and the motor envelope.
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "sim_plant/plant.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;

namespace {

PlantConfig conservative_config(bool body_fixed) {
  PlantConfig c;
  c.body_fixed = body_fixed;
  c.ground_contact = false;
  c.joint_friction = false;
  c.end_stops.enabled = false;  // their damping would dissipate; the swings below stay inside the limits anyway
  return c;
}

/// Legs in different poses, swinging: hip and knee speeds of a few rad/s.
void swing_legs(Plant& plant) {
  const double q0[kLegCount][2] = {{0.76, 1.52}, {0.3, 1.0}, {1.2, 2.0}, {-0.2, 0.8}};
  const double qd0[kLegCount][2] = {{3.0, -5.0}, {-4.0, 6.0}, {2.0, 2.0}, {-1.0, -8.0}};
  for (int i = 0; i < kLegCount; ++i) plant.set_leg(i, Vec2d(q0[i][0], q0[i][1]), Vec2d(qd0[i][0], qd0[i][1]));
}

const std::array<Vec2d, kLegCount> kNoTorque = {Vec2d::Zero(), Vec2d::Zero(), Vec2d::Zero(), Vec2d::Zero()};

}  // namespace

TEST_GROUP(Plant){};

TEST(Plant, MassesAreSpirit40) {
  const Plant plant(PlantConfig{});
  // Torso 7.388 + 4 hip pods 0.575 rigid with the body; 4 legs of 0.792 + 0.096 + 0.015.
  DOUBLES_EQUAL(9.688, plant.body_mass_kg(), 1e-12);
  DOUBLES_EQUAL(0.903, plant.leg_mass_kg(0), 1e-12);
  DOUBLES_EQUAL(13.300, plant.total_mass_kg(), 1e-12);
  DOUBLES_EQUAL(0.2263, plant.hip_offset_m(0).x(), 1e-12);   // FL front
  DOUBLES_EQUAL(-0.2263, plant.hip_offset_m(1).x(), 1e-12);  // BL back
}

// The body equation needs sum_l m_l Jdot_l qd (vector); the leg model gives
// C qd = sum_l m_l J_l^T Jdot_l qd. The centripetal formula must agree with it.
TEST(Plant, CentripetalTermsMatchTheModelsCoriolis) {
  const Plant plant(PlantConfig{});
  const Leg& leg = plant.leg(0);
  const double qs[3][4] = {{0.76, 1.52, 3.0, -5.0}, {-0.4, 0.3, -12.0, 20.0}, {2.0, 2.8, 7.0, 1.0}};
  for (const auto& s : qs) {
    const Vec2d q(s[0], s[1]);
    const Vec2d qd(s[2], s[3]);
    Leg::Dynamics dyn;
    leg.dynamics(q, qd, dyn);
    Vec2d cqd = Vec2d::Zero();
    for (int l = 0; l < 2; ++l) {
      const auto& link = leg.params().links[l];
      cqd += link.mass_kg * leg.point_jacobian(q, l, link.com_m).transpose() *
             centripetal_acceleration(leg, q, qd, l, link.com_m);
    }
    DOUBLES_EQUAL(dyn.coriolis(0), cqd(0), 1e-12);
    DOUBLES_EQUAL(dyn.coriolis(1), cqd(1), 1e-12);
  }
}

// The plant's once-per-step kinematics must be the leg model's, bit for bit.
TEST(Plant, CachedKinematicsEqualTheLegModelsExactly) {
  const Plant plant(PlantConfig{});
  for (int i = 0; i < kLegCount; ++i) {
    const Leg& leg = plant.leg(i);
    const Vec2d q(0.3 + 0.2 * i, 1.7 - 0.3 * i);
    const LegKinematics kin(leg, q);
    for (int l = 0; l < 2; ++l) {
      const Vec3<double> offsets[2] = {leg.params().links[l].com_m, leg.params().foot_m};
      for (const Vec3<double>& o : offsets) {
        CHECK(kin.point(l, o) == leg.point_position(q, l, o));
        CHECK(kin.jacobian(l, o) == leg.point_jacobian(q, l, o));
        const Vec2d qd(4.0, -7.0);
        const Vec2d a = kin.centripetal(l, o, qd);
        const Vec2d b = centripetal_acceleration(leg, q, qd, l, o);
        DOUBLES_EQUAL(b.x(), a.x(), 1e-12);
        DOUBLES_EQUAL(b.y(), a.y(), 1e-12);
      }
    }
  }
}

// Body held, legs swinging in the air under gravity, no motor, no friction:
// each leg is a conservative double pendulum. Semi-implicit Euler keeps the
// energy error bounded at O(dt): tolerance 2e-3 J on a ~1.5 J swing energy
// (measured: see the printed figure).
TEST(Plant, UnactuatedFrictionlessLegsOnAHeldBodyConserveEnergy) {
  Plant plant(conservative_config(true));
  plant.set_body(Vec2d(0.0, 1.0), Vec2d::Zero());
  swing_legs(plant);
  const double e0 = plant.kinetic_energy_J() + plant.potential_energy_J();
  const double ke0 = plant.kinetic_energy_J();
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 2 s
    plant.step(kNoTorque);
    worst = std::fmax(worst, std::fabs(plant.kinetic_energy_J() + plant.potential_energy_J() - e0));
  }
  std::printf("\n  held body: kinetic energy %.3f J, worst energy error over 2 s %.2e J\n", ke0, worst);
  CHECK(worst < 2e-3);
}

// Body free-falling with the legs swinging: the whole robot is conservative;
// horizontal momentum is constant and the vertical momentum falls by m g t.
// In free fall semi-implicit Euler's energy error is not bounded by a constant
// but by its shadow-energy term, (dt / 2) p . g, which grows with the fall
// speed: for the body alone m g^2 t dt / 2 = 0.032 J after 0.5 s at 0.1 ms.
// So: the energy error must be within 1e-3 of the energy exchanged (157 J)
// and must halve when dt halves (first order, as the integrator is; a wrong
// coupling term would leave an error that does not shrink with dt).
namespace {

struct FreeFallErrors {
  double energy_J = 0.0;
  double momentum_x_Ns = 0.0;
  double momentum_z_Ns = 0.0;
  double exchanged_J = 0.0;
};

FreeFallErrors free_fall(double step_s) {
  PlantConfig c = conservative_config(false);
  c.step_s = step_s;
  Plant plant(c);
  plant.set_body(Vec2d(0.0, 10.0), Vec2d(0.3, 0.0));
  swing_legs(plant);
  const double e0 = plant.kinetic_energy_J() + plant.potential_energy_J();
  const double pe0 = plant.potential_energy_J();
  const Vec2d p0 = plant.total_momentum_Nspm();
  FreeFallErrors out;
  const int steps = static_cast<int>(std::lround(0.5 / step_s));  // 0.5 s, 1.2 m of fall
  for (int k = 1; k <= steps; ++k) {
    plant.step(kNoTorque);
    const Vec2d p = plant.total_momentum_Nspm();
    const double t = k * step_s;
    out.energy_J = std::fmax(out.energy_J, std::fabs(plant.kinetic_energy_J() + plant.potential_energy_J() - e0));
    out.momentum_x_Ns = std::fmax(out.momentum_x_Ns, std::fabs(p.x() - p0.x()));
    out.momentum_z_Ns = std::fmax(out.momentum_z_Ns, std::fabs(p.y() - (p0.y() - plant.total_mass_kg() * 9.81 * t)));
  }
  out.exchanged_J = pe0 - plant.potential_energy_J();
  return out;
}

}  // namespace

TEST(Plant, UnactuatedFrictionlessFreeFallConservesEnergyAndMomentum) {
  const FreeFallErrors coarse = free_fall(1e-4);
  const FreeFallErrors fine = free_fall(5e-5);
  std::printf("\n  free fall 0.5 s: energy error %.2e J of %.1f J exchanged (%.2e J at dt/2: ratio %.2f),"
              " momentum error x %.2e z %.2e N s\n",
              coarse.energy_J, coarse.exchanged_J, fine.energy_J, coarse.energy_J / fine.energy_J, coarse.momentum_x_Ns,
              coarse.momentum_z_Ns);
  CHECK(coarse.energy_J < 1e-3 * coarse.exchanged_J);
  CHECK(coarse.energy_J / fine.energy_J > 1.8);
  CHECK(coarse.energy_J / fine.energy_J < 2.2);
  CHECK(coarse.momentum_x_Ns < 1e-3);  // of 4 N s
  CHECK(coarse.momentum_z_Ns < 1e-3);  // of 65 N s gained
}

TEST(Plant, MotorCannotDriveAJointPastItsSpeedLimit) {
  const Plant plant(PlantConfig{});
  const double qd_max = plant.leg(0).params().joints[1].qd_max_radps;  // knee 25.1 rad/s
  DOUBLES_EQUAL(32.0, plant.motor_torque(0, 1, 50.0, 0.0), 1e-12);       // saturated at the limit
  DOUBLES_EQUAL(32.0, plant.motor_torque(0, 1, 50.0, 0.5 * qd_max), 1e-12);  // full torque up to the corner
  DOUBLES_EQUAL(16.0, plant.motor_torque(0, 1, 50.0, 0.75 * qd_max), 1e-9);  // halfway down the line
  DOUBLES_EQUAL(0.0, plant.motor_torque(0, 1, 50.0, qd_max), 1e-12);
  DOUBLES_EQUAL(0.0, plant.motor_torque(0, 1, 5.0, 1.2 * qd_max), 1e-12);
  DOUBLES_EQUAL(-32.0, plant.motor_torque(0, 1, -50.0, 1.2 * qd_max), 1e-12);  // braking is not limited
}

// Closed loop on the plant: full torque on a hip in the air (no gravity, body
// held) spins it up to, but not past, its 37.7 rad/s limit.
TEST(Plant, FullTorqueSpinsAJointUpToItsSpeedLimitAndNoFurther) {
  PlantConfig c = conservative_config(true);
  c.gravity_mps2 = 0.0;
  Plant plant(c);
  plant.set_body(Vec2d(0.0, 1.0), Vec2d::Zero());
  for (int i = 0; i < kLegCount; ++i) plant.set_leg(i, Vec2d(-1.5, 1.5), Vec2d::Zero());
  std::array<Vec2d, kLegCount> tau = kNoTorque;
  tau[0] = Vec2d(21.0, 0.0);  // FL hip at its torque limit; the knee is left free
  const double qd_max = plant.leg(0).params().joints[0].qd_max_radps;
  double fastest = 0.0;
  while (plant.leg_state(0).q(0) < 3.0) {  // 4.5 rad of travel, inside the front hip's range
    plant.step(tau);
    fastest = std::fmax(fastest, std::fabs(plant.leg_state(0).qd(0)));
  }
  std::printf("\n  hip at full torque: top speed %.2f rad/s (limit %.1f)\n", fastest, qd_max);
  CHECK(fastest <= qd_max);
  CHECK(fastest > 0.9 * qd_max);
}

// A foot resting on the ground: the normal spring carries the load at the
// static penetration and the tangential spring holds the toe in place.
TEST(Plant, ContactCarriesAStaticLoadWithoutSlipping) {
  PlantConfig c;
  c.body_fixed = true;
  Plant plant(c);
  plant.set_body(Vec2d(0.0, 0.27), Vec2d::Zero());
  // FL in its standing pose with the toe 2 mm into the ground, others in the air.
  const Vec2d stand(0.76, 1.52);
  for (int i = 0; i < kLegCount; ++i) plant.set_leg(i, Vec2d(0.0, 0.5), Vec2d::Zero());
  plant.set_leg(0, stand, Vec2d::Zero());
  const double toe_z = plant.foot_world(0).y();
  plant.set_body(Vec2d(0.0, 0.27 - (toe_z - 0.018)), Vec2d::Zero());
  const Vec2d x0 = plant.foot_world(0);
  // Push down with 60 N and back with 20 N through the joints (tau = -J^T f).
  const Vec2d push(-20.0, 60.0);
  std::array<Vec2d, kLegCount> tau = kNoTorque;
  for (int k = 0; k < 5000; ++k) {
    Leg::Dynamics dyn;
    plant.leg(0).dynamics(plant.leg_state(0).q, plant.leg_state(0).qd, dyn);
    tau[0] = dyn.gravity - plant.leg(0).foot_jacobian(plant.leg_state(0).q).transpose() * push;
    plant.step(tau);
  }
  const FootContact& fc = plant.contact(0);
  CHECK(fc.active);
  CHECK(!fc.slipping);
  DOUBLES_EQUAL(60.0, fc.force_N.y(), 0.05);
  DOUBLES_EQUAL(-20.0, fc.force_N.x(), 0.05);
  CHECK(std::fabs(plant.foot_world(0).x() - x0.x()) < 2e-3);
}

// ---- The pitching body, checked from first principles: every mass point's
// world position and velocity built here from the leg model's kinematics and
// the torso pose alone (not from the plant's coupling terms).
namespace {

struct MassPoint {
  double mass_kg;
  double inertia_kgm2;  ///< about its own COM, about y
  Vec2d position_m;
  Vec2d velocity_mps;
  double angular_rate_radps;  ///< about +y
};

/// Torso, four hip pods and the eight links, in the world.
std::vector<MassPoint> mass_points(const Plant& plant) {
  using G = SagittalGeometry<double>;
  const BodyParams& b = plant.config().body;
  const double w = plant.body_pitch_rate_radps();
  std::vector<MassPoint> out;
  out.push_back({b.torso_mass_kg, b.torso_pitch_inertia_kgm2, plant.body_position(), plant.body_velocity(), w});
  for (int i = 0; i < kLegCount; ++i) {
    const Vec2d hip = plant.hip_offset_m(i);
    out.push_back({b.hip_pod_mass_kg, b.hip_pod_pitch_inertia_kgm2, plant.body_to_world(hip),
                   plant.body_point_velocity(hip), w});
    const Leg& leg = plant.leg(i);
    const LegJointState& s = plant.leg_state(i);
    for (int l = 0; l < 2; ++l) {
      const auto& link = leg.params().links[l];
      const Vec2d p = leg.point_position(s.q, l, link.com_m);
      const Vec2d v_rel = leg.point_jacobian(s.q, l, link.com_m) * s.qd;
      const double phi_rate = leg.axis_sign(0) * s.qd(0) + (l == 1 ? leg.axis_sign(1) * s.qd(1) : 0.0);
      out.push_back({link.mass_kg, link.inertia_diag_kgm2.y(), plant.body_to_world(p),
                     plant.body_point_velocity(p) + G::rotate(plant.body_rotation(), v_rel), w + phi_rate});
    }
  }
  return out;
}

/// 1/2 sum m v^2 + 1/2 sum I w^2, plus each rotor's spin: a rotor of inertia
/// J (the reflected N^2 J over N^2) in the hip pod turns at pitch' + N qd.
double first_principles_kinetic_J(const Plant& plant) {
  double e = 0.0;
  for (const MassPoint& p : mass_points(plant))
    e += 0.5 * p.mass_kg * p.velocity_mps.squaredNorm() + 0.5 * p.inertia_kgm2 * p.angular_rate_radps * p.angular_rate_radps;
  for (int i = 0; i < kLegCount; ++i)
    for (int j = 0; j < 2; ++j) {
      const auto& joint = plant.leg(i).params().joints[j];
      const double spin = plant.body_pitch_rate_radps() + joint.gear_ratio * plant.leg_state(i).qd(j);
      e += 0.5 * (joint.rotor_inertia_kgm2 / (joint.gear_ratio * joint.gear_ratio)) * spin * spin;
    }
  return e;
}

/// Angular momentum about the robot's centre of mass, about +y, the rotors'
/// spin (J (pitch' + N qd), their stators in the hip pods) included.
double angular_momentum_about_com(const Plant& plant) {
  const std::vector<MassPoint> points = mass_points(plant);
  double m = 0.0;
  Vec2d c = Vec2d::Zero();
  Vec2d cd = Vec2d::Zero();
  for (const MassPoint& p : points) {
    m += p.mass_kg;
    c += p.mass_kg * p.position_m;
    cd += p.mass_kg * p.velocity_mps;
  }
  c /= m;
  cd /= m;
  double h = 0.0;
  for (const MassPoint& p : points) {
    const Vec2d d = p.position_m - c;
    const Vec2d v = p.velocity_mps - cd;
    h += p.mass_kg * (d.y() * v.x() - d.x() * v.y()) + p.inertia_kgm2 * p.angular_rate_radps;
  }
  for (int i = 0; i < kLegCount; ++i)
    for (int j = 0; j < 2; ++j) {
      const auto& joint = plant.leg(i).params().joints[j];
      h += (joint.rotor_inertia_kgm2 / (joint.gear_ratio * joint.gear_ratio)) *
           (plant.body_pitch_rate_radps() + joint.gear_ratio * plant.leg_state(i).qd(j));
    }
  return h;
}

}  // namespace

TEST(Plant, PitchedKineticEnergyEqualsTheSumOverMassPoints) {
  Plant plant(conservative_config(false));
  plant.set_body(Vec2d(0.3, 0.5), Vec2d(0.4, -0.2), 0.35, -2.5);
  swing_legs(plant);
  DOUBLES_EQUAL(first_principles_kinetic_J(plant), plant.kinetic_energy_J(), 1e-12);
  double mass_z = 0.0;
  for (const MassPoint& p : mass_points(plant)) mass_z += p.mass_kg * p.position_m.y();
  DOUBLES_EQUAL(9.81 * mass_z, plant.potential_energy_J(), 1e-12);
}

// A tumbling robot in free flight (no ground, no friction, no torque): the
// angular momentum about its centre of mass is conserved whatever the legs
// do, and the energy error is first order in the step.
TEST(Plant, TumblingFreeFlightConservesAngularMomentumAboutTheCom) {
  double h_error[2] = {0.0, 0.0};
  double e_error[2] = {0.0, 0.0};
  double h0 = 0.0;
  for (int run = 0; run < 2; ++run) {
    PlantConfig c = conservative_config(false);
    c.step_s = run == 0 ? 1e-4 : 5e-5;
    Plant plant(c);
    plant.set_body(Vec2d(0.0, 10.0), Vec2d(0.3, 1.0), 0.2, 3.0);
    swing_legs(plant);
    h0 = angular_momentum_about_com(plant);
    const double e0 = plant.kinetic_energy_J() + plant.potential_energy_J();
    const int steps = static_cast<int>(std::lround(0.5 / c.step_s));
    for (int k = 0; k < steps; ++k) {
      plant.step(kNoTorque);
      h_error[run] = std::fmax(h_error[run], std::fabs(angular_momentum_about_com(plant) - h0));
      e_error[run] = std::fmax(e_error[run], std::fabs(plant.kinetic_energy_J() + plant.potential_energy_J() - e0));
    }
  }
  std::printf("\n  tumbling 0.5 s: angular momentum %.3f N m s, error %.2e (%.2e at dt/2); energy error %.2e J (ratio %.2f)\n",
              h0, h_error[0], h_error[1], e_error[0], e_error[0] / e_error[1]);
  CHECK(std::fabs(h0) > 0.5);
  CHECK(h_error[0] < 1e-3 * std::fabs(h0));
  CHECK(e_error[0] / e_error[1] > 1.8);
  CHECK(e_error[0] / e_error[1] < 2.2);
}

// An off-centre force on a free-floating robot (no gravity, no ground): the
// rate of its angular momentum about the centre of mass is the force's moment
// about that centre, (p - c) x F, with p where the force acts. Checked for a
// force on the body (a hip pod) and on a shin, against the momentum built
// from the mass points (not from the plant's generalised moment).
namespace {

class ConstantForce : public ExternalLoads {
 public:
  ConstantForce(int leg, int link, const Vec3<double>& offset, const Vec2d& force)
      : leg_(leg), link_(link), offset_(offset), force_(force) {}
  void apply(const Plant& plant, int64_t, ExternalLoadSet& out) override {
    point_ = application_point(plant);
    if (leg_ < 0)
      out.add_body_force(plant, force_, point_);
    else
      out.add_link_force(plant, leg_, link_, offset_, force_);
  }
  Vec2d application_point(const Plant& plant) const {
    if (leg_ < 0) return plant.body_to_world(Vec2d(offset_.x(), offset_.z()));
    return plant.body_to_world(plant.kinematics(leg_).point(link_, offset_));
  }
  const Vec2d& force() const { return force_; }

 private:
  int leg_, link_;
  Vec3<double> offset_;
  Vec2d force_;
  Vec2d point_ = Vec2d::Zero();
};

/// (about +y) (p - c) x F integrated over 0.2 s against the change of H.
void check_moment_of(ConstantForce& source) {
  PlantConfig c = conservative_config(false);
  c.gravity_mps2 = 0.0;
  c.step_s = 1e-5;
  Plant plant(c);
  plant.set_body(Vec2d(0.0, 1.0), Vec2d(0.1, 0.0), 0.1, 0.5);
  swing_legs(plant);
  plant.set_external_loads(&source);
  const double h0 = angular_momentum_about_com(plant);
  double impulse = 0.0;
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) {
    // The centre of mass now (the mass points' mean), the force's point now.
    double m = 0.0;
    Vec2d com = Vec2d::Zero();
    for (const MassPoint& p : mass_points(plant)) {
      m += p.mass_kg;
      com += p.mass_kg * p.position_m;
    }
    com /= m;
    const Vec2d d = source.application_point(plant) - com;
    impulse += c.step_s * (d.y() * source.force().x() - d.x() * source.force().y());
    plant.step(kNoTorque);
  }
  const double dh = angular_momentum_about_com(plant) - h0;
  std::printf("\n  moment of a 5 N force: dH %.6f N m s, integral of (p - c) x F %.6f N m s\n", dh, impulse);
  CHECK(std::fabs(impulse) > 0.05);
  DOUBLES_EQUAL(impulse, dh, 2e-3 * std::fabs(impulse));
}

}  // namespace

TEST(Plant, ABodyForceOffTheCentreTurnsTheRobotByItsMomentAboutTheCom) {
  ConstantForce pod(-1, 0, Vec3<double>(0.2263, 0.0, 0.04), Vec2d(-3.0, 4.0));  // front hip pod, above the hip
  check_moment_of(pod);
}

TEST(Plant, AShinForceTurnsTheRobotByItsMomentAboutTheCom) {
  ConstantForce shin(1, 1, Vec3<double>(0.0, 0.0, -0.1), Vec2d(-4.0, 3.0));  // BL lower link, half-way
  check_moment_of(shin);
}
