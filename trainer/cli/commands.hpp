#pragma once
// The tdgr subcommands, kept out of the CLI11 translation unit (which is slow to compile).
#include <string>

#include "trainer/collect.hpp"

namespace tdgr {

struct CollectArgs {
  std::string out;
  CollectOptions options;
  bool raw_actions = false;
};

int run_collect(CollectArgs args);
int run_data_info(const std::string& path);

}  // namespace tdgr
