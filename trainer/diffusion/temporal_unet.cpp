// The temporal U-net (see temporal_unet.hpp). Every block keeps its forward intermediates and its
// input gradient as members, so a training step reuses the same buffers and allocates nothing of its
// own once the batch size is steady. Parameter names follow the reference's state dict (t-DGR's
// unet.py; DGR's single time path is named time_mlp as in methods/dgr/unet.py).
#include "trainer/diffusion/temporal_unet.hpp"

#include <stdexcept>
#include <string>

#include "tdgr/rng.hpp"
#include "trainer/nn/embedding.hpp"
#include "trainer/nn/linear.hpp"
#include "trainer/nn/linear_attention.hpp"

namespace tdgr::diffusion {

using nn::Matrix;

// ------------------------------------------------------------------------------------------ config

TemporalUnetConfig TemporalUnetConfig::paper() {
  TemporalUnetConfig c;
  c.dim = 128;
  c.dim_mults = {1, 2, 4, 8};
  c.attention = true;
  return c;
}

TemporalUnetConfig TemporalUnetConfig::quarter_paper() {
  TemporalUnetConfig c;
  c.dim = 32;
  c.dim_mults = {1, 2, 4, 8};
  c.attention = true;
  return c;
}

TemporalUnetConfig TemporalUnetConfig::small() {
  TemporalUnetConfig c;
  c.dim = 32;
  c.dim_mults = {1, 2, 4};
  c.attention = false;
  return c;
}

void TemporalUnetConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("TemporalUnetConfig: " + what); };
  if (state_channels <= 0 || cond_channels < 0) fail("state_channels must be positive, cond_channels >= 0");
  if (dim < 4 || dim % 2 != 0) fail("dim must be even and >= 4 (sinusoidal embedding)");
  if (dim_mults.empty() || dim_mults.size() > 16) fail("dim_mults must have 1 to 16 levels");
  for (int m : dim_mults)
    if (m <= 0 || (dim * m) % 8 != 0)
      fail("every dim * mult must be a positive multiple of 8 (GroupNorm(8))");
  const int factor = 1 << static_cast<int>(dim_mults.size() - 1);
  if (horizon <= 0 || horizon % factor != 0)
    fail("horizon " + std::to_string(horizon) + " must be a positive multiple of " + std::to_string(factor));
}

long long TemporalUnetConfig::parameter_count() const {
  validate();
  const long long E = dim, paths = traj_time ? 2 : 1;
  long long n = paths * (E * 4 * E + 4 * E + 4 * E * E + E);
  auto res = [&](long long i, long long o) {
    long long c = (i * o * 5 + o + 2 * o) + (o * o * 5 + o + 2 * o) + paths * (E * o + o);
    if (i != o) c += i * o + o;
    return c;
  };
  auto attn = [&](long long c) { return attention ? 2 * c + c * 3 * 128 + 128 * c + c : 0LL; };
  std::vector<long long> dims{in_channels()};
  for (int m : dim_mults) dims.push_back(static_cast<long long>(dim) * m);
  const size_t levels = dim_mults.size();
  for (size_t k = 0; k < levels; ++k) {
    const long long o = dims[k + 1];
    n += res(dims[k], o) + res(o, o) + attn(o);
    if (k + 1 < levels) n += o * o * 3 + o;
  }
  n += 2 * res(dims.back(), dims.back()) + attn(dims.back());
  for (size_t k = levels - 1; k >= 1; --k) {
    const long long i = dims[k], o = dims[k + 1];
    n += res(2 * o, i) + res(i, i) + attn(i) + i * i * 4 + i;
  }
  const long long final_in = E + (input_skip ? in_channels() : 0);
  n += E * E * 5 + E + 2 * E + final_in * in_channels() + in_channels();
  return n;
}

// ------------------------------------------------------------------------------------------ blocks
// Every activation below is CLB: channels x (length * B), column l * B + b.

namespace {

template <class T>
void append(nn::ParamList<T>& to, const nn::ParamList<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Y(c, l * B + b) += E(c, b): a per-sample, per-channel embedding (E: channels x B) over the length.
template <class T>
void add_over_length(Matrix<T>& Y, const Matrix<T>& E) {
  const Eigen::Index B = E.cols(), L = Y.cols() / B;
  for (Eigen::Index c = 0; c < Y.rows(); ++c)
    Eigen::Map<Matrix<T>>(Y.row(c).data(), L, B).rowwise() += E.row(c);
}

// The adjoint: dE(c, b) = sum_l dY(c, l * B + b).
template <class T>
void sum_over_length(const Matrix<T>& dY, Eigen::Index B, Matrix<T>& dE) {
  const Eigen::Index L = dY.cols() / B;
  nn::ensure_shape(dE, dY.rows(), B);
  for (Eigen::Index c = 0; c < dY.rows(); ++c)
    dE.row(c) = Eigen::Map<const Matrix<T>>(dY.row(c).data(), L, B).colwise().sum();
}

// One Mish -> Linear(emb -> C) projection of a time embedding, kept transposed: E = W M + b (C x B) from
// M = Mish(embedding)^T (emb x B). Parameters are an nn::Linear's (weight C x emb, bias 1 x C).
template <class T>
struct Projection {
  nn::Linear<T> lin;
  Matrix<T> e, de;

  Projection() = default;
  Projection(int emb, int out, const std::string& name) : lin(emb, out, name) {}
  void init(Rng& rng) { lin.init(rng); }
  const Matrix<T>& forward(const Matrix<T>& M) {
    nn::ensure_shape(e, lin.out(), M.cols());
    nn::product_into(e, lin.weight.value, M, nn::Accumulate::No);
    e.colwise() += lin.bias.value.row(0).transpose();
    return e;
  }
  // dY: the gradient of the activation E was added to; accumulates dM (emb x B).
  void backward(const Matrix<T>& M, const Matrix<T>& dY, Matrix<T>& dM) {
    sum_over_length(dY, M.cols(), de);
    nn::product_into(lin.weight.grad, de, M.transpose(), nn::Accumulate::Yes);
    lin.bias.grad.row(0) += de.rowwise().sum().transpose();
    nn::product_into(dM, lin.weight.value.transpose(), de, nn::Accumulate::Yes);
  }
  nn::ParamList<T> params() { return lin.params(); }
};

// Diffuser's Conv1dBlock: Conv1d(k, padding k/2) -> GroupNorm(8) -> Mish.
template <class T>
struct ConvBlock {
  unet_detail::Conv1d<T> conv;
  unet_detail::GroupNorm<T> gn;
  Matrix<T> a, g, y;  // conv output, norm output, block output
  Matrix<T> dg, da, dx;
  const Matrix<T>* x = nullptr;

  ConvBlock(int in, int out, int k, const std::string& name)
      : conv(in, out, k, name + ".block.0", 1, k / 2), gn(8, out, name + ".block.2") {}

  void init(Rng& rng) {
    conv.init(rng);
    gn.init(rng);
  }
  void forward(const Matrix<T>& in, Eigen::Index B) {
    x = &in;
    conv.forward(in, B, a);
    gn.forward(a, B, g);
    unet_detail::mish_forward(g, y);
  }
  // dy: the gradient of y. Mish's backward reads only g, so callers may add to y in place after
  // forward. Writes dx when need_dx.
  void backward(const Matrix<T>& dy, bool need_dx) {
    unet_detail::mish_backward(g, dy, dg);
    gn.backward(a, dg, &da);
    conv.backward(*x, da, need_dx ? &dx : nullptr);
  }
  nn::ParamList<T> params() {
    nn::ParamList<T> p = conv.params();
    append(p, gn.params());
    return p;
  }
};

// ResidualTemporalBlock: out = B2(B1(x) + P_t(mish(t_emb))) [+ P_j(mish(j_emb))] + skip(x).
// Mish of the embeddings is computed once per net (TimeMlp::mt) and shared by all blocks. The sums are
// done in place in the conv blocks' outputs, so the block output is b2.y and the input gradient b1.dx.
template <class T>
struct ResBlock {
  bool traj = false, has_skip = false;
  ConvBlock<T> b1, b2;
  Projection<T> tproj, jproj;
  unet_detail::Conv1d<T> skip;
  Matrix<T> skip_y, dskip_x;
  const Matrix<T>* x = nullptr;
  const Matrix<T>* mt = nullptr;  // the embeddings of the last forward
  const Matrix<T>* mj = nullptr;

  ResBlock(int in_ch, int out_ch, int emb, bool traj_time, const std::string& name)
      : traj(traj_time),
        has_skip(in_ch != out_ch),
        b1(in_ch, out_ch, 5, name + ".blocks.0"),
        b2(out_ch, out_ch, 5, name + ".blocks.1"),
        tproj(emb, out_ch, name + (traj_time ? ".diffusion_time_mlp.1" : ".time_mlp.1")) {
    if (traj) jproj = Projection<T>(emb, out_ch, name + ".traj_time_mlp.1");
    if (has_skip) skip = unet_detail::Conv1d<T>(in_ch, out_ch, 1, name + ".residual_conv");
  }

  void init(Rng& rng) {
    b1.init(rng);
    b2.init(rng);
    tproj.init(rng);
    if (traj) jproj.init(rng);
    if (has_skip) skip.init(rng);
  }
  const Matrix<T>& y() const { return b2.y; }
  const Matrix<T>& dx() const { return b1.dx; }  // after backward(..., need_dx = true)

  void forward(const Matrix<T>& xin, Eigen::Index B, const Matrix<T>& mte, const Matrix<T>* mje) {
    x = &xin;
    mt = &mte;
    mj = mje;
    b1.forward(xin, B);
    add_over_length(b1.y, tproj.forward(mte));
    b2.forward(b1.y, B);
    if (traj) add_over_length(b2.y, jproj.forward(*mje));
    if (has_skip) {
      skip.forward(xin, B, skip_y);
      b2.y += skip_y;
    } else {
      b2.y += xin;
    }
  }

  // Accumulates the parameter gradients and the embeddings' gradients (dmt, dmj).
  void backward(const Matrix<T>& dy, Matrix<T>& dmt, Matrix<T>* dmj, bool need_dx) {
    if (traj) jproj.backward(*mj, dy, *dmj);
    b2.backward(dy, true);
    tproj.backward(*mt, b2.dx, dmt);
    b1.backward(b2.dx, need_dx);
    if (has_skip) {
      skip.backward(*x, dy, need_dx ? &dskip_x : nullptr);
      if (need_dx) b1.dx += dskip_x;
    } else if (need_dx) {
      b1.dx += dy;
    }
  }

  nn::ParamList<T> params() {
    nn::ParamList<T> p = b1.params();
    append(p, b2.params());
    append(p, tproj.params());
    if (traj) append(p, jproj.params());
    if (has_skip) append(p, skip.params());
    return p;
  }
};

// sinusoid(dim) -> Linear(dim, 4 dim) -> Mish -> Linear(4 dim, dim), on batch x features; mt is
// Mish(embedding) transposed (dim x B), the shared input of every block's projection, and dmt its
// accumulated gradient.
template <class T>
struct TimeMlp {
  nn::SinusoidalPosEmb emb;
  nn::Linear<T> l1, l2;
  Matrix<T> s, h, hm, e, me, mt;
  Matrix<T> dmt, dme, de, dhm, dh;

  TimeMlp(int dim, const std::string& name)
      : emb(dim), l1(dim, 4 * dim, name + ".1"), l2(4 * dim, dim, name + ".3") {}

  void init(Rng& rng) {
    l1.init(rng);
    l2.init(rng);
  }
  void forward(const std::vector<double>& t) {
    emb.forward(t, s);
    l1.forward(s, h);
    unet_detail::mish_forward(h, hm);
    l2.forward(hm, e);
    unet_detail::mish_forward(e, me);
    nn::ensure_shape(mt, me.cols(), me.rows());
    mt = me.transpose();
  }
  void begin_backward() { dmt.setZero(mt.rows(), mt.cols()); }
  void backward() {
    nn::ensure_shape(dme, me.rows(), me.cols());
    dme = dmt.transpose();
    unet_detail::mish_backward(e, dme, de);
    l2.backward(hm, de, &dhm);
    unet_detail::mish_backward(h, dhm, dh);
    l1.backward(s, dh, nullptr);
  }
  nn::ParamList<T> params() {
    nn::ParamList<T> p = l1.params();
    append(p, l2.params());
    return p;
  }
};

// Optional residual attention: identity when disabled.
template <class T>
struct MaybeAttention {
  bool on = false;
  nn::LinearAttention<T> attn;
  Matrix<T> y, dx;
  const Matrix<T>* x = nullptr;

  MaybeAttention(bool enabled, int channels, const std::string& name) : on(enabled) {
    if (on) attn = nn::LinearAttention<T>(channels, name);
  }
  void init(Rng& rng) {
    if (on) attn.init(rng);
  }
  const Matrix<T>& forward(const Matrix<T>& in, Eigen::Index B) {
    x = &in;
    if (!on) return in;
    attn.forward_clb(in, B, y);
    return y;
  }
  const Matrix<T>& output() const { return on ? y : *x; }
  const Matrix<T>& backward(const Matrix<T>& dy) {
    if (!on) return dy;
    attn.backward_clb(dy, &dx);
    return dx;
  }
  nn::ParamList<T> params() { return on ? attn.params() : nn::ParamList<T>{}; }
};

// [A; S]: the channel concatenation of two CLB activations, and its split.
template <class T>
void concat_rows(const Matrix<T>& a, const Matrix<T>& b, Matrix<T>& y) {
  nn::ensure_shape(y, a.rows() + b.rows(), a.cols());
  y.topRows(a.rows()) = a;
  y.bottomRows(b.rows()) = b;
}

}  // namespace

// ------------------------------------------------------------------------------------------ network

template <class T>
struct TemporalUnet<T>::Net {
  struct Down {
    ResBlock<T> r1, r2;
    MaybeAttention<T> attn;
    bool has_down;
    unet_detail::Conv1d<T> down;
    Matrix<T> down_y, dh;

    Down(int i, int o, int emb, bool traj, bool attention, bool last, const std::string& name)
        : r1(i, o, emb, traj, name + ".0"),
          r2(o, o, emb, traj, name + ".1"),
          attn(attention, o, name + ".2"),
          has_down(!last) {
      if (has_down) down = unet_detail::Conv1d<T>(o, o, 3, name + ".3.conv", 2, 1);
    }
    const Matrix<T>& h() const { return attn.output(); }
    const Matrix<T>& out() const { return has_down ? down_y : h(); }
  };
  struct Up {
    ResBlock<T> r1, r2;
    MaybeAttention<T> attn;
    unet_detail::ConvTranspose1d<T> up;
    Matrix<T> cat, up_y, dh, dx, dskip;

    Up(int i, int o, int emb, bool traj, bool attention, const std::string& name)
        : r1(2 * o, i, emb, traj, name + ".0"),
          r2(i, i, emb, traj, name + ".1"),
          attn(attention, i, name + ".2"),
          up(i, i, 4, name + ".3.conv", 2, 1) {}
  };

  TemporalUnetConfig cfg;
  TimeMlp<T> tmlp, jmlp;
  std::vector<Down> downs;
  ResBlock<T> mid1;
  MaybeAttention<T> mid_attn;
  ResBlock<T> mid2;
  std::vector<Up> ups;
  ConvBlock<T> final_block;
  unet_detail::Conv1d<T> final_conv;
  Matrix<T> in, out, dout, dfinal, fcat, dfcat;
  Eigen::Index batch = -1;

  explicit Net(const TemporalUnetConfig& c)
      : cfg(c),
        tmlp(c.dim, c.traj_time ? "diffusion_time_mlp" : "time_mlp"),
        jmlp(c.dim, "traj_time_mlp"),
        mid1(top(c), top(c), c.dim, c.traj_time, "mid_block1"),
        mid_attn(c.attention, top(c), "mid_attn"),
        mid2(top(c), top(c), c.dim, c.traj_time, "mid_block2"),
        final_block(c.dim, c.dim, 5, "final_conv.0"),
        final_conv(c.dim + (c.input_skip ? c.in_channels() : 0), c.in_channels(), 1, "final_conv.1") {
    const std::vector<int> dims = channel_dims(c);
    const size_t levels = c.dim_mults.size();
    downs.reserve(levels);
    for (size_t k = 0; k < levels; ++k)
      downs.emplace_back(dims[k], dims[k + 1], c.dim, c.traj_time, c.attention, k + 1 == levels,
                         "downs." + std::to_string(k));
    ups.reserve(levels - 1);
    for (size_t k = levels - 1; k >= 1; --k)
      ups.emplace_back(dims[k], dims[k + 1], c.dim, c.traj_time, c.attention,
                       "ups." + std::to_string(levels - 1 - k));
  }

  static int top(const TemporalUnetConfig& c) { return c.dim * c.dim_mults.back(); }
  static std::vector<int> channel_dims(const TemporalUnetConfig& c) {
    std::vector<int> d{c.in_channels()};
    for (int m : c.dim_mults) d.push_back(c.dim * m);
    return d;
  }

  // Initialised in the reference's construction order: time MLPs, downs, middle, ups, final.
  void init(Rng& rng) {
    tmlp.init(rng);
    if (cfg.traj_time) jmlp.init(rng);
    for (Down& d : downs) {
      d.r1.init(rng);
      d.r2.init(rng);
      d.attn.init(rng);
      if (d.has_down) d.down.init(rng);
    }
    mid1.init(rng);
    mid_attn.init(rng);
    mid2.init(rng);
    for (Up& u : ups) {
      u.r1.init(rng);
      u.r2.init(rng);
      u.attn.init(rng);
      u.up.init(rng);
    }
    final_block.init(rng);
    final_conv.init(rng);
  }

  // The reference's state-dict order: the time MLPs, downs, ups (registered before the middle blocks),
  // middle, final.
  nn::ParamList<T> params() {
    nn::ParamList<T> p = tmlp.params();
    if (cfg.traj_time) append(p, jmlp.params());
    for (Down& d : downs) {
      append(p, d.r1.params());
      append(p, d.r2.params());
      append(p, d.attn.params());
      if (d.has_down) append(p, d.down.params());
    }
    for (Up& u : ups) {
      append(p, u.r1.params());
      append(p, u.r2.params());
      append(p, u.attn.params());
      append(p, u.up.params());
    }
    append(p, mid1.params());
    append(p, mid_attn.params());
    append(p, mid2.params());
    append(p, final_block.params());
    append(p, final_conv.params());
    return p;
  }

  void forward(const DenoiserInput<T>& input, Matrix<T>& eps) {
    const int H = cfg.horizon, S = cfg.state_channels, C = cfg.cond_channels;
    if (!input.x || !input.t) throw std::invalid_argument("TemporalUnet: x and t are required");
    const Matrix<T>& x = *input.x;
    const Eigen::Index B = x.rows();
    if (B == 0) throw std::invalid_argument("TemporalUnet: empty batch");
    if (x.cols() != static_cast<Eigen::Index>(S) * H)
      throw std::invalid_argument("TemporalUnet: x has " + std::to_string(x.cols()) + " columns, expected " +
                                  std::to_string(S * H));
    if (static_cast<Eigen::Index>(input.t->size()) != B)
      throw std::invalid_argument("TemporalUnet: t size != batch");
    if (cfg.traj_time && (!input.traj_t || static_cast<Eigen::Index>(input.traj_t->size()) != B))
      throw std::invalid_argument("TemporalUnet: traj_t (one per sample) is required with traj_time");
    if (C > 0 && (!input.cond || input.cond->rows() != B || input.cond->cols() != C))
      throw std::invalid_argument("TemporalUnet: cond must be batch x " + std::to_string(C));
    batch = B;

    // [x; cond broadcast over the window] in CLB: the state rows are x transposed.
    nn::ensure_shape(in, S + C, static_cast<Eigen::Index>(H) * B);
    Eigen::Map<Matrix<T>>(in.data(), static_cast<Eigen::Index>(S) * H, B) = x.transpose();
    for (int c = 0; c < C; ++c)
      Eigen::Map<Matrix<T>>(in.row(S + c).data(), H, B).rowwise() = input.cond->col(c).transpose();

    tmlp.forward(*input.t);
    const Matrix<T>* mj = nullptr;
    if (cfg.traj_time) {
      jmlp.forward(*input.traj_t);
      mj = &jmlp.mt;
    }
    const Matrix<T>& mt = tmlp.mt;

    const Matrix<T>* cur = &in;
    for (Down& d : downs) {
      d.r1.forward(*cur, B, mt, mj);
      d.r2.forward(d.r1.y(), B, mt, mj);
      const Matrix<T>& h = d.attn.forward(d.r2.y(), B);
      if (d.has_down) d.down.forward(h, B, d.down_y);
      cur = &d.out();
    }
    mid1.forward(*cur, B, mt, mj);
    mid2.forward(mid_attn.forward(mid1.y(), B), B, mt, mj);
    cur = &mid2.y();
    const size_t levels = downs.size();
    for (size_t u = 0; u < ups.size(); ++u) {
      Up& up = ups[u];
      concat_rows(*cur, downs[levels - 1 - u].h(), up.cat);
      up.r1.forward(up.cat, B, mt, mj);
      up.r2.forward(up.r1.y(), B, mt, mj);
      up.up.forward(up.attn.forward(up.r2.y(), B), B, up.up_y);
      cur = &up.up_y;
    }
    final_block.forward(*cur, B);
    if (cfg.input_skip) {
      concat_rows(final_block.y, in, fcat);
      final_conv.forward(fcat, B, out);
    } else {
      final_conv.forward(final_block.y, B, out);
    }
    nn::ensure_shape(eps, B, static_cast<Eigen::Index>(S) * H);
    eps = Eigen::Map<const Matrix<T>>(out.data(), static_cast<Eigen::Index>(S) * H, B).transpose();
  }

  void backward(const Matrix<T>& d_eps) {
    const int H = cfg.horizon, S = cfg.state_channels;
    if (batch < 0) throw std::logic_error("TemporalUnet: backward() before forward()");
    if (d_eps.rows() != batch || d_eps.cols() != static_cast<Eigen::Index>(S) * H)
      throw std::invalid_argument("TemporalUnet: d_eps shape does not match the last forward");
    nn::ensure_shape(dout, out.rows(), out.cols());
    Eigen::Map<Matrix<T>>(dout.data(), static_cast<Eigen::Index>(S) * H, batch) = d_eps.transpose();
    dout.bottomRows(out.rows() - S).setZero();

    tmlp.begin_backward();
    if (cfg.traj_time) jmlp.begin_backward();
    Matrix<T>& dmt = tmlp.dmt;
    Matrix<T>* dmj = cfg.traj_time ? &jmlp.dmt : nullptr;

    if (cfg.input_skip) {
      final_conv.backward(fcat, dout, &dfcat);
      nn::ensure_shape(dfinal, final_block.y.rows(), dfcat.cols());
      dfinal = dfcat.topRows(final_block.y.rows());
    } else {
      final_conv.backward(final_block.y, dout, &dfinal);
    }
    final_block.backward(dfinal, true);
    const Matrix<T>* g = &final_block.dx;
    const size_t levels = downs.size();
    for (size_t u = ups.size(); u-- > 0;) {
      Up& up = ups[u];
      up.up.backward(up.attn.output(), *g, &up.dh);
      up.r2.backward(up.attn.backward(up.dh), dmt, dmj, true);
      up.r1.backward(up.r2.dx(), dmt, dmj, true);
      const Eigen::Index skip_rows = downs[levels - 1 - u].h().rows();
      const Matrix<T>& dcat = up.r1.dx();
      nn::ensure_shape(up.dx, dcat.rows() - skip_rows, dcat.cols());
      nn::ensure_shape(up.dskip, skip_rows, dcat.cols());
      up.dx = dcat.topRows(dcat.rows() - skip_rows);
      up.dskip = dcat.bottomRows(skip_rows);
      g = &up.dx;
    }
    mid2.backward(*g, dmt, dmj, true);
    mid1.backward(mid_attn.backward(mid2.dx()), dmt, dmj, true);
    g = &mid1.dx();
    for (size_t k = levels; k-- > 0;) {
      Down& d = downs[k];
      const Matrix<T>* dskip = k >= 1 ? &ups[levels - 1 - k].dskip : nullptr;
      if (d.has_down) {
        d.down.backward(d.h(), *g, &d.dh);
        if (dskip) d.dh += *dskip;
        g = &d.dh;
      } else if (dskip) {
        nn::ensure_shape(d.dh, g->rows(), g->cols());
        d.dh = *g + *dskip;
        g = &d.dh;
      }
      d.r2.backward(d.attn.backward(*g), dmt, dmj, true);
      d.r1.backward(d.r2.dx(), dmt, dmj, k > 0);
      g = &d.r1.dx();
    }
    tmlp.backward();
    if (cfg.traj_time) jmlp.backward();
  }
};

// ------------------------------------------------------------------------------------------ wrapper

template <class T>
TemporalUnet<T>::TemporalUnet(const TemporalUnetConfig& cfg, std::uint64_t seed) : cfg_(cfg) {
  cfg_.validate();
  net_ = std::make_unique<Net>(cfg_);
  Rng rng(seed);
  net_->init(rng);
}

template <class T>
TemporalUnet<T>::~TemporalUnet() = default;

template <class T>
void TemporalUnet<T>::init(Rng& rng) {
  net_->init(rng);
}

template <class T>
void TemporalUnet<T>::forward(const DenoiserInput<T>& in, Matrix<T>& eps) {
  net_->forward(in, eps);
}

template <class T>
void TemporalUnet<T>::backward(const Matrix<T>& d_eps) {
  net_->backward(d_eps);
}

template <class T>
nn::ParamList<T> TemporalUnet<T>::params() {
  return net_->params();
}

template <class T>
long long TemporalUnet<T>::num_params() const {
  return nn::count_params(net_->params());
}

template <class T>
std::unique_ptr<Denoiser<T>> TemporalUnet<T>::clone() const {
  auto copy = std::make_unique<TemporalUnet<T>>(cfg_, 0);
  const nn::ParamList<T> src = net_->params(), dst = copy->net_->params();
  for (size_t i = 0; i < src.size(); ++i) {
    dst[i]->value = src[i]->value;
    dst[i]->grad = src[i]->grad;
  }
  return copy;
}

template class TemporalUnet<float>;
template class TemporalUnet<double>;

}  // namespace tdgr::diffusion
