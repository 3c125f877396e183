#include "trainer/checkpoint.hpp"

#include <cmath>
#include <stdexcept>

#include "schema/checkpoint_generated.h"
#include "trainer/atomic_file.hpp"
#include "trainer/checksummed_file.hpp"

namespace tdgr {

namespace {
flatbuffers::Offset<fb::Tensor> write_tensor(flatbuffers::FlatBufferBuilder& b, const TensorData& t) {
  auto name = b.CreateString(t.name);
  auto data = b.CreateVector(t.data);
  return fb::CreateTensor(b, name, static_cast<std::uint32_t>(t.rows), static_cast<std::uint32_t>(t.cols),
                          data);
}

flatbuffers::Offset<flatbuffers::Vector<flatbuffers::Offset<fb::Tensor>>> write_tensors(
    flatbuffers::FlatBufferBuilder& b, const std::vector<TensorData>& ts) {
  std::vector<flatbuffers::Offset<fb::Tensor>> out;
  for (const auto& t : ts) out.push_back(write_tensor(b, t));
  return b.CreateVector(out);
}

std::vector<TensorData> read_tensors(const flatbuffers::Vector<flatbuffers::Offset<fb::Tensor>>* ts,
                                     const std::string& path, const std::string& model,
                                     const std::string& field) {
  std::vector<TensorData> out;
  if (!ts) return out;
  for (const fb::Tensor* t : *ts) {
    TensorData d;
    d.name = t->name()->str();
    d.rows = static_cast<int>(t->rows());
    d.cols = static_cast<int>(t->cols());
    if (size_t(t->rows()) * t->cols() != t->data()->size())
      throw std::runtime_error(path + ": model '" + model + "': " + field + " '" + d.name + "': expected " +
                               std::to_string(t->rows()) + "x" + std::to_string(t->cols()) +
                               " numbers, found " + std::to_string(t->data()->size()));
    d.data.assign(t->data()->begin(), t->data()->end());
    // Values at every load, not only at restore: a NaN checkpoint is damage (a run whose loss turns
    // non-finite stops before it writes one), and Adam's second moments are squares.
    for (size_t i = 0; i < d.data.size(); ++i)
      if (!std::isfinite(d.data[i]) || (field == "second_moments" && d.data[i] < 0))
        throw std::runtime_error(
            path + ": model '" + model + "': " + field + " '" + d.name + "'[" + std::to_string(i) +
            "]: " + (std::isfinite(d.data[i]) ? "a negative second moment" : "not a finite number"));
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

TensorData tensor_of(const std::string& name, const nn::Matrix<float>& m) {
  TensorData t;
  t.name = name;
  t.rows = static_cast<int>(m.rows());
  t.cols = static_cast<int>(m.cols());
  t.data.assign(m.data(), m.data() + m.size());
  return t;
}

void copy_into(const TensorData& t, nn::Matrix<float>& m, const std::string& source) {
  if (t.rows != m.rows() || t.cols != m.cols())
    throw std::runtime_error(source + ": tensor '" + t.name + "': expected " + std::to_string(m.rows()) +
                             "x" + std::to_string(m.cols()) + ", found " + std::to_string(t.rows) + "x" +
                             std::to_string(t.cols));
  // A weight, moment or statistic that is not a number would only come back as a NaN loss later.
  for (size_t i = 0; i < t.data.size(); ++i)
    if (!std::isfinite(t.data[i]))
      throw std::runtime_error(source + ": tensor '" + t.name + "'[" + std::to_string(i) +
                               "]: not a finite number");
  std::copy(t.data.begin(), t.data.end(), m.data());
}

namespace {

// The checkpoint's size within a little: the builder starts there instead of doubling its way up (which
// holds the old and the new buffer at once, three times the file's size at the last step).
std::size_t checkpoint_size_estimate(const CheckpointData& c) {
  std::size_t bytes = c.config_json.size() + c.metrics_json.size() + (64 << 10);
  auto add = [&](const std::vector<TensorData>& ts) {
    for (const TensorData& t : ts) bytes += t.data.size() * sizeof(float) + t.name.size() + 64;
  };
  for (const ModelState& m : c.models) {
    add(m.params);
    add(m.first_moments);
    add(m.second_moments);
    add(m.buffers);
  }
  return bytes;
}

}  // namespace

void save_checkpoint(const std::string& path, const CheckpointData& c) {
  flatbuffers::FlatBufferBuilder b(checkpoint_size_estimate(c));
  std::vector<flatbuffers::Offset<fb::ModelState>> models;
  for (const ModelState& m : c.models) {
    auto name = b.CreateString(m.name);
    auto params = write_tensors(b, m.params);
    flatbuffers::Offset<fb::OptimizerState> opt = 0;
    if (m.has_optimizer) {
      auto m1 = write_tensors(b, m.first_moments);
      auto m2 = write_tensors(b, m.second_moments);
      opt = fb::CreateOptimizerState(b, m.optimizer_steps, m1, m2);
    }
    auto buffers = write_tensors(b, m.buffers);
    models.push_back(fb::CreateModelState(b, name, params, opt, buffers));
  }
  auto config = b.CreateString(c.config_json);
  auto metrics = b.CreateString(c.metrics_json);
  auto mv = b.CreateVector(models);
  fb::FinishCheckpointBuffer(
      b, fb::CreateCheckpoint(b, kCheckpointSchemaVersion, config, c.stages_done, metrics, mv));
  write_file_atomic(path, checksummed_bytes(b.GetBufferPointer(), b.GetSize()));
}

CheckpointData load_checkpoint(const std::string& path) { return parse_checkpoint(read_file(path), path); }

CheckpointData parse_checkpoint(const std::string& file, const std::string& path) {
  const std::string_view bytes = verified_payload(file, path, "checkpoint", fb::CheckpointIdentifier());
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  if (bytes.size() < 8 || !fb::CheckpointBufferHasIdentifier(data))
    throw std::runtime_error(path + ": not a tdgr checkpoint (expected file identifier 'TDGC')");
  flatbuffers::Verifier verifier(data, bytes.size());
  if (!fb::VerifyCheckpointBuffer(verifier))
    throw std::runtime_error(path + ": corrupt or truncated checkpoint (FlatBuffers verification failed)");
  const fb::Checkpoint* c = fb::GetCheckpoint(data);
  if (c->schema_version() != kCheckpointSchemaVersion)
    throw std::runtime_error(path + ": schema_version: expected " + std::to_string(kCheckpointSchemaVersion) +
                             ", found " + std::to_string(c->schema_version()));
  CheckpointData out;
  out.config_json = c->config_json()->str();
  out.metrics_json = c->metrics_json()->str();
  out.stages_done = c->stages_done();
  for (const fb::ModelState* m : *c->models()) {
    ModelState s;
    s.name = m->name()->str();
    s.params = read_tensors(m->params(), path, s.name, "params");
    if (m->optimizer()) {
      s.has_optimizer = true;
      s.optimizer_steps = m->optimizer()->steps();
      s.first_moments = read_tensors(m->optimizer()->first_moments(), path, s.name, "first_moments");
      s.second_moments = read_tensors(m->optimizer()->second_moments(), path, s.name, "second_moments");
    }
    s.buffers = read_tensors(m->buffers(), path, s.name, "buffers");
    out.models.push_back(std::move(s));
  }
  return out;
}

ModelState capture_model(const std::string& name, const nn::ParamList<float>& params, nn::Adam<float>* adam) {
  ModelState s;
  s.name = name;
  for (const auto* p : params) s.params.push_back(tensor_of(p->name, p->value));
  if (adam) {
    s.has_optimizer = true;
    s.optimizer_steps = adam->steps();
    for (size_t i = 0; i < params.size(); ++i) {
      s.first_moments.push_back(tensor_of(params[i]->name, adam->first_moments()[i]));
      s.second_moments.push_back(tensor_of(params[i]->name, adam->second_moments()[i]));
    }
  }
  return s;
}

void restore_model(const ModelState& s, const nn::ParamList<float>& params, nn::Adam<float>* adam,
                   const std::string& source) {
  const std::string where = source + ": model '" + s.name + "'";
  if (s.params.size() != params.size())
    throw std::runtime_error(where + ": expected " + std::to_string(params.size()) + " tensors, found " +
                             std::to_string(s.params.size()));
  for (size_t i = 0; i < params.size(); ++i) {
    if (s.params[i].name != params[i]->name)
      throw std::runtime_error(where + ": tensor " + std::to_string(i) + ": expected '" + params[i]->name +
                               "', found '" + s.params[i].name + "'");
    copy_into(s.params[i], params[i]->value, where);
  }
  if (adam) {
    if (!s.has_optimizer || s.first_moments.size() != params.size() ||
        s.second_moments.size() != params.size())
      throw std::runtime_error(where + ": expected the optimiser state of every tensor");
    adam->set_steps(s.optimizer_steps);
    for (size_t i = 0; i < params.size(); ++i) {
      copy_into(s.first_moments[i], adam->first_moments()[i], where);
      copy_into(s.second_moments[i], adam->second_moments()[i], where);
    }
  }
}

}  // namespace tdgr
