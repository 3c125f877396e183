#include "runtime/generator_file.hpp"

#include <cmath>
#include <cstdint>

#include "schema/generator_generated.h"

namespace tdgr {

Status load_generator(const void* data, std::size_t size, GeneratorInfo* out) {
  *out = GeneratorInfo{};
  const auto bad = StatusCode::invalid_model;
  if (size == 0) return Status::error(bad, "empty file: not a tdgr generator");
  if (!data || reinterpret_cast<std::uintptr_t>(data) % 8 != 0)
    return Status::error(StatusCode::invalid_argument, "the generator buffer must be 8-byte aligned");
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  if (size < 12 || !fb::SizePrefixedGeneratorBufferHasIdentifier(bytes))
    return Status::error(bad, "not a tdgr generator (expected file identifier '%s')",
                         fb::GeneratorIdentifier());
  const std::uint64_t expected = 4ull + flatbuffers::ReadScalar<flatbuffers::uoffset_t>(bytes);
  if (expected != size)
    return Status::error(bad, "%s: the file holds %zu bytes, its header says %llu",
                         size < expected ? "truncated" : "trailing data", size,
                         static_cast<unsigned long long>(expected));
  if (size >= FLATBUFFERS_MAX_BUFFER_SIZE) return Status::error(bad, "file too large for a FlatBuffer");
  flatbuffers::Verifier verifier(bytes, size, 64, 10000000);
  if (!fb::VerifySizePrefixedGeneratorBuffer(verifier))
    return Status::error(bad, "corrupt generator (FlatBuffers verification failed)");
  const fb::Generator* g = fb::GetSizePrefixedGenerator(bytes);
  if (g->schema_version() != kGeneratorSchemaVersion)
    return Status::error(bad, "schema_version: expected %u, found %u", kGeneratorSchemaVersion,
                         g->schema_version());
  const fb::UnetConfig* u = g->unet();
  if (u->horizon() < 1 || u->state_channels() < 1 || u->dim() < 1 || u->dim_mults()->size() < 1)
    return Status::error(bad, "unet: horizon, state_channels, dim and dim_mults must be positive");
  if (u->cond_channels() != g->tasks()->size())
    return Status::error(bad, "unet.cond_channels: expected %u (one per task), found %u", g->tasks()->size(),
                         u->cond_channels());
  if (g->max_trajectory_length()->size() != g->tasks()->size())
    return Status::error(bad, "max_trajectory_length: expected %u numbers (one per task), found %u",
                         g->tasks()->size(), g->max_trajectory_length()->size());
  const fb::Schedule* s = g->schedule();
  if (s->timesteps() < 1) return Status::error(bad, "schedule.timesteps: expected a positive number");
  if (g->normalization() && g->normalization()->enabled()) {
    const std::size_t n = static_cast<std::size_t>(u->state_channels()) * u->horizon();
    const auto* sc = g->normalization()->scale();
    const auto* of = g->normalization()->offset();
    if (!sc || !of || sc->size() != n || of->size() != n)
      return Status::error(bad, "normalization: expected %zu scales and offsets", n);
  }
  if (const fb::TaskStandardization* st = g->standardization()) {
    const std::uint64_t n = static_cast<std::uint64_t>(g->tasks()->size()) * u->state_channels();
    if (st->mean()->size() != n || st->scale()->size() != n)
      return Status::error(bad, "standardization: expected %llu means and scales (tasks x state_channels)",
                           static_cast<unsigned long long>(n));
    const std::uint32_t C = u->state_channels();
    for (flatbuffers::uoffset_t k = 0; k < g->tasks()->size(); ++k) {
      const bool seen = g->max_trajectory_length()->Get(k) > 0;
      for (std::uint32_t c = 0; c < C; ++c) {
        const float m = st->mean()->Get(k * C + c), sc = st->scale()->Get(k * C + c);
        if (!std::isfinite(m) || !std::isfinite(sc) || (seen ? !(sc > 0) : sc != 0))
          return Status::error(bad,
                               "standardization: task %u, channel %u: expected a finite mean and a %s scale",
                               k, c, seen ? "positive" : "zero (the task was not seen)");
      }
    }
  }
  if (!(s->clip_range() > 0)) return Status::error(bad, "schedule.clip_range: expected a positive number");
  GeneratorInfo info;
  info.root = g;
  info.num_tasks = static_cast<int>(g->tasks()->size());
  const auto* ws = g->weights();
  if (ws->size() == 0) return Status::error(bad, "weights: empty");
  for (flatbuffers::uoffset_t i = 0; i < ws->size(); ++i) {
    const fb::GeneratorTensor* t = ws->Get(i);
    const std::uint64_t n = static_cast<std::uint64_t>(t->rows()) * t->cols();
    if (n != t->data()->size())
      return Status::error(bad, "weights[%u] '%s': expected %ux%u numbers, found %u", i, t->name()->c_str(),
                           t->rows(), t->cols(), t->data()->size());
    const float* p = t->data()->data();
    for (flatbuffers::uoffset_t k = 0; k < t->data()->size(); ++k)
      if (!std::isfinite(p[k]))
        return Status::error(bad, "weights[%u] '%s'[%u]: not a finite number", i, t->name()->c_str(), k);
    info.num_params += static_cast<long long>(n);
  }
  info.num_tensors = static_cast<int>(ws->size());
  info.weight_bytes = static_cast<std::size_t>(info.num_params) * sizeof(float);
  *out = info;
  return Status::success();
}

}  // namespace tdgr
