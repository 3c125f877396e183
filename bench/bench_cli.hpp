#pragma once
// The benches' command lines, on CLI11 as tdgr's: bad input is one error line and exit 2.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

// "expected a positive number, found 'x'" (CLI11's PositiveNumber prints the whole double range).
inline const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      return end != text.c_str() && *end == '\0' && v > 0
                 ? ""
                 : "expected a positive number, found '" + text + "'";
    },
    "POSITIVE");

// Parses argv into app's options. Returns -1 to go on, or the code to exit with (0 after --help).
inline int parse_bench_flags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", app.get_name().c_str(), e.what());
    return 2;
  }
  return -1;
}
