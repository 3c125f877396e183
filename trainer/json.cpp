#include "trainer/json.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include <nlohmann/json.hpp>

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

// The number as text, for messages ("found 2.5").
std::string number_text(const Value::Data& d) {
  if (auto* i = std::get_if<std::int64_t>(&d)) return std::to_string(*i);
  if (auto* u = std::get_if<std::uint64_t>(&d)) return std::to_string(*u);
  const double x = std::get<double>(d);
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return nlohmann::json(x).dump();  // the text dump() writes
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
// Text: nlohmann-json's parser and printer. What they do not do is this file's: the tree above (integers
// kept exact, labels for messages), duplicate keys and the depth limit refused, and messages that name
// the file.

namespace {

using Text = nlohmann::ordered_json;

Text to_text(const Value& v) {
  const Value::Data& d = Access::data(v);
  switch (d.index()) {
    case 0:
      return nullptr;
    case 1:
      return std::get<bool>(d);
    case 2:
      return std::get<std::int64_t>(d);
    case 3:
      return std::get<std::uint64_t>(d);
    case 4:
      return std::get<double>(d);  // non-finite: nlohmann writes null
    case 5:
      return std::get<std::string>(d);
    case 6: {
      Text a = Text::array();
      for (const Value& e : std::get<Array>(d)) a.push_back(to_text(e));
      return a;
    }
    default: {
      Text o = Text::object();
      for (const Member& m : std::get<Object>(d)) o.emplace(m.first, to_text(m.second));
      return o;
    }
  }
}

// "LINE:COLUMN" of the byte at `at` (LINE counted from first_line; COLUMN counts UTF-8 characters).
std::string position(std::string_view text, std::size_t at, std::size_t first_line) {
  std::size_t line = first_line;
  std::size_t column = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0u) != 0x80u) {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// nlohmann's message less its "[json.exception.parse_error.101] parse error at line L, column C: "
// (its column counts bytes; position() says where instead).
std::string parse_message(std::string what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    const std::size_t end = what.find("] ");
    if (end != std::string::npos) what.erase(0, end + 2);
  }
  if (what.rfind("parse error", 0) == 0) {
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) what.erase(0, colon + 2);
  }
  return what;
}

// nlohmann's SAX events to a Value tree. nlohmann checks the grammar, UTF-8, escapes and numbers; this
// refuses a duplicate key and nesting deeper than kMaxDepth (the tree's destructor recurses).
class TreeBuilder {
 public:
  TreeBuilder(std::string_view text, const std::string& source, std::size_t first_line)
      : text_(text), source_(source), first_line_(first_line) {}

  Value take() { return std::move(root_); }

  bool null() { return add(Value()); }
  bool boolean(bool b) { return add(Value(b)); }
  bool number_integer(Text::number_integer_t i) { return add(Value(static_cast<std::int64_t>(i))); }
  bool number_unsigned(Text::number_unsigned_t u) { return add(Value(static_cast<std::uint64_t>(u))); }
  bool number_float(Text::number_float_t d, const std::string&) { return add(Value(d)); }
  bool string(std::string& s) { return add(Value(std::move(s))); }
  bool binary(Text::binary_t&) { return false; }  // JSON text has none
  bool start_object(std::size_t) { return open(Value(Object())); }
  bool start_array(std::size_t) { return open(Value(Array())); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    Frame& f = open_.back();
    if (!f.keys.insert(k).second) fail(f, "duplicate key \"" + k + "\" in an object");
    key_ = std::move(k);
    return true;
  }

  // `read` counts the bytes nlohmann read, the offending one last; a number out of a double's range is
  // reported once the number is read, so its position is not told
  bool parse_error(std::size_t read, const std::string&, const nlohmann::detail::exception& e) {
    const std::string what = parse_message(e.what());
    if (e.id == 406) throw std::runtime_error(source_ + ": " + what);
    throw std::runtime_error(source_ + ":" + position(text_, read > 0 ? read - 1 : 0, first_line_) + ": " +
                             what);
  }

 private:
  struct Frame {
    Value* value;
    std::string path;  // for messages: "learner.betas[1]"
    std::unordered_set<std::string> keys;
  };

  [[noreturn]] void fail(const Frame& f, const std::string& what) const {
    throw std::runtime_error(source_ + ": " + (f.path.empty() ? std::string() : "key \"" + f.path + "\": ") +
                             what);
  }

  // The path of the value about to be added.
  std::string next_path() const {
    if (open_.empty()) return std::string();
    const Frame& f = open_.back();
    if (f.value->is_array()) return child_path(f.path, f.value->as_array().size());
    return child_path(f.path, key_);
  }

  Value* place(Value v) {
    if (open_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Value& parent = *open_.back().value;
    if (parent.is_array()) {
      Array& a = parent.as_array();
      a.push_back(std::move(v));
      return &a.back();
    }
    Object& o = parent.as_object();
    o.emplace_back(std::move(key_), std::move(v));
    return &o.back().second;
  }

  bool add(Value v) {
    place(std::move(v));
    return true;
  }

  bool open(Value container) {
    std::string path = next_path();
    if (open_.size() >= static_cast<std::size_t>(kMaxDepth)) {
      throw std::runtime_error(source_ + ": arrays and objects nested deeper than " +
                               std::to_string(kMaxDepth) + " levels");
    }
    // A container's place in its parent never moves while it is open: only the innermost open one grows.
    open_.push_back(Frame{place(std::move(container)), std::move(path), {}});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t first_line_;
  Value root_;
  std::vector<Frame> open_;
  std::string key_;
};

Value parse_text(std::string_view text, const std::string& source_name, std::size_t first_line) {
  // nlohmann takes a NUL byte for the end of the text; JSON text holds none (a string escapes it)
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    throw std::runtime_error(source_name + ":" + position(text, nul, first_line) +
                             ": a NUL byte (JSON text has none outside an escape)");
  }
  TreeBuilder builder(text, source_name, first_line);
  // strict: nothing may follow the value; comments are not JSON
  if (!Text::sax_parse(text.begin(), text.end(), &builder, nlohmann::detail::input_format_t::json, true,
                       false))
    throw std::runtime_error(source_name +
                             ": the JSON parser stopped early");  // every handler returns true or throws
  return builder.take();
}

}  // namespace

std::string dump(const Value& v, int indent) {
  // invalid UTF-8 in a string becomes U+FFFD, so the text is always valid JSON
  return to_text(v).dump(indent > 0 ? indent : -1, ' ', false, Text::error_handler_t::replace);
}

Value parse(std::string_view text, const std::string& source_name) {
  Value v = parse_text(text, source_name, 1);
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
      Value v = parse_text(row, source_name, line);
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
