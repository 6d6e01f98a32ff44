// RobotFile: robots/spirit40.yaml read by the robot-file reader equals the
// built-in Spirit-40 (spirit40_leg_params, RobotBody defaults, the paper's
// soft stops) field by field: the file and the C++ are two independent
// writings of the same numbers. Mirroring: the corners are the front-left
// leg with the stated signs. Refusals: each names the file, the line and
// the key of what is wrong.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>

#include <Eigen/Core>

#include "robots/robot_file.hpp"

#include <CppUTest/TestHarness.h>

using untangle::robots::load_robot_file;
using untangle::robots::RobotDescription;
using untangle::robots::RobotFileError;

namespace {

const std::string kSource = UNTANGLE_SOURCE_DIR;
const std::string kTmp = ROBOTS_TEST_TMP;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_case(const std::string& name, const std::string& text) {
  ::mkdir(kTmp.c_str(), 0755);
  const std::string path = kTmp + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// `text` with the first `from` (which must be there) replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  CHECK_TEXT(at != std::string::npos, ("case text lacks: " + from).c_str());
  return text.replace(at, from.size(), to);
}

/// 1-based line of the first `needle` in `text`.
int line_in(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  CHECK_TEXT(at != std::string::npos, needle.c_str());
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

/// Loading `path` throws a RobotFileError that begins "<path>:<line>: <key>: " and contains `rule_part`.
void check_refused(const std::string& path, int line, const std::string& key, const std::string& rule_part) {
  std::string what;
  try {
    (void)load_robot_file(path);
  } catch (const RobotFileError& e) {
    what = e.what();
  }
  const std::string prefix = path + ":" + std::to_string(line) + ": " + key + ": ";
  CHECK_TEXT(what.rfind(prefix, 0) == 0, ("expected \"" + prefix + "...\", got \"" + what + "\"").c_str());
  CHECK_TEXT(what.find(rule_part) != std::string::npos, ("expected \"" + rule_part + "\" in \"" + what + "\"").c_str());
  CHECK_TEXT(what.find('\n') == std::string::npos, ("one line: " + what).c_str());
}

void same(double a, double b, const std::string& where) {
  if (!(std::fabs(a - b) <= 1e-12 * std::fmax(1.0, std::fabs(b))))
    FAIL((where + ": file " + std::to_string(a) + " vs built-in " + std::to_string(b)).c_str());
}

void same(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::string& where) {
  for (int k = 0; k < 3; ++k) same(a(k), b(k), where + "[" + std::to_string(k) + "]");
}

void check_equal(const RobotDescription& f, const RobotDescription& b) {
  same(f.thigh_radius_m, b.thigh_radius_m, "thigh radius");
  for (std::size_t c = 0; c < 4; ++c) {
    const auto& pf = f.legs[c];
    const auto& pb = b.legs[c];
    const std::string leg = "leg " + std::to_string(c);
    for (int i = 0; i < 3; ++i) {
      const auto& jf = pf.joints[i];
      const auto& jb = pb.joints[i];
      const std::string j = leg + " joint " + std::to_string(i);
      same(jf.axis, jb.axis, j + " axis");
      same(jf.origin_m, jb.origin_m, j + " origin");
      same(jf.rotor_inertia_kgm2, jb.rotor_inertia_kgm2, j + " rotor");
      same(jf.coulomb_friction_Nm, jb.coulomb_friction_Nm, j + " coulomb");
      same(jf.viscous_friction_Nms, jb.viscous_friction_Nms, j + " viscous");
      same(jf.q_min_rad, jb.q_min_rad, j + " q_min");
      same(jf.q_max_rad, jb.q_max_rad, j + " q_max");
      same(jf.qd_max_radps, jb.qd_max_radps, j + " qd_max");
      same(jf.tau_max_Nm, jb.tau_max_Nm, j + " tau_max");
      same(jf.gear_ratio, jb.gear_ratio, j + " gear");
      same(jf.torque_constant_NmpA, jb.torque_constant_NmpA, j + " kt");
      same(jf.winding_resistance_ohm, jb.winding_resistance_ohm, j + " resistance");
      same(pf.links[i].mass_kg, pb.links[i].mass_kg, leg + " link mass");
      same(pf.links[i].com_m, pb.links[i].com_m, leg + " link com");
      same(pf.links[i].inertia_diag_kgm2, pb.links[i].inertia_diag_kgm2, leg + " link inertia");
    }
    same(pf.foot_m, pb.foot_m, leg + " foot");
    same(pf.foot_radius_m, pb.foot_radius_m, leg + " foot radius");
    same(pf.shin_radius_m, pb.shin_radius_m, leg + " shin radius");
    same(pf.gravity_mps2, pb.gravity_mps2, leg + " gravity");
    same(pf.friction_smoothing_radps, pb.friction_smoothing_radps, leg + " smoothing");
  }
  same(f.body.torso_mass_kg, b.body.torso_mass_kg, "torso mass");
  same(f.body.torso_pitch_inertia_kgm2, b.body.torso_pitch_inertia_kgm2, "torso Iyy");
  same(f.body.torso_length_m, b.body.torso_length_m, "torso length");
  same(f.body.torso_height_m, b.body.torso_height_m, "torso height");
  same(f.body.hip_pod_mass_kg, b.body.hip_pod_mass_kg, "pod mass");
  same(f.body.hip_pod_pitch_inertia_kgm2, b.body.hip_pod_pitch_inertia_kgm2, "pod Iyy");
  same(f.body.hip_pod_radius_m, b.body.hip_pod_radius_m, "pod radius");
  CHECK_TRUE(f.soft_stops.hip_rad.has_value() && b.soft_stops.hip_rad.has_value());
  CHECK_TRUE(f.soft_stops.knee_rad.has_value() && b.soft_stops.knee_rad.has_value());
  same(*f.soft_stops.hip_rad, *b.soft_stops.hip_rad, "hip soft stop");
  same(*f.soft_stops.knee_rad, *b.soft_stops.knee_rad, "knee soft stop");
}

/// The corners are the front-left leg mirrored: the mount's y by side and x by end, axes unchanged.
void check_mirroring(const RobotDescription& d) {
  const auto& fl = d.legs[0];
  const auto& bl = d.legs[1];
  const auto& fr = d.legs[2];
  const auto& br = d.legs[3];
  DOUBLES_EQUAL(-fl.joints[0].origin_m.y(), fr.joints[0].origin_m.y(), 0.0);
  DOUBLES_EQUAL(fl.joints[0].origin_m.x(), fr.joints[0].origin_m.x(), 0.0);
  DOUBLES_EQUAL(-fl.joints[0].origin_m.x(), bl.joints[0].origin_m.x(), 0.0);
  DOUBLES_EQUAL(fl.joints[0].origin_m.y(), bl.joints[0].origin_m.y(), 0.0);
  DOUBLES_EQUAL(-fl.joints[0].origin_m.x(), br.joints[0].origin_m.x(), 0.0);
  DOUBLES_EQUAL(-fl.joints[0].origin_m.y(), br.joints[0].origin_m.y(), 0.0);
  // The ab/ad-to-hip offset: y by side, unchanged front to back.
  DOUBLES_EQUAL(-fl.joints[1].origin_m.y(), fr.joints[1].origin_m.y(), 0.0);
  DOUBLES_EQUAL(fl.joints[1].origin_m.y(), bl.joints[1].origin_m.y(), 0.0);
  CHECK_TRUE(fl.joints[1].origin_m.y() != 0.0);
  for (const auto& p : d.legs)
    for (int i = 0; i < 3; ++i) CHECK_TRUE(p.joints[i].axis == fl.joints[i].axis);
}

std::string spirit_path() { return kSource + "/robots/spirit40.yaml"; }
std::string go1_path() { return kSource + "/robots/go1/go1.yaml"; }

/// A Go1 sidecar case in the case folder, next to a copy (maybe altered) of go1.urdf.
std::string go1_case(const std::string& name, const std::string& sidecar, const std::string& urdf) {
  write_case(name + ".urdf", urdf);
  return write_case(name + ".yaml", replaced(sidecar, "file: go1.urdf", "file: " + name + ".urdf"));
}

}  // namespace

TEST_GROUP(RobotFile){};

TEST(RobotFile, Spirit40FileEqualsBuiltIn) {
  const RobotDescription f = load_robot_file(spirit_path());
  const RobotDescription b = untangle::robots::spirit40_robot();
  STRCMP_EQUAL("spirit40", f.name.c_str());
  STRCMP_EQUAL(spirit_path().c_str(), f.file.c_str());
  check_equal(f, b);
}

TEST(RobotFile, BuiltInPassesItsOwnChecks) { untangle::robots::check_robot(untangle::robots::spirit40_robot()); }

TEST(RobotFile, MirroringOfTheYamlLeg) { check_mirroring(load_robot_file(spirit_path())); }

// Go1's four chains are read from its URDF one by one (corner prefixes); the
// URDF itself is written leg by leg, so the same relations are a check of both.
TEST(RobotFile, MirroringOfTheUrdfLegs) {
  const RobotDescription d = load_robot_file(go1_path());
  check_mirroring(d);
  // The ab/ad link's COM x turns with the end in Go1's URDF (the hip pods face outwards).
  DOUBLES_EQUAL(-d.legs[0].links[0].com_m.x(), d.legs[1].links[0].com_m.x(), 0.0);
}

// The URDF-side numbers a sidecar cannot change, against the URDF's text:
// the body (trunk 5.204 kg + four 0.089 kg ab/ad rotors), the box, the pod's
// cylinder, the foot and the limits (URDF's, tightened by the sidecar).
TEST(RobotFile, Go1FromUrdf) {
  const RobotDescription d = load_robot_file(go1_path());
  STRCMP_EQUAL("go1", d.name.c_str());
  DOUBLES_EQUAL(5.204 + 4 * 0.089, d.body.torso_mass_kg, 1e-12);
  DOUBLES_EQUAL(0.3762, d.body.torso_length_m, 0.0);
  DOUBLES_EQUAL(0.114, d.body.torso_height_m, 0.0);
  DOUBLES_EQUAL(0.046, d.body.hip_pod_radius_m, 0.0);
  DOUBLES_EQUAL(0.591 + 0.089, d.body.hip_pod_mass_kg, 1e-12);
  for (const auto& p : d.legs) {
    DOUBLES_EQUAL(-0.213, p.foot_m.z(), 0.0);
    DOUBLES_EQUAL(0.02, p.foot_radius_m, 0.0);
    DOUBLES_EQUAL(0.135862 + 0.06, p.links[2].mass_kg, 1e-12);
    DOUBLES_EQUAL(-0.863, p.joints[0].q_min_rad, 0.0);  // the SDK's +-1.047 is wider: the URDF's stands
    DOUBLES_EQUAL(-0.663, p.joints[1].q_min_rad, 0.0);  // tightened by the sidecar
    DOUBLES_EQUAL(2.966, p.joints[1].q_max_rad, 0.0);
    DOUBLES_EQUAL(-2.721, p.joints[2].q_min_rad, 0.0);
    DOUBLES_EQUAL(-0.888, p.joints[2].q_max_rad, 0.0);
    DOUBLES_EQUAL(35.55, p.joints[2].tau_max_Nm, 0.0);
    DOUBLES_EQUAL(9.5 * 9.5 * 1.118e-4, p.joints[2].rotor_inertia_kgm2, 1e-15);
  }
}

TEST_GROUP(RobotFileRefusals){};

TEST(RobotFileRefusals, UnknownKey) {
  const std::string text =
      replaced(read_text(spirit_path()), "  torso_height_m: 0.104\n", "  torso_height_m: 0.104\n  colour: red\n");
  check_refused(write_case("unknown_key.yaml", text), line_in(text, "colour"), "body.colour", "unknown key");
}

TEST(RobotFileRefusals, SoftStopOutsideTheKneeRange) {
  const std::string text = replaced(read_text(spirit_path()), "knee_rad: 0.3", "knee_rad: 3.5");
  check_refused(write_case("soft_stop.yaml", text), line_in(text, "soft_stops:"), "soft_stops.knee_rad",
                "outside the FL knee's range [0, 3.14159]");
}

TEST(RobotFileRefusals, NonPositiveMass) {
  const std::string text = replaced(read_text(spirit_path()), "mass_kg: 0.096", "mass_kg: 0");
  check_refused(write_case("mass.yaml", text), line_in(text, "mass_kg: 0\n"), "leg.knee.link.mass_kg",
                "is zero: a mass must be in (0, 1000] kg");
}

TEST(RobotFileRefusals, HardwareLimitOutsideTheUrdfRange) {
  const std::string sidecar = replaced(read_text(go1_path()), "q_max_rad: 2.966", "q_max_rad: 4.6");
  const std::string path = go1_case("wide_limit", sidecar, read_text(kSource + "/robots/go1/go1.urdf"));
  check_refused(path, line_in(sidecar, "q_max_rad: 4.6"), "leg.hip.limits.q_max_rad",
                "4.6 is outside the URDF's range [-0.686, 4.501] rad");
}

TEST(RobotFileRefusals, UrdfJointWithRpy) {
  const std::string urdf = read_text(kSource + "/robots/go1/go1.urdf");
  const std::size_t joint = urdf.find("<joint name=\"FL_thigh_joint\"");
  CHECK_TRUE(joint != std::string::npos);
  std::string bad = urdf;
  bad.replace(bad.find("rpy=\"0 0 0\"", joint), 11, "rpy=\"0.1 0 0\"");
  const std::string sidecar = read_text(go1_path());
  check_refused(go1_case("rpy", sidecar, bad), line_in(sidecar, "joints:"), "urdf.joints[1]",
                "joint \"FL_thigh_joint\" has origin rpy 0.1 0 0");
}

TEST(RobotFileRefusals, UrdfThatDoesNotParse) {
  const std::string sidecar = read_text(go1_path());
  check_refused(go1_case("garbage", sidecar, "<robot name=\"go1\"><link name=\"trunk\"></robot>\n"),
                line_in(sidecar, "file:"), "urdf.file", "does not parse as a URDF");
}

TEST(RobotFileRefusals, MissingJointName) {
  const std::string sidecar = replaced(read_text(go1_path()), "FL_calf_joint]", "FL_knee_joint]");
  check_refused(go1_case("missing_joint", sidecar, read_text(kSource + "/robots/go1/go1.urdf")),
                line_in(sidecar, "joints:"), "urdf.joints[2]", "the URDF has no joint named \"FL_knee_joint\"");
}

TEST(RobotFileRefusals, UrdfLinkWithProducts) {
  const std::string bad = replaced(read_text(kSource + "/robots/go1/go1.urdf"), "ixx=\"0.004431760472\" ixy=\"0\"",
                                   "ixx=\"0.004431760472\" ixy=\"5.7e-05\"");
  const std::string sidecar = read_text(go1_path());
  check_refused(go1_case("products", sidecar, bad), line_in(sidecar, "joints:"), "urdf.joints[1]",
                "link \"FL_thigh\" has products of inertia");
}

TEST(RobotFileRefusals, NotPlainDecimal) {
  const std::string text = replaced(read_text(spirit_path()), "gear_ratio: 12", "gear_ratio: 0x0c");
  check_refused(write_case("hex.yaml", text), line_in(text, "gear_ratio: 0x0c"), "leg.knee.motor.gear_ratio",
                "expected a number");
}

TEST(RobotFileRefusals, MissingKey) {
  const std::string text = replaced(read_text(spirit_path()), "  shin_radius_m: 0.013\n", "");
  check_refused(write_case("missing_key.yaml", text), line_in(text, "  abad:"), "leg.shin_radius_m",
                "required key missing");
}

// urdfdom reports a value that is not a number (iyy="inf") as an error and
// goes on with a zero in its place: the importer refuses it.
TEST(RobotFileRefusals, UrdfValueUrdfdomCouldNotRead) {
  const std::string bad = replaced(read_text(kSource + "/robots/go1/go1.urdf"), "iyy=\"0.063009565\"", "iyy=\"inf\"");
  const std::string sidecar = read_text(go1_path());
  check_refused(go1_case("inf_inertia", sidecar, bad), line_in(sidecar, "file:"), "urdf.file",
                "does not parse as a URDF");
}

// A folder named as the URDF, or as the robot file itself: one line, no crash.
TEST(RobotFileRefusals, FolderInsteadOfAFile) {
  const std::string sidecar = replaced(read_text(go1_path()), "file: go1.urdf", "file: .");
  check_refused(write_case("folder_urdf.yaml", sidecar), line_in(sidecar, "file: ."), "urdf.file",
                "is not a readable file");
  const std::string dir = write_case("folder_probe.yaml", "name: x\n");
  const std::string folder = dir.substr(0, dir.rfind('/'));
  check_refused(folder, 0, "(file)", "cannot be read: not a regular file");
}

// No rigid body has principal moments that break the triangle inequality.
TEST(RobotFileRefusals, InertiaNoBodyHas) {
  const std::string text =
      replaced(read_text(spirit_path()), "inertia_diag_kgm2: [5e-3, 7e-3, 7e-3]", "inertia_diag_kgm2: [5e-3, 7e-3, 70]");
  check_refused(write_case("triangle.yaml", text), line_in(text, "inertia_diag_kgm2: [5e-3, 7e-3, 70]"),
                "leg.hip.link.inertia_diag_kgm2",
                "breaks the triangle inequality");
}

// A thigh that lies along y has no length in the side view the models use.
TEST(RobotFileRefusals, ThighWithNoSideViewLength) {
  const std::string text = replaced(read_text(spirit_path()), "origin_m: [-0.206, 0, 0]", "origin_m: [0, 0.206, 0]");
  check_refused(write_case("sideways.yaml", text), line_in(text, "leg:"), "leg",
                "long in the side view (x-z): each must be at least 0.02 m");
}

// Explicit YAML tags ask for a reading this format does not give.
TEST(RobotFileRefusals, TaggedNumber) {
  const std::string text = replaced(read_text(spirit_path()), "gear_ratio: 12", "gear_ratio: !!float 12");
  check_refused(write_case("tagged.yaml", text), line_in(text, "gear_ratio: !!float 12"), "leg.knee.motor.gear_ratio",
                "expected a number");
}

// A second YAML document would be dropped by the parser without a word.
TEST(RobotFileRefusals, SecondDocument) {
  const std::string text = read_text(spirit_path()) + "---\nname: other\n";
  check_refused(write_case("two_docs.yaml", text), line_in(text, "---\nname: other"), "(file)", "a second YAML document");
}

// A YAML error that quotes a byte of the file (a newline) stays one
// printable line: the input fuzz_robot_file found, kept in fuzz/regressions.
TEST(RobotFileRefusals, YamlErrorQuotingANewlineIsOneLine) {
  const std::string path = kSource + "/fuzz/regressions/fuzz_robot_file/yaml_error_quotes_a_newline";
  check_refused(path, 18, "YAML syntax", "unknown escape character: \\x0A");
}
