#include "trainer/dataset.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "schema/dataset_generated.h"
#include "tdgr/task.hpp"
#include "tdgr/version.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/checksummed_file.hpp"

namespace tdgr {

std::string serialize_dataset(const Dataset& ds) {
  flatbuffers::FlatBufferBuilder b(1 << 20);
  std::vector<flatbuffers::Offset<fb::Trajectory>> trajs;
  trajs.reserve(ds.trajectories.size());
  for (const Trajectory& t : ds.trajectories) {
    auto task = b.CreateString(t.task);
    auto obs = b.CreateVector(t.observations);
    auto act = b.CreateVector(t.actions);
    auto fin = b.CreateVector(t.final_observation);
    fb::TrajectoryBuilder tb(b);
    tb.add_task(task);
    tb.add_task_index(static_cast<std::uint8_t>(t.task_index));
    tb.add_seed(t.seed);
    tb.add_attempt(t.attempt);
    tb.add_length(static_cast<std::uint32_t>(t.length));
    tb.add_success(t.success);
    tb.add_observations(obs);
    tb.add_actions(act);
    tb.add_final_observation(fin);
    trajs.push_back(tb.Finish());
  }
  auto tasks = b.CreateVectorOfStrings(ds.tasks);
  auto trajv = b.CreateVector(trajs);
  auto producer = b.CreateString(std::string("tdgr ") + version());
  fb::DatasetBuilder db(b);
  db.add_schema_version(kDatasetSchemaVersion);
  db.add_producer(producer);
  db.add_obs_dim(kObsDim);
  db.add_action_dim(kActionDim);
  db.add_max_steps(ds.max_steps);
  db.add_actions_clipped(ds.actions_clipped);
  db.add_reset_obs(
      static_cast<std::uint8_t>(ds.reset_obs == ResetObs::metaworld ? 1 : 0));  // 0 is not stored
  db.add_seed(ds.seed);
  db.add_tasks(tasks);
  db.add_trajectories(trajv);
  fb::FinishDatasetBuffer(b, db.Finish());
  return checksummed_bytes(b.GetBufferPointer(), b.GetSize());
}

void save_dataset(const std::string& path, const Dataset& ds) {
  write_file_atomic(path, serialize_dataset(ds));
}

namespace {
// Far beyond any CW10 observation (metres within the table, unit quaternions) or expert action (its
// raw, unclipped proportional commands), far below what breaks the arithmetic.
constexpr float kObservationLimit = 100.0f;
constexpr float kUnclippedActionLimit = 1000.0f;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

void require_size(const std::string& path, const std::string& field, size_t got, size_t want) {
  if (got != want)
    fail(path, field + ": expected " + std::to_string(want) + " numbers, found " + std::to_string(got));
}

// Finite, and within +-limit: a well-formed file can still be wrong, and one observation of 3e38 or one
// "clipped" action of 1e30 made every loss NaN from the first epoch (issue 22, case 3).
void require_in_range(const std::string& path, const std::string& field, const flatbuffers::Vector<float>* v,
                      float limit, const char* meaning) {
  for (flatbuffers::uoffset_t i = 0; i < v->size(); ++i) {
    const float x = v->Get(i);
    if (!std::isfinite(x) || std::fabs(x) > limit) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", static_cast<double>(x));
      fail(path, field + "[" + std::to_string(i) + "]: expected a finite number within +-" +
                     std::to_string(static_cast<int>(limit)) + " (" + meaning + "), found " + value);
    }
  }
}
}  // namespace

Dataset parse_dataset(const std::string& file, const std::string& path) {
  const std::string_view bytes = verified_payload(file, path, "dataset", fb::DatasetIdentifier());
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  if (bytes.size() < 8 || !fb::DatasetBufferHasIdentifier(data))
    fail(path, "not a tdgr dataset (expected file identifier 'TDGD')");
  flatbuffers::Verifier verifier(data, bytes.size());
  if (!fb::VerifyDatasetBuffer(verifier))
    fail(path, "corrupt or truncated dataset (FlatBuffers verification failed)");
  const fb::Dataset* d = fb::GetDataset(data);
  if (d->schema_version() != kDatasetSchemaVersion)
    fail(path, "schema_version: expected " + std::to_string(kDatasetSchemaVersion) + ", found " +
                   std::to_string(d->schema_version()));
  if (d->obs_dim() != kObsDim) fail(path, "obs_dim: expected 39, found " + std::to_string(d->obs_dim()));
  if (d->action_dim() != kActionDim)
    fail(path, "action_dim: expected 4, found " + std::to_string(d->action_dim()));
  Dataset ds;
  ds.max_steps = d->max_steps();
  ds.actions_clipped = d->actions_clipped();
  if (d->reset_obs() > 1)
    throw std::runtime_error(path + ": reset_obs: expected 0 (fresh) or 1 (metaworld), found " +
                             std::to_string(d->reset_obs()));
  ds.reset_obs = d->reset_obs() == 1 ? ResetObs::metaworld : ResetObs::fresh;
  ds.seed = d->seed();
  for (const auto* s : *d->tasks()) ds.tasks.push_back(s->str());
  ds.trajectories.reserve(d->trajectories()->size());
  int index = 0;
  for (const fb::Trajectory* t : *d->trajectories()) {
    const std::string where = "trajectories[" + std::to_string(index++) + "]";
    Trajectory out;
    out.task = t->task()->str();
    out.task_index = t->task_index();
    if (out.task_index >= static_cast<int>(ds.tasks.size()) || ds.tasks[out.task_index] != out.task)
      fail(path, where + ".task_index: expected the index of '" + out.task + "' in tasks, found " +
                     std::to_string(out.task_index));
    out.seed = t->seed();
    out.attempt = t->attempt();
    out.length = static_cast<int>(t->length());
    out.success = t->success();
    if (out.length < 1 || t->length() > ds.max_steps)
      fail(path, where + ".length: expected 1.." + std::to_string(ds.max_steps) + ", found " +
                     std::to_string(t->length()));
    require_size(path, where + ".observations", t->observations()->size(), size_t(out.length) * kObsDim);
    require_size(path, where + ".actions", t->actions()->size(), size_t(out.length) * kActionDim);
    require_size(path, where + ".final_observation", t->final_observation()->size(), kObsDim);
    require_in_range(path, where + ".observations", t->observations(), kObservationLimit,
                     "positions in metres, quaternions, the gripper");
    require_in_range(path, where + ".actions", t->actions(),
                     ds.actions_clipped ? 1.0f : kUnclippedActionLimit,
                     ds.actions_clipped ? "actions marked clipped to [-1, 1]" : "raw expert actions");
    require_in_range(path, where + ".final_observation", t->final_observation(), kObservationLimit,
                     "positions in metres, quaternions, the gripper");
    out.observations.assign(t->observations()->begin(), t->observations()->end());
    out.actions.assign(t->actions()->begin(), t->actions()->end());
    out.final_observation.assign(t->final_observation()->begin(), t->final_observation()->end());
    ds.trajectories.push_back(std::move(out));
  }
  return ds;
}

Dataset load_dataset(const std::string& path) { return parse_dataset(read_file(path), path); }

}  // namespace tdgr
