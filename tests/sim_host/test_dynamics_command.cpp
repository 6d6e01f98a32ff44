// `sim_host dynamics` output: the numbers printed are the model's numbers to
// the last bit, M prints symmetric, and the key sets and shapes are as the
// README describes `sim_host dynamics` (plus the documented extra keys).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "json_reader.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "sim_cli/args.hpp"
#include "sim_cli/cli.hpp"
#include "sim_cli/dynamics_command.hpp"

// CppUTest last: its leak detector redefines `new`.
#include <CppUTest/TestHarness.h>

using sim_cli::DynamicsRequest;
using sim_cli::LegKind;
using sim_cli_test::JsonValue;
using untangle::Corner;

namespace {

const Corner kCorners[] = {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight};

std::uint64_t bits_of(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

void check_same_bits(double expected, const JsonValue& printed, const std::string& where) {
  CHECK_TEXT(printed.is_number(), where.c_str());
  if (bits_of(expected) != bits_of(printed.number)) {
    FAIL(("printed " + printed.text + " for " + where + ", model has " + sim_cli::format_short(expected)).c_str());
  }
}

template <typename Derived>
void check_vector(const Eigen::MatrixBase<Derived>& expected, const JsonValue& printed, const std::string& where) {
  CHECK_TEXT(printed.is_array(), where.c_str());
  LONGS_EQUAL(expected.size(), printed.size());
  for (Eigen::Index i = 0; i < expected.size(); ++i)
    check_same_bits(expected(i), printed[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]");
}

template <typename Derived>
void check_matrix(const Eigen::MatrixBase<Derived>& expected, const JsonValue& printed, const std::string& where) {
  CHECK_TEXT(printed.is_array(), where.c_str());
  LONGS_EQUAL(expected.rows(), printed.size());
  for (Eigen::Index r = 0; r < expected.rows(); ++r)
    check_vector(expected.row(r), printed[static_cast<std::size_t>(r)], where + "[" + std::to_string(r) + "]");
}

DynamicsRequest request(LegKind leg, Corner corner, std::vector<double> q, std::vector<double> qd) {
  DynamicsRequest r;
  r.leg = leg;
  r.corner = corner;
  r.q = std::move(q);
  r.qd = std::move(qd);
  return r;
}

std::vector<std::string> sorted_keys(const JsonValue& v) {
  std::vector<std::string> k = v.keys;
  std::sort(k.begin(), k.end());
  return k;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + " ";
  return s;
}

/// The printed values against the model computed here, bit for bit.
template <typename Model>
void check_against_model(const DynamicsRequest& r, const typename Model::Params& params) {
  Model model;
  CHECK(model.set_params(params) == untangle::ParamStatus::kOk);
  using Vector = typename Model::Vector;
  const Vector q = Eigen::Map<const Vector>(r.q.data());
  const Vector qd = Eigen::Map<const Vector>(r.qd.data());
  typename Model::Dynamics d;
  model.dynamics(q, qd, d);

  const JsonValue out = sim_cli_test::parse_json(sim_cli::dynamics_json(r));
  check_matrix(d.mass, out.at("M"), "M");
  check_vector(d.gravity, out.at("G"), "G");
  check_vector(d.coriolis, out.at("Cqd"), "Cqd");
  check_vector(d.coriolis_transpose, out.at("CTqd"), "CTqd");
  check_vector(d.beta(), out.at("beta"), "beta");
  check_vector(model.foot_position(q), out.at("foot_position"), "foot_position");
  check_vector(q, out.at("q"), "q");
  check_vector(qd, out.at("qd"), "qd");
  check_vector(params.gravity_mps2, out.at("gravity"), "gravity");
  check_vector(params.foot_m, out.at("foot"), "foot");
  for (int i = 0; i < Model::kDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const untangle::JointParams<double>& j = params.joints[i];
    const untangle::LinkParams<double>& l = params.links[i];
    check_vector(j.axis, out.at("joints")[k].at("axis"), "axis");
    check_vector(j.origin_m, out.at("joints")[k].at("origin"), "origin");
    check_same_bits(l.mass_kg, out.at("links")[k].at("mass"), "mass");
    check_vector(l.com_m, out.at("links")[k].at("com"), "com");
    check_matrix(Eigen::Matrix3d(l.inertia_diag_kgm2.asDiagonal()), out.at("links")[k].at("inertia"), "inertia");
    check_same_bits(j.rotor_inertia_kgm2, out.at("rotor_inertia")[k], "rotor_inertia");
    check_same_bits(j.coulomb_friction_Nm, out.at("friction").at("coulomb")[k], "coulomb");
    check_same_bits(j.viscous_friction_Nms, out.at("friction").at("viscous")[k], "viscous");
    check_same_bits(j.q_min_rad, out.at("limits").at("q_min")[k], "q_min");
    check_same_bits(j.q_max_rad, out.at("limits").at("q_max")[k], "q_max");
    check_same_bits(j.qd_max_radps, out.at("limits").at("qd_max")[k], "qd_max");
    check_same_bits(j.tau_max_Nm, out.at("limits").at("tau_max")[k], "tau_max");
  }
  check_same_bits(params.friction_smoothing_radps, out.at("friction").at("smoothing"), "smoothing");
}

void check_shapes(const JsonValue& out, std::size_t n) {
  LONGS_EQUAL(n, out.at("M").size());
  for (std::size_t i = 0; i < n; ++i) LONGS_EQUAL(n, out.at("M")[i].size());
  for (const char* key : {"q", "qd", "G", "Cqd", "CTqd", "beta", "rotor_inertia"}) LONGS_EQUAL(n, out.at(key).size());
  LONGS_EQUAL(3, out.at("gravity").size());
  LONGS_EQUAL(3, out.at("foot").size());
  LONGS_EQUAL(n == 2 ? 2 : 3, out.at("foot_position").size());  // planar: [x, z]
  LONGS_EQUAL(n, out.at("joints").size());
  LONGS_EQUAL(n, out.at("links").size());
  for (std::size_t i = 0; i < n; ++i) {
    LONGS_EQUAL(3, out.at("joints")[i].at("axis").size());
    LONGS_EQUAL(3, out.at("joints")[i].at("origin").size());
    LONGS_EQUAL(3, out.at("links")[i].at("com").size());
    LONGS_EQUAL(3, out.at("links")[i].at("inertia").size());
    for (std::size_t r = 0; r < 3; ++r) LONGS_EQUAL(3, out.at("links")[i].at("inertia")[r].size());
  }
  for (const char* key : {"q_min", "q_max", "qd_max", "tau_max"}) LONGS_EQUAL(n, out.at("limits").at(key).size());
}

const std::vector<std::string> kTopKeys = {
    "CTqd", "Cqd",    "G",        "M",       "beta",  "corner", "foot",          "foot_position", "friction",
    "gravity", "joints", "leg",   "limits",  "links", "q",      "qd",            "robot",         "rotor_inertia",
    "units"};

}  // namespace

TEST_GROUP(DynamicsCommand){};

TEST(DynamicsCommand, Spirit3PrintsTheModelsNumbersExactly) {
  for (const Corner c : kCorners) {
    const DynamicsRequest r = request(LegKind::kSpirit3, c, {0.1, 0.76, 1.52}, {0.5, 2.0, -4.0});
    check_against_model<untangle::Spirit3Leg<double>>(r, untangle::spirit40_leg_params<double>(c));
  }
}

TEST(DynamicsCommand, PlanarPrintsTheModelsNumbersExactly) {
  for (const Corner c : kCorners) {
    const DynamicsRequest r = request(LegKind::kPlanar, c, {-0.3, 2.2}, {7.5, -11.0});
    check_against_model<untangle::PlanarLeg<double>>(r, untangle::spirit40_planar_params<double>(c));
  }
}

TEST(DynamicsCommand, MassMatrixPrintsSymmetric) {
  const DynamicsRequest requests[] = {
      request(LegKind::kSpirit3, Corner::kBackRight, {-0.4, -1.1, 2.9}, {3, -20, 25}),
      request(LegKind::kPlanar, Corner::kFrontLeft, {1.3, 0.2}, {-30, 1}),
  };
  for (const DynamicsRequest& r : requests) {
    const JsonValue m = sim_cli_test::parse_json(sim_cli::dynamics_json(r)).at("M");
    for (std::size_t i = 0; i < m.size(); ++i)
      for (std::size_t j = 0; j < m.size(); ++j) STRCMP_EQUAL(m[i][j].text.c_str(), m[j][i].text.c_str());
  }
}

TEST(DynamicsCommand, Spirit3KeysAndShapes) {
  const JsonValue out = sim_cli_test::parse_json(
      sim_cli::dynamics_json(request(LegKind::kSpirit3, Corner::kFrontLeft, {0, 0.76, 1.52}, {0, 2, -4})));
  STRCMP_EQUAL(joined(kTopKeys).c_str(), joined(sorted_keys(out)).c_str());
  check_shapes(out, 3);
  STRCMP_EQUAL("spirit3", out.at("leg").text.c_str());
  STRCMP_EQUAL("FL", out.at("corner").text.c_str());
  STRCMP_EQUAL("abad hip knee ", (out.at("joints")[0].at("name").text + " " + out.at("joints")[1].at("name").text +
                                  " " + out.at("joints")[2].at("name").text + " ").c_str());
  STRCMP_EQUAL("coulomb smoothing viscous ", joined(sorted_keys(out.at("friction"))).c_str());
  STRCMP_EQUAL("q_max q_min qd_max tau_max ", joined(sorted_keys(out.at("limits"))).c_str());
}

TEST(DynamicsCommand, PlanarKeysAndShapes) {
  const JsonValue out = sim_cli_test::parse_json(
      sim_cli::dynamics_json(request(LegKind::kPlanar, Corner::kBackLeft, {0.76, 1.52}, {2, -4})));
  STRCMP_EQUAL(joined(kTopKeys).c_str(), joined(sorted_keys(out)).c_str());
  check_shapes(out, 2);
  STRCMP_EQUAL("planar", out.at("leg").text.c_str());
  STRCMP_EQUAL("BL", out.at("corner").text.c_str());
}

TEST(DynamicsCommand, PlanarEqualsTheSagittalPartOfSpirit3) {
  // A plumbing check: both legs must come from the same corner's parameters.
  for (const Corner c : kCorners) {
    const JsonValue p =
        sim_cli_test::parse_json(sim_cli::dynamics_json(request(LegKind::kPlanar, c, {0.76, 1.52}, {2, -4})));
    const JsonValue s = sim_cli_test::parse_json(
        sim_cli::dynamics_json(request(LegKind::kSpirit3, c, {0, 0.76, 1.52}, {0, 2, -4})));
    for (std::size_t i = 0; i < 2; ++i) {
      for (std::size_t j = 0; j < 2; ++j) DOUBLES_EQUAL(s.at("M")[i + 1][j + 1].number, p.at("M")[i][j].number, 1e-15);
      DOUBLES_EQUAL(s.at("G")[i + 1].number, p.at("G")[i].number, 1e-14);
      DOUBLES_EQUAL(s.at("beta")[i + 1].number, p.at("beta")[i].number, 1e-14);
    }
    DOUBLES_EQUAL(s.at("foot_position")[0].number, p.at("foot_position")[0].number, 1e-15);
    DOUBLES_EQUAL(s.at("foot_position")[2].number, p.at("foot_position")[1].number, 1e-15);
  }
}

TEST(DynamicsCommand, RunPrintsOneObjectEndingInNewline) {
  std::ostringstream out;
  std::ostringstream err;
  const int status =
      sim_cli::run_cli({"dynamics", "--leg", "spirit3", "--q", "0,0.76,1.52", "--qd", "0,2,-4"}, out, err);
  LONGS_EQUAL(0, status);
  STRCMP_EQUAL("", err.str().c_str());
  const std::string text = out.str();
  CHECK(!text.empty() && text.front() == '{' && text.back() == '\n');
  CHECK(sim_cli_test::parse_json(text).is_object());
  CHECK(text.find("nan") == std::string::npos && text.find("inf") == std::string::npos);
}

TEST(DynamicsCommand, UsageErrorLeavesStdoutEmpty) {
  std::ostringstream out;
  std::ostringstream err;
  bool threw = false;
  try {
    sim_cli::run_dynamics({"--leg", "spirit3", "--q", "0,0.76,9", "--qd", "0,2,-4"}, out, err);
  } catch (const sim_cli::UsageError&) {
    threw = true;
  }
  CHECK(threw);
  STRCMP_EQUAL("", out.str().c_str());
}

TEST(DynamicsCommand, UncheckedRequestIsAnInternalError) {
  bool threw = false;
  try {
    sim_cli::dynamics_json(request(LegKind::kSpirit3, Corner::kFrontLeft, {0, 1}, {0, 1}));
  } catch (const std::logic_error&) {
    threw = true;
  }
  CHECK(threw);
}

// --robot: Go1's planar leg standing (hip 0.9, knee -1.8 rad) against the
// gravity torque worked out by hand from the URDF's masses, each its own
// point (thigh, the knee rotor fixed to the thigh, calf, foot): with every
// axis +y, a point's height z has dz/dq = -(x - x_joint), so
// G_hip = -g sum m (x - x_hip) over everything below the hip and
// G_knee = -g sum m (x - x_knee) over the calf and foot.
TEST(DynamicsCommand, RobotFileGravityMatchesHandComputation) {
  const double q1 = 0.9, q2 = -1.8, g = 9.81;
  // x of a point p of the thigh frame (the hip at the origin), and of the calf frame.
  auto thigh_x = [&](double px, double pz) { return px * std::cos(q1) + pz * std::sin(q1); };
  const double knee_x = thigh_x(0.0, -0.213);
  auto calf_x = [&](double px, double pz) { return knee_x + px * std::cos(q1 + q2) + pz * std::sin(q1 + q2); };
  const double calf_moment = 0.135862 * (calf_x(0.006197, -0.116695) - knee_x) + 0.06 * (calf_x(0.0, -0.213) - knee_x);
  const double hip_moment = 0.92 * thigh_x(-0.003342, -0.033451) + 0.089 * thigh_x(0.0, 0.0) +
                            0.135862 * calf_x(0.006197, -0.116695) + 0.06 * calf_x(0.0, -0.213);
  const double expected_hip = -g * hip_moment;
  const double expected_knee = -g * calf_moment;

  std::ostringstream out, err;
  const int status = sim_cli::run_dynamics({"--leg", "planar", "--robot", std::string(UNTANGLE_SOURCE_DIR) + "/robots/go1/go1.yaml",
                                            "--q", "0.9,-1.8", "--qd", "0,0"},
                                           out, err);
  LONGS_EQUAL(0, status);
  const JsonValue json = sim_cli_test::parse_json(out.str());
  STRCMP_EQUAL("go1", json.at("robot").text.c_str());
  DOUBLES_EQUAL(expected_hip, json.at("G")[0].number, 1e-12 * std::fabs(expected_hip));
  DOUBLES_EQUAL(expected_knee, json.at("G")[1].number, 1e-12 * std::fabs(expected_knee));
  // A sanity figure: the standing leg's hip holds a few tenths of a N m, not zero.
  CHECK(std::fabs(expected_hip) > 0.05);
}

TEST(DynamicsCommand, BadRobotFileIsOneLine) {
  const std::string path = std::string(UNTANGLE_SOURCE_DIR) + "/robots/go1/no_such_robot.yaml";
  std::ostringstream out, err;
  const int status =
      sim_cli::run_cli({"dynamics", "--leg", "planar", "--robot", path, "--q", "0.9,-1.8", "--qd", "0,0"}, out, err);
  LONGS_EQUAL(2, status);
  STRCMP_EQUAL("", out.str().c_str());
  STRCMP_EQUAL(("sim_host dynamics: --robot: " + path + ":0: (file): cannot be read: no such file\n").c_str(), err.str().c_str());
}
