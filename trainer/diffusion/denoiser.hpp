#pragma once
// The interface between a diffusion process and the network that predicts the noise. Implementations:
// the temporal U-net over windows of states (t-DGR, DGR) and an MLP over single states (CRIL's
// start-state generator, the toy). Templates on the scalar: float to train, double for gradient checks.
#include <memory>
#include <vector>

#include "trainer/nn/param.hpp"

namespace tdgr::diffusion {

template <class T>
struct DenoiserInput {
  const nn::Matrix<T>* x = nullptr;             // B x data_dim noisy samples (windows: channel-major C*H)
  const std::vector<double>* t = nullptr;       // B diffusion steps, 0..T-1
  const std::vector<double>* traj_t = nullptr;  // B trajectory timesteps; nullptr when not conditioned
  const nn::Matrix<T>* cond = nullptr;          // B x cond_dim clean conditioning (task one-hot); may be null
};

template <class T>
class Denoiser {
 public:
  virtual ~Denoiser() = default;
  virtual int data_dim() const = 0;
  virtual int cond_dim() const = 0;
  virtual bool uses_traj_time() const = 0;
  // Predicts epsilon (B x data_dim) and keeps what backward() needs.
  virtual void forward(const DenoiserInput<T>& in, nn::Matrix<T>& eps) = 0;
  // Accumulates parameter gradients from d(loss)/d(eps) of the last forward().
  virtual void backward(const nn::Matrix<T>& d_eps) = 0;
  virtual nn::ParamList<T> params() = 0;
  // A deep copy (weights and configuration) with its own buffers, e.g. one per sampling thread.
  virtual std::unique_ptr<Denoiser<T>> clone() const = 0;
};

}  // namespace tdgr::diffusion
