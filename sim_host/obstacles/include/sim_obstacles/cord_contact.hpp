// Contact of one cord (a point in the sagittal plane that spans the aisle)
// with one leg, or with the torso.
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
// Surfaces of a leg (features):
//   0 upper link: the capsule side of the segment hip -> knee, radius r_link
//   1 lower link: knee -> foot, radius r_link
//   2 knee: a sphere of r_link at the knee (the capsules' round joint), so a
//     cord sliding over the back of the knee passes from one link to the other
//     without a gap
//   3 toe: a sphere of r_toe at the foot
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
#pragma once

#include <array>

#include <Eigen/Core>

#include "sim_obstacles/force_law.hpp"

namespace untangle {
namespace sim {

using Vec2d = Eigen::Vector2d;

enum LegFeature : int { kUpperLinkSurface = 0, kLowerLinkSurface = 1, kKneeSurface = 2, kToeSurface = 3 };
constexpr int kLegFeatureCount = 4;

/// One leg's contact geometry in the world (x, z) at one plant step.
struct LegSurfaces {
  Vec2d hip = Vec2d::Zero();
  Vec2d knee = Vec2d::Zero();
  Vec2d foot = Vec2d::Zero();
  double link_radius_m = 0.013;  ///< both links (the Spirit shin radius)
  double toe_radius_m = 0.02;
};

/// What one (cord, leg) pair remembers between plant steps.
struct CordLegMemory {
  std::array<bool, kLegFeatureCount> engaged{};
  std::array<double, 2> side{};            ///< segments: +1 / -1 side of the centreline normal, 0 not yet seen
  std::array<Vec2d, 2> sphere_direction{Vec2d::Zero(), Vec2d::Zero()};  ///< knee, toe: unit vector from the centre to the contact point
  Vec2d contact_point = Vec2d::Zero();       ///< where the cord was last held (valid while any is engaged)
  double deflection_m = 0.0;               ///< |p - c| last step (0 when free)
  bool any_engaged() const { return engaged[0] || engaged[1] || engaged[2] || engaged[3]; }
};

/// The force one feature puts on the leg.
struct FeatureForce {
  bool active = false;
  Vec2d force_N = Vec2d::Zero();  ///< on the leg, world (x, z)
  int link = 0;                 ///< 0 upper, 1 lower: the link it acts on
  double along = 0.0;           ///< where, as a fraction of the link from its joint (0) to its end (1)
};

struct CordContact {
  bool touching = false;        ///< some surface holds the cord out of its rest point
  double deflection_m = 0.0;
  double deflection_rate_mps = 0.0;
  double force_N = 0.0;         ///< the law's force magnitude
  Vec2d contact_point = Vec2d::Zero();
  std::array<FeatureForce, kLegFeatureCount> features{};
};

/// One step of the (cord, leg) contact: updates the memory, returns the
/// forces on the leg (not yet scaled by anything: the law's force, split over
/// the surfaces that hold the cord). dt is the plant step (for the deflection rate).
CordContact cord_leg_contact(const Vec2d& rest_m, const LegSurfaces& leg, const ForceLaw& law, double dt_s,
                             CordLegMemory& memory);

/// The torso as a box (length along x, height along z) centred on the body
/// position, pitch level. The face a cord enters through is remembered the
/// same way; the cord slides off over a face's edge.
struct TorsoBox {
  Vec2d centre = Vec2d::Zero();
  double half_length_m = 0.1675;
  double half_height_m = 0.052;
};

struct CordTorsoMemory {
  int face = -1;                 ///< -1 free; 0 +x, 1 -x, 2 +z, 3 -z
  double deflection_m = 0.0;
};

struct TorsoContact {
  bool touching = false;
  double deflection_m = 0.0;
  double force_N = 0.0;
  Vec2d force_on_torso_N = Vec2d::Zero();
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
/// inside every half-plane (p = c, no contact).
bool project_onto_half_planes(const Vec2d& c, const HalfPlane* planes, int count, Vec2d& p, double* weights);

}  // namespace sim
}  // namespace untangle
