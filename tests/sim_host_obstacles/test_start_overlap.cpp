// ObstacleField::strands_inside_robot and the band geometry under it: which
// strands start inside a contact surface of the robot (grown by
// kStartClearance_m), with hand-placed strands just inside and just outside
// each kind of surface, and the band extents against a brute-force scan.
#include <algorithm>
#include <cmath>
#include <vector>

#include "obstacle_rig.hpp"
#include "sim_obstacles/obstacle_field.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using rig::Rig;
using untangle::sim::ContactFeature;
using untangle::sim::kStartClearance_m;
using untangle::sim::ObstacleField;
using untangle::sim::ObstacleFieldConfig;
using untangle::sim::ObstacleSpec;
using untangle::sim::ObstacleType;
using untangle::sim::StrandOverlap;
using untangle::sim::Vec2d;

std::vector<StrandOverlap> inside(const Rig& r, const std::vector<Vec2d>& points, double margin = kStartClearance_m) {
  std::vector<ObstacleSpec> specs;
  for (const Vec2d& p : points) specs.push_back(rig::cord_at(ObstacleType::kRigid, p));
  const ObstacleField field(specs, ObstacleFieldConfig{});
  return field.strands_inside_robot(r.plant, margin);
}

bool has(const std::vector<StrandOverlap>& v, int obstacle, int leg, ContactFeature f) {
  for (const StrandOverlap& o : v)
    if (o.obstacle == obstacle && o.leg == leg && o.feature == f) return true;
  return false;
}

bool any_of_obstacle(const std::vector<StrandOverlap>& v, int obstacle) {
  for (const StrandOverlap& o : v)
    if (o.obstacle == obstacle) return true;
  return false;
}

constexpr double kPod = 0.055;  // the hip pod's radius (PlantConfig::body)

}  // namespace

TEST_GROUP(StartOverlap){};

// Straight above the FL hip (clear of the torso, which ends 6 cm short of the
// hip): 2 mm inside the pod grown by the margin, and 2 mm outside it. The
// front legs share the sagittal plane, so FL and FR both hold the first.
TEST(StartOverlap, AStrandAtTheHipInsideThePodAndOneJustOutside) {
  const Rig r;
  const Vec2d hip = r.hip(0);
  const double grown = kPod + kStartClearance_m;
  const std::vector<StrandOverlap> v = inside(r, {hip + Vec2d(0.0, grown - 0.002), hip + Vec2d(0.0, grown + 0.002)});
  CHECK_TRUE(has(v, 0, 0, ContactFeature::kHipPod));
  CHECK_TRUE(has(v, 0, 2, ContactFeature::kHipPod));
  CHECK_FALSE(any_of_obstacle(v, 1));
  for (const StrandOverlap& o : v) {
    DOUBLES_EQUAL(hip.x(), o.x_m, 1e-12);
    DOUBLES_EQUAL(hip.y() + grown - 0.002, o.z_m, 1e-12);
  }
}

// The margin is what makes the first one inside: 5 mm off the bare pod is clear
// with no margin and inside with kStartClearance_m.
TEST(StartOverlap, TheMarginGrowsEverySurface) {
  const Rig r;
  const std::vector<Vec2d> p = {r.hip(0) + Vec2d(0.0, kPod + 0.005)};
  CHECK_TRUE(inside(r, p, 0.0).empty());
  CHECK_FALSE(inside(r, p).empty());
  CHECK_TRUE(inside(r, {r.hip(0) + Vec2d(0.0, kPod - 0.001)}, 0.0).size() == 2);
}

// The torso box, pitched: a point 1 cm inside its front face in the body
// frame is inside; the same distance beyond the grown face is not.
TEST(StartOverlap, TheTorsoBoxPitchesWithTheBody) {
  Rig r;
  r.move_body(r.body0, 0.3);
  const double half_length = 0.5 * r.plant.config().body.torso_length_m;
  const Vec2d in = r.plant.body_to_world(Vec2d(half_length + kStartClearance_m - 0.002, 0.0));
  const Vec2d out = r.plant.body_to_world(Vec2d(half_length + kStartClearance_m + 0.002, 0.0));
  // Unpitched, `in` would be outside the box's x extent: the pitch is used.
  CHECK_TRUE(in.x() - r.body0.x() < half_length + kStartClearance_m);
  const std::vector<StrandOverlap> v = inside(r, {in, out});
  CHECK_TRUE(has(v, 0, -1, ContactFeature::kTorso));
  CHECK_FALSE(has(v, 1, -1, ContactFeature::kTorso));
}

// Half-way down the FL lower link, off its centreline by its radius plus the
// margin, less or more 2 mm; and at the toe.
TEST(StartOverlap, LowerLinkAndToe) {
  const Rig r;
  const Vec2d knee = r.knee(0), foot = r.foot(0);
  Vec2d along, front;
  rig::frame(knee, foot, along, front);
  const double rl = r.plant.leg(0).params().shin_radius_m + kStartClearance_m;
  const Vec2d mid = 0.5 * (knee + foot);
  const double rt = r.plant.leg(0).params().foot_radius_m + kStartClearance_m;
  const std::vector<StrandOverlap> v =
      inside(r, {mid + (rl - 0.002) * front, mid + (rl + 0.002) * front, foot - Vec2d(0.0, rt - 0.002),
                 foot - Vec2d(0.0, rt + 0.002)});
  CHECK_TRUE(has(v, 0, 0, ContactFeature::kLowerLink));
  CHECK_FALSE(any_of_obstacle(v, 1));
  CHECK_TRUE(has(v, 2, 0, ContactFeature::kToe));
  CHECK_FALSE(any_of_obstacle(v, 3));
}

// A net is tested strand by strand: only the strands at the hips are listed.
TEST(StartOverlap, NetStrandsOneByOne) {
  const Rig r;
  ObstacleSpec net;
  net.type = ObstacleType::kNet;
  net.x_m = r.hip(1).x() - 0.5;  // BL hip
  net.length_m = 0.5;
  net.mesh_m = 0.5;              // strands at BL hip - 0.5 (clear) and at the BL hip
  net.height_m = r.hip(1).y();
  const ObstacleField field({net}, ObstacleFieldConfig{});
  const std::vector<StrandOverlap> v = field.strands_inside_robot(r.plant);
  CHECK_FALSE(v.empty());
  for (const StrandOverlap& o : v) LONGS_EQUAL(1, o.strand);
  CHECK_TRUE(has(v, 0, 1, ContactFeature::kHipPod));
}

// The band extent of a capsule is exact: against a 0.1 mm scan of points
// within r of the segment, at heights through it and across a band.
TEST(StartOverlap, BandExtentMatchesABruteForceScan) {
  untangle::sim::RobotSurface s;
  s.a = Vec2d(0.1, 0.3);
  s.b = Vec2d(0.25, 0.05);
  s.radius_m = 0.02;
  const double margin = 0.01, r = s.radius_m + margin;
  auto dist = [&](const Vec2d& p) {
    const Vec2d ab = s.b - s.a;
    const double t = std::max(0.0, std::min(1.0, (p - s.a).dot(ab) / ab.squaredNorm()));
    return (p - (s.a + t * ab)).norm();
  };
  const double bands[][2] = {{0.2, 0.2}, {0.04, 0.04}, {0.31, 0.31}, {0.1, 0.2}, {0.0, 0.06}, {0.25, 0.5}};
  for (const auto& band : bands) {
    double lo = 1e9, hi = -1e9;
    for (double z = band[0]; z <= band[1] + 1e-12; z += (band[1] > band[0] ? 1e-4 : 1.0))
      for (double x = -0.1; x <= 0.5; x += 1e-4)
        if (dist(Vec2d(x, z)) <= r) lo = std::min(lo, x), hi = std::max(hi, x);
    untangle::sim::XInterval e;
    CHECK_TRUE(untangle::sim::surface_band_extent(s, band[0], band[1], margin, e));
    DOUBLES_EQUAL(lo, e.lo, 2e-4);
    DOUBLES_EQUAL(hi, e.hi, 2e-4);
  }
  untangle::sim::XInterval e;
  CHECK_FALSE(untangle::sim::surface_band_extent(s, 0.34, 0.4, margin, e));  // above its top (0.33)
}

// The robot's cover at one height is the merged extents: under the standing
// robot's hips, two stretches (front legs, rear legs) with the gap between.
TEST(StartOverlap, CoverMergesSurfacesIntoStretches) {
  const Rig r;
  const auto surfaces = untangle::sim::robot_surfaces(r.plant, untangle::sim::ContactGeometry{});
  LONGS_EQUAL(1 + 4 * 5, surfaces.size());
  const double z = r.knee(0).y();
  const auto cover = untangle::sim::robot_band_cover(surfaces, z, z, kStartClearance_m);
  LONGS_EQUAL(2, cover.size());
  CHECK_TRUE(cover[0].hi < cover[1].lo);
  CHECK_TRUE(cover[0].lo < r.knee(1).x() && r.knee(1).x() < cover[0].hi);
  CHECK_TRUE(cover[1].lo < r.knee(0).x() && r.knee(0).x() < cover[1].hi);
}
