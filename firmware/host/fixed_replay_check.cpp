#include "fixed_replay_check.hpp"

#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "firmware/board_config_cast.hpp"
#include "firmware/board_supervisor.hpp"
#include "firmware/replay.hpp"
#include "leg_model/fixed_point.hpp"
#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"

namespace untangle {
namespace replay {
namespace {

constexpr int kLegs = 4;

template <template <typename> class ModelT>
FixedCheckResult replay_all(const std::string& path, const std::vector<uint8_t>& bytes, const ReplayHeader& header,
                            std::size_t offset, DecisionLimits<double> limits, bool override_thresholds) {
  using FloatModel = ModelT<float>;
  using DoubleModel = ModelT<double>;
  using FixedModel = ModelT<Q20>;
  constexpr int kDof = FloatModel::kDof;
  FixedCheckResult res;
  BoardConfig<FloatModel, kLegs> cfg;
  const ReplayStatus s = make_board_config(header, cfg);
  if (s != ReplayStatus::kOk) {
    res.error = path + ": header does not describe a 4-leg core: " + to_string(s);
    return res;
  }
  // The cores are large (four legs of models, observers, reactions): heap, host only.
  // Supervisors (core + actuator policy), as the boards run them: a repeated
  // tick in the recording is held, not run.
  auto ref = std::make_unique<BoardSupervisor<DoubleModel, kLegs>>();
  auto fix = std::make_unique<BoardSupervisor<FixedModel, kLegs>>();
  auto flt = std::make_unique<BoardSupervisor<FloatModel, kLegs>>();
  const BoardConfigStatus flt_status = flt->configure(cfg);
  if (flt_status != BoardConfigStatus::kOk) {
    res.error = path + ": the float supervisor refused the header's configuration: " + to_string(flt_status);
    return res;
  }
  const BoardConfigStatus ref_status = ref->configure(cast_board_config<DoubleModel>(cfg));
  if (ref_status != BoardConfigStatus::kOk) {
    res.error = path + ": the double core refused the header's configuration: " + to_string(ref_status);
    return res;
  }
  const BoardConfigStatus fix_status = fix->configure(cast_board_config<FixedModel>(cfg));
  if (fix_status != BoardConfigStatus::kOk) {
    res.error = path + ": the fixed-point core refused the header's configuration: " + to_string(fix_status);
    return res;
  }
  if (!override_thresholds) {
    limits.tau_start_Nm = static_cast<double>(cfg.detector.tau_contact_start_Nm);
    limits.tau_end_Nm = static_cast<double>(cfg.detector.tau_contact_end_Nm);
  }
  DecisionComparator<double, kLegs, kDof> fixed_cmp(limits);
  DecisionComparator<double, kLegs, kDof> float_cmp(limits);
  BoardTickInput<kLegs, kDof> in{};
  RecordedOutput<kLegs, kDof> recorded{};
  RecordedOutput<kLegs, kDof> replayed{};
  typename BoardSupervisor<DoubleModel, kLegs>::Output out_ref{};
  typename BoardSupervisor<FixedModel, kLegs>::Output out_fix{};
  typename BoardSupervisor<FloatModel, kLegs>::Output out_flt{};
  for (uint32_t t = 0; t < header.tick_count; ++t) {
    std::size_t used = 0;
    const ReplayStatus r = decode_tick(bytes.data() + offset, bytes.size() - offset, in, recorded, used);
    if (r != ReplayStatus::kOk) {
      res.error = path + ": record " + std::to_string(t) + ": " + to_string(r);
      return res;
    }
    offset += used;
    ref->tick(in, out_ref);
    fix->tick(in, out_fix);
    flt->tick(in, out_flt);
    fixed_cmp.add(in.tick, out_ref.core, out_fix.core);
    float_cmp.add(in.tick, out_ref.core, recorded.core);
    to_recorded(out_flt, replayed);
    const OutputDiff d = compare_outputs(replayed, recorded);
    if (d.differing_fields != 0) {
      if (res.float_mismatching_ticks == 0) {
        res.first_float_mismatch = d;
        res.first_float_mismatch_tick = in.tick;
      }
      ++res.float_mismatching_ticks;
    }
  }
  if (offset != bytes.size()) {
    res.error = path + ": " + std::to_string(bytes.size() - offset) + " bytes after the last record";
    return res;
  }
  fixed_cmp.finish();
  float_cmp.finish();
  res.fixed_vs_double = fixed_cmp.summary();
  res.max_float_vs_double_residual_Nm = float_cmp.summary().max_residual_error_Nm;
  res.float_decision_differing_ticks = float_cmp.summary().differing_ticks;
  res.ok = true;
  return res;
}

}  // namespace

FixedCheckResult check_fixed_against_double(const std::string& path, DecisionLimits<double> limits,
                                            bool override_thresholds) {
  FixedCheckResult res;
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    res.error = path + ": cannot open";
    return res;
  }
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ReplayHeader header;
  std::size_t used = 0;
  const ReplayStatus s = decode_header(bytes.data(), bytes.size(), header, used);
  if (s != ReplayStatus::kOk) {
    res.error = path + ": bad header: " + to_string(s);
    return res;
  }
  if (header.legs != kLegs) {
    res.error = path + ": " + std::to_string(header.legs) + " legs; this check runs 4-leg cores";
    return res;
  }
  if (header.model == ModelKind::kPlanar) return replay_all<PlanarLeg>(path, bytes, header, used, limits, override_thresholds);
  return replay_all<Spirit3Leg>(path, bytes, header, used, limits, override_thresholds);
}

}  // namespace replay
}  // namespace untangle
