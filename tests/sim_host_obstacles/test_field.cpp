// The field: wires break and stay broken; nets and vines have the stated
// count and extent and are seeded; ground truth per tick; cleared().
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "obstacle_rig.hpp"
#include "sim_obstacles/obstacle_field.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::sim;
using rig::Rig;

TEST_GROUP(Field){};

// 1000 N/m wire (assumed), 5 N break force: breaks at 5 mm, then gone for good.
TEST(Field, WireBreaksAtItsBreakForceAndStaysBroken) {
  Rig r;
  Vec2d along, front;
  rig::frame(r.knee(), r.foot(), along, front);
  const Vec2d rest = r.knee() + 0.1 * along + (0.013 + 0.001) * front;
  ObstacleField field({rig::cord_at(ObstacleType::kWire, rest)}, ObstacleFieldConfig{});
  const Vec2d start = r.plant.body_position();
  double last_force_N = 0.0;
  int broke_at = -1;
  for (int k = 1; k <= 200; ++k) {  // 0.1 mm per step
    r.move_body(start + (1e-4 * k) * front);
    const ExternalLoadSet out = r.ask(field);
    if (field.status(0).broken) {
      if (broke_at < 0) broke_at = k;
      CHECK(out.leg_force_N[0].norm() == 0.0);
    } else {
      last_force_N = out.leg_force_N[0].norm();
      CHECK(last_force_N <= 5.0 + 1e-9);
    }
  }
  CHECK(field.status(0).broken);
  // Deflection 0.1 mm per step past the 1 mm gap: 5 N at 5 mm (step 60; rounding
  // decides whether that step is just above or just below), broken at the first step above.
  CHECK(broke_at == 60 || broke_at == 61);
  CHECK(last_force_N > 4.9 - 1e-6);
  CHECK(field.status(0).max_force_N > 5.0);
  CHECK(field.status(0).max_force_N < 5.1 + 1e-6);
  // Back and forth again: nothing.
  for (int k = 200; k >= 0; --k) {
    r.move_body(start + (1e-4 * k) * front);
    CHECK(r.ask(field).leg_force_N[0].norm() == 0.0);
  }
}

TEST(Field, NetHasAStrandPerMeshOverItsLength) {
  ObstacleSpec net;
  net.type = ObstacleType::kNet;
  net.x_m = 1.0;
  const std::vector<Strand> s = build_strands(net, 0, 0.0, 1);
  // 1 m at 0.14 m openings: strands at 1.00, 1.14, ..., 1.98: 8.
  LONGS_EQUAL(8, static_cast<long>(s.size()));
  for (size_t k = 0; k < s.size(); ++k) {
    DOUBLES_EQUAL(1.0 + 0.14 * static_cast<double>(k), s[k].rest_m.x(), 1e-12);
    DOUBLES_EQUAL(0.076, s[k].rest_m.y(), 0.0);
    DOUBLES_EQUAL(kNetStrandStiffness_Npm, s[k].law.stiffness_Npm, 0.0);
  }
}

TEST(Field, VinesAreASeededTangleOfTheStatedDensityAndDepth) {
  ObstacleSpec v;
  v.type = ObstacleType::kVines;
  v.x_m = 1.0;  // defaults: 2 m, 8 cm deep, 20 per metre
  const std::vector<Strand> a = build_strands(v, 3, 0.0, 7);
  const std::vector<Strand> b = build_strands(v, 3, 0.0, 7);
  const std::vector<Strand> c = build_strands(v, 3, 0.0, 8);
  LONGS_EQUAL(40, static_cast<long>(a.size()));
  LONGS_EQUAL(40, static_cast<long>(c.size()));
  bool same = true;
  bool differs = false;
  double k_min = 1e9, k_max = 0.0, x_min = 1e9, x_max = -1e9, z_min = 1e9, z_max = -1e9;
  for (size_t k = 0; k < a.size(); ++k) {
    same = same && a[k].rest_m == b[k].rest_m && a[k].law.stiffness_Npm == b[k].law.stiffness_Npm;
    differs = differs || a[k].rest_m != c[k].rest_m;
    k_min = std::min(k_min, a[k].law.stiffness_Npm);
    k_max = std::max(k_max, a[k].law.stiffness_Npm);
    x_min = std::min(x_min, a[k].rest_m.x());
    x_max = std::max(x_max, a[k].rest_m.x());
    z_min = std::min(z_min, a[k].rest_m.y());
    z_max = std::max(z_max, a[k].rest_m.y());
    LONGS_EQUAL(3, a[k].obstacle);
  }
  CHECK(same);
  CHECK(differs);
  std::printf("\n  vines: x [%.3f, %.3f] m, z [%.4f, %.4f] m, k [%.0f, %.0f] N/m\n", x_min, x_max, z_min, z_max, k_min,
              k_max);
  CHECK(x_min >= 1.0 && x_max <= 3.0 && x_max - x_min > 1.5);
  CHECK(z_min >= kVinesLowestFraction * 0.08 && z_max <= 0.08);
  CHECK(k_min >= kVineStiffnessMin_Npm && k_max <= kVineStiffnessMax_Npm && k_max / k_min > 2.0);
}

// Ground truth names the obstacle and the link, per tick; a strand far ahead
// is not cleared, one far behind is.
TEST(Field, TickTruthAndCleared) {
  Rig r;
  Vec2d along, front;
  rig::frame(r.knee(), r.foot(), along, front);
  const Vec2d rest = r.knee() + 0.1 * along + (0.013 + 0.001) * front;
  std::vector<ObstacleSpec> specs = {rig::cord_at(ObstacleType::kBungee, Vec2d(5.0, 0.1)),
                                     rig::cord_at(ObstacleType::kBungee, rest),
                                     rig::cord_at(ObstacleType::kRope, Vec2d(-3.0, 0.1))};
  ObstacleFieldConfig config;
  config.plant_steps_per_tick = 10;
  ObstacleField field(specs, config);
  const Vec2d start = r.plant.body_position();
  for (int k = 1; k <= 20; ++k) {
    r.move_body(start + (5e-4 * k) * front);
    r.ask(field);
  }
  const TickTruth& t = field.tick_truth();
  LONGS_EQUAL(1, t.tick);  // plant steps 10..19
  LONGS_EQUAL(2, t.legs[0].links);
  LONGS_EQUAL(1, static_cast<long>(t.legs[0].obstacles[1].size()));
  LONGS_EQUAL(1, t.legs[0].obstacles[1][0]);
  CHECK(t.legs[0].torque_Nm.norm() > 0.0);
  CHECK(field.status(1).in_contact);
  CHECK_FALSE(field.status(0).in_contact);
  CHECK_FALSE(field.cleared(0));
  CHECK_FALSE(field.cleared(1));
  CHECK(field.cleared(2));
  LONGS_EQUAL(1, field.cleared_count());
}

namespace {

/// Moves the torso by `by` in `steps` equal plant steps at a fixed pitch, asking the field each step.
ExternalLoadSet push_pitched(Rig& r, ExternalLoads& field, const Vec2d& by, int steps, double pitch_rad) {
  const Vec2d start = r.plant.body_position();
  ExternalLoadSet last;
  for (int k = 1; k <= steps; ++k) {
    r.move_body(start + (static_cast<double>(k) / steps) * by, pitch_rad);
    last = r.ask(field);
  }
  return last;
}

bool contains(const std::string& text, const char* word) { return text.find(word) != std::string::npos; }

}  // namespace

// The hip pods (URDF r 0.055 m round the hip joint, rigid with the body) take
// a cord ahead of them with the body pitched 0.2 rad: the force goes to the
// body, no hip or knee torque, its moment that of a force through the pod's
// centre; each front leg side meets its own copy; the stored energy is the
// two springs' 1/2 k d^2.
TEST(Field, HipPodsTakeACordWithNoJointTorque) {
  const double pitch = 0.2;
  Rig r;
  r.move_body(r.body0, pitch);
  const Vec2d pod_centre = r.hip(0);  // the hip joint, through the pitched body
  // By hand: the hip is 0.2263 m ahead of the body centre along the body's x axis.
  CHECK((pod_centre - (r.body0 + 0.2263 * Vec2d(std::cos(pitch), -std::sin(pitch)))).norm() < 1e-12);
  const Vec2d rest = pod_centre + Vec2d(0.055 + 0.005, 0.0);
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, rest)}, ObstacleFieldConfig{});
  const ExternalLoadSet out = push_pitched(r, field, Vec2d(0.025, 0.0), 50, pitch);  // 2 cm into each pod
  const Vec2d one_pod(-250.0 * 0.02, 0.0);
  CHECK((out.torso_force_N - 2.0 * one_pod).norm() < 1e-9);
  for (int i = 0; i < kLegCount; ++i) {
    CHECK(out.leg_torque_Nm[static_cast<size_t>(i)].norm() == 0.0);
    CHECK(out.leg_force_N[static_cast<size_t>(i)].norm() == 0.0);
  }
  const Vec2d d = r.hip(0) - r.plant.body_position();  // the force's line passes through the pod's centre
  DOUBLES_EQUAL(2.0 * (d.y() * one_pod.x() - d.x() * one_pod.y()), out.body_moment_Nm, 1e-9);
  DOUBLES_EQUAL(2.0 * 0.5 * 250.0 * 0.02 * 0.02, field.passive_stored_energy_J().value(), 1e-12);
  const std::vector<ContactRecord>& c = field.tick_truth().contacts;
  LONGS_EQUAL(2, static_cast<long>(c.size()));
  LONGS_EQUAL(0, c[0].leg);
  LONGS_EQUAL(2, c[1].leg);
  CHECK(c[0].feature == ContactFeature::kHipPod && c[1].feature == ContactFeature::kHipPod);
  DOUBLES_EQUAL(5.0, c[0].peak_force_N, 1e-9);
  LONGS_EQUAL(1, static_cast<long>(field.tick_truth().torso_obstacles.size()));
  STRCMP_EQUAL("", field.law_violation().c_str());
  const std::string largest = field.largest_contact();
  CHECK(contains(largest, "obstacle 0 (bungee) on FL hip_pod"));
  std::printf("\n  pods: %s; body moment %.4f N m\n", largest.c_str(), out.body_moment_Nm);
}

// The torso box pitches with the body: pushed along its own x axis into a
// cord 3 cm above its centre line, the face pushes back along the face's
// normal (not the world's x), and the force's line passes through the cord.
TEST(Field, PitchedTorsoFacePushesAlongItsOwnNormal) {
  const double pitch = 0.3;
  Rig r(Vec2d(-1.5, 2.5));  // legs folded up out of the way
  r.move_body(r.body0, pitch);
  const Vec2d body_x(std::cos(pitch), -std::sin(pitch));  // the body's axes in the world (nose down for pitch > 0)
  const Vec2d body_z(std::sin(pitch), std::cos(pitch));
  const Vec2d rest = r.body0 + (0.1675 + 0.01) * body_x + 0.03 * body_z;
  ObstacleFieldConfig config;
  config.geometry.hip_pods = false;
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, rest)}, config);
  const ExternalLoadSet out = push_pitched(r, field, 0.03 * body_x, 60, pitch);  // 2 cm into the front face
  const Vec2d expected = -250.0 * 0.02 * body_x;
  CHECK((out.torso_force_N - expected).norm() < 1e-9);
  for (int i = 0; i < kLegCount; ++i) CHECK(out.leg_force_N[static_cast<size_t>(i)].norm() == 0.0);
  const Vec2d d = rest - r.plant.body_position();  // any point of the line of action
  DOUBLES_EQUAL(d.y() * expected.x() - d.x() * expected.y(), out.body_moment_Nm, 1e-9);
  DOUBLES_EQUAL(0.5 * 250.0 * 0.02 * 0.02, field.passive_stored_energy_J().value(), 1e-12);
  const std::vector<ContactRecord>& c = field.tick_truth().contacts;
  LONGS_EQUAL(1, static_cast<long>(c.size()));
  LONGS_EQUAL(-1, c[0].leg);
  CHECK(c[0].feature == ContactFeature::kTorso);
  CHECK(contains(field.largest_contact(), "obstacle 0 (bungee) on torso"));
}

// A tick's records: one per (obstacle, leg, feature), sorted, each with its
// largest force over the tick's plant steps (the shin pushed in, then eased back).
TEST(Field, ContactRecordsKeepThePeakOverTheTick) {
  Rig r;
  Vec2d along, front;
  rig::frame(r.knee(), r.foot(), along, front);
  const Vec2d rest = r.knee() + 0.1 * along + (0.013 + 0.001) * front;
  std::vector<ObstacleSpec> specs = {rig::cord_at(ObstacleType::kBungee, Vec2d(5.0, 0.1)),
                                     rig::cord_at(ObstacleType::kBungee, rest)};
  ObstacleFieldConfig config;
  config.plant_steps_per_tick = 10;
  ObstacleField field(specs, config);
  const Vec2d start = r.plant.body_position();
  // Steps 0..14 forward 0.5 mm each, steps 15..19 back: tick 1 (steps 10..19) peaks at step 14.
  for (int k = 0; k < 20; ++k) {
    const int out_steps = k < 15 ? k + 1 : 29 - k;
    r.move_body(start + (5e-4 * out_steps) * front);
    r.ask(field);
  }
  const std::vector<ContactRecord>& c = field.tick_truth().contacts;
  LONGS_EQUAL(2, static_cast<long>(c.size()));  // FL and FR lower links: the rear legs are far
  for (const ContactRecord& x : c) {
    LONGS_EQUAL(1, x.obstacle);
    CHECK(x.feature == ContactFeature::kLowerLink);
    DOUBLES_EQUAL(250.0 * (15 * 5e-4 - 0.001), x.peak_force_N, 1e-9);
  }
  LONGS_EQUAL(0, c[0].leg);
  LONGS_EQUAL(2, c[1].leg);
  // The last step's largest is the step's force, not the tick's peak.
  CHECK(contains(field.largest_contact(), "obstacle 1 (bungee) on FL lower_link"));
  STRCMP_EQUAL("", field.law_violation().c_str());
}

TEST(Field, GeometryIsDescribedLineByLine) {
  const Plant plant(PlantConfig{});
  const std::vector<std::string> lines = describe_contact_geometry(plant, ContactGeometry{});
  LONGS_EQUAL(6, static_cast<long>(lines.size()));
  CHECK(contains(lines[0], "0.335 x 0.104"));
  CHECK(contains(lines[1], "r 0.055"));
  CHECK(contains(lines[2], "r 0.0275"));
  CHECK(contains(lines[4], "r 0.013"));
  CHECK(contains(lines[5], "r 0.02"));
  for (const std::string& l : lines) std::printf("\n  %s", l.c_str());
  std::printf("\n");
}

// A law that gives no finite force (an infinitely stiff cord) is reported,
// naming the obstacle, its type, the leg and the surface.
TEST(Field, ANonFiniteForceIsReportedAsALawViolation) {
  Rig r;
  Vec2d along, front;
  rig::frame(r.knee(), r.foot(), along, front);
  ObstacleSpec stiff = rig::cord_at(ObstacleType::kRope, r.knee() + 0.1 * along + 0.014 * front);
  stiff.stiffness_Npm = std::numeric_limits<double>::infinity();
  stiff.slack_m = 0.0;
  ObstacleField field({rig::cord_at(ObstacleType::kBungee, Vec2d(5.0, 0.1)), stiff}, ObstacleFieldConfig{});
  const Vec2d start = r.plant.body_position();
  for (int k = 1; k <= 6; ++k) {
    r.move_body(start + (5e-4 * k) * front);
    r.ask(field);
  }
  const std::string v = field.law_violation();
  std::printf("\n  %s\n", v.c_str());
  CHECK(contains(v, "obstacle 1 (rope) on FL lower_link"));
  CHECK(contains(v, "not finite"));
}
