// Replays the trainer loaders' fuzz corpora (tests/trainer/fuzz_corpus/{dataset,checkpoint,config}/, grown
// by scripts/fuzz.sh) in CI under the ci and asan builds: every input loads or is refused with a message
// (anything else fails the test), and the valid seeds load.
// TDGR_WRITE_FUZZ_SEEDS=DIR writes the seed files again (DIR/dataset, DIR/checkpoint, DIR/config).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "trainer/fuzz_trainer.hpp"
#include "trainer/run_config.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

Dataset seed_dataset() {
  Dataset ds;
  ds.seed = 3;
  ds.tasks = {"push", "hammer"};
  for (int k = 0; k < 2; ++k) {
    Trajectory t;
    t.task = ds.tasks[k];
    t.task_index = k;
    t.seed = 10 + k;
    t.length = 2;
    t.success = true;
    t.observations.assign(2 * 39, 0.125f * (k + 1));
    t.actions.assign(2 * 4, -0.25f);
    t.final_observation.assign(39, 0.5f);
    ds.trajectories.push_back(t);
  }
  return ds;
}

std::string seed_config() { return json::dump(to_json(preset_config("smoke")), 2); }

std::string seed_checkpoint(const fs::path& dir) {
  CheckpointData c;
  c.config_json = seed_config();
  c.metrics_json = "{}";
  c.stages_done = 1;
  ModelState m;
  m.name = "learner";
  m.params.push_back(TensorData{"fc0.weight", 2, 3, std::vector<float>(6, 0.5f)});
  m.has_optimizer = true;
  m.optimizer_steps = 4;
  m.first_moments.push_back(TensorData{"fc0.weight", 2, 3, std::vector<float>(6, 0.01f)});
  m.second_moments.push_back(TensorData{"fc0.weight", 2, 3, std::vector<float>(6, 0.001f)});
  c.models.push_back(m);
  const fs::path p = dir / "seed.tdgrc";
  fs::create_directories(dir);
  save_checkpoint(p.string(), c);
  const std::string bytes = read_bytes(p);
  fs::remove(p);
  return bytes;
}

}  // namespace

TEST_CASE("trainer fuzz corpus: (re)write the seeds when asked") {
  const char* dir = std::getenv("TDGR_WRITE_FUZZ_SEEDS");
  if (!dir || !*dir) return;
  const fs::path d(dir);
  const std::string ds = serialize_dataset(seed_dataset()), ck = seed_checkpoint(d), cfg = seed_config();
  write(d / "dataset" / "valid-dataset", ds);
  write(d / "dataset" / "valid-dataset-unverified", ds.substr(0, ds.size() - 8));  // before checksums
  write(d / "dataset" / "truncated", ds.substr(0, ds.size() / 2));
  write(d / "checkpoint" / "valid-checkpoint", ck);
  write(d / "checkpoint" / "valid-checkpoint-unverified", ck.substr(0, ck.size() - 8));
  write(d / "checkpoint" / "truncated", ck.substr(0, ck.size() - 20));
  write(d / "config" / "valid-config", cfg);
  write(d / "config" / "truncated", cfg.substr(0, cfg.size() / 2));
  write(d / "config" / "wrong-type", "{\"benchmark\": 10, \"method\": [\"tdgr\"]}");
}

TEST_CASE("trainer fuzz corpus: every input loads or is refused with a message, and the valid seeds load") {
  const struct {
    const char* folder;
    test::TrainerFile kind;
  } kinds[] = {{"dataset", test::TrainerFile::dataset},
               {"checkpoint", test::TrainerFile::checkpoint},
               {"config", test::TrainerFile::config}};
  for (const auto& k : kinds) {
    int files = 0, valid = 0;
    for (const auto& e : fs::directory_iterator(fs::path(TDGR_TRAINER_FUZZ_CORPUS) / k.folder)) {
      const std::string bytes = read_bytes(e.path());
      const std::string name = e.path().filename().string();
      CAPTURE(name);
      const bool ok =
          test::fuzz_trainer_file(k.kind, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      if (name.rfind("valid-", 0) == 0) CHECK(ok);
      valid += ok;
      ++files;
    }
    MESSAGE(std::string(k.folder) << ": " << files << " corpus inputs, " << valid << " of them valid");
    CHECK(files >= 3);
    CHECK(valid >= 1);
  }
}
