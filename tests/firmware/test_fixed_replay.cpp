// The fixed-point (Q20) board core against the double one on a whole run:
// the scripted scenario of replay_scenario.hpp (a trot, an external torque
// on FL that the detector must catch and the reaction answer, a corrupt
// frame, a link dropout), fed to both cores tick by tick. The rule of
// decision_compare.hpp must hold, and a core that is wrong by a little (a
// threshold 10 % high, a slower retraction, no knee push, a longer
// min_switch) must be caught by the same comparison. The file path
// (untangle_fixed_check's) is checked on the recorded file, and its errors
// name the file.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "firmware/board_defaults.hpp"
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

/// Q20 core (its configuration changed by `mutate`) against the double core
/// with the defaults, both on the scenario's inputs.
template <typename Mutate> DecisionSummary<double> q20_against_double(Mutate mutate) {
  const BoardConfig<PlanarLeg<float>, 4> cfg = default_planar_board_config<4>();
  auto ref = std::make_unique<BoardCore<PlanarLeg<double>, 4>>();
  auto fix = std::make_unique<BoardCore<PlanarLeg<Q20>, 4>>();
  CHECK(ref->configure(cast_board_config<PlanarLeg<double>>(cfg)) == BoardConfigStatus::kOk);
  BoardConfig<PlanarLeg<Q20>, 4> fcfg = cast_board_config<PlanarLeg<Q20>>(cfg);
  mutate(fcfg);
  CHECK(fix->configure(fcfg) == BoardConfigStatus::kOk);
  DecisionComparator<double, 4, 2> cmp(DecisionLimits<double>{0.05, 2.0, 2.0});
  auto out_ref = std::make_unique<BoardTickOutput<double, 4, 2>>();
  auto out_fix = std::make_unique<BoardTickOutput<Q20, 4, 2>>();
  const untangle_test::ScenarioFacts facts =
      untangle_test::run_scenario(kTicks, [&](const BoardTickInput<4, 2>& in, const replay::RecordedOutput<4, 2>&) {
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
  const DecisionSummary<double> s = q20_against_double([](BoardConfig<PlanarLeg<Q20>, 4>&) {});
  std::printf("\n  Q20 vs double, scripted run: max |dr| %.2e N m (swing %.2e), %u of %u ticks differ, "
              "%u transitions, %u moved (max %d), %u blips\n",
              s.max_residual_error_Nm, s.max_swing_residual_error_Nm, s.differing_ticks, s.ticks, s.transitions,
              s.shifted, s.max_shift_ticks, s.blips);
  CHECK_TRUE(s.pass());
  CHECK(s.transitions >= 4);  // stuck, retract and back: the comparison saw decisions
  CHECK(s.max_residual_error_Nm < 0.05);
  CHECK(s.max_residual_error_Nm > 0.0);  // two builds, not one run twice
}

TEST(FixedReplay, TheQ20BoardImagesOwnDefaultsKeepTheDecisions) {
  // untangle_board_q20 forms its Spirit-40 defaults in Q20 arithmetic
  // (firmware/target/board_defaults.hpp), not by casting the float set: that
  // configuration, not only the cast one, must pass against double.
  const DecisionSummary<double> s =
      q20_against_double([](BoardConfig<PlanarLeg<Q20>, 4>& c) { c = default_planar_board_config<4, Q20>(); });
  CHECK_TRUE(s.pass());
  CHECK(s.max_residual_error_Nm < 0.05);
}

TEST(FixedReplay, ConfigurationsBeyondQ20AreRefusedNotRunWrong) {
  // A 0.2 ms period: 1 / T = 5000 does not fit Q20 (+-2048), so the speed
  // would come out 2.4 times too low. Refused by every stage that forms 1 / T.
  BoardConfig<PlanarLeg<Q20>, 4> c = cast_board_config<PlanarLeg<Q20>>(default_planar_board_config<4>());
  c.observer.period_s = c.detector.period_s = Q20(0.0002);
  for (auto& leg : c.sensors)
    for (auto& s : leg) s.period_s = Q20(0.0002);
  auto core = std::make_unique<BoardCore<PlanarLeg<Q20>, 4>>();
  CHECK(core->configure(c) != BoardConfigStatus::kOk);
  JointSensor<Q20> sensor;
  JointSensorConfig<Q20> sc;
  sc.period_s = Q20(0.0002);
  CHECK_FALSE(sensor.configure(sc));
  sc.period_s = Q20(0.001);
  CHECK_TRUE(sensor.configure(sc));
  // Friction smoothing below 1 / 2048 rad/s: 1 / v_s would saturate.
  LegParams<Q20, 2> leg = cast_leg_params<Q20>(spirit40_planar_params<double>(Corner::kFrontLeft));
  leg.friction_smoothing_radps = Q20(0.0003);
  CHECK(PlanarLeg<Q20>::validate(leg) == ParamStatus::kBadSmoothing);
  // The same values are fine in float.
  LegParams<float, 2> legf = spirit40_planar_params<float>(Corner::kFrontLeft);
  legf.friction_smoothing_radps = 0.0003f;
  CHECK(PlanarLeg<float>::validate(legf) == ParamStatus::kOk);
}

TEST(FixedReplay, ASaturatedEstimateIsAnInputFault) {
  EntanglementDetector<Q20, 2> det;
  DetectorConfig<Q20> dc;
  const LegParams<Q20, 2> leg = cast_leg_params<Q20>(spirit40_planar_params<double>(Corner::kFrontLeft));
  CHECK(det.configure(dc, leg, TravelDirection::kForward) == DetectorConfigStatus::kOk);
  Eigen::Matrix<Q20, 2, 1> r;
  r << Q20::from_raw(Q20::kRawMax), Q20(0);  // r saturated at +2048 N m
  CHECK_TRUE(det.update(r).input_fault);
  r << Q20(3), Q20(0);
  CHECK_FALSE(det.update(r).input_fault);
}

TEST(FixedReplay, ACoreWrongByALittleIsCaught) {
  using Cfg = BoardConfig<PlanarLeg<Q20>, 4>;
  const DecisionSummary<double> threshold = q20_against_double([](Cfg& c) {
    c.detector.tau_contact_start_Nm = c.detector.tau_contact_end_Nm = Q20(2.2);
  });
  CHECK_FALSE(threshold.pass());
  CHECK(threshold.first == DecisionViolation::kOutsideBand || threshold.first == DecisionViolation::kShiftTooLarge);
  const DecisionSummary<double> slow = q20_against_double([](Cfg& c) { c.reaction.retract_vel_radps = Q20(10.0); });
  CHECK_FALSE(slow.pass());
  CHECK(slow.first == DecisionViolation::kCommand);
  const DecisionSummary<double> no_push = q20_against_double([](Cfg& c) { c.reaction.tau_push_Nm = Q20(0.0); });
  CHECK_FALSE(no_push.pass());
  CHECK(no_push.first == DecisionViolation::kCommand);
  const DecisionSummary<double> late = q20_against_double([](Cfg& c) { c.reaction.min_switch_s = Q20(0.15); });
  CHECK_FALSE(late.pass());
}

TEST(FixedReplay, TheFileCheckPassesOnARecordingAndNamesABadFile) {
  const std::string path = "fixed_replay_test.replay";
  {
    replay::ReplayWriter w;
    const auto cfg = default_planar_board_config<4>();
    CHECK_TRUE(w.open(path, replay::make_header(cfg, kDefaultTickRateHz)));
    untangle_test::run_scenario(kTicks, [&](const BoardTickInput<4, 2>& in, const replay::RecordedOutput<4, 2>& out) {
      CHECK_TRUE(w.append(in, out));
    });
    CHECK_TRUE(w.close());
  }
  const replay::FixedCheckResult r = replay::check_fixed_against_double(path, DecisionLimits<double>{0.05, 2.0, 2.0});
  CHECK_TRUE(r.ok);
  CHECK_TRUE(r.fixed_vs_double.pass());
  CHECK_EQUAL(0u, r.float_mismatching_ticks);  // the float supervisor reproduces every recorded bit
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
