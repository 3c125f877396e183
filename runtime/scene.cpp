#include "tdgr/scene.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <sys/stat.h>

#if !defined(TDGR_MODELS_DIR) || !defined(TDGR_INSTALLED_MODELS_DIR)
#error "TDGR_MODELS_DIR and TDGR_INSTALLED_MODELS_DIR must be defined by the build"
#endif

namespace tdgr {

const char* models_dir() {
  const char* env = std::getenv("TDGR_MODELS_DIR");
  if (env && *env) return env;
  // The source tree's scenes while it exists (a build tree), else those `cmake --install` copied.
  struct stat st;
  if (::stat(TDGR_MODELS_DIR, &st) == 0 && S_ISDIR(st.st_mode)) return TDGR_MODELS_DIR;
  return TDGR_INSTALLED_MODELS_DIR;
}

namespace {
void silent_warning(const char*) {}
}  // namespace

void install_mujoco_handlers() { mju_user_warning = silent_warning; }

Scene::~Scene() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

Status Scene::load(const char* file) {
  install_mujoco_handlers();
  char path[1024];
  std::snprintf(path, sizeof path, "%s/%s", models_dir(), file);
  if (FILE* f = std::fopen(path, "rb")) {
    std::fclose(f);
  } else {
    return Status::error(StatusCode::not_found, "%s: cannot open the scene file (set TDGR_MODELS_DIR?)",
                         path);
  }
  char error[1000] = {0};
  mjModel* m = mj_loadXML(path, nullptr, error, sizeof error);
  if (!m) return Status::error(StatusCode::invalid_model, "%s: %s", path, error);
  mjData* d = mj_makeData(m);
  if (!d) {
    mj_deleteModel(m);
    return Status::error(StatusCode::invalid_model, "%s: mj_makeData failed", path);
  }
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
  model_ = m;
  data_ = d;
  return Status::success();
}

}  // namespace tdgr
