#include "trainer/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_set>

#include "trainer/atomic_file.hpp"

namespace tdgr::json {

// ---------------------------------------------------------------------------------------------
// Value

struct Access {
  static const Value::Data& data(const Value& v) { return v.data_; }
};

namespace {

constexpr double kTwoTo63 = 9223372036854775808.0;
constexpr double kTwoTo64 = 18446744073709551616.0;

std::string format_double(double d) {
  if (!std::isfinite(d)) return "null";
  char buf[64];
  char* end = buf;
  for (int precision = 15; precision <= 17; ++precision) {
    end = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::general, precision).ptr;
    double back = 0.0;
    std::from_chars(buf, end, back);
    if (back == d) break;  // 17 digits always round-trip
  }
  std::string s(buf, end);
  // Keep it a double on reading back: "1" -> "1.0", "-0" -> "-0.0" ("1e+300" already is).
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// The number as text, for messages ("found 2.5").
std::string number_text(const Value::Data& d) {
  if (auto* i = std::get_if<std::int64_t>(&d)) return std::to_string(*i);
  if (auto* u = std::get_if<std::uint64_t>(&d)) return std::to_string(*u);
  const double x = std::get<double>(d);
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return format_double(x);
}

std::string child_path(const std::string& parent, std::string_view key) {
  std::string p = parent;
  if (!p.empty()) p += '.';
  p += key;
  return p;
}

std::string child_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

}  // namespace

const char* type_name(Type type) noexcept {
  switch (type) {
    case Type::Null:
      return "null";
    case Type::Bool:
      return "a boolean";
    case Type::Number:
      return "a number";
    case Type::String:
      return "a string";
    case Type::Array:
      return "an array";
    case Type::Object:
      return "an object";
  }
  return "an unknown type";
}

Type Value::type() const noexcept {
  switch (data_.index()) {
    case 0:
      return Type::Null;
    case 1:
      return Type::Bool;
    case 2:
    case 3:
    case 4:
      return Type::Number;
    case 5:
      return Type::String;
    case 6:
      return Type::Array;
    default:
      return Type::Object;
  }
}

bool Value::is_integer() const noexcept {
  return std::holds_alternative<std::int64_t>(data_) || std::holds_alternative<std::uint64_t>(data_);
}

std::string Value::where() const {
  std::string w = source_ ? *source_ : std::string();
  if (!path_.empty()) {
    if (!w.empty()) w += ": ";
    w += path_is_element_ ? "element \"" : "key \"";
    w += path_;
    w += '"';
  }
  if (w.empty()) w = "JSON value";
  return w;
}

void Value::type_error(const char* expected) const {
  std::string found = is_number() && std::string_view(expected).find("integer") != std::string_view::npos
                          ? number_text(data_)
                          : type_name(type());
  throw std::runtime_error(where() + ": expected " + expected + ", found " + found);
}

bool Value::as_bool() const {
  if (auto* b = std::get_if<bool>(&data_)) return *b;
  type_error("a boolean");
}

double Value::as_double() const {
  if (auto* d = std::get_if<double>(&data_)) return *d;
  if (auto* i = std::get_if<std::int64_t>(&data_)) return static_cast<double>(*i);
  if (auto* u = std::get_if<std::uint64_t>(&data_)) return static_cast<double>(*u);
  type_error("a number");
}

std::int64_t Value::as_int() const {
  if (auto* i = std::get_if<std::int64_t>(&data_)) return *i;
  if (auto* d = std::get_if<double>(&data_)) {
    if (std::isfinite(*d) && std::floor(*d) == *d && *d >= -kTwoTo63 && *d < kTwoTo63)
      return static_cast<std::int64_t>(*d);
  }
  type_error(is_number() ? "an integer in the int64 range" : "an integer");
}

std::uint64_t Value::as_uint64() const {
  if (auto* u = std::get_if<std::uint64_t>(&data_)) return *u;
  if (auto* i = std::get_if<std::int64_t>(&data_)) {
    if (*i >= 0) return static_cast<std::uint64_t>(*i);
  }
  if (auto* d = std::get_if<double>(&data_)) {
    if (std::isfinite(*d) && std::floor(*d) == *d && *d >= 0.0 && *d < kTwoTo64)
      return static_cast<std::uint64_t>(*d);
  }
  type_error(is_number() ? "a non-negative integer below 2^64" : "a non-negative integer");
}

const std::string& Value::as_string() const {
  if (auto* s = std::get_if<std::string>(&data_)) return *s;
  type_error("a string");
}

const Array& Value::as_array() const {
  if (auto* a = std::get_if<Array>(&data_)) return *a;
  type_error("an array");
}

Array& Value::as_array() {
  if (auto* a = std::get_if<Array>(&data_)) return *a;
  type_error("an array");
}

const Object& Value::as_object() const {
  if (auto* o = std::get_if<Object>(&data_)) return *o;
  type_error("an object");
}

Object& Value::as_object() {
  if (auto* o = std::get_if<Object>(&data_)) return *o;
  type_error("an object");
}

const Value* Value::find(std::string_view key) const {
  for (const Member& m : as_object())
    if (m.first == key) return &m.second;
  return nullptr;
}

Value* Value::find(std::string_view key) {
  return const_cast<Value*>(static_cast<const Value&>(*this).find(key));
}

const Value& Value::at(std::string_view key) const {
  if (const Value* v = find(key)) return *v;
  std::string msg = source_ ? *source_ + ": " : std::string();
  msg += "missing key \"" + child_path(path_, key) + "\"";
  throw std::runtime_error(msg);
}

Value& Value::at(std::string_view key) {
  return const_cast<Value&>(static_cast<const Value&>(*this).at(key));
}

const Value& Value::at(std::size_t index) const {
  const Array& a = as_array();
  if (index < a.size()) return a[index];
  throw std::runtime_error(where() + ": index " + std::to_string(index) + " is out of range (the array has " +
                           std::to_string(a.size()) + " elements)");
}

Value& Value::at(std::size_t index) { return const_cast<Value&>(static_cast<const Value&>(*this).at(index)); }

std::size_t Value::size() const {
  if (auto* a = std::get_if<Array>(&data_)) return a->size();
  if (auto* o = std::get_if<Object>(&data_)) return o->size();
  type_error("an array or an object");
}

Value& Value::set(std::string key, Value value) {
  if (is_null()) data_ = Object();
  Object& o = as_object();
  label_child(value, key);
  for (Member& m : o) {
    if (m.first == key) {
      m.second = std::move(value);
      return *this;
    }
  }
  o.emplace_back(std::move(key), std::move(value));
  return *this;
}

Value& Value::push_back(Value value) {
  if (is_null()) data_ = Array();
  Array& a = as_array();
  label_child(value, a.size());
  a.push_back(std::move(value));
  return *this;
}

void Value::label(const std::shared_ptr<const std::string>& source, std::string path, bool is_element) {
  source_ = source;
  path_ = std::move(path);
  path_is_element_ = is_element;
  if (auto* a = std::get_if<Array>(&data_)) {
    for (std::size_t i = 0; i < a->size(); ++i) (*a)[i].label(source, child_path(path_, i), true);
  } else if (auto* o = std::get_if<Object>(&data_)) {
    for (Member& m : *o) m.second.label(source, child_path(path_, m.first), false);
  }
}

void Value::label_child(Value& child, std::string_view key) const {
  if (source_) child.label(source_, child_path(path_, key), false);
}

void Value::label_child(Value& child, std::size_t index) const {
  if (source_) child.label(source_, child_path(path_, index), true);
}

Value& Value::relabel(const std::string& source_name) {
  label(std::make_shared<const std::string>(source_name), std::string(), false);
  return *this;
}

bool operator==(const Value& a, const Value& b) noexcept {
  const Value::Data& x = a.data_;
  const Value::Data& y = b.data_;
  if (a.is_number() && b.is_number()) {
    if (a.is_integer() != b.is_integer()) return false;
    if (!a.is_integer()) return std::get<double>(x) == std::get<double>(y);
    if (x.index() != y.index()) return false;  // an int64 never equals a uint64 above INT64_MAX
    return x == y;
  }
  return x == y;  // recurses through Array/Object element comparison
}

// ---------------------------------------------------------------------------------------------
// dump

namespace {

// Length of the valid UTF-8 sequence at s[i], or 0 if it is not one (overlong, surrogate, > U+10FFFF,
// truncated).
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned c = byte(i);
  const std::size_t left = s.size() - i;
  const auto cont = [&](std::size_t k) { return (byte(i + k) & 0xC0u) == 0x80u; };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return left >= 2 && cont(1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    if (left < 3 || !cont(1) || !cont(2)) return 0;
    const unsigned c1 = byte(i + 1);
    if (c == 0xE0 && c1 < 0xA0) return 0;  // overlong
    if (c == 0xED && c1 > 0x9F) return 0;  // UTF-16 surrogate
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (left < 4 || !cont(1) || !cont(2) || !cont(3)) return 0;
    const unsigned c1 = byte(i + 1);
    if (c == 0xF0 && c1 < 0x90) return 0;  // overlong
    if (c == 0xF4 && c1 > 0x8F) return 0;  // above U+10FFFF
    return 4;
  }
  return 0;
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Escapes ", \ and control characters; passes valid UTF-8 through; writes each byte of invalid UTF-8
// as \ufffd so the output is always valid JSON.
void dump_string(std::string& out, std::string_view s) {
  out += '"';
  std::size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    switch (c) {
      case '"':
        out += "\\\"";
        ++i;
        continue;
      case '\\':
        out += "\\\\";
        ++i;
        continue;
      case '\b':
        out += "\\b";
        ++i;
        continue;
      case '\f':
        out += "\\f";
        ++i;
        continue;
      case '\n':
        out += "\\n";
        ++i;
        continue;
      case '\r':
        out += "\\r";
        ++i;
        continue;
      case '\t':
        out += "\\t";
        ++i;
        continue;
      default:
        break;
    }
    if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else if (const std::size_t n = utf8_sequence_length(s, i)) {
      out.append(s.data() + i, n);
      i += n;
    } else {
      out += "\\ufffd";
      ++i;
    }
  }
  out += '"';
}

void newline(std::string& out, int indent, int level) {
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(level), ' ');
}

void dump_value(std::string& out, const Value& v, int indent, int level) {
  const Value::Data& d = Access::data(v);
  switch (d.index()) {
    case 0:
      out += "null";
      return;
    case 1:
      out += std::get<bool>(d) ? "true" : "false";
      return;
    case 2:
      out += std::to_string(std::get<std::int64_t>(d));
      return;
    case 3:
      out += std::to_string(std::get<std::uint64_t>(d));
      return;
    case 4:
      out += format_double(std::get<double>(d));
      return;
    case 5:
      dump_string(out, std::get<std::string>(d));
      return;
    case 6: {
      const Array& a = std::get<Array>(d);
      if (a.empty()) {
        out += "[]";
        return;
      }
      out += '[';
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (i > 0) out += ',';
        if (indent > 0) newline(out, indent, level + 1);
        dump_value(out, a[i], indent, level + 1);
      }
      if (indent > 0) newline(out, indent, level);
      out += ']';
      return;
    }
    default: {
      const Object& o = std::get<Object>(d);
      if (o.empty()) {
        out += "{}";
        return;
      }
      out += '{';
      for (std::size_t i = 0; i < o.size(); ++i) {
        if (i > 0) out += ',';
        if (indent > 0) newline(out, indent, level + 1);
        dump_string(out, o[i].first);
        out += indent > 0 ? ": " : ":";
        dump_value(out, o[i].second, indent, level + 1);
      }
      if (indent > 0) newline(out, indent, level);
      out += '}';
      return;
    }
  }
}

}  // namespace

std::string dump(const Value& v, int indent) {
  std::string out;
  dump_value(out, v, indent < 0 ? 0 : indent, 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// parse

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& source, std::size_t first_line)
      : text_(text), source_(source), first_line_(first_line) {}

  Value parse_document() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // a UTF-8 byte order mark
    Value v = parse_value(0, "a JSON value");
    skip_whitespace();
    if (pos_ < text_.size()) fail(pos_, "expected the end of input after the JSON value, found " + found());
    return v;
  }

 private:
  // "line:column" of a byte offset (column counts characters, not UTF-8 continuation bytes).
  std::string position(std::size_t at) const {
    std::size_t line = first_line_;
    std::size_t column = 1;
    for (std::size_t i = 0; i < at && i < text_.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(text_[i]);
      if (c == '\n') {
        ++line;
        column = 1;
      } else if ((c & 0xC0u) != 0x80u) {
        ++column;
      }
    }
    return std::to_string(line) + ":" + std::to_string(column);
  }

  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw std::runtime_error(source_ + ":" + position(at) + ": " + what);
  }

  // What is at pos_, for messages.
  std::string found() const { return describe(pos_); }

  std::string describe(std::size_t at) const {
    if (at >= text_.size()) return "end of input";
    const unsigned char c = static_cast<unsigned char>(text_[at]);
    if (c >= 0x21 && c < 0x7F) return std::string("'") + static_cast<char>(c) + "'";
    char buf[32];
    if (c == ' ') return "a space";
    if (c == '\n') return "a line break";
    std::snprintf(buf, sizeof buf, "byte 0x%02X", static_cast<unsigned>(c));
    return buf;
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }

  void skip_whitespace() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
      ++pos_;
    }
  }

  Value parse_value(int depth, const char* expected) {
    skip_whitespace();
    if (at_end()) fail(pos_, std::string("expected ") + expected + ", found end of input");
    switch (peek()) {
      case '{':
        return parse_object(depth + 1);
      case '[':
        return parse_array(depth + 1);
      case '"':
        return Value(parse_string());
      case 't':
        return parse_literal("true", Value(true));
      case 'f':
        return parse_literal("false", Value(false));
      case 'n':
        return parse_literal("null", Value());
      default:
        break;
    }
    if (peek() == '-' || (peek() >= '0' && peek() <= '9')) return parse_number();
    fail(pos_, std::string("expected ") + expected + ", found " + found());
  }

  Value parse_literal(std::string_view word, Value v) {
    if (text_.substr(pos_, word.size()) != word) {
      fail(pos_, "expected '" + std::string(word) + "', found an invalid literal");
    }
    pos_ += word.size();
    return v;
  }

  void check_depth(int depth) const {
    if (depth > kMaxDepth)
      fail(pos_, "arrays and objects nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }

  Value parse_array(int depth) {
    check_depth(depth);
    ++pos_;  // '['
    Array a;
    skip_whitespace();
    if (!at_end() && peek() == ']') {
      ++pos_;
      return Value(std::move(a));
    }
    a.push_back(parse_value(depth, "a value or ']'"));
    for (;;) {
      skip_whitespace();
      if (!at_end() && peek() == ',') {
        ++pos_;
        a.push_back(parse_value(depth, "a value after ',' in an array"));
      } else if (!at_end() && peek() == ']') {
        ++pos_;
        return Value(std::move(a));
      } else {
        fail(pos_, "expected ',' or ']' after an array element, found " + found());
      }
    }
  }

  Value parse_object(int depth) {
    check_depth(depth);
    ++pos_;  // '{'
    Object o;
    std::unordered_set<std::string> keys;  // only used for big objects; small ones are scanned
    skip_whitespace();
    if (!at_end() && peek() == '}') {
      ++pos_;
      return Value(std::move(o));
    }
    const char* expected_key = "a string key or '}'";
    for (;;) {
      skip_whitespace();
      if (at_end() || peek() != '"')
        fail(pos_, std::string("expected ") + expected_key + ", found " + found());
      const std::size_t key_pos = pos_;
      std::string key = parse_string();
      bool duplicate = false;
      if (o.size() < 16) {
        for (const Member& m : o) duplicate = duplicate || m.first == key;
      } else {
        if (keys.empty())
          for (const Member& m : o) keys.insert(m.first);
        duplicate = !keys.insert(key).second;
      }
      if (duplicate) fail(key_pos, "duplicate key \"" + key + "\" in an object");
      skip_whitespace();
      if (at_end() || peek() != ':') fail(pos_, "expected ':' after an object key, found " + found());
      ++pos_;
      Value v = parse_value(depth, "a value after ':'");
      o.emplace_back(std::move(key), std::move(v));
      skip_whitespace();
      if (!at_end() && peek() == ',') {
        ++pos_;
        expected_key = "a string key after ',' in an object";
      } else if (!at_end() && peek() == '}') {
        ++pos_;
        return Value(std::move(o));
      } else {
        fail(pos_, "expected ',' or '}' after an object member, found " + found());
      }
    }
  }

  int hex_digit(std::size_t at) const {
    if (at >= text_.size()) return -1;
    const char c = text_[at];
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }

  // Reads the 4 hex digits of a \u escape that starts (at the backslash) at `escape`.
  std::uint32_t read_u_escape(std::size_t escape) {
    std::uint32_t cp = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const int h = hex_digit(escape + 2 + k);
      if (h < 0) fail(escape + 2 + k, "expected 4 hex digits after '\\u', found " + describe(escape + 2 + k));
      cp = cp * 16 + static_cast<std::uint32_t>(h);
    }
    pos_ = escape + 6;
    return cp;
  }

  std::string parse_string() {
    const std::size_t open = pos_;
    ++pos_;  // '"'
    std::string out;
    for (;;) {
      if (at_end()) {
        fail(pos_,
             "expected '\"' to close the string that begins at " + position(open) + ", found end of input");
      }
      const unsigned char c = static_cast<unsigned char>(peek());
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c == '\\') {
        parse_escape(out, open);
      } else if (c < 0x20) {
        char buf[80];
        std::snprintf(buf, sizeof buf, "control character 0x%02X must be escaped in a string",
                      static_cast<unsigned>(c));
        fail(pos_, buf);
      } else if (c < 0x80) {
        const std::size_t start = pos_;
        while (pos_ < text_.size()) {
          const unsigned char d = static_cast<unsigned char>(text_[pos_]);
          if (d == '"' || d == '\\' || d < 0x20 || d >= 0x80) break;
          ++pos_;
        }
        out.append(text_.data() + start, pos_ - start);
      } else {
        const std::size_t n = utf8_sequence_length(text_, pos_);
        if (n == 0) fail(pos_, "invalid UTF-8 (" + describe(pos_) + ") in a string");
        out.append(text_.data() + pos_, n);
        pos_ += n;
      }
    }
  }

  void parse_escape(std::string& out, std::size_t open) {
    const std::size_t escape = pos_;
    if (escape + 1 >= text_.size()) {
      fail(escape + 1,
           "expected '\"' to close the string that begins at " + position(open) + ", found end of input");
    }
    const char e = text_[escape + 1];
    pos_ = escape + 2;
    switch (e) {
      case '"':
        out += '"';
        return;
      case '\\':
        out += '\\';
        return;
      case '/':
        out += '/';
        return;
      case 'b':
        out += '\b';
        return;
      case 'f':
        out += '\f';
        return;
      case 'n':
        out += '\n';
        return;
      case 'r':
        out += '\r';
        return;
      case 't':
        out += '\t';
        return;
      case 'u':
        break;
      default: {
        const unsigned char u = static_cast<unsigned char>(e);
        const std::string shown =
            u >= 0x21 && u < 0x7F ? "'\\" + std::string(1, e) + "'" : "'\\' then " + describe(escape + 1);
        fail(escape,
             "invalid escape " + shown + " in a string (valid: \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
      }
    }
    std::uint32_t cp = read_u_escape(escape);
    char hex[8];
    std::snprintf(hex, sizeof hex, "%04X", static_cast<unsigned>(cp));
    if (cp >= 0xDC00 && cp <= 0xDFFF) {
      fail(escape, std::string("unpaired UTF-16 low surrogate '\\u") + hex + "' in a string");
    }
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      const std::size_t second = pos_;
      std::uint32_t low = 0;
      if (second + 1 < text_.size() && text_[second] == '\\' && text_[second + 1] == 'u')
        low = read_u_escape(second);
      if (low < 0xDC00 || low > 0xDFFF) {
        fail(escape, std::string("unpaired UTF-16 high surrogate '\\u") + hex +
                         "' in a string (expected a '\\uDC00'..'\\uDFFF' escape right after it)");
      }
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(out, cp);
  }

  bool digit_at(std::size_t at) const { return at < text_.size() && text_[at] >= '0' && text_[at] <= '9'; }

  Value parse_number() {
    const std::size_t start = pos_;
    if (peek() == '-') ++pos_;
    if (!digit_at(pos_)) fail(pos_, "expected a digit in a number, found " + found());
    // Decimal magnitude estimate for telling overflow from underflow: digits before the point
    // (or minus the zeros after "0.") plus the exponent.
    long long magnitude = 0;
    if (text_[pos_] == '0') {
      ++pos_;
      if (digit_at(pos_)) fail(pos_, "leading zeros are not allowed in a number");
    } else {
      while (digit_at(pos_)) {
        ++pos_;
        ++magnitude;
      }
    }
    bool integral = true;
    if (!at_end() && peek() == '.') {
      integral = false;
      ++pos_;
      if (!digit_at(pos_)) fail(pos_, "expected a digit after the decimal point, found " + found());
      bool leading = magnitude == 0;
      while (digit_at(pos_)) {
        if (leading && text_[pos_] == '0')
          --magnitude;
        else
          leading = false;
        ++pos_;
      }
    }
    if (!at_end() && (peek() == 'e' || peek() == 'E')) {
      integral = false;
      ++pos_;
      bool negative = false;
      if (!at_end() && (peek() == '+' || peek() == '-')) negative = text_[pos_++] == '-';
      if (!digit_at(pos_)) fail(pos_, "expected a digit in the exponent of a number, found " + found());
      long long exponent = 0;
      while (digit_at(pos_)) {
        if (exponent < 1000000000) exponent = exponent * 10 + (text_[pos_] - '0');
        ++pos_;
      }
      magnitude += negative ? -exponent : exponent;
    }
    const char* first = text_.data() + start;
    const char* last = text_.data() + pos_;
    const bool negative = *first == '-';
    if (integral && !(negative && pos_ - start == 2 && first[1] == '0')) {  // "-0" is the double -0.0
      std::int64_t i = 0;
      if (std::from_chars(first, last, i).ec == std::errc()) return Value(i);
      std::uint64_t u = 0;
      if (!negative && std::from_chars(first, last, u).ec == std::errc()) return Value(u);
    }
    double d = 0.0;
    const std::from_chars_result r = std::from_chars(first, last, d);
    if (r.ec == std::errc::result_out_of_range) {
      if (magnitude > 0)
        fail(start, "number " + std::string(first, std::min<std::size_t>(last - first, 40)) +
                        (last - first > 40 ? "..." : "") + " is out of the range of a double");
      d = negative ? -0.0 : 0.0;  // underflow
    } else if (r.ec != std::errc() || r.ptr != last) {
      fail(start, "invalid number");
    }
    return Value(d);
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t first_line_;
  std::size_t pos_ = 0;
};

}  // namespace

Value parse(std::string_view text, const std::string& source_name) {
  Value v = Parser(text, source_name, 1).parse_document();
  v.relabel(source_name);
  return v;
}

std::vector<Value> parse_lines(std::string_view text, const std::string& source_name) {
  std::vector<Value> values;
  std::size_t line = 1;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view row = text.substr(begin, end - begin);
    if (row.find_first_not_of(" \t\r") != std::string_view::npos) {
      Value v = Parser(row, source_name, line).parse_document();
      v.relabel(source_name + ":" + std::to_string(line));
      values.push_back(std::move(v));
    }
    begin = end + 1;
    ++line;
  }
  return values;
}

Value parse_file(const std::string& path) { return parse(read_file(path), path); }

void write_file(const std::string& path, const Value& v) { write_file_atomic(path, dump(v, 2) + "\n"); }

}  // namespace tdgr::json
