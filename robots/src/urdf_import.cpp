#include "urdf_import.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "strict_yaml.hpp"

namespace untangle {
namespace robots {
namespace detail {

namespace {

// A product of inertia up to this fraction of the link's largest moment is
// rounding in the file, not a rotated body.
constexpr double kProductTolerance = 1e-9;
// An origin's rotation within this of the identity (quaternion components) is zero rpy.
constexpr double kRotationTolerance = 1e-12;

/// Keeps urdfdom's console_bridge messages (its only account of a parse
/// failure) instead of printing them, so the refusal can carry the first one.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw UrdfImportError{"urdf.file", "\"" + path + "\" is not a readable file"};
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDFFile(path);
  } catch (const std::exception& e) {
    handler.first_error = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  // urdfdom reports some bad values (an inertia element that is not a number)
  // as an error and goes on with a zero in its place: any error refuses.
  if (!model || !handler.first_error.empty()) {
    std::string why = handler.first_error.empty() ? std::string("no reason given") : handler.first_error;
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    throw UrdfImportError{"urdf.file", "\"" + path + "\" does not parse as a URDF (urdfdom: " + why + ")"};
  }
  return model;
}

Eigen::Vector3d vec(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

bool is_identity(const urdf::Rotation& r) {
  return std::fabs(std::fabs(r.w) - 1.0) <= kRotationTolerance && std::fabs(r.x) <= kRotationTolerance &&
         std::fabs(r.y) <= kRotationTolerance && std::fabs(r.z) <= kRotationTolerance;
}

std::string rpy_text(const urdf::Rotation& r) {
  double roll = 0, pitch = 0, yaw = 0;
  r.getRPY(roll, pitch, yaw);
  return num(roll + 0.0) + " " + num(pitch + 0.0) + " " + num(yaw + 0.0);  // + 0.0: no "-0"
}

/// A rigid body as mass, COM and the full inertia tensor about the COM, in one frame.
struct Body {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();
};

/// Inertia about `point` of a body whose COM is `com`, from its inertia about the COM.
Eigen::Matrix3d shifted(const Body& b, const Eigen::Vector3d& point) {
  const Eigen::Vector3d d = b.com_m - point;
  return b.inertia_kgm2 + b.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

/// The two bodies as one (parallel-axis theorem).
Body combined(const Body& a, const Body& b) {
  Body out;
  out.mass_kg = a.mass_kg + b.mass_kg;
  if (!(out.mass_kg > 0.0)) return out;
  out.com_m = (a.mass_kg * a.com_m + b.mass_kg * b.com_m) / out.mass_kg;
  out.inertia_kgm2 = shifted(a, out.com_m) + shifted(b, out.com_m);
  return out;
}

/// The link's own inertial, in the link frame; refused when it is not
/// diagonal in axes parallel to the link frame (the model has no rotation).
Body own_body(const urdf::Link& link, const std::string& key) {
  Body b;
  if (!link.inertial) return b;
  const urdf::Inertial& in = *link.inertial;
  if (!is_identity(in.origin.rotation))
    throw UrdfImportError{key, "link \"" + link.name + "\" has an inertial origin with rpy " +
                                   rpy_text(in.origin.rotation) +
                                   ": the leg model needs the principal axes parallel to the joint frame (rpy 0 0 0)"};
  const double largest = std::fmax(std::fabs(in.ixx), std::fmax(std::fabs(in.iyy), std::fabs(in.izz)));
  const double product = std::fmax(std::fabs(in.ixy), std::fmax(std::fabs(in.ixz), std::fabs(in.iyz)));
  if (product > kProductTolerance * largest)
    throw UrdfImportError{key, "link \"" + link.name + "\" has products of inertia (ixy " + num(in.ixy) + ", ixz " +
                                   num(in.ixz) + ", iyz " + num(in.iyz) +
                                   " kg m^2) beyond 1e-9 of its largest moment " + num(largest) +
                                   " kg m^2: the leg model needs a diagonal inertia in the joint frame"};
  if (!(in.mass > 0.0))
    throw UrdfImportError{key, "link \"" + link.name + "\" has mass " + num(in.mass) + " kg: a mass must be positive"};
  b.mass_kg = in.mass;
  b.com_m = vec(in.origin.position);
  b.inertia_kgm2 = Eigen::Vector3d(in.ixx, in.iyy, in.izz).asDiagonal();
  return b;
}

/// `link` and, recursively, every link fixed to it except through `skip`
/// (the next joint of the chain). A moving joint off the chain is refused:
/// the model has exactly one joint per link.
Body folded_body(const urdf::Link& link, const std::string& skip, const std::string& key) {
  Body b = own_body(link, key);
  for (const urdf::JointSharedPtr& j : link.child_joints) {
    if (j->name == skip) continue;
    if (j->type != urdf::Joint::FIXED)
      throw UrdfImportError{key, "joint \"" + j->name + "\" moves link \"" + j->child_link_name +
                                     "\" off the leg's chain at link \"" + link.name +
                                     "\": only fixed links (feet, rotors) can be folded into a link"};
    if (!is_identity(j->parent_to_joint_origin_transform.rotation))
      throw UrdfImportError{key, "fixed joint \"" + j->name + "\" has origin rpy " +
                                     rpy_text(j->parent_to_joint_origin_transform.rotation) +
                                     ": folding it in needs parallel frames (rpy 0 0 0)"};
    Body child;
    for (const urdf::LinkSharedPtr& l : link.child_links)
      if (l->name == j->child_link_name) child = folded_body(*l, "", key);
    child.com_m += vec(j->parent_to_joint_origin_transform.position);
    b = combined(b, child);
  }
  return b;
}

/// `joints[i]` of `names`, checked: it exists, is revolute, hangs off `parent`, has rpy 0.
const urdf::Joint& chain_joint(const urdf::ModelInterface& model, const UrdfLegNames& names, int i,
                               const std::string& parent) {
  const std::string key = "urdf.joints[" + std::to_string(i) + "]";
  const std::string& name = names.joints[static_cast<std::size_t>(i)];
  const urdf::JointConstSharedPtr j = model.getJoint(name);
  if (!j) throw UrdfImportError{key, "the URDF has no joint named \"" + name + "\" (the " + names.corner + " leg)"};
  if (j->type != urdf::Joint::REVOLUTE)
    throw UrdfImportError{
        key, "joint \"" + name + "\" is not revolute: the leg's chain is three revolute joints with limits"};
  if (j->parent_link_name != parent)
    throw UrdfImportError{key, "joint \"" + name + "\" hangs off link \"" + j->parent_link_name + "\", expected \"" +
                                   parent + "\" (the chain runs base, ab/ad, hip, knee)"};
  if (!is_identity(j->parent_to_joint_origin_transform.rotation))
    throw UrdfImportError{key, "joint \"" + name + "\" has origin rpy " +
                                   rpy_text(j->parent_to_joint_origin_transform.rotation) +
                                   ": the leg model needs every joint frame parallel to the base (rpy 0 0 0)"};
  if (!j->limits) throw UrdfImportError{key, "joint \"" + name + "\" has no <limit>"};
  return *j;
}

/// Where the foot link sits in `knee_link`'s frame (through fixed joints only), and its sphere radius.
void find_foot(const urdf::ModelInterface& model, const UrdfLegNames& names, const std::string& knee_link,
               UrdfLeg& leg) {
  const urdf::LinkConstSharedPtr foot = model.getLink(names.foot);
  if (!foot)
    throw UrdfImportError{"urdf.foot",
                          "the URDF has no link named \"" + names.foot + "\" (the " + names.corner + " leg)"};
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  urdf::LinkConstSharedPtr l = foot;
  while (l && l->name != knee_link) {
    const urdf::JointSharedPtr& j = l->parent_joint;
    if (!j || j->type != urdf::Joint::FIXED)
      throw UrdfImportError{"urdf.foot",
                            "link \"" + names.foot + "\" is not fixed to \"" + knee_link + "\", the knee's link"};
    at += vec(j->parent_to_joint_origin_transform.position);
    l = l->getParent();
  }
  if (!l)
    throw UrdfImportError{"urdf.foot",
                          "link \"" + names.foot + "\" is not below \"" + knee_link + "\", the knee's link"};
  leg.foot_m = at;
  for (const urdf::CollisionSharedPtr& c : foot->collision_array) {
    if (c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
      leg.foot_radius_m = static_cast<const urdf::Sphere&>(*c->geometry).radius;
      return;
    }
  }
  throw UrdfImportError{"urdf.foot",
                        "link \"" + names.foot + "\" has no sphere collision: the toe's radius comes from it"};
}

std::optional<double> cylinder_radius(const urdf::Link& link) {
  for (const urdf::CollisionSharedPtr& c : link.collision_array)
    if (c->geometry && c->geometry->type == urdf::Geometry::CYLINDER)
      return static_cast<const urdf::Cylinder&>(*c->geometry).radius;
  return std::nullopt;
}

LinkParams<double> link_params(const Body& b) {
  // Only the diagonal of the folded tensor: a link of the leg model has its
  // principal axes parallel to the joint frame. The own inertias were checked
  // diagonal above; folding an off-axis child (a rotor, the foot) adds
  // products, which are dropped. Iyy, all the sagittal model uses, is exact.
  return LinkParams<double>{b.mass_kg, b.com_m, b.inertia_kgm2.diagonal()};
}

UrdfLeg import_leg(const urdf::ModelInterface& model, const std::string& base, const UrdfLegNames& names) {
  UrdfLeg leg{};
  std::string parent = base;
  const urdf::Joint* joints[3];
  for (int i = 0; i < 3; ++i) {
    joints[i] = &chain_joint(model, names, i, parent);
    parent = joints[i]->child_link_name;
  }
  for (int i = 0; i < 3; ++i) {
    const urdf::Joint& j = *joints[i];
    const auto k = static_cast<std::size_t>(i);
    const std::string key = "urdf.joints[" + std::to_string(i) + "]";
    leg.axis[k] = vec(j.axis);
    leg.origin_m[k] = vec(j.parent_to_joint_origin_transform.position);
    leg.limits[k] = {j.limits->lower, j.limits->upper, j.limits->effort, j.limits->velocity};
    const urdf::LinkConstSharedPtr link = model.getLink(j.child_link_name);
    const std::string next = i < 2 ? joints[i + 1]->name : std::string();
    const Body b = folded_body(*link, next, key);
    if (!(b.mass_kg > 0.0))
      throw UrdfImportError{key, "link \"" + link->name + "\" and its fixed children have no mass"};
    leg.links[k] = link_params(b);
    if (i == 0) leg.abad_cylinder_radius_m = cylinder_radius(*link);
  }
  find_foot(model, names, joints[2]->child_link_name, leg);
  return leg;
}

UrdfBody import_body(const urdf::ModelInterface& model, const std::string& base,
                     const std::array<UrdfLegNames, 4>& legs) {
  const urdf::LinkConstSharedPtr link = model.getLink(base);
  if (!link) throw UrdfImportError{"urdf.base", "the URDF has no link named \"" + base + "\""};
  // The base with what is fixed to it; the legs' first joints are where the
  // chains start, every other moving joint on the base is refused.
  Body b = own_body(*link, "urdf.base");
  for (const urdf::JointSharedPtr& j : link->child_joints) {
    bool is_leg = false;
    for (const UrdfLegNames& n : legs) is_leg = is_leg || j->name == n.joints[0];
    if (is_leg) continue;
    if (j->type != urdf::Joint::FIXED)
      throw UrdfImportError{"urdf.base",
                            "joint \"" + j->name + "\" moves a link on the base that is not one of the four legs"};
    if (!is_identity(j->parent_to_joint_origin_transform.rotation))
      throw UrdfImportError{"urdf.base", "fixed joint \"" + j->name + "\" has origin rpy " +
                                             rpy_text(j->parent_to_joint_origin_transform.rotation) +
                                             ": folding it into the body needs parallel frames (rpy 0 0 0)"};
    Body child;
    for (const urdf::LinkSharedPtr& l : link->child_links)
      if (l->name == j->child_link_name) child = folded_body(*l, "", "urdf.base");
    child.com_m += vec(j->parent_to_joint_origin_transform.position);
    b = combined(b, child);
  }
  if (!(b.mass_kg > 0.0))
    throw UrdfImportError{"urdf.base", "link \"" + base + "\" and its fixed children have no mass"};
  UrdfBody out{b.mass_kg, b.inertia_kgm2(1, 1), std::nullopt};
  for (const urdf::CollisionSharedPtr& c : link->collision_array)
    if (c->geometry && c->geometry->type == urdf::Geometry::BOX)
      out.box_size_m = vec(static_cast<const urdf::Box&>(*c->geometry).dim);
  return out;
}

}  // namespace

UrdfRobot import_urdf(const std::string& urdf_path, const std::string& base, const std::array<UrdfLegNames, 4>& legs) {
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_path);
  UrdfRobot robot{};
  for (std::size_t c = 0; c < 4; ++c) robot.legs[c] = import_leg(*model, base, legs[c]);
  robot.body = import_body(*model, base, legs);
  return robot;
}

}  // namespace detail
}  // namespace robots
}  // namespace untangle
