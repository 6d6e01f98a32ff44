#include "sim_cli/json_writer.hpp"

#include <cmath>
#include <cstdio>

namespace sim_cli {

JsonWriter::JsonWriter(int indent) : indent_(indent < 0 ? 0 : indent) {}

std::string JsonWriter::format_number(double number) {
  if (!std::isfinite(number)) throw NonFiniteNumber("JSON cannot hold a non-finite number");
  // 17 significant digits are enough to round-trip any double; %g picks the
  // shorter of fixed and exponent notation, and both are valid JSON numbers.
  // The C locale is never changed by these tools, so the decimal point is '.'.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", number);
  return buf;
}

std::string JsonWriter::quote(std::string_view text) {
  std::string q;
  q.reserve(text.size() + 2);
  q += '"';
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': q += "\\\""; break;
      case '\\': q += "\\\\"; break;
      case '\b': q += "\\b"; break;
      case '\f': q += "\\f"; break;
      case '\n': q += "\\n"; break;
      case '\r': q += "\\r"; break;
      case '\t': q += "\\t"; break;
      default:
        if (c < 0x20) {  // the other control characters have no short escape
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          q += buf;
        } else {
          q += ch;  // bytes >= 0x80 pass through: the text is taken to be UTF-8
        }
    }
  }
  q += '"';
  return q;
}

void JsonWriter::newline_and_indent(std::size_t depth) {
  out_ += '\n';
  out_.append(depth * static_cast<std::size_t>(indent_), ' ');
}

void JsonWriter::next_member() {
  Frame& top = stack_.back();
  if (!top.empty) out_ += block_frame() ? "," : ", ";
  if (block_frame()) newline_and_indent(stack_.size());
  top.empty = false;
}

void JsonWriter::before_value() {
  if (done_) throw std::logic_error("JsonWriter: a document holds one top-level value");
  if (stack_.empty()) return;
  if (!stack_.back().is_object) {
    next_member();
    return;
  }
  if (!key_pending_) throw std::logic_error("JsonWriter: a value inside an object needs a key first");
  key_pending_ = false;  // the separator went out with the key
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (stack_.empty() || !stack_.back().is_object)
    throw std::logic_error("JsonWriter: key() outside an object");
  if (key_pending_) throw std::logic_error("JsonWriter: two keys in a row");
  next_member();
  out_ += quote(name);
  out_ += ": ";
  key_pending_ = true;
  last_key_ = std::string(name);
  return *this;
}

JsonWriter& JsonWriter::begin_container(bool is_object, Layout layout, char open) {
  before_value();
  out_ += open;
  // Everything inside an inline container stays inline.
  const bool parent_inline = !stack_.empty() && stack_.back().inline_layout;
  stack_.push_back(Frame{is_object, parent_inline || layout == Layout::kInline, true});
  return *this;
}

JsonWriter& JsonWriter::end_container(bool is_object, char close) {
  if (stack_.empty() || stack_.back().is_object != is_object)
    throw std::logic_error(is_object ? "JsonWriter: end_object() without a matching begin_object()"
                                     : "JsonWriter: end_array() without a matching begin_array()");
  if (key_pending_) throw std::logic_error("JsonWriter: key without a value");
  const bool had_members = !stack_.back().empty;
  const bool block = block_frame();
  stack_.pop_back();
  if (had_members && block) newline_and_indent(stack_.size());
  out_ += close;
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object(Layout layout) { return begin_container(true, layout, '{'); }
JsonWriter& JsonWriter::end_object() { return end_container(true, '}'); }
JsonWriter& JsonWriter::begin_array(Layout layout) { return begin_container(false, layout, '['); }
JsonWriter& JsonWriter::end_array() { return end_container(false, ']'); }

void JsonWriter::write_scalar(const std::string& text) {
  before_value();
  out_ += text;
  if (stack_.empty()) done_ = true;
}

JsonWriter& JsonWriter::value(double number) {
  if (!std::isfinite(number)) {
    const std::string where = last_key_.empty() ? std::string() : " (in or after key \"" + last_key_ + "\")";
    throw NonFiniteNumber(std::string("JSON output: non-finite number ") + (std::isnan(number) ? "nan" : "inf") +
                          where);
  }
  write_scalar(format_number(number));
  return *this;
}

JsonWriter& JsonWriter::value(bool flag) {
  write_scalar(flag ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view text) {
  write_scalar(quote(text));
  return *this;
}

JsonWriter& JsonWriter::null_value() {
  write_scalar("null");
  return *this;
}

JsonWriter& JsonWriter::write_integer(long long number) {
  write_scalar(std::to_string(number));
  return *this;
}

JsonWriter& JsonWriter::write_unsigned(unsigned long long number) {
  write_scalar(std::to_string(number));
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!done_) throw std::logic_error("JsonWriter: document is not complete");
  return out_;
}

}  // namespace sim_cli
