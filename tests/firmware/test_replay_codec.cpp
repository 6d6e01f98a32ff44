// Replay files: the documented layout (REPLAY_FORMAT.md offsets checked
// byte by byte), round trips of header and records, a status for every kind
// of damage, bit-exact output comparison, and the writer's all-or-nothing file.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "firmware/replay.hpp"
#include "hal/link/crc32.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "replay_scenario.hpp"
#include "replay_writer.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle;
using namespace untangle::replay;

namespace {

using Model = PlanarLeg<float>;
using In = BoardTickInput<4, 2>;
using Out = RecordedOutput<4, 2>;  // the supervisor's whole output

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint16_t le16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }
uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
void refresh_crc(uint8_t* buf, std::size_t size) {
  const uint32_t c = link::crc32(buf, size - 4);
  for (int k = 0; k < 4; ++k) buf[size - 4 + k] = static_cast<uint8_t>(c >> (8 * k));
}

ReplayHeader default_header() { return make_header(default_planar_board_config<4>(), 1000); }

constexpr std::size_t kTicks = 900;
/// The scenario's first ticks, recorded once in fixed arrays (no heap, so the
/// leak detector sees nothing of it).
struct Recorded {
  In in[kTicks];
  Out out[kTicks];
  std::size_t size() const { return kTicks; }
};
const Recorded& recorded() {
  static Recorded r;
  static bool done = false;
  if (!done) {
    std::size_t k = 0;
    untangle_test::run_scenario(kTicks, [&](const In& i, const Out& o) {
      r.in[k] = i;
      r.out[k] = o;
      ++k;
    });
    done = true;
  }
  return r;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_GROUP(ReplayCodec){};

TEST(ReplayCodec, HeaderLayoutIsAsDocumented) {
  ReplayHeader h = default_header();
  h.tick_count = 1234;
  uint8_t buf[kMaxHeaderSize];
  std::size_t n = 0;
  CHECK(encode_header(h, buf, sizeof buf, n) == ReplayStatus::kOk);
  LONGS_EQUAL(1224, n);
  LONGS_EQUAL(header_size(4, 2), n);
  CHECK(std::memcmp(buf, "UTRP", 4) == 0);
  LONGS_EQUAL(2, le16(buf + 4));
  LONGS_EQUAL(1224, le16(buf + 6));
  LONGS_EQUAL(0, buf[8]);  // planar
  LONGS_EQUAL(4, buf[9]);
  LONGS_EQUAL(2, buf[10]);
  LONGS_EQUAL(2, buf[11]);  // leg parameters explicit
  LONGS_EQUAL(1000, le32(buf + 12));
  LONGS_EQUAL(1234, le32(buf + 16));
  LONGS_EQUAL(1, buf[20]);     // forward
  LONGS_EQUAL(0x01, buf[21]);  // friction compensation on, free_on_knee_only off
  LONGS_EQUAL(0, buf[25]);     // strategy: ours
  LONGS_EQUAL(3, buf[26]);     // entrapped_after
  LONGS_EQUAL(100, le32(buf + 28));
  LONGS_EQUAL(bits(0.001f), le32(buf + 32));
  LONGS_EQUAL(bits(0.03f), le32(buf + 36));
  LONGS_EQUAL(bits(2.0f), le32(buf + 52));
  LONGS_EQUAL(bits(0.04f), le32(buf + 60));
  LONGS_EQUAL(bits(15.0f), le32(buf + 68));   // retract_vel
  LONGS_EQUAL(bits(0.135f), le32(buf + 80));  // t_down
  LONGS_EQUAL(bits(0.97f), le32(buf + 116));  // reach_margin
  LONGS_EQUAL(bits(25.0f), le32(buf + 124));  // K_O hip
  LONGS_EQUAL(bits(25.0f), le32(buf + 128));  // K_O knee
  // Sensor (leg 2, joint 1) at 132 + 26 * (2 * 2 + 1).
  const uint8_t* s = buf + 132 + 26 * 5;
  LONGS_EQUAL(65536, le32(s));
  LONGS_EQUAL(bits(0.01f), le32(s + 8));
  LONGS_EQUAL(bits(1.092f), le32(s + 12));  // knee torque constant
  LONGS_EQUAL(32767, le16(s + 24));
  // Leg parameters (leg 1) at 340 + 220: joint 0 axis y, joint 1 tau_max, link 1 mass, friction smoothing.
  const BoardConfig<Model, 4> cfg = default_planar_board_config<4>();
  const uint8_t* l = buf + 340 + 220;
  LONGS_EQUAL(bits(cfg.legs[1].joints[0].axis.y()), le32(l + 4));
  LONGS_EQUAL(bits(cfg.legs[1].joints[1].tau_max_Nm), le32(l + 64 + 48));
  LONGS_EQUAL(bits(cfg.legs[1].links[1].mass_kg), le32(l + 128 + 28));
  LONGS_EQUAL(bits(cfg.legs[1].friction_smoothing_radps), le32(l + 216));
  LONGS_EQUAL(link::crc32(buf, 1220), le32(buf + 1220));
}

TEST(ReplayCodec, HeaderRoundTripsAndConfiguresTheSameCore) {
  const ReplayHeader h = default_header();
  uint8_t buf[kMaxHeaderSize], again[kMaxHeaderSize];
  std::size_t n = 0, used = 0, m = 0;
  CHECK(encode_header(h, buf, sizeof buf, n) == ReplayStatus::kOk);
  ReplayHeader d;
  CHECK(decode_header(buf, n, d, used) == ReplayStatus::kOk);
  LONGS_EQUAL(n, used);
  CHECK(encode_header(d, again, sizeof again, m) == ReplayStatus::kOk);
  LONGS_EQUAL(n, m);
  CHECK(std::memcmp(buf, again, n) == 0);
  static BoardConfig<Model, 4> cfg;
  CHECK(make_board_config(d, cfg) == ReplayStatus::kOk);
  static BoardCore<Model, 4> core;
  CHECK(core.configure(cfg) == BoardConfigStatus::kOk);
  // The rebuilt config equals the one recorded (legs rebuilt from the defaults).
  const BoardConfig<Model, 4> ref = default_planar_board_config<4>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) {
      CHECK_EQUAL(bits(ref.legs[i].joints[j].tau_max_Nm), bits(cfg.legs[i].joints[j].tau_max_Nm));
      CHECK_EQUAL(bits(ref.legs[i].links[j].mass_kg), bits(cfg.legs[i].links[j].mass_kg));
      CHECK_EQUAL(bits(ref.sensors[i][j].torque_constant_NmpA), bits(cfg.sensors[i][j].torque_constant_NmpA));
    }
  static BoardConfig<Spirit3Leg<float>, 4> wrong;
  CHECK(make_board_config(d, wrong) == ReplayStatus::kShapeMismatch);
}

TEST(ReplayCodec, LegParametersRoundTripOrComeFromTheDefaults) {
  // Explicit legs carry any parameters: a mirrored (knee-forward) set here.
  static BoardConfig<Model, 4> cfg;
  cfg = default_planar_board_config<4>();
  for (int i = 0; i < 4; ++i) {
    cfg.legs[i].joints[1].q_min_rad = -3.1f;
    cfg.legs[i].joints[1].q_max_rad = 0.0f;
    cfg.legs[i].links[1].com_m.x() = 0.0875f + 0.001f * static_cast<float>(i);
  }
  uint8_t buf[kMaxHeaderSize];
  std::size_t n = 0, used = 0;
  CHECK(encode_header(make_header(cfg, 1000), buf, sizeof buf, n) == ReplayStatus::kOk);
  static ReplayHeader d;
  CHECK(decode_header(buf, n, d, used) == ReplayStatus::kOk);
  static BoardConfig<Model, 4> back;
  CHECK(make_board_config(d, back) == ReplayStatus::kOk);
  for (int i = 0; i < 4; ++i) {
    CHECK_EQUAL(bits(cfg.legs[i].joints[1].q_min_rad), bits(back.legs[i].joints[1].q_min_rad));
    CHECK_EQUAL(bits(cfg.legs[i].links[1].com_m.x()), bits(back.legs[i].links[1].com_m.x()));
    CHECK(std::memcmp(&cfg.legs[i], &back.legs[i], sizeof cfg.legs[i]) == 0);
  }
  // The compact form: the reader builds the Spirit-40 defaults itself.
  static ReplayHeader compact;
  compact = make_header(default_planar_board_config<4>(), 1000);
  compact.leg_params = LegParamsSource::kSpirit40DefaultsPerCorner;
  CHECK(encode_header(compact, buf, sizeof buf, n) == ReplayStatus::kOk);
  LONGS_EQUAL(344, n);
  LONGS_EQUAL(header_size(4, 2, false), n);
  CHECK(decode_header(buf, n, d, used) == ReplayStatus::kOk);
  CHECK(make_board_config(d, back) == ReplayStatus::kOk);
  const BoardConfig<Model, 4> ref = default_planar_board_config<4>();
  for (int i = 0; i < 4; ++i) CHECK(std::memcmp(&ref.legs[i], &back.legs[i], sizeof ref.legs[i]) == 0);
}

// Byte 27 holds ours_plus's additions: each value round-trips under
// ours_plus; under ours it is 0 (make_header clears it), and a file with bits
// set under another strategy, or an unknown bit, is refused, by the encoder
// and the decoder alike.
TEST(ReplayCodec, PlusPartsAreByte27UnderOursPlusOnly) {
  for (uint8_t parts : {uint8_t{0}, uint8_t{1}, uint8_t{2}, uint8_t{3}}) {
    ReplayHeader h = default_header();
    h.strategy = SwingStrategy::kOursPlus;
    h.reaction.plus_parts = parts;
    uint8_t buf[kMaxHeaderSize];
    std::size_t n = 0, used = 0;
    CHECK(encode_header(h, buf, sizeof buf, n) == ReplayStatus::kOk);
    LONGS_EQUAL(parts, buf[27]);
    LONGS_EQUAL(5, buf[25]);
    ReplayHeader d;
    CHECK(decode_header(buf, n, d, used) == ReplayStatus::kOk);
    LONGS_EQUAL(parts, d.reaction.plus_parts);
  }
  BoardConfig<Model, 4> cfg = default_planar_board_config<4>();
  cfg.strategy = SwingStrategy::kOurs;
  cfg.reaction.plus_parts = kPlusPartsAll;
  LONGS_EQUAL(0, make_header(cfg, 10).reaction.plus_parts);
  ReplayHeader bad = default_header();
  bad.reaction.plus_parts = 1;  // under ours
  uint8_t buf[kMaxHeaderSize];
  std::size_t n = 0, used = 0;
  CHECK(encode_header(bad, buf, sizeof buf, n) == ReplayStatus::kBadField);
  bad.strategy = SwingStrategy::kOursPlus;
  bad.reaction.plus_parts = 0x80;  // no such addition
  CHECK(encode_header(bad, buf, sizeof buf, n) == ReplayStatus::kBadField);
  bad.reaction.plus_parts = 3;
  CHECK(encode_header(bad, buf, sizeof buf, n) == ReplayStatus::kOk);
  buf[27] = 0x80;
  refresh_crc(buf, n);
  ReplayHeader d;
  CHECK(decode_header(buf, n, d, used) == ReplayStatus::kBadField);
  buf[27] = 1;
  buf[25] = 0;  // ours with an addition set
  refresh_crc(buf, n);
  CHECK(decode_header(buf, n, d, used) == ReplayStatus::kBadField);
}

TEST(ReplayCodec, DamagedHeaderGetsItsStatus) {
  uint8_t buf[kMaxHeaderSize];
  std::size_t n = 0, used = 0;
  CHECK(encode_header(default_header(), buf, sizeof buf, n) == ReplayStatus::kOk);
  ReplayHeader d;
  CHECK(decode_header(buf, n - 1, d, used) == ReplayStatus::kTruncated);
  CHECK(decode_header(buf, 5, d, used) == ReplayStatus::kTruncated);
  CHECK(decode_header(nullptr, n, d, used) == ReplayStatus::kTruncated);
  uint8_t bad[kMaxHeaderSize];
  std::memcpy(bad, buf, n);
  bad[0] ^= 0xFFu;
  CHECK(decode_header(bad, n, d, used) == ReplayStatus::kBadMagic);
  std::memcpy(bad, buf, n);
  bad[4] = 1;  // the previous version (core outputs only)
  CHECK(decode_header(bad, n, d, used) == ReplayStatus::kBadVersion);
  std::memcpy(bad, buf, n);
  bad[6] = 0xFF;
  bad[7] = 0xFF;
  CHECK(decode_header(bad, n, d, used) == ReplayStatus::kBadSize);
  std::memcpy(bad, buf, n);
  bad[100] ^= 0x10u;
  CHECK(decode_header(bad, n, d, used) == ReplayStatus::kBadCrc);
  std::memcpy(bad, buf, n);
  bad[25] = 9;  // strategy out of its set, CRC made valid
  refresh_crc(bad, n);
  CHECK(decode_header(bad, n, d, used) == ReplayStatus::kBadField);
  std::memcpy(bad, buf, n);
  bad[10] = 3;  // planar with 3 dof: the size no longer fits either
  refresh_crc(bad, n);
  CHECK(decode_header(bad, n, d, used) != ReplayStatus::kOk);
  LONGS_EQUAL(0, used);
  // Encoding: a short buffer and values outside their set.
  std::size_t w = 1;
  CHECK(encode_header(default_header(), buf, n - 1, w) == ReplayStatus::kBufferTooSmall);
  LONGS_EQUAL(0, w);
  ReplayHeader h = default_header();
  h.legs = 5;
  CHECK(encode_header(h, buf, sizeof buf, w) == ReplayStatus::kBadField);
  h = default_header();
  h.dof = 3;  // planar is 2 dof
  CHECK(encode_header(h, buf, sizeof buf, w) == ReplayStatus::kBadField);
}

TEST(ReplayCodec, RecordsRoundTripBitForBit) {
  const Recorded& r = recorded();
  std::size_t with_frames = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    uint8_t buf[kMaxRecordSize];
    std::size_t n = 0, used = 0;
    CHECK(encode_tick(r.in[k], r.out[k], buf, sizeof buf, n) == ReplayStatus::kOk);
    LONGS_EQUAL(record_size(4, 2, r.in[k].planner_byte_count), n);
    LONGS_EQUAL(n, le16(buf));
    In in{};
    Out out{};
    CHECK(decode_tick(buf, n, in, out, used) == ReplayStatus::kOk);
    LONGS_EQUAL(n, used);
    CHECK(std::memcmp(&in, &r.in[k], sizeof in) == 0);  // value-initialised inputs: padding is zero too
    LONGS_EQUAL(0, compare_outputs(out, r.out[k]).differing_fields);
    if (in.planner_byte_count > 0) ++with_frames;
  }
  CHECK(with_frames > 30);
}

TEST(ReplayCodec, RecordLayoutIsAsDocumented) {
  const Recorded& r = recorded();
  const In& in = r.in[800];
  const Out& out = r.out[800];
  uint8_t buf[kMaxRecordSize];
  std::size_t n = 0;
  CHECK(encode_tick(in, out, buf, sizeof buf, n) == ReplayStatus::kOk);
  LONGS_EQUAL(800, le32(buf + 2));
  // Joint sample (leg 1, joint 0) at 6 + 10 * 2.
  LONGS_EQUAL(static_cast<uint32_t>(in.joints[1][0].encoder_counts), le32(buf + 26));
  LONGS_EQUAL(static_cast<uint16_t>(in.joints[1][0].current_counts), le16(buf + 30));
  LONGS_EQUAL(in.joints[1][0].sample_tick, le32(buf + 32));
  const std::size_t p = 88 + in.planner_byte_count;  // first output byte
  LONGS_EQUAL(in.planner_byte_count, le16(buf + 86));
  CHECK(std::memcmp(buf + 88, in.planner_bytes, in.planner_byte_count) == 0);
  // Offsets of REPLAY_FORMAT.md, "Tick record", for 4 legs x 2 joints.
  LONGS_EQUAL(bits(out.core.q_rad[0][0]), le32(buf + p));
  LONGS_EQUAL(bits(out.core.residual_Nm[0][1]), le32(buf + p + 4 * (3 * 8 + 1)));
  LONGS_EQUAL(out.core.in_swing[2] ? 1 : 0, buf[p + 160 + 2]);
  LONGS_EQUAL(out.core.stuck[2] ? 1 : 0, buf[p + 164 + 2]);
  LONGS_EQUAL(out.core.observer_faults[3], buf[p + 172 + 3]);
  LONGS_EQUAL(out.core.link_timed_out ? 1 : 0, buf[p + 176]);
  LONGS_EQUAL(out.core.param_rejected ? 1 : 0, buf[p + 177]);
  LONGS_EQUAL(static_cast<uint8_t>(out.core.reaction_state[2]), buf[p + 178 + 2]);
  LONGS_EQUAL(out.core.overrides_nominal[2] ? 1 : 0, buf[p + 182 + 2]);
  LONGS_EQUAL(bits(out.core.command[1][1].kp_Nmprad), le32(buf + p + 186 + 20 * 3 + 8));
  LONGS_EQUAL(out.core.entrapped[2] ? 1 : 0, buf[p + 346 + 2]);
  LONGS_EQUAL(out.core.consecutive_stuck_swings[1], buf[p + 350 + 1]);
  LONGS_EQUAL(out.core.touchdown_late[3] ? 1 : 0, buf[p + 354 + 3]);
  LONGS_EQUAL(out.core.reaction_faults[3], buf[p + 358 + 3]);
  LONGS_EQUAL(bits(out.tau_command_Nm[2][1]), le32(buf + p + 362 + 4 * 5));
  LONGS_EQUAL(out.actuator_faults[1], buf[p + 394 + 1]);
  LONGS_EQUAL(out.tick_faults, buf[p + 398]);
  LONGS_EQUAL(out.board_faults, le32(buf + p + 399));
  LONGS_EQUAL(p + 403 + 4, n);
  LONGS_EQUAL(link::crc32(buf, n - 4), le32(buf + n - 4));
}

TEST(ReplayCodec, DamagedRecordGetsItsStatus) {
  const Recorded& r = recorded();
  uint8_t buf[kMaxRecordSize];
  std::size_t n = 0, used = 0;
  CHECK(encode_tick(r.in[0], r.out[0], buf, sizeof buf, n) == ReplayStatus::kOk);
  CHECK(r.in[0].planner_byte_count > 0);
  In in{};
  Out out{};
  CHECK(decode_tick(buf, n - 1, in, out, used) == ReplayStatus::kTruncated);
  CHECK(decode_tick(buf, 1, in, out, used) == ReplayStatus::kTruncated);
  uint8_t bad[kMaxRecordSize];
  std::memcpy(bad, buf, n);
  bad[n / 2] ^= 0x01u;
  CHECK(decode_tick(bad, n, in, out, used) == ReplayStatus::kBadCrc);
  std::memcpy(bad, buf, n);
  bad[0] = 3;
  bad[1] = 0;  // smaller than any record
  CHECK(decode_tick(bad, n, in, out, used) == ReplayStatus::kBadSize);
  std::memcpy(bad, buf, n);
  bad[86] = static_cast<uint8_t>(bad[86] + 1);  // planner count disagrees with the record size
  refresh_crc(bad, n);
  CHECK(decode_tick(bad, n, in, out, used) == ReplayStatus::kBadSize);
  std::memcpy(bad, buf, n);
  bad[88 + r.in[0].planner_byte_count + 160] = 2;  // a bool that is neither 0 nor 1
  refresh_crc(bad, n);
  CHECK(decode_tick(bad, n, in, out, used) == ReplayStatus::kBadField);
  LONGS_EQUAL(0, used);
  std::size_t w = 1;
  CHECK(encode_tick(r.in[0], r.out[0], buf, n - 1, w) == ReplayStatus::kBufferTooSmall);
  LONGS_EQUAL(0, w);
  In too_many = r.in[0];
  too_many.planner_byte_count = kMaxPlannerBytesPerTick + 1;
  CHECK(encode_tick(too_many, r.out[0], buf, sizeof buf, w) == ReplayStatus::kBadField);
}

TEST(ReplayCodec, ComparisonIsByBits) {
  Out a = recorded().out[700];
  Out b = a;
  LONGS_EQUAL(0, compare_outputs(a, b).differing_fields);
  b.core.residual_Nm[2][1] = -b.core.residual_Nm[2][1];
  if (a.core.residual_Nm[2][1] == 0.0f)
    CHECK(bits(a.core.residual_Nm[2][1]) != bits(b.core.residual_Nm[2][1]));  // +0 vs -0
  b.core.qd_radps[3][0] = std::nextafter(a.core.qd_radps[3][0], 1e9f);
  b.core.stuck[1] = !a.core.stuck[1];
  b.core.command[0][1].tau_ff_Nm = std::nextafter(a.core.command[0][1].tau_ff_Nm, -1e9f);
  b.tau_command_Nm[1][0] = std::nextafter(a.tau_command_Nm[1][0], 1e9f);
  b.board_faults = a.board_faults ^ 0x4u;
  const OutputDiff d = compare_outputs(a, b);
  LONGS_EQUAL(6, d.differing_fields);
  LONGS_EQUAL(4, compare_outputs(a.core, b.core).differing_fields);
  CHECK(d.first == OutputField::qd_radps);
  LONGS_EQUAL(3, d.leg);
  LONGS_EQUAL(0, d.joint);
  STRCMP_EQUAL("qd_radps", to_string(d.first));
}

TEST(ReplayCodec, WriterIsAllOrNothingAndDeterministic) {
  const std::string path = "firmware_test_writer.replay";
  std::remove(path.c_str());
  const Recorded& r = recorded();
  for (int pass = 0; pass < 2; ++pass) {
    ReplayWriter w;
    CHECK(w.open(path, default_header()));
    for (std::size_t k = 0; k < r.size(); ++k) CHECK(w.append(r.in[k], r.out[k]));
    // Nothing under the final name until close().
    CHECK(file_bytes(path).empty() || pass == 1);
    CHECK(w.close());
  }
  const std::vector<uint8_t> bytes = file_bytes(path);
  CHECK(file_bytes(path + ".partial").empty());
  ReplayHeader h;
  std::size_t used = 0;
  CHECK(decode_header(bytes.data(), bytes.size(), h, used) == ReplayStatus::kOk);
  LONGS_EQUAL(r.size(), h.tick_count);
  std::size_t pos = used, ticks = 0;
  while (pos < bytes.size()) {
    In in{};
    Out out{};
    std::size_t n = 0;
    CHECK(decode_tick(bytes.data() + pos, bytes.size() - pos, in, out, n) == ReplayStatus::kOk);
    LONGS_EQUAL(0, compare_outputs(out, r.out[ticks]).differing_fields);
    pos += n;
    ++ticks;
  }
  LONGS_EQUAL(r.size(), ticks);
  std::remove(path.c_str());
  {
    ReplayWriter w;
    CHECK(w.open(path, default_header()));
    CHECK(w.append(r.in[0], r.out[0]));
    w.abandon();
  }
  CHECK(file_bytes(path).empty());
  CHECK(file_bytes(path + ".partial").empty());
  {
    ReplayWriter w;
    ReplayHeader bad = default_header();
    bad.legs = 0;
    CHECK_FALSE(w.open(path, bad));
    CHECK(!w.error().empty());
  }
}

TEST(ReplayCodec, ScenarioDetectsTheObstacleAndIsRepeatable) {
  const Recorded& r = recorded();
  uint32_t first_stuck = 0;
  for (std::size_t k = 0; k < r.size() && first_stuck == 0; ++k)
    if (r.out[k].core.stuck[0]) first_stuck = static_cast<uint32_t>(k);
  CHECK(first_stuck >= untangle_test::kObstacleStart);
  CHECK(first_stuck < untangle_test::kObstacleStart + 40);
  // Same inputs, same outputs: a second run of the host core is bit-identical.
  std::size_t k = 0, differing = 0;
  untangle_test::run_scenario(900, [&](const In&, const Out& o) {
    differing += compare_outputs(o, r.out[k]).differing_fields;
    ++k;
  });
  LONGS_EQUAL(0, differing);
}
