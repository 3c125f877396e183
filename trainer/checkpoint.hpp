#pragma once
// Checkpoints (schema/checkpoint.fbs): the state after a finished stage, written atomically and
// verified on load.
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/nn/adam.hpp"
#include "trainer/nn/param.hpp"

namespace tdgr {

constexpr std::uint32_t kCheckpointSchemaVersion = 1;

struct TensorData {
  std::string name;
  int rows = 0, cols = 0;
  std::vector<float> data;
};

struct ModelState {
  std::string name;
  std::vector<TensorData> params;
  bool has_optimizer = false;
  long long optimizer_steps = 0;
  std::vector<TensorData> first_moments, second_moments;
  std::vector<TensorData> buffers;
};

struct CheckpointData {
  std::string config_json;
  std::string metrics_json;
  std::uint32_t stages_done = 0;
  std::vector<ModelState> models;
};

void save_checkpoint(const std::string& path, const CheckpointData& ckpt);
// Throws std::runtime_error("PATH: FIELD: ...") for a file that is not a valid checkpoint.
CheckpointData load_checkpoint(const std::string& path);
// The same from a file's bytes (`path` names it in messages).
CheckpointData parse_checkpoint(const std::string& file, const std::string& path);

// One matrix as a named tensor, and back (throws "SOURCE: tensor 'NAME': expected RxC, found ..." when
// the shapes differ).
TensorData tensor_of(const std::string& name, const nn::Matrix<float>& m);
void copy_into(const TensorData& t, nn::Matrix<float>& m, const std::string& source);

// Snapshot of parameters and (optionally) their Adam state.
ModelState capture_model(const std::string& name, const nn::ParamList<float>& params, nn::Adam<float>* adam);
// Restores what capture_model saved; throws if names or shapes differ from the live model.
void restore_model(const ModelState& state, const nn::ParamList<float>& params, nn::Adam<float>* adam,
                   const std::string& source);

}  // namespace tdgr
