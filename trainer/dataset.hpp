#pragma once
// Demonstration datasets (schema/dataset.fbs): in-memory form, writing, and verified loading.
#include <cstdint>
#include <string>
#include <vector>

#include "tdgr/reset_obs.hpp"

namespace tdgr {

constexpr std::uint32_t kDatasetSchemaVersion = 1;

struct Trajectory {
  std::string task;
  int task_index = 0;
  std::uint64_t seed = 0;
  std::uint32_t attempt = 0;
  int length = 0;  // (observation, action) pairs
  bool success = false;
  std::vector<float> observations;       // length x 39
  std::vector<float> actions;            // length x 4
  std::vector<float> final_observation;  // 39
};

struct Dataset {
  std::uint32_t max_steps = 200;
  bool actions_clipped = true;
  ResetObs reset_obs = ResetObs::fresh;  // how its episodes' first observations were made
  std::uint64_t seed = 0;
  std::vector<std::string> tasks;  // one-hot order
  std::vector<Trajectory> trajectories;
};

// The FlatBuffers bytes of a dataset (deterministic for the same content).
std::string serialize_dataset(const Dataset& ds);
// Written through a temporary file and a rename.
void save_dataset(const std::string& path, const Dataset& ds);
// Verifies the identifier, the FlatBuffers structure, the schema version and every size; throws
// std::runtime_error("PATH: FIELD: what was expected") on the first problem.
Dataset parse_dataset(const std::string& bytes, const std::string& path);
Dataset load_dataset(const std::string& path);

}  // namespace tdgr
