#include "tdgr/policy_model.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "schema/policy_generated.h"
#include "tdgr/checksum.hpp"
#include "tdgr/text_format.hpp"

namespace tdgr {

namespace {

using FloatVec = flatbuffers::Vector<float>;

// Index of the first non-finite number, or -1.
long first_non_finite(const FloatVec* v) {
  const float* p = v->data();
  for (flatbuffers::uoffset_t i = 0; i < v->size(); ++i)
    if (!std::isfinite(p[i])) return static_cast<long>(i);
  return -1;
}

Status invalid(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
Status invalid(const char* fmt, ...) {
  Status s;
  s.code = StatusCode::invalid_model;
  va_list args;
  va_start(args, fmt);
  format_text_v(s.message, sizeof s.message, fmt, args);
  va_end(args);
  return s;
}

// A vector of exactly n finite numbers. n is 64-bit unsigned: a count that a file's dimensions multiply
// to must not wrap where long is 32 bits (a 65536 x 65536 layer "expected" 0 numbers on armhf).
Status check_floats(const FloatVec* v, std::uint64_t n, const char* field) {
  if (!v) return invalid("%s: missing", field);
  if (static_cast<std::uint64_t>(v->size()) != n)
    return invalid("%s: expected %llu numbers, found %u", field, static_cast<unsigned long long>(n),
                   static_cast<unsigned>(v->size()));
  const long bad = first_non_finite(v);
  if (bad >= 0) return invalid("%s[%ld]: not a finite number", field, bad);
  return Status::success();
}

Status check_affine(const fb::Affine* a, long n, const char* field) {
  if (!a) return Status::success();
  char name[64];
  format_text(name, sizeof name, "%s.scale", field);
  Status s = check_floats(a->scale(), n, name);
  if (!s) return s;
  format_text(name, sizeof name, "%s.offset", field);
  return check_floats(a->offset(), n, name);
}

// The index of the first control character (a file's text reaches terminals: an escape sequence could
// set a title or hide a line), or -1. Null strings pass.
long first_control_character(const flatbuffers::String* s) {
  if (!s) return -1;
  for (flatbuffers::uoffset_t i = 0; i < s->size(); ++i) {
    const auto c = static_cast<unsigned char>(s->Get(i));
    if (c < 0x20 || c == 0x7f) return static_cast<long>(i);
  }
  return -1;
}

Status check_text(const flatbuffers::String* s, const char* field) {
  const long at = first_control_character(s);
  if (at >= 0) return invalid("%s: a control character at byte %ld", field, at);
  return Status::success();
}

// "push" matches "push" and "push-v2".
bool same_name(std::string_view model_name, std::string_view name) {
  if (model_name == name) return true;
  return name.size() > 3 && name.substr(name.size() - 3) == "-v2" &&
         model_name == name.substr(0, name.size() - 3);
}

// The ownership masks against the tasks' limits and the weights (m's layers are filled in).
// An int8 layer (schema_version 3): weight_q of n entries in -127 .. 127 (a symmetric quantiser never
// writes -128), one finite non-negative scale per output row, no float weight and no owner mask beside it.
Status check_int8_weights(const fb::DenseLayer* l, std::uint64_t n, flatbuffers::uoffset_t i,
                          std::uint32_t version) {
  if (version < kInt8PolicySchemaVersion)
    return invalid("layers[%u].weight_q: int8 weights need schema_version %u, found %u", i,
                   kInt8PolicySchemaVersion, version);
  if (l->weight()) return invalid("layers[%u]: both weight and weight_q (a layer has one of them)", i);
  if (l->owner()) return invalid("layers[%u].owner: owner masks are not supported with int8 weights", i);
  const auto* q = l->weight_q();
  if (!q) return invalid("layers[%u].weight_q: missing (weight_scale is given)", i);
  if (static_cast<std::uint64_t>(q->size()) != n)
    return invalid("layers[%u].weight_q: expected %llu numbers, found %u", i,
                   static_cast<unsigned long long>(n), static_cast<unsigned>(q->size()));
  for (flatbuffers::uoffset_t j = 0; j < q->size(); ++j)
    if (q->Get(j) == -128)
      return invalid("layers[%u].weight_q[%u]: -128, outside the symmetric range -127 .. 127", i, j);
  char field[64];
  format_text(field, sizeof field, "layers[%u].weight_scale", i);
  Status s = check_floats(l->weight_scale(), l->out_dim(), field);
  if (!s) return s;
  for (flatbuffers::uoffset_t r = 0; r < l->weight_scale()->size(); ++r)
    if (!(l->weight_scale()->Get(r) >= 0.0f))
      return invalid("layers[%u].weight_scale[%u]: expected a scale >= 0, found %g", i, r,
                     static_cast<double>(l->weight_scale()->Get(r)));
  return Status::success();
}

Status check_masks(const fb::Policy* p, PolicyModel* m) {
  const auto* limits = p->task_owner_limit();
  const bool masked = m->mlp.layers[0].owner != nullptr;
  if (!masked && !limits) return Status::success();
  if (!masked) return invalid("task_owner_limit: given, but the layers carry no owner masks");
  if (!limits) return invalid("task_owner_limit: missing (the layers carry owner masks)");
  if (static_cast<int>(limits->size()) != m->num_tasks)
    return invalid("task_owner_limit: expected %d entries (one per task), found %u", m->num_tasks,
                   static_cast<unsigned>(limits->size()));
  int highest = 0;
  for (flatbuffers::uoffset_t k = 0; k < limits->size(); ++k) {
    if (limits->Get(k) > kEveryOwner)
      return invalid("task_owner_limit[%u]: expected a stage 0 .. %d, found %u", k, kEveryOwner,
                     static_cast<unsigned>(limits->Get(k)));
    highest = std::max(highest, static_cast<int>(limits->Get(k)));
  }
  for (int i = 0; i < m->mlp.num_layers; ++i) {
    const DenseLayerView& l = m->mlp.layers[i];
    const std::uint64_t n = static_cast<std::uint64_t>(l.in) * static_cast<std::uint64_t>(l.out);
    for (std::uint64_t j = 0; j < n; ++j) {
      if (l.owner[j] == kUnownedWeight) {
        if (l.weight[j] != 0.0f)
          return invalid("layers[%d].weight[%llu]: owned by no stage (owner 255) but not 0", i,
                         static_cast<unsigned long long>(j));
      } else if (l.owner[j] > highest) {
        return invalid("layers[%d].owner[%llu]: stage %u, above every task's limit (at most %d)", i,
                       static_cast<unsigned long long>(j), static_cast<unsigned>(l.owner[j]), highest);
      }
    }
  }
  m->task_owner_limit = limits->data();
  return Status::success();
}

}  // namespace

int PolicyModel::task_index(const char* name) const {
  if (!root) return -1;
  for (int i = 0; i < num_tasks; ++i)
    if (same_name(root->tasks()->Get(static_cast<flatbuffers::uoffset_t>(i))->string_view(), name)) return i;
  return -1;
}

const char* PolicyModel::task_name(int i) const {
  if (!root || i < 0 || i >= num_tasks) return "";
  return root->tasks()->Get(static_cast<flatbuffers::uoffset_t>(i))->c_str();
}

const char* PolicyModel::producer() const {
  return root && root->producer() ? root->producer()->c_str() : "";
}

double PolicyModel::trainer_success(int i) const {
  if (!root || !root->provenance() || !root->provenance()->trainer_success()) return -1;
  const auto* v = root->provenance()->trainer_success();
  if (i < 0 || static_cast<flatbuffers::uoffset_t>(i) >= v->size()) return -1;
  return v->Get(static_cast<flatbuffers::uoffset_t>(i));
}

Status load_policy(const void* data, std::size_t size, PolicyModel* out) {
  *out = PolicyModel{};
  if (!data && size > 0) return Status::error(StatusCode::invalid_argument, "no buffer");
  if (size == 0) return invalid("empty file: not a tdgr policy");
  if (reinterpret_cast<std::uintptr_t>(data) % 8 != 0)
    return Status::error(StatusCode::invalid_argument, "the model buffer must be 8-byte aligned");
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  // Size-prefixed: [uint32 size][root offset][identifier]... so a cut anywhere, even in trailing
  // alignment padding, is detected.
  if (size < 12 || !fb::SizePrefixedPolicyBufferHasIdentifier(bytes))
    return invalid("not a tdgr policy (expected file identifier '%s')", fb::PolicyIdentifier());
  if (size >= FLATBUFFERS_MAX_BUFFER_SIZE) return invalid("file too large for a FlatBuffer");
  ChecksumCheck checksum;  // before anything else of the body is read
  if (Status s = check_model_bytes(bytes, size, "policy", &checksum); !s) return s;
  flatbuffers::Verifier verifier(bytes, checksum.payload_size);
  if (!fb::VerifySizePrefixedPolicyBuffer(verifier))
    return invalid("corrupt policy (FlatBuffers verification failed)");
  const fb::Policy* p = fb::GetSizePrefixedPolicy(bytes);
  if (p->schema_version() < kPolicySchemaVersion || p->schema_version() > kInt8PolicySchemaVersion)
    return invalid("schema_version: expected %u .. %u, found %u", kPolicySchemaVersion,
                   kInt8PolicySchemaVersion, p->schema_version());

  PolicyModel m;
  m.root = p;
  m.file_bytes = size;
  m.checksum = checksum;
  const auto* tasks = p->tasks();
  if (tasks->size() > static_cast<flatbuffers::uoffset_t>(kMaxPolicyTasks))
    return invalid("tasks: at most %d, found %u", kMaxPolicyTasks, static_cast<unsigned>(tasks->size()));
  if (tasks->size() == 0) return invalid("tasks: at least one task is needed");
  for (flatbuffers::uoffset_t i = 0; i < tasks->size(); ++i) {
    if (!tasks->Get(i) || tasks->Get(i)->size() == 0) return invalid("tasks[%u]: empty name", i);
    char field[32];
    format_text(field, sizeof field, "tasks[%u]", i);
    if (Status s = check_text(tasks->Get(i), field); !s) return s;
    for (flatbuffers::uoffset_t j = 0; j < i; ++j)  // the loop would silently act for the first one
      if (tasks->Get(j)->string_view() == tasks->Get(i)->string_view())
        return invalid("tasks[%u]: '%s' again (tasks[%u])", i, tasks->Get(i)->c_str(), j);
  }
  if (Status s = check_text(p->producer(), "producer"); !s) return s;
  if (const fb::Provenance* pr = p->provenance()) {
    const struct {
      const flatbuffers::String* text;
      const char* field;
    } texts[] = {{pr->run_dir(), "provenance.run_dir"},
                 {pr->benchmark(), "provenance.benchmark"},
                 {pr->method(), "provenance.method"},
                 {pr->preset(), "provenance.preset"},
                 {pr->stage_name(), "provenance.stage_name"}};
    for (const auto& t : texts)
      if (Status s = check_text(t.text, t.field); !s) return s;
  }
  m.num_tasks = static_cast<int>(tasks->size());
  if (p->obs_dim() < 1 || p->obs_dim() > static_cast<std::uint32_t>(kMaxPolicyDim))
    return invalid("obs_dim: expected 1 .. %d, found %u", kMaxPolicyDim, p->obs_dim());
  if (p->action_dim() < 1 || p->action_dim() > static_cast<std::uint32_t>(kMaxPolicyActionDim))
    return invalid("action_dim: expected 1 .. %d, found %u", kMaxPolicyActionDim, p->action_dim());
  m.obs_dim = static_cast<int>(p->obs_dim());
  m.action_dim = static_cast<int>(p->action_dim());

  const auto* layers = p->layers();
  if (layers->size() < 1 || layers->size() > static_cast<flatbuffers::uoffset_t>(kMaxMlpLayers))
    return invalid("layers: expected 1 .. %d, found %u", kMaxMlpLayers,
                   static_cast<unsigned>(layers->size()));
  m.mlp.num_layers = static_cast<int>(layers->size());
  char field[64];
  for (flatbuffers::uoffset_t i = 0; i < layers->size(); ++i) {
    const fb::DenseLayer* l = layers->Get(i);
    if (!l) return invalid("layers[%u]: missing", i);
    if (l->in_dim() < 1 || l->in_dim() > static_cast<std::uint32_t>(kMaxPolicyDim) || l->out_dim() < 1 ||
        l->out_dim() > static_cast<std::uint32_t>(kMaxPolicyDim))
      return invalid("layers[%u]: dimensions %u x %u out of range 1 .. %d", i, l->out_dim(), l->in_dim(),
                     kMaxPolicyDim);
    if (i > 0 && l->in_dim() != layers->Get(i - 1)->out_dim())
      return invalid("layers[%u].in_dim: expected %u (the previous layer's out_dim), found %u", i,
                     layers->Get(i - 1)->out_dim(), l->in_dim());
    const auto act = l->activation();
    if (act != fb::Activation::none && act != fb::Activation::relu && act != fb::Activation::tanh)
      return invalid("layers[%u].activation: unknown value %d", i, static_cast<int>(act));
    const std::uint64_t n_weights = static_cast<std::uint64_t>(l->in_dim()) * l->out_dim();
    Status s = Status::success();
    if (l->weight_q() || l->weight_scale()) {
      s = check_int8_weights(l, n_weights, i, p->schema_version());
    } else {
      format_text(field, sizeof field, "layers[%u].weight", i);
      s = check_floats(l->weight(), n_weights, field);
    }
    if (!s) return s;
    format_text(field, sizeof field, "layers[%u].bias", i);
    s = check_floats(l->bias(), l->out_dim(), field);
    if (!s) return s;
    if (const auto* owner = l->owner()) {
      if (p->schema_version() < kMaskedPolicySchemaVersion)
        return invalid("layers[%u].owner: an ownership mask needs schema_version %u, found %u", i,
                       kMaskedPolicySchemaVersion, p->schema_version());
      const std::uint64_t n = static_cast<std::uint64_t>(l->in_dim()) * l->out_dim();
      if (owner->size() != n)
        return invalid("layers[%u].owner: expected %llu entries (one per weight), found %u", i,
                       static_cast<unsigned long long>(n), static_cast<unsigned>(owner->size()));
    } else if (i > 0 && layers->Get(0)->owner()) {
      return invalid("layers[%u].owner: missing (layers[0] has one: mask every layer or none)", i);
    }
    DenseLayerView& v = m.mlp.layers[i];
    v.in = static_cast<int>(l->in_dim());
    v.out = static_cast<int>(l->out_dim());
    v.weight = l->weight() ? l->weight()->data() : nullptr;
    v.weight_q = l->weight_q() ? l->weight_q()->data() : nullptr;
    v.weight_scale = l->weight_scale() ? l->weight_scale()->data() : nullptr;
    v.bias = l->bias()->data();
    v.activation = static_cast<Activation>(static_cast<int>(act));
    v.owner = l->owner() ? l->owner()->data() : nullptr;
    m.num_params += static_cast<long long>(v.in) * v.out + v.out;
    // What one forward reads: float32 weights, or int8 weights and a scale a row; and the biases.
    m.weight_bytes += static_cast<std::size_t>(v.in) * v.out * (v.quantized() ? 1 : sizeof(float)) +
                      static_cast<std::size_t>(v.out) * (v.quantized() ? 2 : 1) * sizeof(float);
  }
  const long input_dim = m.mlp.input_dim();
  if (input_dim != m.obs_dim + m.num_tasks)
    return invalid("layers[0].in_dim: expected obs_dim + tasks = %d, found %ld", m.obs_dim + m.num_tasks,
                   input_dim);
  if (m.mlp.output_dim() != m.action_dim)
    return invalid("layers[%d].out_dim: expected action_dim = %d, found %d", m.mlp.num_layers - 1,
                   m.action_dim, m.mlp.output_dim());
  if (p->onehot_offset() > static_cast<std::uint32_t>(input_dim - m.num_tasks) ||
      p->onehot_offset() < static_cast<std::uint32_t>(m.obs_dim))
    return invalid("onehot_offset: expected %d (after the observation), found %u", m.obs_dim,
                   p->onehot_offset());
  m.onehot_offset = static_cast<int>(p->onehot_offset());

  Status s = check_affine(p->input_normalization(), input_dim, "input_normalization");
  if (!s) return s;
  s = check_affine(p->output_normalization(), m.action_dim, "output_normalization");
  if (!s) return s;
  if (p->input_normalization()) {
    m.input_scale = p->input_normalization()->scale()->data();
    m.input_offset = p->input_normalization()->offset()->data();
  }
  if (p->output_normalization()) {
    m.output_scale = p->output_normalization()->scale()->data();
    m.output_offset = p->output_normalization()->offset()->data();
  }
  if ((p->action_low() != nullptr) != (p->action_high() != nullptr))
    return invalid("action_low and action_high: give both or neither");
  if (p->action_low()) {
    s = check_floats(p->action_low(), m.action_dim, "action_low");
    if (s) s = check_floats(p->action_high(), m.action_dim, "action_high");
    if (!s) return s;
    for (int i = 0; i < m.action_dim; ++i) {
      const float lo = p->action_low()->Get(i), hi = p->action_high()->Get(i);
      if (!(lo < hi)) return invalid("action_low[%d] >= action_high[%d]: a clip box needs room", i, i);
      if (!(lo >= -kMaxActionBound && hi <= kMaxActionBound))
        return invalid("action_low[%d] .. action_high[%d]: expected within +-%g, found %g .. %g", i, i,
                       static_cast<double>(kMaxActionBound), static_cast<double>(lo),
                       static_cast<double>(hi));
    }
    m.action_low = p->action_low()->data();
    m.action_high = p->action_high()->data();
  }
  s = check_masks(p, &m);
  if (!s) return s;
  if (const fb::Provenance* pr = p->provenance()) {
    if (const auto* ts = pr->trainer_success()) {
      if (ts->size() != tasks->size())
        return invalid("provenance.trainer_success: expected %d numbers (one per task), found %u",
                       m.num_tasks, static_cast<unsigned>(ts->size()));
      for (flatbuffers::uoffset_t i = 0; i < ts->size(); ++i) {
        const float v = ts->Get(i);
        if (!(v == -1.0f || (v >= 0.0f && v <= 1.0f)))
          return invalid("provenance.trainer_success[%u]: expected a rate in [0, 1] or -1", i);
      }
    }
    if (pr->reset_obs() > 1)
      return invalid("provenance.reset_obs: expected 0 (fresh) or 1 (metaworld), found %u",
                     static_cast<unsigned>(pr->reset_obs()));
    m.reset_obs = pr->reset_obs() == 1 ? ResetObs::metaworld : ResetObs::fresh;
  }
  *out = m;
  return Status::success();
}

}  // namespace tdgr
