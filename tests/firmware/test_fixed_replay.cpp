// The fixed-point (Q20) board core against the double one on a whole run:
// the scripted scenario of replay_scenario.hpp (a trot, an external torque
// on FL that the detector must catch and the reaction answer, a corrupt
// frame, a link dropout), fed to both cores tick by tick. The rule of
// decision_compare.hpp must hold, and a core that is wrong by a little (a
// threshold 10 % high) must be caught by the same comparison. The file path
// (untangle_fixed_check's) is checked on the recorded file, and its errors
// name the file.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "board_defaults.hpp"
#include "firmware/board_config_cast.hpp"
#include "firmware/decision_compare.hpp"
#include "fixed_replay_check.hpp"
#include "leg_model/fixed_point.hpp"
#include "replay_scenario.hpp"
#include "replay_writer.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;

namespace {

constexpr uint32_t kTicks = 1600;

/// Q20 core (with `fixed_threshold_Nm` as its detector threshold) against the
/// double core with the defaults, both on the scenario's inputs.
DecisionSummary<double> q20_against_double(double fixed_threshold_Nm) {
  const BoardConfig<PlanarLeg<float>, 4> cfg = default_planar_board_config<4>();
  auto ref = std::make_unique<BoardCore<PlanarLeg<double>, 4>>();
  auto fix = std::make_unique<BoardCore<PlanarLeg<Q20>, 4>>();
  CHECK(ref->configure(cast_board_config<PlanarLeg<double>>(cfg)) == BoardConfigStatus::kOk);
  BoardConfig<PlanarLeg<Q20>, 4> fcfg = cast_board_config<PlanarLeg<Q20>>(cfg);
  fcfg.detector.tau_contact_start_Nm = fcfg.detector.tau_contact_end_Nm = Q20(fixed_threshold_Nm);
  CHECK(fix->configure(fcfg) == BoardConfigStatus::kOk);
  DecisionComparator<double, 4, 2> cmp(DecisionLimits<double>{0.05, 2.0, 2.0});
  auto out_ref = std::make_unique<BoardTickOutput<double, 4, 2>>();
  auto out_fix = std::make_unique<BoardTickOutput<Q20, 4, 2>>();
  const untangle_test::ScenarioFacts facts =
      untangle_test::run_scenario(kTicks, [&](const BoardTickInput<4, 2>& in, const BoardTickOutput<float, 4, 2>&) {
        ref->tick(in, *out_ref);
        fix->tick(in, *out_fix);
        cmp.add(in.tick, *out_ref, *out_fix);
      });
  CHECK(facts.first_stuck_tick > 0);  // the scenario did what it is for
  cmp.finish();
  return cmp.summary();
}

}  // namespace

TEST_GROUP(FixedReplay){};

TEST(FixedReplay, Q20KeepsTheDoubleBuildsEstimateAndDecisions) {
  const DecisionSummary<double> s = q20_against_double(2.0);
  std::printf("\n  Q20 vs double, scripted run: max |dr| %.2e N m (swing %.2e), %u of %u ticks differ, "
              "%u transitions, %u moved (max %d), %u blips\n",
              s.max_residual_error_Nm, s.max_swing_residual_error_Nm, s.differing_ticks, s.ticks, s.transitions,
              s.shifted, s.max_shift_ticks, s.blips);
  CHECK_TRUE(s.pass());
  CHECK(s.transitions >= 4);  // stuck, retract and back: the comparison saw decisions
  CHECK(s.max_residual_error_Nm < 0.05);
  CHECK(s.max_residual_error_Nm > 0.0);  // two builds, not one run twice
}

TEST(FixedReplay, AThresholdTenPercentOffIsCaught) {
  const DecisionSummary<double> s = q20_against_double(2.2);
  CHECK_FALSE(s.pass());
  CHECK(s.first == DecisionViolation::kShiftUnexplained || s.first == DecisionViolation::kShiftTooLarge ||
        s.first == DecisionViolation::kUnpaired);
}

TEST(FixedReplay, TheFileCheckPassesOnARecordingAndNamesABadFile) {
  const std::string path = "fixed_replay_test.replay";
  {
    replay::ReplayWriter w;
    const auto cfg = default_planar_board_config<4>();
    CHECK_TRUE(w.open(path, replay::make_header(cfg, kDefaultTickRateHz)));
    untangle_test::run_scenario(kTicks, [&](const BoardTickInput<4, 2>& in, const BoardTickOutput<float, 4, 2>& out) {
      CHECK_TRUE(w.append(in, out));
    });
    CHECK_TRUE(w.close());
  }
  const replay::FixedCheckResult r = replay::check_fixed_against_double(path, DecisionLimits<double>{0.05, 2.0, 2.0});
  CHECK_TRUE(r.ok);
  CHECK_TRUE(r.fixed_vs_double.pass());
  CHECK_EQUAL(kTicks, r.fixed_vs_double.ticks);
  CHECK(r.max_float_vs_double_residual_Nm < 1e-3);  // the float recording stands in for double

  // Truncated: the error names the file and the record.
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(path + ".cut", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 100));
  }
  const replay::FixedCheckResult cut = replay::check_fixed_against_double(path + ".cut", DecisionLimits<double>{});
  CHECK_FALSE(cut.ok);
  CHECK(cut.error.find(path + ".cut") != std::string::npos);
  CHECK(cut.error.find("record") != std::string::npos);
  const replay::FixedCheckResult missing = replay::check_fixed_against_double("no_such.replay", DecisionLimits<double>{});
  CHECK_FALSE(missing.ok);
  CHECK(missing.error.find("no_such.replay: cannot open") != std::string::npos);
  std::remove(path.c_str());
  std::remove((path + ".cut").c_str());
}
