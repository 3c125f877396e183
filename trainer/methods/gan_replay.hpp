#pragma once
// The GAN variants of the replay methods (--generator gan): t-DGR's and DGR's replay of single states
// (gan_replay.cpp), and the generator settings every GAN variant shares.
#include <memory>

#include "trainer/gan/wgan_gp.hpp"
#include "trainer/methods/method.hpp"

namespace tdgr {

// The reference's GAN (wgan_gp.hpp's defaults) with the run's generator batch size.
gan::GanConfig gan_config(const RunConfig& cfg, bool time_conditioned);

// t-DGR (time_conditioned) or DGR with a GAN generator.
std::unique_ptr<Method> make_gan_replay(const RunConfig& cfg, bool time_conditioned);

}  // namespace tdgr
