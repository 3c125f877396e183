// The JSON layer over nlohmann-json: exact dump text, exact round trips, strict parsing with
// file:line:column errors, and accessor errors that name the file and key.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "trainer/atomic_file.hpp"
#include "trainer/json.hpp"

using tdgr::json::Array;
using tdgr::json::dump;
using tdgr::json::parse;
using tdgr::json::Value;

namespace {

std::string parse_error(const std::string& text) {
  try {
    parse(text, "config.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::uint64_t bits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

double round_trip(double d) { return parse(dump(Value(d)), "t").as_double(); }

Value small_object() {
  return Value::object({{"name", "push"},
                        {"seed", 7},
                        {"lr", 0.001},
                        {"ok", true},
                        {"none", nullptr},
                        {"tasks", Value::array({"push", "pull"})},
                        {"empty", Value::array()},
                        {"sub", Value::object({{"x", 1.5}, {"e", Value::object()}})}});
}

}  // namespace

TEST_CASE("json: dump of a small object at indent 2 and indent 0") {
  const Value v = small_object();
  CHECK(dump(v) ==
        "{\n"
        "  \"name\": \"push\",\n"
        "  \"seed\": 7,\n"
        "  \"lr\": 0.001,\n"
        "  \"ok\": true,\n"
        "  \"none\": null,\n"
        "  \"tasks\": [\n"
        "    \"push\",\n"
        "    \"pull\"\n"
        "  ],\n"
        "  \"empty\": [],\n"
        "  \"sub\": {\n"
        "    \"x\": 1.5,\n"
        "    \"e\": {}\n"
        "  }\n"
        "}");
  CHECK(dump(v, 0) ==
        R"({"name":"push","seed":7,"lr":0.001,"ok":true,"none":null,"tasks":["push","pull"],"empty":[],)"
        R"("sub":{"x":1.5,"e":{}}})");
  CHECK(dump(v, -1) == dump(v, 0));
  CHECK(dump(Value()) == "null");
  CHECK(dump(Value(false)) == "false");
  CHECK(dump(Value::array({1, 2}), 4) == "[\n    1,\n    2\n]");
}

TEST_CASE("json: doubles print in the shortest form that reads back identically") {
  CHECK(dump(Value(0.1)) == "0.1");
  CHECK(dump(Value(0.1 + 0.2)) == "0.30000000000000004");
  CHECK(dump(Value(1e-300)) == "1e-300");
  CHECK(dump(Value(1e300)) == "1e+300");
  CHECK(dump(Value(1.0)) == "1.0");  // stays a double when read back
  CHECK(dump(Value(-0.0)) == "-0.0");
  CHECK(dump(Value(2.5f)) == "2.5");
  CHECK(dump(Value(std::numeric_limits<double>::quiet_NaN())) == "null");
  CHECK(dump(Value(std::numeric_limits<double>::infinity())) == "null");
  CHECK(dump(Value::array({-std::numeric_limits<double>::infinity()}), 0) == "[null]");

  const double specials[] = {0.1,
                             1e-300,
                             -0.0,
                             0.0,
                             1.0 / 3.0,
                             123456789.123456789,
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::epsilon(),
                             9007199254740993.0,
                             1e22,
                             5e-324};
  for (double d : specials) {
    CAPTURE(d);
    CHECK(bits(round_trip(d)) == bits(d));
    CHECK_FALSE(parse(dump(Value(d)), "t").is_integer());
  }
  CHECK(std::signbit(round_trip(-0.0)));

  std::mt19937_64 rng(12345);
  int failures = 0;
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t u = rng();
    double d;
    std::memcpy(&d, &u, sizeof d);
    if (!std::isfinite(d)) continue;
    if (bits(round_trip(d)) != bits(d)) ++failures;
  }
  CHECK(failures == 0);
}

TEST_CASE("json: integers round-trip exactly and print without a decimal point") {
  const std::int64_t two53 = std::int64_t{1} << 53;
  const std::int64_t ints[] = {0,
                               1,
                               -1,
                               42,
                               two53,
                               two53 + 1,
                               -two53,
                               -two53 - 1,
                               std::numeric_limits<std::int64_t>::max(),
                               std::numeric_limits<std::int64_t>::min()};
  for (std::int64_t i : ints) {
    CAPTURE(i);
    const std::string text = dump(Value(i));
    CHECK(text == std::to_string(i));
    const Value back = parse(text, "t");
    CHECK(back.is_integer());
    CHECK(back.as_int() == i);
    CHECK(back == Value(i));
  }
  CHECK(parse("9007199254740992", "t").as_double() == 9007199254740992.0);

  const std::uint64_t seeds[] = {0, 7, std::uint64_t{1} << 63, std::numeric_limits<std::uint64_t>::max(),
                                 0xDEADBEEFCAFEF00DULL};
  for (std::uint64_t s : seeds) {
    CAPTURE(s);
    const std::string text = dump(Value(s));
    CHECK(text == std::to_string(s));
    CHECK(parse(text, "t").as_uint64() == s);
  }
  CHECK(dump(Value(std::size_t{12})) == "12");
  CHECK(dump(Value(static_cast<unsigned short>(65535))) == "65535");
  CHECK(dump(Value(-3LL)) == "-3");

  // Integral doubles are accepted by the integer accessors; integers too big for uint64 become doubles.
  CHECK(parse("2.0", "t").as_int() == 2);
  CHECK(parse("1e3", "t").as_uint64() == 1000);
  CHECK(parse("-0", "t").as_int() ==
        0);  // nlohmann reads "-0" as the integer 0 (a double -0.0 prints "-0.0")
  CHECK(std::signbit(parse("-0.0", "t").as_double()));
  const Value huge = parse("123456789012345678901234567890", "t");
  CHECK_FALSE(huge.is_integer());
  CHECK(huge.as_double() == doctest::Approx(1.2345678901234568e29));
  CHECK(parse("1e-400", "t").as_double() == 0.0);
  CHECK(parse("0.0000000000000000000000000000000000000000001", "t").as_double() == 1e-43);
}

TEST_CASE("json: strings escape and unescape, UTF-8 passes through") {
  CHECK(dump(Value("a\"b\\c\n\t\r\b\f\x01\x1f/")) == R"("a\"b\\c\n\t\r\b\f\u0001\u001f/")");
  CHECK(dump(Value("h\xC3\xA9llo \xE2\x9C\x93 \xF0\x9F\x98\x80")) ==
        "\"h\xC3\xA9llo \xE2\x9C\x93 \xF0\x9F\x98\x80\"");
  CHECK(dump(Value("bad \xFF byte")) == "\"bad \xEF\xBF\xBD byte\"");  // U+FFFD

  const Value s = parse(R"("\u00e9\u2713\uD83D\uDE00 \"\\\/\b\f\n\r\t")", "t");
  CHECK(s.as_string() == "\xC3\xA9\xE2\x9C\x93\xF0\x9F\x98\x80 \"\\/\b\f\n\r\t");

  const Value nul = parse(R"("a\u0000b")", "t");
  CHECK(nul.as_string().size() == 3);
  CHECK(dump(nul) == R"("a\u0000b")");

  const std::string tricky = std::string("x\0y\x7f\xC2\x80\xEF\xBF\xBF\xF4\x8F\xBF\xBF", 13);
  CHECK(parse(dump(Value(tricky)), "t").as_string() == tricky);
  CHECK(parse(dump(Value::object({{tricky, 1}})), "t").at(tricky).as_int() == 1);
}

TEST_CASE("json: nested structures round-trip at every indent") {
  const std::string text = R"({
  "name": "run_\u00e9",
  "seeds": [1, 18446744073709551615, -9007199254740992],
  "learner": {"lr": 3e-4, "betas": [0.9, 0.999], "eps": 1e-8, "decay": 0.0, "flag": false},
  "stages": [{"task": "push", "metrics": {"success": 0.75, "curve": [[0, 0.1], [100, 0.5]]}},
             {"task": "pull", "metrics": null}],
  "empty": {"a": [], "b": {}, "c": ""}
})";
  const Value v = parse(text, "t");
  CHECK(v.at("learner").at("betas").at(1).as_double() == 0.999);
  CHECK(v.at("seeds").at(1).as_uint64() == std::numeric_limits<std::uint64_t>::max());
  CHECK(v.at("stages").at(0).at("metrics").at("curve").at(1).at(0).as_int() == 100);
  for (int indent : {0, 1, 2, 4}) {
    CAPTURE(indent);
    const std::string once = dump(v, indent);
    const Value back = parse(once, "t");
    CHECK(back == v);
    CHECK(dump(back, indent) == once);
  }
  CHECK(dump(v, 0).find('\n') == std::string::npos);
  CHECK(dump(v, 0).find(' ') == std::string::npos);
}

// The words after the position are nlohmann-json's; these name the position and what in them says why.
namespace {
struct ParseErrorCase {
  std::string text;
  const char* position;
  const char* says;
};
}  // namespace

TEST_CASE("json: parse errors give the file, line:column and what was wrong") {
  const ParseErrorCase cases[] = {
      {"", "1:1", "unexpected end of input"},
      {"   \n  ", "2:3", "unexpected end of input"},
      // Truncated documents.
      {R"({"a": 1)", "1:8", "unexpected end of input; expected '}'"},
      {R"({"a": )", "1:7", "unexpected end of input"},
      {"[1, 2", "1:6", "unexpected end of input; expected ']'"},
      {R"({"ab)", "1:5", "missing closing quote"},
      {"\"ab\\", "1:5", "invalid string"},
      {"{\n  \"learner\": {\n    \"lr\": 0.1\n    \"batch\": 3\n  }\n}", "4:11",
       "unexpected string literal; expected '}'"},
      {"{\n  \"a\" 1}", "2:7", "expected ':'"},
      // Trailing commas.
      {"[1, 2,]", "1:7", "unexpected ']'"},
      {R"({"a": 1,})", "1:9", "unexpected '}'; expected string literal"},
      {"{,}", "1:2", "unexpected ','"},
      {"[,]", "1:2", "unexpected ','"},
      // Bad escapes and strings.
      {R"(["ok", "a\qb"])", "1:11", "forbidden character after backslash"},
      {R"("\u12G4")", "1:6", "'\\u' must be followed by 4 hex digits"},
      {"\"line\nbreak\"", "1:6", "control character U+000A (LF) must be escaped"},
      {"\"\xFF\"", "1:2", "ill-formed UTF-8 byte"},
      {"\"\xC0\xAF\"", "1:2", "ill-formed UTF-8 byte"},      // overlong
      {"\"\xED\xA0\x80\"", "1:3", "ill-formed UTF-8 byte"},  // surrogate
      {"'single'", "1:1", "invalid literal"},
      // Lone surrogates.
      {R"("x\ud800")", "1:9", "surrogate U+D800..U+DBFF must be followed by U+DC00..U+DFFF"},
      {R"("\ud800\u0041")", "1:13", "must be followed by U+DC00..U+DFFF"},
      {R"("\ud800\n")", "1:9", "must be followed by U+DC00..U+DFFF"},
      {R"("\uDC00")", "1:7", "surrogate U+DC00..U+DFFF must follow U+D800..U+DBFF"},
      // Numbers.
      {"01", "1:2", "unexpected number literal; expected end of input"},
      {"[-007]", "1:4", "unexpected number literal"},
      {"1.", "1:3", "expected digit after '.'"},
      {".5", "1:1", "invalid literal"},
      {"-", "1:2", "expected digit after '-'"},
      {"+1", "1:1", "invalid literal"},
      {"1e+", "1:4", "expected digit after exponent sign"},
      {"NaN", "1:1", "invalid literal"},
      {"[Infinity]", "1:2", "invalid literal"},
      // Literals, garbage, comments.
      {"[tru]", "1:5", "invalid literal"},
      {"nul", "1:4", "invalid literal"},
      {"{} x", "1:4", "expected end of input"},
      {"1 2", "1:3", "expected end of input"},
      {"truex", "1:5", "expected end of input"},
      {"{} // comment", "1:4", "expected end of input"},
      // Columns count characters, not bytes.
      {"[\"\xC3\xA9\xC3\xA9\", x]", "1:8", "invalid literal"},
  };
  for (const ParseErrorCase& c : cases) {
    CAPTURE(c.text);
    const std::string e = parse_error(c.text);
    CAPTURE(e);
    CHECK(starts_with(e, std::string("config.json:") + c.position + ": "));
    CHECK(e.find(c.says) != std::string::npos);
    CHECK(e.find('\n') == std::string::npos);  // one line
  }
  CHECK(parse_error("[1e400]") ==
        "config.json: number overflow parsing '1e400'");  // nlohmann tells no position
  CHECK(parse_error(std::string("[1]\0", 4)) ==
        "config.json:1:4: a NUL byte (JSON text has none outside an escape)");
  CHECK(parse_error(std::string("[\"a\0\"]", 6)) ==
        "config.json:1:4: a NUL byte (JSON text has none outside an escape)");

  // Duplicate keys: where they are is told by the key path.
  CHECK(parse_error("{\"a\": 1, \"a\": 2}") == "config.json: duplicate key \"a\" in an object");
  CHECK(parse_error(R"({"learner": {"lr": 1, "tasks": [{"n": 1, "n": 2}]}})") ==
        "config.json: key \"learner.tasks[0]\": duplicate key \"n\" in an object");
  CHECK(parse(R"([{"a": 1}, {"a": 2}])", "t").size() == 2);  // the same key in two objects is fine
  std::string big = "{";
  for (int i = 0; i < 40; ++i) big += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + ", ";
  CHECK(parse(big + "\"last\": 0}", "t").size() == 41);
  CHECK(parse_error(big + "\"k3\": 0}") == "config.json: duplicate key \"k3\" in an object");
}

TEST_CASE("json: nesting depth is limited") {
  const int max = tdgr::json::kMaxDepth;
  const std::string ok = std::string(max, '[') + std::string(max, ']');
  CHECK(parse(ok, "t").is_array());
  const std::string too_deep = "config.json: arrays and objects nested deeper than 256 levels";
  CHECK(parse_error(std::string(max + 1, '[') + std::string(max + 1, ']')) == too_deep);
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
  CHECK(parse_error(objects) == too_deep);
  CHECK(parse_error(std::string(1000000, '[')) == too_deep);
}

TEST_CASE("json: garbage and mutated documents throw, never crash") {
  const std::string doc =
      dump(parse(R"({"a": [1, -2.5e-3, true, null, "x\u00e9\ud83d\ude00"], "b": {"c": ""}})", "t"), 0);
  std::mt19937 rng(7);
  int parsed = 0, rejected = 0;
  for (int i = 0; i < 4000; ++i) {
    std::string text = doc;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t at = rng() % (text.size() + 1);
      switch (rng() % 4) {
        case 0:
          if (at < text.size()) text[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          text.insert(at, 1, "{}[]\",:\\u0e-+."[rng() % 14]);
          break;
        case 2:
          if (at < text.size()) text.erase(at, 1);
          break;
        default:
          text.resize(at);
          break;
      }
    }
    try {
      const Value v = parse(text, "fuzz");
      (void)dump(v);
      ++parsed;
    } catch (const std::runtime_error& e) {
      CHECK(starts_with(e.what(), "fuzz:"));
      ++rejected;
    }
  }
  CHECK(parsed + rejected == 4000);
  CHECK(rejected > 0);
}

TEST_CASE("json: accessor errors name the source and the key path") {
  Value config = parse(R"({"learner": {"batch_size": "64", "lr": 0.5, "steps": -3},
                           "tasks": ["push", 3], "on": true})",
                       "config.json");
  CHECK(error_of([&] { config.at("learner").at("batch_size").as_double(); }) ==
        "config.json: key \"learner.batch_size\": expected a number, found a string");
  CHECK(error_of([&] { config.at("learner").at("batch_size").as_int(); }) ==
        "config.json: key \"learner.batch_size\": expected an integer, found a string");
  CHECK(error_of([&] { config.at("learner").at("lr").as_int(); }) ==
        "config.json: key \"learner.lr\": expected an integer in the int64 range, found 0.5");
  CHECK(error_of([&] { config.at("learner").at("steps").as_uint64(); }) ==
        "config.json: key \"learner.steps\": expected a non-negative integer below 2^64, found -3");
  CHECK(error_of([&] { config.at("learner").at("epochs"); }) ==
        "config.json: missing key \"learner.epochs\"");
  CHECK(error_of([&] { config.at("model"); }) == "config.json: missing key \"model\"");
  CHECK(error_of([&] { config.at("tasks").at(1).as_string(); }) ==
        "config.json: element \"tasks[1]\": expected a string, found a number");
  CHECK(error_of([&] { config.at("tasks").at(5); }) ==
        "config.json: key \"tasks\": index 5 is out of range (the array has 2 elements)");
  CHECK(error_of([&] { config.at("tasks").at("x"); }) ==
        "config.json: key \"tasks\": expected an object, found an array");
  CHECK(error_of([&] { config.at("on").as_string(); }) ==
        "config.json: key \"on\": expected a string, found a boolean");
  CHECK(error_of([&] { config.at("learner").as_bool(); }) ==
        "config.json: key \"learner\": expected a boolean, found an object");
  CHECK(error_of([&] { config.as_array(); }) == "config.json: expected an array, found an object");
  CHECK(error_of([&] { config.at("on").size(); }) ==
        "config.json: key \"on\": expected an array or an object, found a boolean");
  CHECK(error_of([&] { Value(3).as_string(); }) == "JSON value: expected a string, found a number");
  CHECK(error_of([&] { Value().at("k"); }) == "JSON value: expected an object, found null");
  CHECK(error_of([&] { Value::object().at("k"); }) == "missing key \"k\"");
  CHECK(error_of([&] { parse("1e30", "t").as_int(); }) ==
        "t: expected an integer in the int64 range, found 1e+30");
  CHECK(error_of([&] { parse("2.5", "t").as_uint64(); }) ==
        "t: expected a non-negative integer below 2^64, found 2.5");
  CHECK(error_of([&] { parse("18446744073709551615", "t").as_int(); }) ==
        "t: expected an integer in the int64 range, found 18446744073709551615");

  // Values added to a parsed tree are labelled too.
  config.at("learner").set("momentum", "high");
  CHECK(error_of([&] { config.at("learner").at("momentum").as_double(); }) ==
        "config.json: key \"learner.momentum\": expected a number, found a string");
  config.at("tasks").push_back(Value::object({{"n", "x"}}));
  CHECK(error_of([&] { config.at("tasks").at(2).at("n").as_int(); }) ==
        "config.json: key \"tasks[2].n\": expected an integer, found a string");
  // relabel() names a tree built in code.
  Value built = Value::object({{"a", Value::array({1, "b"})}});
  built.relabel("defaults");
  CHECK(error_of([&] { built.at("a").at(1).as_double(); }) ==
        "defaults: element \"a[1]\": expected a number, found a string");
}

TEST_CASE("json: accessors, find, set and push_back") {
  Value v = parse(R"({"a": 1, "b": [true, "s"], "c": {"d": null}})", "t");
  CHECK(v.is_object());
  CHECK(v.size() == 3);
  CHECK(v.find("zzz") == nullptr);
  REQUIRE(v.find("a") != nullptr);
  CHECK(v.find("a")->as_int() == 1);
  CHECK(v.contains("c"));
  CHECK(v.at("c").at("d").is_null());
  CHECK(v.at("b").at(0).as_bool());
  CHECK(v.at("b").as_array().size() == 2);
  CHECK(v.at("a").as_double() == 1.0);
  CHECK(v.as_object()[1].first == "b");

  v.set("a", 2.5).set("e", "new");
  CHECK(dump(v, 0) == R"({"a":2.5,"b":[true,"s"],"c":{"d":null},"e":"new"})");
  v.at("b").push_back(3).push_back(Value());
  CHECK(dump(v.at("b"), 0) == R"([true,"s",3,null])");

  Value log;  // null becomes an object / an array
  log.set("step", 10).set("loss", 0.25);
  CHECK(dump(log, 0) == R"({"step":10,"loss":0.25})");
  Value list;
  list.push_back("x");
  CHECK(dump(list, 0) == R"(["x"])");
  CHECK_THROWS_AS(Value(1).set("k", 2), std::runtime_error);
  CHECK_THROWS_AS(Value("s").push_back(2), std::runtime_error);

  // Construction from vectors and strings.
  CHECK(dump(Value(std::vector<float>{0.5f, 1.0f}), 0) == "[0.5,1.0]");
  CHECK(dump(Value(std::vector<int>{1, 2}), 0) == "[1,2]");
  CHECK(dump(Value(std::vector<std::string>{"a", "b"}), 0) == R"(["a","b"])");
  CHECK(dump(Value(Array{Value(1), Value("x")}), 0) == R"([1,"x"])");
  CHECK(dump(Value(std::string("s")), 0) == R"("s")");
  CHECK(dump(Value(std::string_view("sv")), 0) == R"("sv")");

  // Equality: structural, order-sensitive, integers are not doubles.
  CHECK(Value(1) != Value(1.0));
  CHECK(Value(1) == Value(1u));
  CHECK(Value(0.0) == Value(-0.0));
  CHECK(Value::object({{"a", 1}, {"b", 2}}) != Value::object({{"b", 2}, {"a", 1}}));
  CHECK(parse(R"({"x": [1, "y"]})", "one") == parse(R"({"x":[1,"y"]})", "two"));
}

TEST_CASE("json: JSON Lines") {
  const std::string text = "{\"step\": 1}\n\n{\"step\": 2, \"loss\": 0.5}\r\n  \n[3]";
  const std::vector<Value> rows = tdgr::json::parse_lines(text, "progress.jsonl");
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].at("loss").as_double() == 0.5);
  CHECK(rows[2].at(0).as_int() == 3);
  CHECK(error_of([&] { rows[1].at("step").as_string(); }) ==
        "progress.jsonl:3: key \"step\": expected a string, found a number");
  CHECK(error_of([&] { tdgr::json::parse_lines("{}\n{}\n{\"a\": 1,\n{}", "p.jsonl"); }) ==
        "p.jsonl:3:9: syntax error while parsing object key - unexpected end of input; expected string "
        "literal");
  CHECK(tdgr::json::parse_lines("", "p").empty());
  // dump at indent 0 writes one line per value.
  std::string log;
  for (const Value& r : rows) log += dump(r, 0) + "\n";
  CHECK(log == "{\"step\":1}\n{\"step\":2,\"loss\":0.5}\n[3]\n");
  CHECK(tdgr::json::parse_lines(log, "p").size() == 3);
}

TEST_CASE("json: files") {
  std::filesystem::create_directories(TDGR_TEST_TMP);
  const std::string path = std::string(TDGR_TEST_TMP) + "/json_round_trip.json";
  const Value v = small_object();
  tdgr::json::write_file(path, v);
  const std::string bytes = tdgr::read_file(path);
  CHECK(bytes == dump(v) + "\n");
  const Value back = tdgr::json::parse_file(path);
  CHECK(back == v);
  CHECK(error_of([&] { back.at("seed").as_string(); }) ==
        path + ": key \"seed\": expected a string, found a number");

  const std::string bad = std::string(TDGR_TEST_TMP) + "/json_bad.json";
  tdgr::write_file_atomic(bad, "{\n  \"a\": 1,\n}\n");
  CHECK(error_of([&] { tdgr::json::parse_file(bad); }) ==
        bad + ":3:1: syntax error while parsing object key - unexpected '}'; expected string literal");
  const std::string missing = std::string(TDGR_TEST_TMP) + "/json_missing.json";
  std::filesystem::remove(missing);
  CHECK(starts_with(error_of([&] { tdgr::json::parse_file(missing); }), missing + ": cannot open"));
}
