#pragma once
// JSON for configs (config.json), results (metrics.json) and progress logs (JSON Lines). The text is
// nlohmann-json's (Debian's nlohmann-json3-dev): its parser and its printer. What is the project's own is
// the tree and what it says when a file is wrong:
//
// - Value: null, bool, number, string, array, object. Numbers keep whether they are integers: an
//   integer is held exactly as an int64 (or a uint64 above INT64_MAX, for seeds) and prints without
//   ".0"; any other number is a double and prints so that it reads back as the same double (1.0 stays
//   "1.0"). Objects keep their members in insertion order; lookup is a linear scan by key.
// - Values that come from parse() know where they came from, so accessor errors name the file and
//   the key path: `config.json: key "learner.batch_size": expected a number, found a string`.
//   Values built in code have no source; relabel() gives a tree one.
// - dump(): nlohmann's text: deterministic, doubles in its shortest round-trip form, non-finite doubles
//   as null, invalid UTF-8 in a string as U+FFFD; indent 0 gives one line with no spaces (JSON Lines).
// - parse(): strict RFC 8259 (nlohmann's grammar, UTF-8 and number checks, no comments, no trailing
//   commas or garbage), and here: no duplicate keys, nesting at most kMaxDepth. Errors throw
//   std::runtime_error as "source:line:column: what" (nlohmann's words), or "source: key "a.b": what"
//   for a duplicate key.
//
// Why not nlohmann's json type throughout: its errors cannot name the file a value came from, and the
// trainer reads about forty files' worth of settings and results through these labelled accessors.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace tdgr::json {

class Value;
using Array = std::vector<Value>;
using Member = std::pair<std::string, Value>;
using Object = std::vector<Member>;

enum class Type { Null, Bool, Number, String, Array, Object };

// "null", "a boolean", "a number", "a string", "an array", "an object".
const char* type_name(Type type) noexcept;

// Arrays and objects nested deeper than this are rejected by parse().
inline constexpr int kMaxDepth = 256;

class Value {
 public:
  Value() noexcept = default;  // null
  Value(std::nullptr_t) noexcept {}
  Value(bool b) noexcept : data_(b) {}
  // Any integer type but bool and the character types (Value('x') does not compile).
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool> &&
                                          !std::is_same_v<T, char> && !std::is_same_v<T, wchar_t> &&
                                          !std::is_same_v<T, char16_t> && !std::is_same_v<T, char32_t>,
                                      int> = 0>
  Value(T n) noexcept {
    if constexpr (std::is_signed_v<T>) {
      data_ = static_cast<std::int64_t>(n);
    } else if (static_cast<std::uint64_t>(n) <= static_cast<std::uint64_t>(INT64_MAX)) {
      data_ = static_cast<std::int64_t>(n);
    } else {
      data_ = static_cast<std::uint64_t>(n);
    }
  }
  Value(double d) noexcept : data_(d) {}  // float converts here too
  Value(const char* s) : data_(std::string(s)) {}
  template <class T>
  Value(const T*) = delete;  // not bool: a stray pointer must not become true
  Value(std::string_view s) : data_(std::string(s)) {}
  Value(std::string s) noexcept : data_(std::move(s)) {}
  Value(Array a) noexcept : data_(std::move(a)) {}
  Value(Object o) noexcept : data_(std::move(o)) {}
  // A std::vector of anything a Value can be made from (floats, ints, strings, ...) becomes an array.
  template <class T, std::enable_if_t<!std::is_same_v<T, Value> && !std::is_same_v<T, Member> &&
                                          std::is_constructible_v<Value, const T&>,
                                      int> = 0>
  Value(const std::vector<T>& v) : data_(Array(v.begin(), v.end())) {}

  // Value::array({1, 2.5, "x"}), Value::object({{"name", "push"}, {"seed", 7}}).
  static Value array(std::initializer_list<Value> items = {}) { return Value(Array(items)); }
  static Value object(std::initializer_list<Member> members = {}) { return Value(Object(members)); }

  Type type() const noexcept;
  bool is_null() const noexcept { return type() == Type::Null; }
  bool is_bool() const noexcept { return type() == Type::Bool; }
  bool is_number() const noexcept { return type() == Type::Number; }
  bool is_integer() const noexcept;  // a number held as an integer (parsed without '.' or exponent)
  bool is_string() const noexcept { return type() == Type::String; }
  bool is_array() const noexcept { return type() == Type::Array; }
  bool is_object() const noexcept { return type() == Type::Object; }

  // Typed reads; each throws std::runtime_error naming where() and the expected type.
  bool as_bool() const;
  double as_double() const;         // any number
  std::int64_t as_int() const;      // an integral number in int64 range (2.0 is accepted, 2.5 is not)
  std::uint64_t as_uint64() const;  // an integral number in [0, 2^64)
  const std::string& as_string() const;
  const Array& as_array() const;
  Array& as_array();
  const Object& as_object() const;
  Object& as_object();

  // Object members. at() throws if this is not an object or the key is absent; find() returns nullptr
  // if the key is absent (and throws if this is not an object).
  const Value& at(std::string_view key) const;
  Value& at(std::string_view key);
  const Value* find(std::string_view key) const;
  Value* find(std::string_view key);
  bool contains(std::string_view key) const { return find(key) != nullptr; }
  // Array elements, bounds-checked.
  const Value& at(std::size_t index) const;
  Value& at(std::size_t index);
  // Number of array elements or object members; throws for other types.
  std::size_t size() const;

  // Replaces the member named key, or appends it; a null Value becomes an object first. Returns *this.
  Value& set(std::string key, Value value);
  // Appends an element; a null Value becomes an array first. Returns *this.
  Value& push_back(Value value);

  // Labels this tree as coming from source_name (a file name): its members' errors then read
  // `source_name: key "a.b[2]": ...`. parse() does this; values added later by set()/push_back() to
  // a labelled tree are labelled too.
  Value& relabel(const std::string& source_name);
  // Where this value is, for messages: `config.json: key "learner.batch_size"`, `config.json`
  // (a root), or `JSON value` (no label).
  std::string where() const;

  // Structural equality, ignoring labels: object members must be in the same order; numbers compare
  // by value, and an integer never equals a double (1 != 1.0).
  friend bool operator==(const Value& a, const Value& b) noexcept;
  friend bool operator!=(const Value& a, const Value& b) noexcept { return !(a == b); }

  // The representation (used by dump()): integers that fit are int64, larger ones uint64.
  using Data =
      std::variant<std::monostate, bool, std::int64_t, std::uint64_t, double, std::string, Array, Object>;

 private:
  friend struct Access;

  [[noreturn]] void type_error(const char* expected) const;
  void label(const std::shared_ptr<const std::string>& source, std::string path, bool is_element);
  void label_child(Value& child, std::string_view key) const;
  void label_child(Value& child, std::size_t index) const;

  Data data_;
  std::shared_ptr<const std::string> source_;  // set by relabel(); shared by the whole tree
  std::string path_;                           // "learner.batch_size", "tasks[2]", "" for a root
  bool path_is_element_ = false;               // the last path step is an array index
};

// Text for v: indent > 0 pretty-prints with that many spaces per level; indent <= 0 writes one line
// with no spaces. No trailing newline.
std::string dump(const Value& v, int indent = 2);

// Parses one JSON text; source_name prefixes error messages and labels the result.
Value parse(std::string_view text, const std::string& source_name);

// JSON Lines: one value per non-blank line; errors name the line in the whole text. Each value is
// labelled "source_name:LINE".
std::vector<Value> parse_lines(std::string_view text, const std::string& source_name);

// Reads and parses a whole file (errors name the path).
Value parse_file(const std::string& path);

// Writes dump(v, 2) plus a trailing newline atomically (readers see the old file or the new one).
void write_file(const std::string& path, const Value& v);

}  // namespace tdgr::json
