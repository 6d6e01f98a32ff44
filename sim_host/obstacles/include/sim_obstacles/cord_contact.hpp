// Contact of one cord (a point in the sagittal plane that spans the aisle)
// with one leg and its hip pod, or with the torso.
//
// The cord's rest point is c. A leg pressing on it moves its contact point to
// p; the cord pulls back toward c with its law's force F(|p - c|) (force_law.hpp).
// Because the cord is massless and slides along the leg without friction, p is
// where that pull is normal to the surfaces holding it: the point of the
// region the cord is held out of that is nearest c. Each surface holds the
// cord out of a half-plane, so p is the projection of c onto the intersection
// of the engaged half-planes (one surface: the foot of the perpendicular from c;
// two: the corner they make, e.g. a cord in the crook of the knee).
//
// Surfaces of one side of the robot (features; ContactGeometry in
// obstacle_field.hpp gives the sizes):
//   hip pod: a disk round the hip joint, rigid with the body (the ab/ad link
//     holds the hip motor), so its force makes no hip or knee torque
//   upper link: the capsule side of the segment hip -> knee. The link is a box
//     in the URDF; a capsule of its half-thickness has round ends instead of
//     square ones, so a cord slides over an end without catching on a corner
//   knee: a sphere of the upper link's half-thickness at the knee (the
//     capsule's round end), so a cord sliding over the back of the knee passes
//     from one link to the other without a gap
//   lower link: the capsule side of knee -> foot
//   toe: a sphere at the foot
// Side memory (no tunnelling): while a segment is free, the side of its
// centreline the cord is on is tracked; when the cord comes within r of the
// centreline inside the segment's span, that side is frozen and the surface
// keeps pushing the cord to it however far the centreline goes past c (the
// deflection, and the force, keep growing). The surface lets go when the
// deflection returns to zero or the contact point slides past an end of the
// segment (past the foot, over the knee, up to the hip). A sphere remembers
// the direction from its centre to the contact point and turns it only by
// the cord sliding round it (never flipping through the centre); it lets go
// when the cord is no longer pressed or has slid round and off.
//
// What keeps the forces bounded (the solve can otherwise put p at the far tip
// of a thin wedge between two nearly opposed surfaces, and the weights of the
// split grow without bound):
//   - Pinch: two engaged surfaces whose normals make a wedge narrower than
//     kPinchOpeningMin_rad hold the cord as ONE contact, the one engaged first
//     (ties: the deeper). Both surfaces belong to one leg side, so a cord
//     between nearly opposed normals would have had to come through the leg
//     to reach the second one: the first holds its true side.
//   - On the surface: the point each surface is given must lie on that surface
//     (within kOnSurfaceTolerance_m): a corner past a segment's end, or far
//     along a sphere's tangent, is not a contact of that surface, and it is
//     dropped (let go) and the rest solved again.
//   - Sphere turn: per step, a sphere's contact direction turns by at most the
//     distance its centre moved (the cord is held still in the world, so that
//     is how far the surface slid under it) divided by its radius.
//   - Bound: a corner of opening beta splits the law's force F into two
//     normal forces of at most F / sin(beta) each (beta < 90 deg; at most F
//     for wider corners). With beta >= kPinchOpeningMin_rad (30 deg) every
//     feature's force is <= kFeatureForceFactor F = 2 F, and the sum of the
//     features' forces equals F along p - c exactly.
//   - Continuity: the cord moves only as far as a surface can push it in a
//     step (6 m/s x dt). A surface that engages and would move the cord
//     farther (a round surface's tangent plane claiming the cord far from
//     where it is, or a link first meeting the cord deep past an end) does
//     not hold it that step: it would store energy no surface gave. The cord
//     then passes that surface until it meets it within the step's reach.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "leg_model/scalar_math.hpp"
#include "sim_obstacles/contact_feature.hpp"
#include "sim_obstacles/force_law.hpp"

namespace untangle {
namespace sim {

using Vec2d = Eigen::Vector2d;

/// The narrowest wedge two surfaces of one leg side hold a cord in as a corner
/// (rad): 30 deg. Spirit's knee crook stays wider than this up to 150 deg of
/// knee flexion (the links' interior angle is pi - q_knee), beyond any walking
/// or retraction pose; narrower is a pinch, resolved as one contact.
constexpr double kPinchOpeningMin_rad = 0.52359877559829887;
/// -cos(kPinchOpeningMin_rad): two engaged normals whose dot product is below
/// this pinch the cord (the normals of a wedge of opening beta meet at pi - beta).
constexpr double kPinchNormalDot = -0.86602540378443865;
/// The most one feature's force can be, as a multiple of its law's force:
/// 1 / sin(kPinchOpeningMin_rad).
constexpr double kFeatureForceFactor = 2.0;
/// A surface's contact point is on the surface within this (m). A sphere's
/// tangent line stands in for the sphere in the solve: 1 mm off the toe
/// (0.02 m) is 6 mm along the tangent from the tangent point.
constexpr double kOnSurfaceTolerance_m = 1e-3;

enum LegFeature : int {
  kHipPodSurface = 0,
  kUpperLinkSurface = 1,
  kKneeSurface = 2,
  kLowerLinkSurface = 3,
  kToeSurface = 4
};
constexpr int kLegFeatureCount = 5;

/// The timeline's name of a leg feature (hip_pod ... toe).
ContactFeature contact_feature_of(int leg_feature);
/// The two links are segments (capsule sides); the rest are spheres.
constexpr bool is_segment_feature(int leg_feature) {
  return leg_feature == kUpperLinkSurface || leg_feature == kLowerLinkSurface;
}

/// One leg side's contact geometry in the world (x, z) at one plant step.
struct LegSurfaces {
  Vec2d hip = Vec2d::Zero();
  Vec2d knee = Vec2d::Zero();
  Vec2d foot = Vec2d::Zero();
  double pod_radius_m = 0.055;     ///< hip pod round the hip; <= 0: no pod
  double upper_radius_m = 0.0275;  ///< upper link capsule, and the knee sphere
  double lower_radius_m = 0.013;
  double toe_radius_m = 0.02;
};

/// What one (cord, leg side) pair remembers between plant steps.
struct CordLegMemory {
  std::array<bool, kLegFeatureCount> engaged{};
  /// When each feature engaged (this pair's count of engagements): a pinch keeps the earlier.
  std::array<uint32_t, kLegFeatureCount> engaged_order{};
  uint32_t engagements = 0;
  std::array<double, kLegFeatureCount> side{};  ///< segments: +1 / -1 side of the centreline normal, 0 not yet seen
  /// Spheres: unit vector from the centre to the contact point, and the centre at the last step.
  std::array<Vec2d, kLegFeatureCount> direction{Vec2d::Zero(), Vec2d::Zero(), Vec2d::Zero(), Vec2d::Zero(),
                                                Vec2d::Zero()};
  std::array<Vec2d, kLegFeatureCount> centre{Vec2d::Zero(), Vec2d::Zero(), Vec2d::Zero(), Vec2d::Zero(),
                                             Vec2d::Zero()};
  Vec2d contact_point = Vec2d::Zero();  ///< where the cord was last held (valid while any is engaged)
  double deflection_m = 0.0;           ///< |p - c| last step (0 when free)
  bool any_engaged() const {
    for (bool e : engaged)
      if (e) return true;
    return false;
  }
};

/// The force one feature puts on the robot.
struct FeatureForce {
  bool active = false;
  Vec2d force_N = Vec2d::Zero();  ///< on the robot, world (x, z)
  Vec2d point_m = Vec2d::Zero();  ///< the surface point on its line of action (world)
  int link = 0;                   ///< 0 upper, 1 lower: the link it acts on; -1 the body (hip pod)
  double along = 0.0;             ///< where, as a fraction of the link from its joint (0) to its end (1)
  bool capped = false;            ///< it was cut to the bound (the geometry should never need it)
};

struct CordContact {
  bool touching = false;        ///< some surface holds the cord out of its rest point
  double deflection_m = 0.0;
  double deflection_rate_mps = 0.0;
  double force_N = 0.0;         ///< the law's force magnitude
  Vec2d contact_point = Vec2d::Zero();
  std::array<FeatureForce, kLegFeatureCount> features{};
};

/// One step of the (cord, leg side) contact: updates the memory, returns the
/// forces (the law's force, split over the surfaces that hold the cord). dt
/// is the plant step (for the deflection rate).
CordContact cord_leg_contact(const Vec2d& rest_m, const LegSurfaces& leg, const ForceLaw& law, double dt_s,
                             CordLegMemory& memory);

/// The torso as a box (length along the body's x, height along its z) centred
/// on the body position and pitched with it. The face a cord enters through is
/// remembered the same way; the cord slides off over a face's edge.
struct TorsoBox {
  Vec2d centre = Vec2d::Zero();
  SinCos<double> rotation{0.0, 1.0};  ///< the body's (Plant::body_rotation()): body frame -> world
  double half_length_m = 0.1675;
  double half_height_m = 0.052;
};

struct CordTorsoMemory {
  int face = -1;                 ///< -1 free; 0 +x, 1 -x, 2 +z, 3 -z (body frame)
  double deflection_m = 0.0;
};

struct TorsoContact {
  bool touching = false;
  double deflection_m = 0.0;
  double force_N = 0.0;
  Vec2d force_on_torso_N = Vec2d::Zero();  ///< world
  Vec2d point_m = Vec2d::Zero();  ///< where it acts (world): the held cord point on the face
};

TorsoContact cord_torso_contact(const Vec2d& rest_m, const TorsoBox& box, const ForceLaw& law, double dt_s,
                                CordTorsoMemory& memory);

// ---- building blocks (exposed for tests)

/// {p : normal . p >= offset}
struct HalfPlane {
  Vec2d normal = Vec2d::UnitX();  ///< unit
  double offset = 0.0;
};

/// Nearest point p to c in the intersection of the half-planes, and weights
/// w_k >= 0 with p - c = sum w_k normal_k (the share of each plane in pushing
/// the point out). If the intersection is empty (surfaces closing on the cord
/// like scissors), the most violated plane alone. Returns false if c is
/// inside every half-plane (p = c, no contact). Callers remove pinching pairs
/// first (cord_leg_contact); a corner of nearly opposed planes is still solved
/// exactly here.
bool project_onto_half_planes(const Vec2d& c, const HalfPlane* planes, int count, Vec2d& p, double* weights);

/// `direction` turned toward `target` (both unit) by at most `max_turn_rad`.
Vec2d turn_toward(const Vec2d& direction, const Vec2d& target, double max_turn_rad);

}  // namespace sim
}  // namespace untangle
