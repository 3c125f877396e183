#include "tdgr/unet_layout.hpp"

#include <cstddef>
#include <cstring>

namespace tdgr {

namespace {

// LinearAttention's fixed geometry (trainer/nn/linear_attention.hpp): 4 heads of 32.
constexpr std::uint32_t kAttentionHidden = 4 * 32;
// Widths above this would let rows x cols (at most 3 x 128 x width x 5, or width^2 x 5) pass 2^32.
constexpr std::uint32_t kMaxWidth = 1u << 14;

// A tensor name built from pieces on the stack (the longest, "ups.1.0.diffusion_time_mlp.1.weight", is
// 35 characters; levels are at most 16, so nothing here comes near the bound).
class Name {
 public:
  Name() = default;
  Name(const Name& base, const char* piece) : Name(base) { add(piece); }
  Name(const Name& base, std::uint32_t number, const char* piece) : Name(base) {
    char digits[10];
    int n = 0;
    do digits[n++] = static_cast<char>('0' + number % 10);
    while ((number /= 10) != 0);
    while (n > 0) add_char(digits[--n]);
    add(piece);
  }
  const char* c_str() const { return text_; }

 private:
  void add(const char* piece) {
    while (*piece) add_char(*piece++);
  }
  void add_char(char c) {
    if (length_ + 1 < sizeof text_) text_[length_++] = c;
    text_[length_] = '\0';
  }
  char text_[96] = {};
  std::size_t length_ = 0;
};

// Walks the net in the trainer's parameter order.
class Walker {
 public:
  Walker(const UnetShape& u, UnetTensorVisitor visit, void* context)
      : u_(u), visit_(visit), context_(context) {}

  Status tensor(const Name& name, std::uint32_t rows, std::uint32_t cols) {
    return visit_(UnetTensor{name.c_str(), rows, cols}, context_);
  }
  // A Linear(in -> out) or a 1 x k convolution: weight (out x in * k), bias (1 x out).
  Status affine(const Name& prefix, std::uint32_t rows, std::uint32_t cols, std::uint32_t bias) {
    if (Status s = tensor(Name(prefix, ".weight"), rows, cols); !s) return s;
    return tensor(Name(prefix, ".bias"), 1, bias);
  }
  // sinusoid(dim) -> Linear(dim, 4 dim) -> Mish -> Linear(4 dim, dim), named .1 and .3.
  Status time_mlp(const Name& name) {
    const std::uint32_t e = u_.dim;
    if (Status s = affine(Name(name, ".1"), 4 * e, e, 4 * e); !s) return s;
    return affine(Name(name, ".3"), e, 4 * e, e);
  }
  // Conv1d(k 5) -> GroupNorm(8) -> Mish.
  Status conv_block(const Name& name, std::uint32_t in, std::uint32_t out) {
    if (Status s = affine(Name(name, ".block.0"), out, in * 5, out); !s) return s;
    return affine(Name(name, ".block.2"), 1, out, out);
  }
  Status res_block(const Name& name, std::uint32_t in, std::uint32_t out) {
    if (Status s = conv_block(Name(name, ".blocks.0"), in, out); !s) return s;
    if (Status s = conv_block(Name(name, ".blocks.1"), out, out); !s) return s;
    const char* time = u_.traj_time ? ".diffusion_time_mlp.1" : ".time_mlp.1";
    if (Status s = affine(Name(name, time), out, u_.dim, out); !s) return s;
    if (u_.traj_time)
      if (Status s = affine(Name(name, ".traj_time_mlp.1"), out, u_.dim, out); !s) return s;
    if (in == out) return Status::success();
    return affine(Name(name, ".residual_conv"), out, in, out);
  }
  Status attention(const Name& name, std::uint32_t c) {
    if (!u_.attention) return Status::success();
    if (Status s = tensor(Name(name, ".fn.fn.to_qkv.weight"), 3 * kAttentionHidden, c); !s) return s;
    if (Status s = tensor(Name(name, ".fn.fn.to_out.weight"), c, kAttentionHidden); !s) return s;
    if (Status s = tensor(Name(name, ".fn.fn.to_out.bias"), 1, c); !s) return s;
    if (Status s = tensor(Name(name, ".fn.norm.g"), 1, c); !s) return s;
    return tensor(Name(name, ".fn.norm.b"), 1, c);
  }

  Status walk() {
    const Name root;
    if (Status s = time_mlp(Name(root, u_.traj_time ? "diffusion_time_mlp" : "time_mlp")); !s) return s;
    if (u_.traj_time)
      if (Status s = time_mlp(Name(root, "traj_time_mlp")); !s) return s;
    const std::uint32_t levels = u_.levels;
    const Name downs(root, "downs."), ups(root, "ups.");
    for (std::uint32_t k = 0; k < levels; ++k) {
      const std::uint32_t in = width(k), out = width(k + 1);
      if (Status s = res_block(Name(downs, k, ".0"), in, out); !s) return s;
      if (Status s = res_block(Name(downs, k, ".1"), out, out); !s) return s;
      if (Status s = attention(Name(downs, k, ".2"), out); !s) return s;
      if (k + 1 < levels)  // Conv1d(k 3, stride 2)
        if (Status s = affine(Name(downs, k, ".3.conv"), out, out * 3, out); !s) return s;
    }
    // The ups come before the middle blocks in the state dict (registered first).
    for (std::uint32_t k = levels - 1; k >= 1; --k) {
      const std::uint32_t in = width(k), out = width(k + 1), up = levels - 1 - k;
      if (Status s = res_block(Name(ups, up, ".0"), 2 * out, in); !s) return s;
      if (Status s = res_block(Name(ups, up, ".1"), in, in); !s) return s;
      if (Status s = attention(Name(ups, up, ".2"), in); !s) return s;
      // ConvTranspose1d(k 4): weight (in x out * k)
      if (Status s = affine(Name(ups, up, ".3.conv"), in, in * 4, in); !s) return s;
    }
    const std::uint32_t top = width(levels);
    if (Status s = res_block(Name(root, "mid_block1"), top, top); !s) return s;
    if (Status s = attention(Name(root, "mid_attn"), top); !s) return s;
    if (Status s = res_block(Name(root, "mid_block2"), top, top); !s) return s;
    if (Status s = conv_block(Name(root, "final_conv.0"), u_.dim, u_.dim); !s) return s;
    const std::uint32_t channels = u_.state_channels + u_.cond_channels;
    return affine(Name(root, "final_conv.1"), channels, u_.dim + (u_.input_skip ? channels : 0), channels);
  }

 private:
  // Level k's channels: the input's at 0, dim * mult after.
  std::uint32_t width(std::uint32_t k) const {
    return k == 0 ? u_.state_channels + u_.cond_channels : u_.dim * u_.dim_mults[k - 1];
  }

  const UnetShape& u_;
  UnetTensorVisitor visit_;
  void* context_;
};

}  // namespace

Status check_unet_shape(const UnetShape& u) {
  const auto bad = StatusCode::invalid_model;
  if (u.state_channels < 1 || u.state_channels > kMaxWidth || u.cond_channels > kMaxWidth)
    return Status::error(bad, "unet: state_channels must be 1 .. %u and cond_channels at most %u", kMaxWidth,
                         kMaxWidth);
  if (u.dim < 4 || u.dim % 2 != 0 || u.dim > kMaxWidth)
    return Status::error(bad, "unet.dim: expected an even number in 4 .. %u, found %u", kMaxWidth, u.dim);
  if (u.levels < 1 || u.levels > 16 || !u.dim_mults)
    return Status::error(bad, "unet.dim_mults: expected 1 to 16 levels, found %u", u.levels);
  for (std::uint32_t k = 0; k < u.levels; ++k) {
    const std::uint64_t w = static_cast<std::uint64_t>(u.dim) * u.dim_mults[k];
    if (u.dim_mults[k] < 1 || w > kMaxWidth || w % 8 != 0)
      return Status::error(bad, "unet.dim_mults[%u]: dim x mult must be a positive multiple of 8 up to %u", k,
                           kMaxWidth);
  }
  const std::uint32_t factor = 1u << (u.levels - 1);
  if (u.horizon < 1 || u.horizon % factor != 0)
    return Status::error(bad, "unet.horizon: expected a positive multiple of %u (2^(levels - 1)), found %u",
                         factor, u.horizon);
  return Status::success();
}

Status for_each_unet_tensor(const UnetShape& u, UnetTensorVisitor visit, void* context) {
  return Walker(u, visit, context).walk();
}

bool is_known_unet_layout(const char* name) {
  static const char* const kKnown[] = {"tiny", "small", "small-skip", "quarter", "default", "paper"};
  for (const char* known : kKnown)
    if (std::strcmp(name, known) == 0) return true;
  return false;
}

}  // namespace tdgr
