// The field: wires break and stay broken; nets and vines have the stated
// count and extent and are seeded; ground truth per tick; cleared().
#include <algorithm>
#include <cmath>
#include <cstdio>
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
