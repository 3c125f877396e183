#pragma once
// An MLP noise predictor over single states: CRIL's start-state generator (`TimeMLP`, reference §5),
// plus an optional trajectory-timestep input for the toy's t-DGR variant.
//
//   temb  = Linear(time_hidden -> time_dim)(Mish(Linear(time_dim -> time_hidden)(Sinusoid(time_dim)(t))))
//   jemb  = the same construction with its own weights on the trajectory timestep (if traj_time)
//   h     = [x (data_dim) | cond (cond_dim) | temb (time_dim) | jemb (time_dim, if traj_time)]
//   eps   = Linear(-> data_dim)(ReLU(Linear(... ReLU(Linear(h -> hidden[0])) ...)))
//
// Reference sizes: data_dim 39, cond_dim 10, time_dim 32, time_hidden 128, hidden
// 128,256,512,1024,1024,512,256,128. Weights start as PyTorch's defaults (U(+-1/sqrt(fan_in))).
// Implemented for float (training) and double (gradient checks).
#include <memory>
#include <vector>

#include "tdgr/rng.hpp"
#include "trainer/diffusion/denoiser.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/embedding.hpp"
#include "trainer/nn/linear.hpp"

namespace tdgr::diffusion {

struct MlpDenoiserConfig {
  int data_dim = 39;
  int cond_dim = 10;
  int time_dim = 32;
  int time_hidden = 128;
  bool traj_time = false;
  std::vector<int> hidden = {128, 256, 512, 1024, 1024, 512, 256, 128};
};

template <class T>
class MlpDenoiser final : public Denoiser<T> {
 public:
  explicit MlpDenoiser(const MlpDenoiserConfig& cfg);

  void init(Rng& rng);  // all weights, in params() order

  int data_dim() const override { return cfg_.data_dim; }
  int cond_dim() const override { return cfg_.cond_dim; }
  bool uses_traj_time() const override { return cfg_.traj_time; }
  void forward(const DenoiserInput<T>& in, nn::Matrix<T>& eps) override;
  void backward(const nn::Matrix<T>& d_eps) override;
  nn::ParamList<T> params() override;
  std::unique_ptr<Denoiser<T>> clone() const override { return std::make_unique<MlpDenoiser<T>>(*this); }

  const MlpDenoiserConfig& config() const { return cfg_; }
  int input_dim() const { return cfg_.data_dim + cfg_.cond_dim + cfg_.time_dim * (cfg_.traj_time ? 2 : 1); }

 private:
  // Sinusoid -> Linear -> Mish -> Linear, with what its backward needs.
  struct TimeMlp {
    nn::Linear<T> fc1, fc2;
    nn::Matrix<T> sin, pre, act, out, d_out, d_act, d_pre;
    void forward(const nn::SinusoidalPosEmb& emb, const std::vector<double>& t);
    void backward();  // from d_out
  };

  MlpDenoiserConfig cfg_;
  nn::SinusoidalPosEmb emb_;
  TimeMlp time_, traj_;
  std::vector<nn::Linear<T>> layers_;  // hidden layers, then the output layer
  // Forward cache: inputs_[i] feeds layers_[i]; pre_[i] = layers_[i] output before ReLU.
  std::vector<nn::Matrix<T>> inputs_, pre_;
  nn::Matrix<T> d_h_, d_pre_;
};

extern template class MlpDenoiser<float>;
extern template class MlpDenoiser<double>;

}  // namespace tdgr::diffusion
