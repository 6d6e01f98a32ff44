// Command-line checks of `sim_host dynamics` and the dispatcher: every
// rejection gives exit status 2, one line on stderr naming the option, and
// nothing on stdout.
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "sim_cli/args.hpp"
#include "sim_cli/cli.hpp"
#include "sim_cli/dynamics_command.hpp"
#include "sim_cli/json_writer.hpp"

#include "firmware/replay.hpp"
#include "hal/link/link_codec.hpp"
#include "hal/version.hpp"

// CppUTest last: its leak detector redefines `new`.
#include <CppUTest/TestHarness.h>

using sim_cli::DynamicsArgs;
using sim_cli::LegKind;
using untangle::Corner;

namespace {

using Args = std::vector<std::string>;

struct Run {
  int status;
  std::string out;
  std::string err;
};

Run run_sim_host(const Args& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int status = sim_cli::run_cli(args, out, err);
  return {status, out.str(), err.str()};
}

/// `sim_host dynamics <args>` must fail with exactly this one-line message.
void check_rejected(const Args& args, const std::string& message) {
  Args full = {"dynamics"};
  full.insert(full.end(), args.begin(), args.end());
  const Run r = run_sim_host(full);
  LONGS_EQUAL(2, r.status);
  STRCMP_EQUAL("", r.out.c_str());
  STRCMP_EQUAL(("sim_host dynamics: " + message + "\n").c_str(), r.err.c_str());
}

/// A spirit3 request with one option replaced.
Args spirit3_with(const std::string& option, const std::string& value) {
  Args a = {"--leg", "spirit3", "--q", "0,0.76,1.52", "--qd", "0,2,-4"};
  for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
    if (a[i] == option) {
      a[i + 1] = value;
      return a;
    }
  }
  a.push_back(option);
  a.push_back(value);
  return a;
}

}  // namespace

TEST_GROUP(DynamicsArgs){};

// ------------------------------------------------------------ accepted

TEST(DynamicsArgs, PlanarWithDefaultCorner) {
  const DynamicsArgs a = sim_cli::parse_dynamics_args({"--leg", "planar", "--q", "0.76,1.52", "--qd", "2,-4"});
  CHECK_FALSE(a.help);
  CHECK(a.request.leg == LegKind::kPlanar);
  CHECK(a.request.corner == Corner::kFrontLeft);
  LONGS_EQUAL(2, a.request.q.size());
  DOUBLES_EQUAL(1.52, a.request.q[1], 0.0);
  DOUBLES_EQUAL(-4.0, a.request.qd[1], 0.0);
}

TEST(DynamicsArgs, Spirit3EveryCornerAndOptionOrder) {
  const char* names[] = {"FL", "BL", "FR", "BR"};
  const Corner corners[] = {Corner::kFrontLeft, Corner::kBackLeft, Corner::kFrontRight, Corner::kBackRight};
  for (int i = 0; i < 4; ++i) {
    const DynamicsArgs a =
        sim_cli::parse_dynamics_args({"--qd", "0,0,0", "--corner", names[i], "--q", "0,0.5,1", "--leg", "spirit3"});
    CHECK(a.request.leg == LegKind::kSpirit3);
    CHECK(a.request.corner == corners[i]);
    LONGS_EQUAL(3, a.request.qd.size());
  }
}

TEST(DynamicsArgs, EqualsFormAndNegativeValues) {
  const DynamicsArgs a = sim_cli::parse_dynamics_args({"--leg=planar", "--q=-0.5,1", "--qd", "-1,-2e0"});
  DOUBLES_EQUAL(-0.5, a.request.q[0], 0.0);
  DOUBLES_EQUAL(-2.0, a.request.qd[1], 0.0);
}

TEST(DynamicsArgs, AnglesExactlyAtTheLimitsAreAccepted) {
  // FL hip [-1.57, 3.14], knee [0, 3.14159265358979]; BL hip [-3.14, 1.57].
  sim_cli::parse_dynamics_args({"--leg", "planar", "--q", "-1.57,0", "--qd", "0,0"});
  sim_cli::parse_dynamics_args({"--leg", "planar", "--q", "3.14,3.14159265358979", "--qd", "37.7,-25.1"});
  sim_cli::parse_dynamics_args({"--leg", "spirit3", "--corner", "BL", "--q", "-0.707,-3.14,0", "--qd", "0,0,0"});
}

TEST(DynamicsArgs, UnderflowIsAFiniteNumber) {
  const DynamicsArgs a = sim_cli::parse_dynamics_args({"--leg", "planar", "--q", "1e-400,1", "--qd", "0,0"});
  DOUBLES_EQUAL(0.0, a.request.q[0], 0.0);
}

TEST(DynamicsArgs, DecimalGrammar) {
  for (const char* ok : {"0", "-0", "+1", "1.", ".5", "-.5", "1e5", "1E-5", "1.5e+3", "007"})
    CHECK_TEXT(sim_cli::is_decimal_number(ok), ok);
  for (const char* bad : {"", "-", "+", ".", "e5", "1e", "1e+", " 1", "1 ", "0x1p3", "nan", "inf", "1,5", "1.5.2", "--1"})
    CHECK_TEXT(!sim_cli::is_decimal_number(bad), bad);
}

// ------------------------------------------------------------ help

TEST(DynamicsArgs, SubcommandHelpGoesToStdout) {
  for (const char* flag : {"--help", "-h"}) {
    const Run r = run_sim_host({"dynamics", "--leg", "planar", flag});
    LONGS_EQUAL(0, r.status);
    STRCMP_EQUAL("", r.err.c_str());
    STRCMP_EQUAL(sim_cli::dynamics_usage(), r.out.c_str());
    CHECK(r.out.find("--corner FL|BL|FR|BR") != std::string::npos);
  }
}

TEST(DynamicsArgs, TopLevelHelpListsOnlyExistingSubcommands) {
  const Run r = run_sim_host({"--help"});
  LONGS_EQUAL(0, r.status);
  STRCMP_EQUAL("", r.err.c_str());
  CHECK(r.out.find("dynamics") != std::string::npos);
  CHECK(r.out.find("run ") != std::string::npos);
  STRCMP_EQUAL(r.out.c_str(), run_sim_host({"-h"}).out.c_str());
}

TEST(DynamicsArgs, VersionPrintsTheReleaseAndTheWireFormats) {
  const Run r = run_sim_host({"--version"});
  LONGS_EQUAL(0, r.status);
  STRCMP_EQUAL("", r.err.c_str());
  STRCMP_EQUAL(("sim_host (untangle) " + std::string(UNTANGLE_VERSION_STRING) + "\n" +
                "link protocol version " + std::to_string(untangle::link::kProtocolVersion) + "\n" +
                "replay format version " + std::to_string(untangle::replay::kVersion) + "\n")
                   .c_str(),
               r.out.c_str());
  STRCMP_EQUAL("sim_host (untangle) 0.2.0\nlink protocol version 2\nreplay format version 2\n", r.out.c_str());
  STRCMP_EQUAL(sim_cli::version_text().c_str(), r.out.c_str());
  CHECK(run_sim_host({"--help"}).out.find("--version") != std::string::npos);
}

TEST(DynamicsArgs, VersionTakesNoArguments) {
  const Run r = run_sim_host({"--version", "dynamics"});
  LONGS_EQUAL(2, r.status);
  STRCMP_EQUAL("", r.out.c_str());
  STRCMP_EQUAL("sim_host: --version takes no arguments (try sim_host --help)\n", r.err.c_str());
}

TEST(DynamicsArgs, VersionConstantsAgree) {
  LONGS_EQUAL(UNTANGLE_VERSION_MAJOR, untangle::kVersionMajor);
  LONGS_EQUAL(UNTANGLE_VERSION_MINOR, untangle::kVersionMinor);
  LONGS_EQUAL(UNTANGLE_VERSION_PATCH, untangle::kVersionPatch);
  const std::string joined = std::to_string(untangle::kVersionMajor) + "." + std::to_string(untangle::kVersionMinor) +
                             "." + std::to_string(untangle::kVersionPatch);
  STRCMP_EQUAL(joined.c_str(), untangle::kVersionString);
}

// ------------------------------------------------------------ dispatcher errors

TEST(DynamicsArgs, MissingSubcommand) {
  const Run r = run_sim_host({});
  LONGS_EQUAL(2, r.status);
  STRCMP_EQUAL("", r.out.c_str());
  STRCMP_EQUAL("sim_host: missing subcommand (try sim_host --help)\n", r.err.c_str());
}

TEST(DynamicsArgs, UnknownSubcommand) {
  const Run r = run_sim_host({"dynamix", "--leg", "planar"});
  LONGS_EQUAL(2, r.status);
  STRCMP_EQUAL("", r.out.c_str());
  STRCMP_EQUAL("sim_host: unknown subcommand \"dynamix\" (try sim_host --help)\n", r.err.c_str());
}

TEST(DynamicsArgs, UnknownTopLevelOption) {
  const Run r = run_sim_host({"--verbose"});
  LONGS_EQUAL(2, r.status);
  STRCMP_EQUAL("sim_host: unknown option \"--verbose\" (try sim_host --help)\n", r.err.c_str());
}

// ------------------------------------------------------------ option errors

TEST(DynamicsArgs, UnknownOption) {
  check_rejected(spirit3_with("--foot", "1"), "unknown option \"--foot\"");
  check_rejected(spirit3_with("-q", "1"), "unknown option \"-q\"");
}

TEST(DynamicsArgs, MissingValue) {
  check_rejected({"--leg", "spirit3", "--qd", "0,0,0", "--q"}, "--q: missing value");
  check_rejected({"--leg", "spirit3", "--q", "--qd", "0,0,0"}, "--q: missing value");
}

TEST(DynamicsArgs, RepeatedOption) {
  check_rejected({"--leg", "planar", "--q", "0,1", "--q", "0,1", "--qd", "0,0"}, "--q: given more than once");
}

TEST(DynamicsArgs, StrayArgument) {
  check_rejected({"--leg", "planar", "--q", "0,1", "--qd", "0,0", "extra"}, "unexpected argument \"extra\"");
}

TEST(DynamicsArgs, RequiredOptionsMissing) {
  check_rejected({"--q", "0,1", "--qd", "0,0"}, "--leg: required option missing");
  check_rejected({"--leg", "planar", "--qd", "0,0"}, "--q: required option missing");
  check_rejected({"--leg", "planar", "--q", "0,1"}, "--qd: required option missing");
}

TEST(DynamicsArgs, UnknownLegAndCorner) {
  check_rejected(spirit3_with("--leg", "spirit4"), "--leg: unknown leg \"spirit4\" (expected planar or spirit3)");
  check_rejected(spirit3_with("--corner", "XL"), "--corner: unknown corner \"XL\" (expected FL, BL, FR or BR)");
  check_rejected(spirit3_with("--corner", "fl"), "--corner: unknown corner \"fl\" (expected FL, BL, FR or BR)");
}

TEST(DynamicsArgs, WrongNumberOfValues) {
  check_rejected(spirit3_with("--q", "0,0.76"), "--q: expected 3 comma-separated numbers for spirit3, got 2");
  check_rejected(spirit3_with("--qd", "0,0,0,0"), "--qd: expected 3 comma-separated numbers for spirit3, got 4");
  check_rejected({"--leg", "planar", "--q", "0,0.76,1.52", "--qd", "0,0"},
                 "--q: expected 2 comma-separated numbers for planar, got 3");
  check_rejected({"--leg", "planar", "--q", "0,1", "--qd", "0"},
                 "--qd: expected 2 comma-separated numbers for planar, got 1");
}

TEST(DynamicsArgs, NotANumber) {
  check_rejected(spirit3_with("--q", "0,nan,1"), "--q: value 2 \"nan\" is not a number");
  check_rejected(spirit3_with("--q", "0,1,NaN"), "--q: value 3 \"NaN\" is not a number");
  check_rejected(spirit3_with("--q", "inf,0,1"), "--q: value 1 \"inf\" is not a number");
  check_rejected(spirit3_with("--qd", "-inf,0,1"), "--qd: value 1 \"-inf\" is not a number");
  check_rejected(spirit3_with("--qd", "0,infinity,1"), "--qd: value 2 \"infinity\" is not a number");
  check_rejected(spirit3_with("--q", "0,1.5x,1"), "--q: value 2 \"1.5x\" is not a number");
  check_rejected(spirit3_with("--q", "0,0x1p0,1"), "--q: value 2 \"0x1p0\" is not a number");
  check_rejected(spirit3_with("--q", "0, 1,1"), "--q: value 2 \" 1\" is not a number");
  check_rejected(spirit3_with("--q", "0;1;1"), "--q: value 1 \"0;1;1\" is not a number");
}

TEST(DynamicsArgs, OutOfTheRangeOfADouble) {
  check_rejected(spirit3_with("--q", "0,1e999,1"),
                 "--q: value 2 \"1e999\" is not a finite number (out of the range of a double)");
  check_rejected(spirit3_with("--qd", "-1e999,0,0"),
                 "--qd: value 1 \"-1e999\" is not a finite number (out of the range of a double)");
}

TEST(DynamicsArgs, EmptyFields) {
  check_rejected(spirit3_with("--q", "0,,1"), "--q: value 2 is empty (in \"0,,1\")");
  check_rejected(spirit3_with("--q", ",0,1"), "--q: value 1 is empty (in \",0,1\")");
  check_rejected(spirit3_with("--qd", "0,1,"), "--qd: value 3 is empty (in \"0,1,\")");
  check_rejected({"--leg", "spirit3", "--q=", "--qd", "0,0,0"}, "--q: value 1 is empty (in \"\")");
}

TEST(DynamicsArgs, AnglesOutsideTheJointLimits) {
  check_rejected(spirit3_with("--q", "0.708,0.76,1.52"),
                 "--q: abad angle 0.708 rad is outside the joint limits [-0.707, 0.707] rad of the spirit3 FL leg");
  check_rejected(spirit3_with("--q", "0,-1.6,1.52"),
                 "--q: hip angle -1.6 rad is outside the joint limits [-1.57, 3.14] rad of the spirit3 FL leg");
  check_rejected({"--leg", "spirit3", "--corner", "BR", "--q", "0,1.6,1.52", "--qd", "0,0,0"},
                 "--q: hip angle 1.6 rad is outside the joint limits [-3.14, 1.57] rad of the spirit3 BR leg");
  check_rejected({"--leg", "planar", "--q", "0.76,-0.01", "--qd", "0,0"},
                 "--q: knee angle -0.01 rad is outside the joint limits [0, 3.14159265358979] rad of the planar FL leg");
  check_rejected({"--leg", "planar", "--q", "0.76,3.1415926535897932", "--qd", "0,0"},
                 "--q: knee angle 3.141592653589793 rad is outside the joint limits [0, 3.14159265358979] rad of "
                 "the planar FL leg");
}

TEST(DynamicsArgs, SpeedsBeyondTheLimits) {
  check_rejected(spirit3_with("--qd", "0,0,25.2"),
                 "--qd: knee speed 25.2 rad/s is beyond the speed limit +-25.1 rad/s of the spirit3 FL leg");
  check_rejected({"--leg", "planar", "--q", "0,1", "--qd", "-1e300,0"},
                 "--qd: hip speed -1e+300 rad/s is beyond the speed limit +-37.7 rad/s of the planar FL leg");
}

// ------------------------------------------------------------ error policy

namespace {

int throws_non_finite(const Args&, std::ostream&, std::ostream&) {
  sim_cli::JsonWriter w;
  w.begin_object().key("M").value(std::numeric_limits<double>::quiet_NaN());
  return 0;
}

int throws_usage(const Args&, std::ostream&, std::ostream&) { throw sim_cli::UsageError("--x: bad"); }

}  // namespace

TEST_GROUP(Dispatcher){};

TEST(Dispatcher, NonFiniteOutputIsAnInternalErrorWithExitOne) {
  const sim_cli::Subcommand fake = {"fake", "test only", &throws_non_finite};
  std::ostringstream out;
  std::ostringstream err;
  LONGS_EQUAL(1, sim_cli::run_subcommand(fake, {}, out, err));
  STRCMP_EQUAL("", out.str().c_str());
  STRCMP_EQUAL("sim_host fake: internal error: JSON output: non-finite number nan (in or after key \"M\")\n",
               err.str().c_str());
}

TEST(Dispatcher, UsageErrorIsPrefixedWithTheSubcommand) {
  const sim_cli::Subcommand fake = {"fake", "test only", &throws_usage};
  std::ostringstream out;
  std::ostringstream err;
  LONGS_EQUAL(2, sim_cli::run_subcommand(fake, {}, out, err));
  STRCMP_EQUAL("sim_host fake: --x: bad\n", err.str().c_str());
}

TEST(Dispatcher, EveryListedSubcommandHasHelp) {
  for (const sim_cli::Subcommand& s : sim_cli::subcommands()) {
    const Run r = run_sim_host({s.name, "--help"});
    LONGS_EQUAL(0, r.status);
    CHECK(r.out.rfind("usage: sim_host " + std::string(s.name), 0) == 0);
  }
}
