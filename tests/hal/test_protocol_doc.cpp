// hal/LINK_PROTOCOL.md against the codec's constants, which are the source of
// truth: the version, the frame sizes of the framing table, the receiver
// bound, each payload and block size, the offsets of every layout table (each
// row starts where the one before ended, and the last ends at the block's
// size), and the lsb and raw range of every fixed-point, time, enum and code
// field.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/link/cobs.hpp"
#include "hal/link/link_codec.hpp"

#include <CppUTest/TestHarness.h>

#ifndef UNTANGLE_LINK_PROTOCOL_MD
#error "UNTANGLE_LINK_PROTOCOL_MD must name hal/LINK_PROTOCOL.md (tests/hal/CMakeLists.txt)"
#endif

using namespace untangle::link;

namespace {

std::string read_doc() {
  std::string text;
  std::FILE* f = std::fopen(UNTANGLE_LINK_PROTOCOL_MD, "rb");
  if (f == nullptr) return text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' ');
  if (a == std::string::npos) return std::string();
  const std::size_t b = s.find_last_not_of(' ');
  return s.substr(a, b - a + 1);
}

std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> cells;
  std::size_t start = 1;  // after the leading '|'
  while (start < row.size()) {
    const std::size_t bar = row.find('|', start);
    if (bar == std::string::npos) break;
    cells.push_back(trim(row.substr(start, bar - start)));
    start = bar + 1;
  }
  return cells;
}

struct Row {
  long offset;
  std::string field;
  std::string type;
  std::string lsb;
  std::string raw_range;
};

// The first table after the heading line `heading` (exact), as rows of
// offset | field | type | lsb | range (raw) | ...
std::vector<Row> table_after(const std::vector<std::string>& lines, const std::string& heading) {
  std::vector<Row> rows;
  std::size_t i = 0;
  while (i < lines.size() && lines[i] != heading) ++i;
  if (i == lines.size()) {
    FAIL(("heading not found: " + heading).c_str());
    return rows;
  }
  while (i < lines.size() && lines[i].rfind("|", 0) != 0) ++i;
  i += 2;  // column names and the |---| line
  for (; i < lines.size() && lines[i].rfind("|", 0) == 0; ++i) {
    const std::vector<std::string> c = cells_of(lines[i]);
    if (c.size() < 5) {
      FAIL(("short table row: " + lines[i]).c_str());
      return rows;
    }
    char* end = nullptr;
    const long offset = std::strtol(c[0].c_str(), &end, 10);
    if (end == c[0].c_str() || *end != '\0') FAIL(("offset is not a number: " + lines[i]).c_str());
    rows.push_back(Row{offset, c[1], c[2], c[3], c[4]});
  }
  return rows;
}

// Bytes a row's type occupies: u8 (enum, code), u16/i16, u32/i32, "N × M bytes", "N × i16".
long width_of(const std::string& type) {
  const std::string times = " \xC3\x97 ";  // " × "
  const std::size_t x = type.find(times);
  if (x != std::string::npos) {
    const long n = std::strtol(type.substr(0, x).c_str(), nullptr, 10);
    const std::string each = type.substr(x + times.size());
    if (each.size() > 6 && each.compare(each.size() - 6, 6, " bytes") == 0) {
      return n * std::strtol(each.c_str(), nullptr, 10);
    }
    return n * width_of(each);
  }
  const std::string base = type.substr(0, type.find(' '));
  if (base == "u8") return 1;
  if (base == "u16" || base == "i16") return 2;
  if (base == "u32" || base == "i32") return 4;
  FAIL(("unknown type: " + type).c_str());
  return 0;
}

// The offsets add up: 0, then each row where the previous one ended, the last
// ending at `size`.
void check_layout(const std::vector<Row>& rows, std::size_t size, const std::string& table) {
  long at = 0;
  for (const Row& r : rows) {
    if (r.offset != at) {
      FAIL(StringFromFormat("%s: %s at offset %ld, the row before ends at %ld", table.c_str(), r.field.c_str(),
                            r.offset, at)
               .asCharString());
    }
    at += width_of(r.type);
  }
  LONGS_EQUAL(static_cast<long>(size), at);
}

// "−32767–32767" (U+2212 minus, U+2013 en dash) as the document writes ranges.
std::string range_text(int64_t lo, int64_t hi) {
  const auto number = [](int64_t v) {
    const std::string digits = std::to_string(v < 0 ? -v : v);
    return v < 0 ? "\xE2\x88\x92" + digits : digits;
  };
  return number(lo) + "\xE2\x80\x93" + number(hi);
}

// The lsb as the document writes it, from the counts per unit.
std::string lsb_text(float counts_per_unit) {
  struct Name {
    float counts;
    const char* text;
  };
  const Name names[] = {{1.0f, "1"},        {100.0f, "0.01"},   {500.0f, "2e-3"},
                        {1000.0f, "1e-3"},  {10000.0f, "1e-4"}, {1000000.0f, "1e-6"}};
  for (const Name& n : names) {
    if (n.counts == counts_per_unit) return n.text;
  }
  FAIL("an lsb without a spelling in lsb_text(): add it");
  return std::string();
}

const Row* find_row(const std::vector<Row>& rows, const std::string& field) {
  for (const Row& r : rows) {
    if (r.field == field) return &r;
  }
  FAIL(("row not found: " + field).c_str());
  return nullptr;
}

void check_field(const std::vector<Row>& rows, const std::string& field, const FieldSpec& spec) {
  const Row* r = find_row(rows, field);
  if (r == nullptr) return;
  STRCMP_EQUAL(range_text(spec.raw_min, spec.raw_max).c_str(), r->raw_range.c_str());
  const std::string lsb = lsb_text(spec.counts_per_unit);
  const bool starts = r->lsb.compare(0, lsb.size(), lsb) == 0 && (r->lsb.size() == lsb.size() || r->lsb[lsb.size()] == ' ');
  if (!starts) FAIL((field + ": lsb '" + r->lsb + "', the codec's is " + lsb).c_str());
}

void check_codes(const std::vector<Row>& rows, const std::string& field, uint8_t count) {
  const Row* r = find_row(rows, field);
  if (r != nullptr) STRCMP_EQUAL(range_text(0, count - 1).c_str(), r->raw_range.c_str());
}

bool contains(const std::string& text, const std::string& piece) { return text.find(piece) != std::string::npos; }

std::string frame_row(const char* name, std::size_t payload) {
  const std::size_t raw = kHeaderSize + payload + kCrcSize;
  return StringFromFormat("| %s | %u + %u + %u = %u | %u |", name, static_cast<unsigned>(kHeaderSize),
                          static_cast<unsigned>(payload), static_cast<unsigned>(kCrcSize), static_cast<unsigned>(raw),
                          static_cast<unsigned>(cobs_max_encoded_size(raw) + 1u))
      .asCharString();
}

}  // namespace

TEST_GROUP(ProtocolDoc){};

TEST(ProtocolDoc, VersionAndFrameSizesAreTheCodecs) {
  const std::string doc = read_doc();
  CHECK_TEXT(!doc.empty(), "hal/LINK_PROTOCOL.md not readable");
  const std::string v = std::to_string(kProtocolVersion);
  CHECK(doc.rfind("# Planner link protocol, version " + v + "\n", 0) == 0);
  CHECK(contains(doc, "| 0 | version | u8 | " + v + " |"));
  CHECK(contains(doc, "version \xE2\x89\xA0 " + v + " \xE2\x86\x92 `wrong_version`"));  // "version ≠ 2 → `wrong_version`"
  CHECK(contains(doc, frame_row("PlannerCommand", kCommandPayloadSize)));
  CHECK(contains(doc, frame_row("BoardStatus", kStatusPayloadSize)));
  CHECK(contains(doc, "| 5 | payload length | u16 | " + std::to_string(kCommandPayloadSize) + " (command) or " +
                          std::to_string(kStatusPayloadSize) + " (status) |"));
  const std::string bound = std::to_string(kMaxEncodedFrameSize);
  CHECK(contains(doc, "buffers at most " + bound + " encoded bytes"));
  CHECK(contains(doc, "more than " + bound + " bytes before a delimiter"));
  CHECK(contains(doc, "header + CRC (" + std::to_string(kHeaderSize + kCrcSize) + " bytes)"));
  CHECK(contains(doc, "**N = " + std::to_string(kSeqWindow) + "** (`kSeqWindow`)"));
  CHECK(contains(doc, "**N = " + std::to_string(kSeqResyncWindow) + "** (`kSeqResyncWindow`)"));
}

TEST(ProtocolDoc, EveryLayoutTableAddsUpToItsBlock) {
  const std::vector<std::string> lines = lines_of(read_doc());
  const std::string command = "## PlannerCommand payload (type 0x01, " + std::to_string(kCommandPayloadSize) + " bytes)";
  const std::string status = "## BoardStatus payload (type 0x02, " + std::to_string(kStatusPayloadSize) + " bytes)";
  const std::string leg = "### Leg block (" + std::to_string(kLegCommandSize) + " bytes)";
  const std::string joint = "### Joint command (" + std::to_string(kJointCommandSize) + " bytes)";
  const std::string slot = "### Parameter slot (" + std::to_string(kParamSlotSize) + " bytes)";
  const std::string state = "### Joint state (" + std::to_string(kJointStateSize) + " bytes)";
  const std::string leg_status = "### Leg status (" + std::to_string(kLegStatusSize) + " bytes)";
  check_layout(table_after(lines, command), kCommandPayloadSize, command);
  check_layout(table_after(lines, status), kStatusPayloadSize, status);
  check_layout(table_after(lines, leg), kLegCommandSize, leg);
  check_layout(table_after(lines, joint), kJointCommandSize, joint);
  check_layout(table_after(lines, slot), kParamSlotSize, slot);
  check_layout(table_after(lines, state), kJointStateSize, state);
  check_layout(table_after(lines, leg_status), kLegStatusSize, leg_status);
  // The repeated blocks are as many as the structs hold.
  const std::vector<Row> c = table_after(lines, command);
  STRCMP_EQUAL(StringFromFormat("%d \xC3\x97 %u bytes", kNumLegs, static_cast<unsigned>(kLegCommandSize)).asCharString(),
               find_row(c, "leg blocks")->type.c_str());
  STRCMP_EQUAL(StringFromFormat("%d \xC3\x97 %u bytes", kMaxParamUpdates, static_cast<unsigned>(kParamSlotSize)).asCharString(),
               find_row(c, "parameter slots")->type.c_str());
  const std::vector<Row> l = table_after(lines, leg);
  STRCMP_EQUAL(StringFromFormat("%d \xC3\x97 %u bytes", kJointsPerLeg, static_cast<unsigned>(kJointCommandSize)).asCharString(),
               find_row(l, "joint commands")->type.c_str());
  const std::vector<Row> s = table_after(lines, status);
  STRCMP_EQUAL(StringFromFormat("%d \xC3\x97 i16", kNumLegs * kJointsPerLeg).asCharString(),
               find_row(s, "joint torque estimates")->type.c_str());
  STRCMP_EQUAL(StringFromFormat("%d \xC3\x97 %u bytes", kNumLegs * kJointsPerLeg, static_cast<unsigned>(kJointStateSize)).asCharString(),
               find_row(s, "joint states")->type.c_str());
  STRCMP_EQUAL(StringFromFormat("%d \xC3\x97 %u bytes", kNumLegs, static_cast<unsigned>(kLegStatusSize)).asCharString(),
               find_row(s, "leg status blocks")->type.c_str());
}

TEST(ProtocolDoc, EveryFieldRangeAndLsbIsTheCodecs) {
  const std::vector<std::string> lines = lines_of(read_doc());
  const std::vector<Row> command =
      table_after(lines, "## PlannerCommand payload (type 0x01, " + std::to_string(kCommandPayloadSize) + " bytes)");
  check_codes(command, "board mode", kBoardModeCount);
  check_codes(command, "strategy", kStrategyCount);
  check_codes(command, "parameter count", kMaxParamUpdates + 1);

  const std::vector<Row> leg = table_after(lines, "### Leg block (" + std::to_string(kLegCommandSize) + " bytes)");
  check_codes(leg, "leg mode", kLegModeCount);
  check_field(leg, "gait phase", kGaitPhaseSpec);
  check_field(leg, "time to lift-off", kTimeMsSpec);
  check_field(leg, "time to touchdown", kTimeMsSpec);
  check_field(leg, "swing duration", kTimeMsSpec);
  check_field(leg, "foothold x", kFootholdSpec);
  check_field(leg, "foothold y", kFootholdSpec);
  check_field(leg, "foothold z", kFootholdSpec);
  check_field(leg, "clearance", kClearanceSpec);

  const std::vector<Row> joint = table_after(lines, "### Joint command (" + std::to_string(kJointCommandSize) + " bytes)");
  check_field(joint, "q_des", kJointQDesSpec);
  check_field(joint, "qd_des", kJointQdDesSpec);
  check_field(joint, "kp", kJointKpSpec);
  check_field(joint, "kd", kJointKdSpec);
  check_field(joint, "tau_ff", kJointTauFfSpec);

  const std::vector<Row> slot = table_after(lines, "### Parameter slot (" + std::to_string(kParamSlotSize) + " bytes)");
  check_codes(slot, "id", kParamIdCount);
  check_field(slot, "value", kParamValueSpec);

  const std::vector<Row> status =
      table_after(lines, "## BoardStatus payload (type 0x02, " + std::to_string(kStatusPayloadSize) + " bytes)");
  check_codes(status, "board mode", kBoardModeCount);
  check_field(status, "joint torque estimates", kJointTorqueSpec);
  check_field(status, "worst tick time", kWorstTickSpec);

  const std::vector<Row> state = table_after(lines, "### Joint state (" + std::to_string(kJointStateSize) + " bytes)");
  check_field(state, "q", kJointQSpec);
  check_field(state, "qd", kJointQdSpec);
  check_field(state, "tau", kJointTauSpec);

  const std::vector<Row> leg_status = table_after(lines, "### Leg status (" + std::to_string(kLegStatusSize) + " bytes)");
  check_codes(leg_status, "reaction state", kReactionStateCount);
}
