// The robot-file reader (robots/: load_robot_file, the YAML leg description
// or a URDF sidecar, then check_robot) on arbitrary text. The input is written
// as robot.yaml into a scratch folder that also holds the Go1's go1.urdf, so a
// sidecar naming `file: go1.urdf` reaches the URDF importer. Properties:
//   - the only way to refuse is a RobotFileError (nothing else escapes from
//     yaml-cpp, urdfdom or the checks; nothing crashes, no sanitizer report);
//   - its message is one line that begins with the file's path;
//   - an accepted robot is one the models take: every corner's leg passes
//     Spirit3Leg and PlanarLeg set_params, and its soft stops, when given, lie
//     inside every corner's hip and knee limits.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "fuzz_util.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "robots/robot_file.hpp"

namespace {

/// The scratch folder, made once per process, with go1.urdf copied in.
const std::string& scratch_dir() {
  static const std::string dir = [] {
    char name[] = "/tmp/fuzz_robot_file.XXXXXX";
    const char* made = mkdtemp(name);
    if (made == nullptr) std::abort();
    std::ifstream urdf(std::string(FUZZ_ROBOTS_DIR) + "/go1/go1.urdf", std::ios::binary);
    std::ofstream copy(std::string(made) + "/go1.urdf", std::ios::binary);
    copy << urdf.rdbuf();
    return std::string(made);
  }();
  return dir;
}

void check_accepted(const untangle::robots::RobotDescription& d) {
  for (const untangle::LegParams<double, 3>& p : d.legs) {
    untangle::Spirit3Leg<double> leg3;
    FUZZ_CHECK(leg3.set_params(p) == untangle::ParamStatus::kOk);
    untangle::PlanarLeg<double> planar;
    FUZZ_CHECK(planar.set_params(untangle::sagittal_leg_params(p)) == untangle::ParamStatus::kOk);
    if (d.soft_stops.hip_rad)
      FUZZ_CHECK(*d.soft_stops.hip_rad >= p.joints[1].q_min_rad && *d.soft_stops.hip_rad <= p.joints[1].q_max_rad);
    if (d.soft_stops.knee_rad)
      FUZZ_CHECK(*d.soft_stops.knee_rad >= p.joints[2].q_min_rad && *d.soft_stops.knee_rad <= p.joints[2].q_max_rad);
  }
  FUZZ_CHECK(d.thigh_radius_m > 0.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string path = scratch_dir() + "/robot.yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    check_accepted(untangle::robots::load_robot_file(path));
  } catch (const untangle::robots::RobotFileError& e) {
    const std::string m = e.what();
    FUZZ_CHECK(m.rfind(path, 0) == 0);
    FUZZ_CHECK(m.find('\n') == std::string::npos);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped: %s\n", e.what());
    FUZZ_CHECK(!"an exception other than RobotFileError escaped the reader");
  }
  return 0;
}
