#include "tdgr/generator_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "schema/generator_generated.h"
#include "tdgr/checksum.hpp"
#include "tdgr/text_format.hpp"
#include "tdgr/unet_layout.hpp"

namespace tdgr {

namespace {

// (string_view, not strcmp on c_str(): GCC's -Wstringop-overread misreads the FlatBuffers table's size.)
bool is(const flatbuffers::String* s, const char* text) {
  return s && s->string_view() == std::string_view(text);
}

// A text field that would reach a terminal with an escape sequence in it.
bool has_control_character(const flatbuffers::String* s) {
  if (!s) return false;
  for (flatbuffers::uoffset_t i = 0; i < s->size(); ++i) {
    const auto c = static_cast<unsigned char>(s->Get(i));
    if (c < 0x20 || c == 0x7f) return true;
  }
  return false;
}

// The WGAN-GP generator's layout (schema/generator.fbs GanConfig) against its tensors, in order.
Status check_gan(const fb::Generator* g) {
  const auto bad = StatusCode::invalid_model;
  const fb::GanConfig* c = g->gan();
  if (c->noise_dim() < 1 || c->state_channels() < 1 || c->hidden()->size() < 1)
    return Status::error(bad, "gan: noise_dim, state_channels and hidden must be positive");
  if (c->cond_channels() != g->tasks()->size())
    return Status::error(bad, "gan.cond_channels: expected %u (one per task), found %u", g->tasks()->size(),
                         c->cond_channels());
  if (c->time_conditioned() && (c->time_dim() < 4 || c->time_dim() % 2 != 0 || c->time_hidden() < 1))
    return Status::error(bad, "gan: time_dim must be even and at least 4, time_hidden positive");
  if (!(c->bn_eps() > 0) || !(c->leaky_slope() >= 0))
    return Status::error(bad, "gan: bn_eps must be positive and leaky_slope non-negative");
  const auto* ws = g->weights();
  flatbuffers::uoffset_t next = 0;
  char name[96];
  // The next tensor must be `name`, rows x cols.
  auto expect = [&](std::uint32_t rows, std::uint32_t cols) -> Status {
    if (next >= ws->size())
      return Status::error(bad, "weights: '%s' missing (only %u tensors)", name, ws->size());
    const fb::GeneratorTensor* t = ws->Get(next);
    if (!is(t->name(), name))
      return Status::error(bad, "weights[%u]: expected '%s', found '%s'", next, name, t->name()->c_str());
    if (t->rows() != rows || t->cols() != cols)
      return Status::error(bad, "weights[%u] '%s': expected %u x %u, found %u x %u", next, name, rows, cols,
                           t->rows(), t->cols());
    ++next;
    return Status::success();
  };
  const std::uint32_t n = c->hidden()->size();
  std::uint32_t in = c->noise_dim() + c->cond_channels() + (c->time_conditioned() ? c->time_dim() : 0);
  for (std::uint32_t i = 0; i <= n; ++i) {
    const std::uint32_t out = i < n ? c->hidden()->Get(i) : c->state_channels();
    if (out < 1) return Status::error(bad, "gan.hidden[%u]: expected a positive width", i);
    const char* layer = i < n ? "linear" : "";
    if (i < n)
      format_text(name, sizeof name, "generator.%u.%s.weight", i, layer);
    else
      format_text(name, sizeof name, "generator.out.weight");
    Status s = expect(out, in);
    if (!s) return s;
    if (i < n)
      format_text(name, sizeof name, "generator.%u.%s.bias", i, layer);
    else
      format_text(name, sizeof name, "generator.out.bias");
    if (!(s = expect(1, out))) return s;
    if (i > 0 && i < n) {
      format_text(name, sizeof name, "generator.%u.norm.weight", i);
      if (!(s = expect(1, out))) return s;
      format_text(name, sizeof name, "generator.%u.norm.bias", i);
      if (!(s = expect(1, out))) return s;
    }
    in = out;
  }
  if (c->time_conditioned()) {
    const std::uint32_t dims[2][2] = {{c->time_hidden(), c->time_dim()}, {c->time_dim(), c->time_hidden()}};
    for (int l = 0; l < 2; ++l) {
      format_text(name, sizeof name, "generator.time.%d.weight", 2 * l);
      Status s = expect(dims[l][0], dims[l][1]);
      if (!s) return s;
      format_text(name, sizeof name, "generator.time.%d.bias", 2 * l);
      if (!(s = expect(1, dims[l][0]))) return s;
    }
  }
  for (std::uint32_t i = 1; i < n; ++i) {
    for (const char* stat : {"running_mean", "running_var"}) {
      format_text(name, sizeof name, "generator.%u.norm.%s", i, stat);
      Status s = expect(1, c->hidden()->Get(i));
      if (!s) return s;
    }
    const fb::GeneratorTensor* var = ws->Get(next - 1);
    for (flatbuffers::uoffset_t k = 0; k < var->data()->size(); ++k)
      if (!(var->data()->Get(k) >= 0))
        return Status::error(bad, "weights '%s'[%u]: a variance must be non-negative", name, k);
  }
  if (next != ws->size())
    return Status::error(bad, "weights: %u tensors past the layout's %u", ws->size() - next, next);
  return Status::success();
}

// The diffusion generator's tensors against the U-net its UnetConfig describes, in order.
Status check_unet(const fb::Generator* g) {
  const fb::UnetConfig* c = g->unet();
  UnetShape u;
  u.horizon = c->horizon();
  u.state_channels = c->state_channels();
  u.cond_channels = c->cond_channels();
  u.dim = c->dim();
  std::uint32_t mults[16];  // check_unet_shape allows at most 16 levels
  u.levels = c->dim_mults()->size();
  for (std::uint32_t k = 0; k < u.levels && k < 16; ++k) mults[k] = c->dim_mults()->Get(k);
  u.dim_mults = mults;
  u.attention = c->attention();
  u.traj_time = c->traj_time();
  u.input_skip = c->input_skip();
  if (Status s = check_unet_shape(u); !s) return s;
  struct Cursor {
    const flatbuffers::Vector<flatbuffers::Offset<fb::GeneratorTensor>>* weights;
    flatbuffers::uoffset_t next;
  } cursor{g->weights(), 0};
  const Status s = for_each_unet_tensor(
      u,
      [](const UnetTensor& want, void* context) -> Status {
        const auto bad = StatusCode::invalid_model;
        auto* at = static_cast<Cursor*>(context);
        if (at->next >= at->weights->size())
          return Status::error(bad, "weights: '%s' missing (only %u tensors)", want.name,
                               at->weights->size());
        const fb::GeneratorTensor* t = at->weights->Get(at->next);
        if (!is(t->name(), want.name))
          return Status::error(bad, "weights[%u]: expected '%s', found '%s'", at->next, want.name,
                               t->name()->c_str());
        if (t->rows() != want.rows || t->cols() != want.cols)
          return Status::error(bad, "weights[%u] '%s': expected %u x %u, found %u x %u", at->next, want.name,
                               want.rows, want.cols, t->rows(), t->cols());
        ++at->next;
        return Status::success();
      },
      &cursor);
  if (!s) return s;
  if (cursor.next != g->weights()->size())
    return Status::error(StatusCode::invalid_model, "weights: %u tensors past the U-net's %u",
                         g->weights()->size() - cursor.next, cursor.next);
  return Status::success();
}

// Every tensor's count and finiteness, and the totals.
Status finish(const fb::Generator* g, const ChecksumCheck& checksum, GeneratorInfo* out) {
  const auto bad = StatusCode::invalid_model;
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
  info.checksum = checksum;
  *out = info;
  return Status::success();
}

}  // namespace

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
  if (size >= FLATBUFFERS_MAX_BUFFER_SIZE) return Status::error(bad, "file too large for a FlatBuffer");
  ChecksumCheck checksum;  // before anything else of the body is read
  if (Status s = check_model_bytes(bytes, size, "generator", &checksum); !s) return s;
  flatbuffers::Verifier verifier(bytes, checksum.payload_size, 64, 10000000);
  if (!fb::VerifySizePrefixedGeneratorBuffer(verifier))
    return Status::error(bad, "corrupt generator (FlatBuffers verification failed)");
  const fb::Generator* g = fb::GetSizePrefixedGenerator(bytes);
  const std::uint32_t version = g->schema_version();
  if (version != kGeneratorSchemaVersion && version != kGanGeneratorSchemaVersion)
    return Status::error(bad, "schema_version: expected %u or %u, found %u", kGeneratorSchemaVersion,
                         kGanGeneratorSchemaVersion, version);
  if (g->max_trajectory_length()->size() != g->tasks()->size())
    return Status::error(bad, "max_trajectory_length: expected %u numbers (one per task), found %u",
                         g->tasks()->size(), g->max_trajectory_length()->size());
  for (const flatbuffers::String* text : {g->producer(), g->architecture(), g->run_dir(), g->method()})
    if (has_control_character(text))
      return Status::error(bad, "a control character in the file's text fields");
  for (flatbuffers::uoffset_t k = 0; k < g->tasks()->size(); ++k)
    if (!g->tasks()->Get(k) || g->tasks()->Get(k)->size() == 0 || has_control_character(g->tasks()->Get(k)))
      return Status::error(bad, "tasks[%u]: expected a printable name", k);
  if (version == kGanGeneratorSchemaVersion) {
    if (!is(g->architecture(), "wgan_gp"))
      return Status::error(bad, "architecture: expected 'wgan_gp' in schema_version %u, found '%s'", version,
                           g->architecture()->c_str());
    if (!g->gan()) return Status::error(bad, "gan: missing (architecture wgan_gp)");
    if (g->unet() || g->schedule() || g->standardization() || g->normalization() || g->spread_anchor())
      return Status::error(
          bad,
          "wgan_gp: unet, schedule, normalization, standardization and spread_anchor must be "
          "absent");
    Status st = check_gan(g);
    if (!st) return st;
    return finish(g, checksum, out);
  }
  if (!is(g->architecture(), "temporal_unet"))
    return Status::error(bad, "architecture: expected 'temporal_unet' in schema_version 1, found '%s'",
                         g->architecture()->c_str());
  if (!g->unet() || !g->schedule())
    return Status::error(bad, "unet and schedule: required for temporal_unet");
  if (g->gan()) return Status::error(bad, "gan: only in schema_version %u", kGanGeneratorSchemaVersion);
  const fb::UnetConfig* u = g->unet();
  if (u->cond_channels() != g->tasks()->size())
    return Status::error(bad, "unet.cond_channels: expected %u (one per task), found %u", g->tasks()->size(),
                         u->cond_channels());
  // What the header promises, checked (issue 22, case 7): a file can verify and still mean nothing.
  if (u->layout() && !is_known_unet_layout(u->layout()->c_str()))
    return Status::error(bad, "unet.layout: expected tiny, small, small-skip, quarter or paper, found '%s'",
                         u->layout()->c_str());
  if (Status st = check_unet(g); !st) return st;
  const fb::Schedule* s = g->schedule();
  if (s->timesteps() < 1) return Status::error(bad, "schedule.timesteps: expected a positive number");
  if (!is(s->kind(), "cosine")) return Status::error(bad, "schedule.kind: expected 'cosine'");
  if (!(std::isfinite(s->cosine_s()) && s->cosine_s() > 0 && s->cosine_s() < 1))
    return Status::error(bad, "schedule.cosine_s: expected a number in (0, 1), found %g", s->cosine_s());
  if (!(s->max_beta() > 0 && s->max_beta() < 1))
    return Status::error(bad, "schedule.max_beta: expected a number in (0, 1), found %g", s->max_beta());
  if (!is(s->prediction(), "epsilon") && !is(s->prediction(), "x0") && !is(s->prediction(), "v"))
    return Status::error(bad, "schedule.prediction: expected epsilon, x0 or v");
  if (!is(s->loss(), "l1") && !is(s->loss(), "l2"))
    return Status::error(bad, "schedule.loss: expected l1 or l2");
  if (!is(s->sampler(), "ddpm") && !is(s->sampler(), "ddim"))
    return Status::error(bad, "schedule.sampler: expected ddpm or ddim");
  if (is(s->sampler(), "ddim") && (s->ddim_steps() < 1 || s->ddim_steps() > s->timesteps()))
    return Status::error(bad, "schedule.ddim_steps: expected 1 .. timesteps (%u), found %u", s->timesteps(),
                         s->ddim_steps());
  if (!std::isfinite(s->clip_range())) return Status::error(bad, "schedule.clip_range: not a finite number");
  if (g->normalization() && g->normalization()->enabled()) {
    // 64-bit: the product of two file numbers must not wrap in a 32-bit size_t
    const std::uint64_t n = static_cast<std::uint64_t>(u->state_channels()) * u->horizon();
    const auto* sc = g->normalization()->scale();
    const auto* of = g->normalization()->offset();
    if (!sc || !of || sc->size() != n || of->size() != n)
      return Status::error(bad, "normalization: expected %llu scales and offsets",
                           static_cast<unsigned long long>(n));
    for (flatbuffers::uoffset_t i = 0; i < sc->size(); ++i)
      if (!std::isfinite(sc->Get(i)) || sc->Get(i) == 0 || !std::isfinite(of->Get(i)))
        return Status::error(bad, "normalization[%u]: expected a finite non-zero scale and a finite offset",
                             i);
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
  if (const fb::SpreadAnchor* a = g->spread_anchor()) {
    const std::uint32_t K = g->tasks()->size(), C = u->state_channels();
    const std::uint64_t n = static_cast<std::uint64_t>(K) * C;
    if (a->within()->size() != n || a->pooled()->size() != n || a->frames()->size() != K)
      return Status::error(bad, "spread_anchor: expected %llu spreads of each kind and %u frame counts",
                           static_cast<unsigned long long>(n), K);
    for (flatbuffers::uoffset_t k = 0; k < K; ++k) {
      const std::uint32_t frames = a->frames()->Get(k), longest = g->max_trajectory_length()->Get(k);
      if (frames > longest)
        return Status::error(bad,
                             "spread_anchor: task %u: fitted over %u timesteps, more than its longest "
                             "trajectory (%u)",
                             k, frames, longest);
      for (std::uint32_t c = 0; c < C; ++c) {
        const float w = a->within()->Get(k * C + c), p = a->pooled()->Get(k * C + c);
        if (!std::isfinite(w) || !std::isfinite(p) || w < 0 || p < 0 || (frames == 0 && (w != 0 || p != 0)))
          return Status::error(bad,
                               "spread_anchor: task %u, channel %u: expected finite, non-negative "
                               "spreads (0 for a task without a fit)",
                               k, c);
      }
    }
  }
  if (!(s->clip_range() > 0)) return Status::error(bad, "schedule.clip_range: expected a positive number");
  return finish(g, checksum, out);
}

}  // namespace tdgr
