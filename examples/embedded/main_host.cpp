// The example on a host: the same loop as the firmware, its lines on stdout.
#include <cstdio>
#include <cstdlib>

#include "policy_demo.hpp"

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 200;
  return run_policy_demo([](const char* line) { std::printf("%s\n", line); }, steps > 0 ? steps : 200);
}
