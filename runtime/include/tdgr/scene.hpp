#pragma once
// Loading an MJCF scene of models/ into a MuJoCo model and data. All of MuJoCo's allocation for a task
// happens here, once, before the first reset.
#include <mujoco/mujoco.h>

#include "tdgr/status.hpp"

namespace tdgr {

// Directory of the MJCF files: $TDGR_MODELS_DIR if set, else the source tree's models/ when it exists,
// else the installed copy (<prefix>/share/tdgr/models).
const char* models_dir();

// Owns an mjModel and its mjData.
class Scene {
 public:
  Scene() = default;
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // Loads models_dir()/file. On failure the scene stays empty and the status names the file.
  Status load(const char* file);

  mjModel* model() const { return model_; }
  mjData* data() const { return data_; }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

// Route MuJoCo's warning text to nowhere (warnings are read from mjData::warning and reported as
// faults) so that MuJoCo never opens its log file from inside a step. Idempotent.
void install_mujoco_handlers();

}  // namespace tdgr
