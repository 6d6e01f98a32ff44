// JsonWriter: layout, commas and nesting, string escaping, and numbers that
// read back to the same bits.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "json_reader.hpp"
#include "sim_cli/json_writer.hpp"

// CppUTest last: its leak detector redefines `new`.
#include <CppUTest/TestHarness.h>

using sim_cli::JsonWriter;
using sim_cli_test::parse_json;

namespace {

std::uint64_t bits_of(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

double from_bits(std::uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

/// splitmix64: a fixed, portable sequence of 64-bit patterns.
std::uint64_t next_pattern(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Writes `d`, checks the text is a JSON number, parses it back with strtod
/// and compares bits.
void check_round_trip(double d) {
  JsonWriter w;
  w.value(d);
  const std::string text = w.str();
  const sim_cli_test::JsonValue v = parse_json(text);  // throws if not a JSON number
  CHECK(v.is_number());
  const double back = std::strtod(text.c_str(), nullptr);
  if (bits_of(back) != bits_of(d)) FAIL(("round trip changed the bits of " + text).c_str());
}

template <typename Fn> std::string logic_error_of(Fn fn) {
  try {
    fn();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_GROUP(JsonWriter){};

TEST(JsonWriter, EmptyContainers) {
  JsonWriter a;
  a.begin_object().end_object();
  STRCMP_EQUAL("{}", a.str().c_str());
  JsonWriter b;
  b.begin_array().end_array();
  STRCMP_EQUAL("[]", b.str().c_str());
}

TEST(JsonWriter, ScalarDocument) {
  JsonWriter w;
  CHECK_FALSE(w.complete());
  w.value("x");
  CHECK(w.complete());
  STRCMP_EQUAL("\"x\"", w.str().c_str());
}

TEST(JsonWriter, BlockLayoutCommasAndNesting) {
  JsonWriter w;
  w.begin_object();
  w.key("a").value(1);
  w.key("v").begin_array(JsonWriter::Layout::kInline).value(1.5).value(-2).end_array();
  w.key("m").begin_array();
  w.begin_array(JsonWriter::Layout::kInline).value(1).value(2).end_array();
  w.begin_array(JsonWriter::Layout::kInline).value(3).value(4).end_array();
  w.end_array();
  w.key("o").begin_object(JsonWriter::Layout::kInline);
  w.key("t").value(true).key("f").value(false).key("n").null_value();
  w.key("e").begin_array().end_array();
  w.end_object();
  w.key("empty").begin_object().end_object();
  w.end_object();
  const char* expected =
      "{\n"
      "  \"a\": 1,\n"
      "  \"v\": [1.5, -2],\n"
      "  \"m\": [\n"
      "    [1, 2],\n"
      "    [3, 4]\n"
      "  ],\n"
      "  \"o\": {\"t\": true, \"f\": false, \"n\": null, \"e\": []},\n"
      "  \"empty\": {}\n"
      "}";
  STRCMP_EQUAL(expected, w.str().c_str());
}

TEST(JsonWriter, IndentZeroIsOneLine) {
  JsonWriter w(0);
  w.begin_object().key("a").begin_array().value(1).begin_object().key("b").value("c").end_object().end_array();
  w.end_object();
  STRCMP_EQUAL("{\"a\": [1, {\"b\": \"c\"}]}", w.str().c_str());
}

TEST(JsonWriter, DeepNestingParsesBack) {
  JsonWriter w;
  w.begin_array();
  for (int i = 0; i < 20; ++i) w.begin_object().key("k").begin_array();
  w.value(7);
  for (int i = 0; i < 20; ++i) w.end_array().end_object();
  w.end_array();
  sim_cli_test::JsonValue v = parse_json(w.str());
  const sim_cli_test::JsonValue* p = &v[0];
  for (int i = 0; i < 19; ++i) p = &p->at("k")[0];
  DOUBLES_EQUAL(7.0, p->at("k")[0].number, 0.0);
}

TEST(JsonWriter, EscapesQuotesBackslashesAndControlCharacters) {
  STRCMP_EQUAL("\"a\\\"b\\\\c\"", JsonWriter::quote("a\"b\\c").c_str());
  STRCMP_EQUAL("\"\\n\\r\\t\\b\\f\"", JsonWriter::quote("\n\r\t\b\f").c_str());
  STRCMP_EQUAL("\"\\u0001\\u001f\\u0000\"", JsonWriter::quote(std::string("\x01\x1f\0", 3)).c_str());
  STRCMP_EQUAL("\"/ \x7f\"", JsonWriter::quote("/ \x7f").c_str());  // neither needs escaping
}

TEST(JsonWriter, Utf8PassesThrough) {
  const std::string text = "\xce\xb2 = G - C\xe1\xb5\x80q\xcc\x87";  // "β = G - Cᵀq̇"
  STRCMP_EQUAL(("\"" + text + "\"").c_str(), JsonWriter::quote(text).c_str());
}

TEST(JsonWriter, EscapedStringsAndKeysParseBack) {
  const std::string nasty = std::string("q\"uo\\te\n\t\x02 end", 15);
  JsonWriter w;
  w.begin_object().key(nasty).value(nasty).end_object();
  const sim_cli_test::JsonValue v = parse_json(w.str());
  CHECK(v.has(nasty));
  STRCMP_EQUAL(nasty.c_str(), v.at(nasty).text.c_str());
}

TEST(JsonWriter, NumbersUseSeventeenSignificantDigits) {
  STRCMP_EQUAL("0.10000000000000001", JsonWriter::format_number(0.1).c_str());
  STRCMP_EQUAL("1", JsonWriter::format_number(1.0).c_str());
  STRCMP_EQUAL("-0", JsonWriter::format_number(-0.0).c_str());
  STRCMP_EQUAL("1.0000000000000001e-05", JsonWriter::format_number(1e-5).c_str());
  STRCMP_EQUAL("3.1415926535897931", JsonWriter::format_number(3.14159265358979323846).c_str());
  STRCMP_EQUAL("1e+22", JsonWriter::format_number(1e22).c_str());
}

TEST(JsonWriter, SpecialNumbersRoundTripBitExactly) {
  using L = std::numeric_limits<double>;
  const double values[] = {0.0,         -0.0,        1.0,         -1.0,       0.1,          1.0 / 3.0,
                           2.0 / 3.0,   3.14159265358979323846,        L::min(),    -L::min(),  L::denorm_min(), L::max(),
                           -L::max(),   L::epsilon(), 9007199254740993.0, 1e-5, 123456789.123456789,
                           0.0030851999999999997, 5e-324, 2.2250738585072009e-308};
  for (const double d : values) check_round_trip(d);
}

TEST(JsonWriter, RandomBitPatternsRoundTripBitExactly) {
  std::uint64_t state = 20240611;
  int checked = 0;
  while (checked < 20000) {
    const double d = from_bits(next_pattern(state));
    if (!std::isfinite(d)) continue;
    check_round_trip(d);
    ++checked;
  }
}

TEST(JsonWriter, NonFiniteNumbersThrow) {
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const double d : bad) {
    JsonWriter w;
    w.begin_object().key("M");
    bool threw = false;
    try {
      w.value(d);
    } catch (const sim_cli::NonFiniteNumber& e) {
      threw = true;
      CHECK(std::string(e.what()).find("\"M\"") != std::string::npos);  // names where it happened
    }
    CHECK(threw);
  }
  bool threw = false;
  try {
    JsonWriter::format_number(std::nan(""));
  } catch (const sim_cli::NonFiniteNumber&) {
    threw = true;
  }
  CHECK(threw);
}

TEST(JsonWriter, IntegersAreExact) {
  JsonWriter w(0);
  w.begin_array()
      .value(std::numeric_limits<std::int64_t>::max())
      .value(std::numeric_limits<std::int64_t>::min())
      .value(std::numeric_limits<std::uint64_t>::max())
      .value(0)
      .value(-3)
      .end_array();
  STRCMP_EQUAL("[9223372036854775807, -9223372036854775808, 18446744073709551615, 0, -3]", w.str().c_str());
}

TEST(JsonWriter, MisuseThrowsLogicError) {
  CHECK(!logic_error_of([] { JsonWriter w; w.begin_object().value(1); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.begin_array().key("k"); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.key("k"); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.begin_object().key("a").key("b"); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.begin_object().key("a").end_object(); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.begin_object().end_array(); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.end_object(); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.value(1).value(2); }).empty());
  CHECK(!logic_error_of([] { JsonWriter w; w.begin_array(); (void)w.str(); }).empty());
}
