#include "sim_obstacles/obstacle_spec.hpp"

#include <cstdio>

#include "sim_obstacles/force_law.hpp"

namespace untangle {
namespace sim {

namespace {

struct TypeName {
  ObstacleType type;
  const char* name;
};

constexpr TypeName kTypeNames[] = {
    {ObstacleType::kBungee, "bungee"}, {ObstacleType::kSoftBungee, "soft_bungee"}, {ObstacleType::kRope, "rope"},
    {ObstacleType::kRigid, "rigid"},   {ObstacleType::kWire, "wire"},              {ObstacleType::kNet, "net"},
    {ObstacleType::kVines, "vines"},
};

bool is_cord(ObstacleType t) { return t != ObstacleType::kNet && t != ObstacleType::kVines; }

/// Default small-deflection (or taut, or strand) stiffness of a type; 0 for vines (mixed).
double default_stiffness_Npm(ObstacleType t) {
  switch (t) {
    case ObstacleType::kBungee:
    case ObstacleType::kSoftBungee: return kBungeeStiffness_Npm;
    case ObstacleType::kRope: return kRopeTautStiffness_Npm;
    case ObstacleType::kRigid: return kRigidStiffness_Npm;
    case ObstacleType::kWire: return kWireStiffness_Npm;
    case ObstacleType::kNet: return kNetStrandStiffness_Npm;
    case ObstacleType::kVines: return 0.0;
  }
  return 0.0;
}

std::string format_value(const char* what, double value, const char* unit) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %g %s (assumed)", what, value, unit);
  return buf;
}

}  // namespace

const char* obstacle_type_name(ObstacleType type) {
  for (const TypeName& t : kTypeNames)
    if (t.type == type) return t.name;
  return "unknown";
}

bool parse_obstacle_type(const std::string& name, ObstacleType& type) {
  for (const TypeName& t : kTypeNames) {
    if (name == t.name) {
      type = t.type;
      return true;
    }
  }
  return false;
}

ObstacleSpec obstacle_defaults(const ObstacleSpec& spec) {
  ObstacleSpec s = spec;
  const ObstacleType t = s.type;
  if (is_cord(t)) {
    if (!s.height_m) s.height_m = kDefaultCordHeight_m;
    if (!s.stiffness_Npm) s.stiffness_Npm = default_stiffness_Npm(t);
    if (t == ObstacleType::kRope && !s.slack_m) s.slack_m = kRopeSlack_m;
    if (t == ObstacleType::kWire && !s.break_force_N) s.break_force_N = kWireBreakForce_N;
    const bool bungee = t == ObstacleType::kBungee || t == ObstacleType::kSoftBungee;
    if (bungee && !s.force_scale) s.force_scale = 1.0;
  } else if (t == ObstacleType::kNet) {
    if (!s.height_m) s.height_m = kNetHeight_m;
    if (!s.length_m) s.length_m = kNetLength_m;
    if (!s.mesh_m) s.mesh_m = kNetMesh_m;
    if (!s.stiffness_Npm) s.stiffness_Npm = kNetStrandStiffness_Npm;
  } else {  // vines: stiffness is mixed (drawn per strand), so none is filled in
    if (!s.length_m) s.length_m = kVinesLength_m;
    if (!s.depth_m) s.depth_m = kVinesDepth_m;
    if (!s.density_per_m) s.density_per_m = kVinesDensity_per_m;
  }
  return s;
}

std::vector<std::string> obstacle_assumptions(const ObstacleSpec& spec) {
  std::vector<std::string> out;
  const ObstacleType t = spec.type;
  if (is_cord(t) && !spec.height_m) out.push_back(format_value("cord height", kDefaultCordHeight_m, "m"));
  switch (t) {
    case ObstacleType::kBungee:
    case ObstacleType::kSoftBungee:
      out.push_back("bungee law read as force per unit sideways deflection of the contact point (assumed)");
      if (spec.stiffness_Npm)
        out.push_back(format_value("bungee stiffness beyond 8 cm kept at", kBungeeBeyondKnee_Npm,
                                   "N/m with the small-deflection stiffness overridden"));
      break;
    case ObstacleType::kRope:
      if (!spec.slack_m) out.push_back(format_value("rope slack", kRopeSlack_m, "m"));
      if (!spec.stiffness_Npm) out.push_back(format_value("rope taut stiffness", kRopeTautStiffness_Npm, "N/m"));
      break;
    case ObstacleType::kRigid:
      if (!spec.stiffness_Npm) out.push_back(format_value("rigid bar contact stiffness", kRigidStiffness_Npm, "N/m"));
      out.push_back(format_value("rigid bar contact damping", kRigidDamping_Nspm, "N s/m"));
      break;
    case ObstacleType::kWire:
      if (!spec.break_force_N) out.push_back(format_value("wire break force", kWireBreakForce_N, "N"));
      if (!spec.stiffness_Npm) out.push_back(format_value("wire stiffness", kWireStiffness_Npm, "N/m"));
      break;
    case ObstacleType::kNet:
      if (!spec.length_m) out.push_back(format_value("net length", kNetLength_m, "m"));
      if (!spec.stiffness_Npm) out.push_back(format_value("net strand stiffness", kNetStrandStiffness_Npm, "N/m"));
      out.push_back("net: one strand every mesh opening, all at the average height (assumed)");
      break;
    case ObstacleType::kVines:
      if (!spec.length_m) out.push_back(format_value("vines length", kVinesLength_m, "m"));
      if (!spec.density_per_m) out.push_back(format_value("vines density", kVinesDensity_per_m, "strands/m"));
      {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "vine strand stiffness log-uniform in [%g, %g] N/m, heights uniform in [%g, 1] x depth (assumed)",
                      kVineStiffnessMin_Npm, kVineStiffnessMax_Npm, kVinesLowestFraction);
        out.push_back(buf);
      }
      break;
  }
  return out;
}

}  // namespace sim
}  // namespace untangle
