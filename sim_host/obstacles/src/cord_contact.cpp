#include "sim_obstacles/cord_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace untangle {
namespace sim {

namespace {

/// A constraint counts as met within this (m): the projection puts points
/// exactly on planes, up to rounding.
constexpr double kFeasibleTolerance_m = 1e-10;
/// A surface that no longer presses the cord lets go once the cord sits this
/// far off it (m): 0.1 mm, far below any deflection that matters and far above
/// rounding, so a surface that just touches does not chatter on and off.
constexpr double kReleaseGap_m = 1e-4;

double side_of(double v) { return v < 0.0 ? -1.0 : 1.0; }

/// u rotated by +90 degrees in the (x, z) plane.
Vec2d perpendicular(const Vec2d& u) { return Vec2d(-u.y(), u.x()); }

struct Segment {
  Vec2d start;
  Vec2d along;   ///< unit, start -> end
  Vec2d normal;  ///< unit, perpendicular(along)
  double length_m;
};

Segment make_segment(const Vec2d& start, const Vec2d& end) {
  Segment s;
  s.start = start;
  const Vec2d d = end - start;
  s.length_m = d.norm();
  s.along = s.length_m > 0.0 ? Vec2d(d / s.length_m) : Vec2d(Vec2d::UnitX());
  s.normal = perpendicular(s.along);
  return s;
}

/// Before the solve: a segment lets go of a cord that has slid past one of its
/// ends; a free segment tracks which side the cord is on, and engages (that
/// side frozen) when the cord comes within the radius inside its span.
void update_segment(const Vec2d& held, const Segment& seg, double radius_m, bool& engaged, double& side) {
  const Vec2d d = held - seg.start;
  const double along = d.dot(seg.along);
  const double across = d.dot(seg.normal);
  const bool in_span = along >= 0.0 && along <= seg.length_m;
  if (engaged) {
    if (!in_span) engaged = false;  // slid off an end; the side is kept until the next free step
    return;
  }
  if (side == 0.0) side = side_of(across);  // first sight of this cord
  if (in_span && std::fabs(across) < radius_m) {
    engaged = true;  // met from the side it was on
  } else {
    side = side_of(across);  // free: follow the cord
  }
}

HalfPlane segment_plane(const Segment& seg, double radius_m, double side) {
  HalfPlane h;
  h.normal = side * seg.normal;
  h.offset = h.normal.dot(seg.start) + radius_m;
  return h;
}

/// Before the solve: an engaged sphere turns its contact direction by the
/// cord sliding round it (frictionless: toward the projection of the rest
/// point on the tangent plane; this never flips through the centre); a free
/// sphere engages when the held cord point comes inside it.
void update_sphere(const Vec2d& rest, const Vec2d& held, const Vec2d& centre, double radius_m, bool& engaged,
                   Vec2d& direction) {
  if (engaged) {
    const Vec2d d = rest - centre;
    const Vec2d tangential = d - d.dot(direction) * direction;
    const Vec2d moved = radius_m * direction + tangential;  // norm >= radius > 0
    direction = moved / moved.norm();
    return;
  }
  const Vec2d d = held - centre;
  const double r = d.norm();
  if (r < radius_m) {
    engaged = true;
    direction = r > 0.0 ? Vec2d(d / r) : Vec2d(Vec2d::UnitX());
  }
}

HalfPlane sphere_plane(const Vec2d& centre, double radius_m, const Vec2d& direction) {
  HalfPlane h;
  h.normal = direction;
  h.offset = direction.dot(centre) + radius_m;
  return h;
}

bool feasible(const Vec2d& q, const HalfPlane* planes, int count) {
  for (int k = 0; k < count; ++k)
    if (planes[k].normal.dot(q) < planes[k].offset - kFeasibleTolerance_m) return false;
  return true;
}

}  // namespace

bool project_onto_half_planes(const Vec2d& c, const HalfPlane* planes, int count, Vec2d& p, double* weights) {
  for (int k = 0; k < count; ++k) weights[k] = 0.0;
  p = c;
  int most_violated = -1;
  double worst = 0.0;
  for (int k = 0; k < count; ++k) {
    const double v = planes[k].offset - planes[k].normal.dot(c);
    if (v > worst) {
      worst = v;
      most_violated = k;
    }
  }
  if (most_violated < 0) return false;
  // The projection lies on one plane or on the corner of two (2-D): try each,
  // keep the nearest feasible one (for a convex region that is the projection).
  double best = std::numeric_limits<double>::infinity();
  Vec2d best_p = c;
  double best_w[2] = {0.0, 0.0};
  int best_planes[2] = {-1, -1};
  for (int k = 0; k < count; ++k) {
    const double v = planes[k].offset - planes[k].normal.dot(c);
    if (v <= 0.0) continue;
    const Vec2d q = c + v * planes[k].normal;
    const double dist = v;
    if (dist < best && feasible(q, planes, count)) {
      best = dist;
      best_p = q;
      best_w[0] = v;
      best_w[1] = 0.0;
      best_planes[0] = k;
      best_planes[1] = -1;
    }
  }
  for (int j = 0; j < count; ++j) {
    for (int k = j + 1; k < count; ++k) {
      // Corner: m_j . q = b_j and m_k . q = b_k; weights: w_j m_j + w_k m_k = q - c,
      // both >= 0 for a projection. 2x2 systems by Cramer's rule.
      const Vec2d& mj = planes[j].normal;
      const Vec2d& mk = planes[k].normal;
      const double det = mj.x() * mk.y() - mj.y() * mk.x();
      if (std::fabs(det) < 1e-9) continue;  // parallel: covered by the single-plane cases
      const double bj = planes[j].offset;
      const double bk = planes[k].offset;
      const Vec2d q((bj * mk.y() - bk * mj.y()) / det, (mj.x() * bk - mk.x() * bj) / det);
      const Vec2d r = q - c;
      const Vec2d w((r.x() * mk.y() - r.y() * mk.x()) / det, (mj.x() * r.y() - mj.y() * r.x()) / det);
      if (w(0) < -kFeasibleTolerance_m || w(1) < -kFeasibleTolerance_m) continue;
      const double dist = (q - c).norm();
      if (dist < best && feasible(q, planes, count)) {
        best = dist;
        best_p = q;
        best_w[0] = std::max(0.0, w(0));
        best_w[1] = std::max(0.0, w(1));
        best_planes[0] = j;
        best_planes[1] = k;
      }
    }
  }
  if (best_planes[0] < 0) {
    // Empty intersection (surfaces closing on the cord): the deepest alone.
    p = c + worst * planes[most_violated].normal;
    weights[most_violated] = worst;
    return true;
  }
  p = best_p;
  weights[best_planes[0]] = best_w[0];
  if (best_planes[1] >= 0) weights[best_planes[1]] = best_w[1];
  return true;
}

CordContact cord_leg_contact(const Vec2d& rest, const LegSurfaces& leg, const ForceLaw& law, double dt_s,
                             CordLegMemory& mem) {
  CordContact out;
  const Vec2d held = mem.any_engaged() ? mem.contact_point : rest;
  const Segment segments[2] = {make_segment(leg.hip, leg.knee), make_segment(leg.knee, leg.foot)};
  const Vec2d centres[2] = {leg.knee, leg.foot};
  const double sphere_radius[2] = {leg.link_radius_m, leg.toe_radius_m};
  for (int k = 0; k < 2; ++k) update_segment(held, segments[k], leg.link_radius_m, mem.engaged[k], mem.side[k]);
  for (int j = 0; j < 2; ++j)
    update_sphere(rest, held, centres[j], sphere_radius[j], mem.engaged[2 + j], mem.sphere_direction[j]);

  HalfPlane planes[kLegFeatureCount];
  int feature_of[kLegFeatureCount];
  int count = 0;
  for (int f = 0; f < kLegFeatureCount; ++f) {
    if (!mem.engaged[f]) continue;
    planes[count] = f < 2 ? segment_plane(segments[f], leg.link_radius_m, mem.side[f])
                          : sphere_plane(centres[f - 2], sphere_radius[f - 2], mem.sphere_direction[f - 2]);
    feature_of[count++] = f;
  }
  Vec2d p;
  double w[kLegFeatureCount];
  if (count == 0 || !project_onto_half_planes(rest, planes, count, p, w)) {
    // The cord is back at rest: nothing holds it.
    mem.engaged.fill(false);
    mem.contact_point = rest;
    mem.deflection_m = 0.0;
    return out;
  }
  const double deflection = (p - rest).norm();
  out.touching = true;
  out.deflection_m = deflection;
  out.deflection_rate_mps = (deflection - mem.deflection_m) / dt_s;
  out.force_N = law_force_N(law, deflection, out.deflection_rate_mps);
  out.contact_point = p;
  // The cord point is in equilibrium: sum of the surfaces' pushes lambda_k m_k
  // = F (p - c) / |p - c|, and p - c = sum w_k m_k, so lambda_k = F w_k / |p - c|.
  const double per_weight = deflection > 0.0 ? out.force_N / deflection : 0.0;
  for (int i = 0; i < count; ++i) {
    const int f = feature_of[i];
    if (w[i] <= 0.0) {
      // Not pressing: let go once the cord sits clearly off this surface.
      if (planes[i].normal.dot(p) - planes[i].offset > kReleaseGap_m) mem.engaged[static_cast<size_t>(f)] = false;
      continue;
    }
    FeatureForce& ff = out.features[static_cast<size_t>(f)];
    ff.active = true;
    ff.force_N = -per_weight * w[i] * planes[i].normal;
    if (f < 2) {
      const Segment& s = segments[f];
      ff.link = f;
      ff.along = s.length_m > 0.0 ? std::clamp((p - s.start).dot(s.along) / s.length_m, 0.0, 1.0) : 0.0;
    } else {
      // Knee sphere: the end of the upper link; toe: the end of the lower.
      ff.link = f == kKneeSurface ? 0 : 1;
      ff.along = 1.0;
    }
  }
  mem.contact_point = p;
  mem.deflection_m = deflection;
  return out;
}

TorsoContact cord_torso_contact(const Vec2d& rest, const TorsoBox& box, const ForceLaw& law, double dt_s,
                                CordTorsoMemory& mem) {
  TorsoContact out;
  const Vec2d d = rest - box.centre;
  // Faces 0 +x, 1 -x, 2 +z, 3 -z: outward normal, penetration of the rest
  // point through the face, its coordinate along the face and the face's half span.
  const Vec2d normals[4] = {Vec2d::UnitX(), -Vec2d::UnitX(), Vec2d::UnitY(), -Vec2d::UnitY()};
  const double half_depth[4] = {box.half_length_m, box.half_length_m, box.half_height_m, box.half_height_m};
  const double half_span[4] = {box.half_height_m, box.half_height_m, box.half_length_m, box.half_length_m};
  auto penetration = [&](int f) { return half_depth[f] - normals[f].dot(d); };
  auto along = [&](int f) { return f < 2 ? d.y() : d.x(); };
  if (mem.face >= 0) {
    const int f = mem.face;
    if (penetration(f) <= 0.0 || std::fabs(along(f)) > half_span[f]) mem.face = -1;  // back at rest, or slid off an edge
  } else if (std::fabs(d.x()) < box.half_length_m && std::fabs(d.y()) < box.half_height_m) {
    // Entered this step (the box moves < 1 mm per step): through the face it is least deep behind.
    int best = 0;
    for (int f = 1; f < 4; ++f)
      if (penetration(f) < penetration(best)) best = f;
    mem.face = best;
  }
  if (mem.face < 0) {
    mem.deflection_m = 0.0;
    return out;
  }
  const int f = mem.face;
  out.touching = true;
  out.deflection_m = penetration(f);
  const double rate = (out.deflection_m - mem.deflection_m) / dt_s;
  out.force_N = law_force_N(law, out.deflection_m, rate);
  out.force_on_torso_N = -out.force_N * normals[f];
  out.point_m = rest + out.deflection_m * normals[f];
  mem.deflection_m = out.deflection_m;
  return out;
}

}  // namespace sim
}  // namespace untangle
