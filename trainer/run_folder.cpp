#include "trainer/run_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace tdgr {

std::string RunFolder::checkpoint_path(int stages_done) const {
  char name[64];
  std::snprintf(name, sizeof name, "stage-%03d.tdgrc", stages_done);
  return checkpoint_dir() + "/" + name;
}

std::vector<std::string> RunFolder::checkpoint_files() const {
  std::vector<std::string> files;
  if (fs::is_directory(checkpoint_dir()))
    for (const auto& e : fs::directory_iterator(checkpoint_dir()))
      if (e.path().extension() == ".tdgrc") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());  // stage-NNN: the names sort as the stages
  return files;
}

void RunFolder::prune_checkpoints(int keep) const {
  if (keep <= 0) return;
  const std::vector<std::string> files = checkpoint_files();
  for (size_t i = 0; i + static_cast<size_t>(keep) < files.size(); ++i) {
    std::error_code ec;
    fs::remove(files[i], ec);
    if (ec) throw std::runtime_error(files[i] + ": cannot remove an old checkpoint: " + ec.message());
  }
}

bool RunFolder::checkpoint_dir_in_use() const {
  return fs::exists(checkpoint_dir()) && !fs::is_empty(checkpoint_dir());
}

bool RunFolder::newest_checkpoint(CheckpointData* out, std::string* path) const {
  const std::vector<std::string> files = checkpoint_files();
  for (auto f = files.rbegin(); f != files.rend(); ++f) {
    try {
      *out = load_checkpoint(*f);
      *path = *f;
      return true;
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "tdgr: warning: skipping %s\n", e.what());
    }
  }
  return false;
}

}  // namespace tdgr
