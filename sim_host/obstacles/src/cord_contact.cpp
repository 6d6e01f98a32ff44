#include "sim_obstacles/cord_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "leg_model/sagittal_chain.hpp"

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
/// A cord moves only as far as the surfaces push it in a step: the fastest
/// surface (a foot at 6 m/s) travels 6 m/s x dt (2 mm in a 1/3 ms plant step). A surface
/// that engages and would move the cord farther (its tangent plane, a stand-in
/// for a round surface, claims the cord far from where it is; or a link first
/// meets the cord deep, having come along its axis past an end) does not hold
/// it this step: otherwise the contact would store energy no surface gave it
/// (measured: 3 J in one step, a rope round a hip pod; 8 J, a stiff net strand
/// on a shin).
constexpr double kMaxSurfaceSpeed_mps = 6.0;

double side_of(double v) { return v < 0.0 ? -1.0 : 1.0; }

/// u rotated by +90 degrees in the (x, z) plane.
Vec2d perpendicular(const Vec2d& u) { return Vec2d(-u.y(), u.x()); }

double cross(const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); }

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

/// One feature's shape at this step: a segment (capsule side) or a sphere.
struct Shape {
  Segment segment;      ///< segments
  Vec2d centre;         ///< spheres
  double radius_m;
};

std::array<Shape, kLegFeatureCount> leg_shapes(const LegSurfaces& leg) {
  std::array<Shape, kLegFeatureCount> s{};
  s[kHipPodSurface].centre = leg.hip;
  s[kHipPodSurface].radius_m = leg.pod_radius_m;
  s[kUpperLinkSurface].segment = make_segment(leg.hip, leg.knee);
  s[kUpperLinkSurface].radius_m = leg.upper_radius_m;
  s[kKneeSurface].centre = leg.knee;
  s[kKneeSurface].radius_m = leg.upper_radius_m;  // the upper link capsule's round end
  s[kLowerLinkSurface].segment = make_segment(leg.knee, leg.foot);
  s[kLowerLinkSurface].radius_m = leg.lower_radius_m;
  s[kToeSurface].centre = leg.foot;
  s[kToeSurface].radius_m = leg.toe_radius_m;
  return s;
}

void engage(CordLegMemory& mem, int f) {
  mem.engaged[static_cast<size_t>(f)] = true;
  mem.engaged_order[static_cast<size_t>(f)] = ++mem.engagements;
}

/// Before the solve: a segment lets go of a cord that has slid past one of its
/// ends; a free segment tracks which side the cord is on, and engages (that
/// side frozen) when the cord comes within the radius inside its span.
void update_segment(const Vec2d& held, const Shape& shape, int f, CordLegMemory& mem) {
  const size_t k = static_cast<size_t>(f);
  const Segment& seg = shape.segment;
  const Vec2d d = held - seg.start;
  const double along = d.dot(seg.along);
  const double across = d.dot(seg.normal);
  const bool in_span = along >= 0.0 && along <= seg.length_m;
  if (mem.engaged[k]) {
    if (!in_span) mem.engaged[k] = false;  // slid off an end; the side is kept until the next free step
    return;
  }
  if (mem.side[k] == 0.0) mem.side[k] = side_of(across);  // first sight of this cord
  if (in_span && std::fabs(across) < shape.radius_m) {
    engage(mem, f);  // met from the side it was on
  } else {
    mem.side[k] = side_of(across);  // free: follow the cord
  }
}

/// Where a frictionless cord held on a sphere slides to: the direction of its
/// rest point when that is on the contact's side (the stable equilibrium), else
/// sideways toward it (never through the centre).
Vec2d sphere_slide_target(const Vec2d& rest, const Vec2d& centre, double radius_m, const Vec2d& direction) {
  const Vec2d d = rest - centre;
  const double ahead = d.dot(direction);
  if (ahead > 0.0) return d / d.norm();
  const Vec2d moved = radius_m * direction + (d - ahead * direction);  // norm >= radius > 0
  return moved / moved.norm();
}

/// Before the solve: an engaged sphere turns its contact direction toward
/// where the cord slides, but by no more than the surface slid under the cord
/// (|centre moved| / radius: the cord is held still in the world); a free
/// sphere engages when the held cord point comes inside it.
void update_sphere(const Vec2d& rest, const Vec2d& held, const Shape& shape, int f, CordLegMemory& mem) {
  const size_t k = static_cast<size_t>(f);
  if (!(shape.radius_m > 0.0)) return;
  if (mem.engaged[k]) {
    const Vec2d target = sphere_slide_target(rest, shape.centre, shape.radius_m, mem.direction[k]);
    const double slide_m = (shape.centre - mem.centre[k]).norm();
    mem.direction[k] = turn_toward(mem.direction[k], target, slide_m / shape.radius_m);
    mem.centre[k] = shape.centre;
    return;
  }
  const Vec2d d = held - shape.centre;
  const double r = d.norm();
  if (r < shape.radius_m) {
    engage(mem, f);
    mem.direction[k] = r > 0.0 ? Vec2d(d / r) : Vec2d(Vec2d::UnitX());
    mem.centre[k] = shape.centre;
  }
}

HalfPlane feature_plane(const Shape& shape, int f, const CordLegMemory& mem) {
  const size_t k = static_cast<size_t>(f);
  HalfPlane h;
  if (is_segment_feature(f)) {
    h.normal = mem.side[k] * shape.segment.normal;
    h.offset = h.normal.dot(shape.segment.start) + shape.radius_m;
  } else {
    h.normal = mem.direction[k];
    h.offset = h.normal.dot(shape.centre) + shape.radius_m;
  }
  return h;
}

/// The point lies on the feature's surface (not just on its plane).
bool on_surface(const Shape& shape, int f, const Vec2d& p) {
  if (is_segment_feature(f)) {
    const Segment& s = shape.segment;
    const Vec2d d = p - s.start;
    const double along = d.dot(s.along);
    return along >= -kOnSurfaceTolerance_m && along <= s.length_m + kOnSurfaceTolerance_m &&
           std::fabs(std::fabs(d.dot(s.normal)) - shape.radius_m) <= kOnSurfaceTolerance_m;
  }
  return std::fabs((p - shape.centre).norm() - shape.radius_m) <= kOnSurfaceTolerance_m;
}

bool feasible(const Vec2d& q, const HalfPlane* planes, int count) {
  for (int k = 0; k < count; ++k)
    if (planes[k].normal.dot(q) < planes[k].offset - kFeasibleTolerance_m) return false;
  return true;
}

/// The engaged features and their planes for this step.
struct ActiveSet {
  int count = 0;
  int feature[kLegFeatureCount];
  HalfPlane plane[kLegFeatureCount];
  void remove(int i) {
    for (int j = i + 1; j < count; ++j) {
      feature[j - 1] = feature[j];
      plane[j - 1] = plane[j];
    }
    --count;
  }
};

/// Drops the later of every pinching pair (normals closer to opposed than
/// kPinchNormalDot): features are taken in the order they engaged (same step:
/// the one the rest point is deeper behind first), and each is kept only if it
/// pinches none kept before it. A dropped segment forgets its side, which the
/// pinch made doubtful: it is seen again from the held point.
void resolve_pinches(const Vec2d& rest, CordLegMemory& mem, ActiveSet& set) {
  int order[kLegFeatureCount];
  for (int i = 0; i < set.count; ++i) order[i] = i;
  auto depth = [&](int i) { return set.plane[i].offset - set.plane[i].normal.dot(rest); };
  auto earlier = [&](int a, int b) {
    const uint32_t oa = mem.engaged_order[static_cast<size_t>(set.feature[a])];
    const uint32_t ob = mem.engaged_order[static_cast<size_t>(set.feature[b])];
    return oa != ob ? oa < ob : depth(a) > depth(b);
  };
  for (int a = 1; a < set.count; ++a)  // insertion sort: at most five
    for (int b = a; b > 0 && earlier(order[b], order[b - 1]); --b) std::swap(order[b], order[b - 1]);
  bool keep[kLegFeatureCount] = {};
  for (int a = 0; a < set.count; ++a) {
    const int i = order[a];
    keep[i] = true;
    for (int b = 0; b < a; ++b) {
      const int j = order[b];
      if (keep[j] && set.plane[i].normal.dot(set.plane[j].normal) < kPinchNormalDot) keep[i] = false;
    }
  }
  for (int i = set.count - 1; i >= 0; --i) {
    if (keep[i]) continue;
    const size_t f = static_cast<size_t>(set.feature[i]);
    mem.engaged[f] = false;
    if (is_segment_feature(set.feature[i])) mem.side[f] = 0.0;
    set.remove(i);
  }
}

/// Projects the rest point on the engaged planes; a surface whose share of
/// the point is not on it lets go and the rest is solved again. False: nothing
/// holds the cord.
bool solve_on_surfaces(const Vec2d& rest, const std::array<Shape, kLegFeatureCount>& shapes, CordLegMemory& mem,
                       ActiveSet& set, Vec2d& p, double* w) {
  for (;;) {
    if (set.count == 0 || !project_onto_half_planes(rest, set.plane, set.count, p, w)) return false;
    bool dropped = false;
    for (int i = set.count - 1; i >= 0; --i) {
      const int f = set.feature[i];
      if (w[i] <= 0.0 || on_surface(shapes[static_cast<size_t>(f)], f, p)) continue;
      mem.engaged[static_cast<size_t>(f)] = false;
      set.remove(i);
      dropped = true;
    }
    if (!dropped) return true;
  }
}

void release_all(const Vec2d& rest, CordLegMemory& mem) {
  mem.engaged.fill(false);
  mem.contact_point = rest;
  mem.deflection_m = 0.0;
}

/// The feature's force on the robot: its push on the cord, reversed.
FeatureForce feature_force(const Shape& shape, int f, const HalfPlane& plane, const Vec2d& p, double push_N,
                           double bound_N) {
  FeatureForce ff;
  ff.active = true;
  ff.capped = push_N > bound_N;
  ff.force_N = -std::min(push_N, bound_N) * plane.normal;
  if (is_segment_feature(f)) {
    const Segment& s = shape.segment;
    ff.point_m = p;
    ff.link = f == kUpperLinkSurface ? 0 : 1;
    ff.along = s.length_m > 0.0 ? std::clamp((p - s.start).dot(s.along) / s.length_m, 0.0, 1.0) : 0.0;
  } else {
    ff.point_m = shape.centre + shape.radius_m * plane.normal;
    // Knee sphere: the end of the upper link; toe: the end of the lower; pod: the body.
    ff.link = f == kHipPodSurface ? -1 : (f == kKneeSurface ? 0 : 1);
    ff.along = f == kHipPodSurface ? 0.0 : 1.0;
  }
  return ff;
}

}  // namespace

ContactFeature contact_feature_of(int leg_feature) {
  switch (leg_feature) {
    case kHipPodSurface: return ContactFeature::kHipPod;
    case kUpperLinkSurface: return ContactFeature::kUpperLink;
    case kKneeSurface: return ContactFeature::kKnee;
    case kLowerLinkSurface: return ContactFeature::kLowerLink;
    default: return ContactFeature::kToe;
  }
}

Vec2d turn_toward(const Vec2d& direction, const Vec2d& target, double max_turn_rad) {
  const double angle = std::atan2(cross(direction, target), direction.dot(target));
  if (std::fabs(angle) <= max_turn_rad) return target;
  const double a = angle > 0.0 ? max_turn_rad : -max_turn_rad;
  const double c = std::cos(a);
  const double s = std::sin(a);
  return Vec2d(c * direction.x() - s * direction.y(), s * direction.x() + c * direction.y());
}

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
  const bool was_held = mem.any_engaged();
  const std::array<bool, kLegFeatureCount> engaged_before = mem.engaged;
  const Vec2d held = was_held ? mem.contact_point : rest;
  const std::array<Shape, kLegFeatureCount> shapes = leg_shapes(leg);
  for (int f = 0; f < kLegFeatureCount; ++f) {
    if (is_segment_feature(f))
      update_segment(held, shapes[static_cast<size_t>(f)], f, mem);
    else
      update_sphere(rest, held, shapes[static_cast<size_t>(f)], f, mem);
  }

  ActiveSet set;
  for (int f = 0; f < kLegFeatureCount; ++f) {
    if (!mem.engaged[static_cast<size_t>(f)]) continue;
    set.plane[set.count] = feature_plane(shapes[static_cast<size_t>(f)], f, mem);
    set.feature[set.count++] = f;
  }
  resolve_pinches(rest, mem, set);
  Vec2d p;
  double w[kLegFeatureCount];
  bool solved = solve_on_surfaces(rest, shapes, mem, set, p, w);
  if (solved && (p - held).norm() > kMaxSurfaceSpeed_mps * dt_s) {
    // The held point jumped: the surfaces that engaged this step let it be.
    bool dropped = false;
    for (int i = set.count - 1; i >= 0; --i) {
      const size_t f = static_cast<size_t>(set.feature[i]);
      if (engaged_before[f]) continue;
      mem.engaged[f] = false;
      set.remove(i);
      dropped = true;
    }
    if (dropped) solved = solve_on_surfaces(rest, shapes, mem, set, p, w);
  }
  if (!solved) {
    release_all(rest, mem);  // the cord is back at rest: nothing holds it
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
  const double bound_N = kFeatureForceFactor * out.force_N;
  for (int i = 0; i < set.count; ++i) {
    const int f = set.feature[i];
    if (w[i] <= 0.0) {
      // Not pressing: let go once the cord sits clearly off this surface.
      if (set.plane[i].normal.dot(p) - set.plane[i].offset > kReleaseGap_m) mem.engaged[static_cast<size_t>(f)] = false;
      continue;
    }
    out.features[static_cast<size_t>(f)] =
        feature_force(shapes[static_cast<size_t>(f)], f, set.plane[i], p, per_weight * w[i], bound_N);
  }
  mem.contact_point = p;
  mem.deflection_m = deflection;
  return out;
}

TorsoContact cord_torso_contact(const Vec2d& rest, const TorsoBox& box, const ForceLaw& law, double dt_s,
                                CordTorsoMemory& mem) {
  using G = SagittalGeometry<double>;
  TorsoContact out;
  // The box's own frame: the rest point relative to the centre, turned back by the pitch.
  const SinCos<double> to_body{-box.rotation.sin, box.rotation.cos};
  const Vec2d d = G::rotate(to_body, Vec2d(rest - box.centre));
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
  const Vec2d normal_world = G::rotate(box.rotation, normals[f]);
  out.force_on_torso_N = -out.force_N * normal_world;
  out.point_m = rest + out.deflection_m * normal_world;  // on the face: the rest point pushed out along its normal
  mem.deflection_m = out.deflection_m;
  return out;
}

}  // namespace sim
}  // namespace untangle
