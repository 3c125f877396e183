// The generator's thread team: every part runs once, on the worker the split names, failures reach the
// caller, the active count may change under it; products and element-wise passes split over it are
// bit-identical to the unsplit ones (the premise of nn/team_product.hpp, checked on this build's vector
// width); and a U-net trained on a team of 1, 2 or 3 ends with the same weights, bit for bit.
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include <doctest/doctest.h>

#include "tdgr/rng.hpp"
#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/gradcheck.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/team_product.hpp"
#include "trainer/thread_team.hpp"

using namespace tdgr;
using tdgr::test::random_matrix;

namespace {

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * static_cast<size_t>(a.size())) == 0;
}

const nn::TeamTuning kSplitEverything{0, 0, 0};

}  // namespace

TEST_CASE("thread team: every part runs once, part p on worker p mod active") {
  ThreadTeam team(3);
  CHECK(team.size() == 3);
  for (int active = 1; active <= 3; ++active) {
    team.set_active(active);
    for (int parts : {1, 2, 3, 7, 100}) {
      std::vector<std::atomic<int>> runs(static_cast<size_t>(parts));
      std::vector<std::thread::id> by(static_cast<size_t>(parts));
      team.run(parts, [&](int p) {
        runs[static_cast<size_t>(p)].fetch_add(1);
        by[static_cast<size_t>(p)] = std::this_thread::get_id();
      });
      for (int p = 0; p < parts; ++p) CHECK(runs[static_cast<size_t>(p)].load() == 1);
      const int n = std::min(active, parts);
      for (int p = 0; p < parts; ++p) {
        CHECK((by[static_cast<size_t>(p)] == std::this_thread::get_id()) == (p % n == 0));
        if (p >= n) CHECK(by[static_cast<size_t>(p)] == by[static_cast<size_t>(p % n)]);
      }
    }
  }
  team.set_active(0);
  CHECK(team.active() == 1);
  team.set_active(99);
  CHECK(team.active() == 3);
}

TEST_CASE("thread team: the lowest worker's exception reaches the caller and the team goes on") {
  ThreadTeam team(3);
  auto fail_on = [&](int bad) {
    team.run(6, [&](int p) {
      if (p % 3 >= bad) throw std::runtime_error("part " + std::to_string(p));
    });
  };
  CHECK_THROWS_WITH(fail_on(1), "part 1");  // workers 1 and 2 both throw: worker 1's
  CHECK_THROWS_WITH(fail_on(0), "part 0");
  std::atomic<int> sum{0};
  team.run(10, [&](int p) { sum += p; });
  CHECK(sum.load() == 45);
}

TEST_CASE("thread team: the active count may change from another thread between sections") {
  ThreadTeam team(2);
  std::atomic<bool> done{false};
  std::thread toggler([&] {
    for (int i = 0; !done.load(); ++i) {
      team.set_active(1 + i % 2);
      std::this_thread::yield();
    }
  });
  long long total = 0;
  for (int s = 0; s < 3000; ++s) {
    std::atomic<int> count{0};
    team.run(5, [&](int) { count.fetch_add(1); });
    total += count.load();
  }
  done = true;
  toggler.join();
  CHECK(total == 3000 * 5);
}

TEST_CASE_TEMPLATE("team product: bit-identical to the plain product, split by columns or rows", T, float,
                   double) {
  const nn::ScopedTeamTuning tuning(kSplitEverything);
  ThreadTeam team(3);
  Rng rng(5);
  // The U-net's shapes (channels 8..1024, depth up to channels x 5 taps, columns = length x batch) and
  // ragged ones.
  const int ms[] = {8, 16, 32, 49, 64, 128, 200};
  const int ks[] = {8, 49, 160, 640};
  const int ns[] = {16, 64, 96, 128, 200, 512};
  long long checked = 0;
  for (int m : ms)
    for (int k : ks)
      for (int n : ns) {
        const nn::Matrix<T> A = random_matrix<T>(m, k, rng), B = random_matrix<T>(k, n, rng);
        const nn::Matrix<T> At = A.transpose(), Bt = B.transpose();
        const nn::Matrix<T> C0 = random_matrix<T>(m, n, rng);
        nn::Matrix<T> plain_set(m, n), plain_add = C0, plain_tt = C0;
        plain_set.noalias() = A * B;
        plain_add.noalias() += A * B;
        plain_tt.noalias() += At.transpose() * Bt.transpose();
        for (int active : {2, 3}) {
          team.set_active(active);
          nn::Matrix<T> set(m, n), add = C0, tt = C0, block = nn::Matrix<T>::Zero(m + 3, n + 50);
          nn::team_product(&team, set, A, B, nn::Accumulate::No);
          nn::team_product(&team, add, A, B, nn::Accumulate::Yes);
          nn::team_product(&team, tt, At.transpose(), Bt.transpose(), nn::Accumulate::Yes);
          nn::team_product(&team, block.block(1, 50, m, n), A, B, nn::Accumulate::No);
          CHECK(same_bits(set, plain_set));
          CHECK(same_bits(add, plain_add));
          CHECK(same_bits(tt, plain_tt));
          CHECK(same_bits(nn::Matrix<T>(block.block(1, 50, m, n)), plain_set));
          ++checked;
        }
      }
  CHECK(checked == 7 * 4 * 6 * 2);
  CHECK(team.shared_sections() > checked);  // the products were in fact split
}

TEST_CASE("team product: the default tuning keeps small products whole") {
  ThreadTeam team(2);
  Rng rng(6);
  const nn::Matrix<float> A = random_matrix<float>(32, 32, rng), B = random_matrix<float>(32, 480, rng);
  nn::Matrix<float> C(32, 480);
  nn::team_product(&team, C, A, B, nn::Accumulate::No);
  CHECK(team.shared_sections() == 0);
  const nn::Matrix<float> W = random_matrix<float>(256, 640, rng), X = random_matrix<float>(640, 128, rng);
  nn::Matrix<float> Y(256, 128);
  nn::team_product(&team, Y, W, X, nn::Accumulate::No);
  CHECK(team.shared_sections() == 1);
}

namespace {
// A small U-net's layout (horizon 8, 5 state channels, 3 condition channels, width 16 x 1,2) and a fixed
// training batch of B windows for it: one-hot conditions by row, trajectory times 3 apart.
struct SmallUnetBatch {
  diffusion::TemporalUnetConfig cfg;
  diffusion::MatF x, cond;
  std::vector<double> traj;
  SmallUnetBatch(int B, bool attention) {
    cfg.horizon = 8;
    cfg.state_channels = 5;
    cfg.cond_channels = 3;
    cfg.dim = 16;
    cfg.dim_mults = {1, 2};
    cfg.attention = attention;
    Rng data_rng(7);
    x = random_matrix<float>(B, cfg.state_channels * cfg.horizon, data_rng);
    cond = diffusion::MatF::Zero(B, cfg.cond_channels);
    traj.resize(static_cast<size_t>(B));
    for (int b = 0; b < B; ++b) {
      cond(b, b % cfg.cond_channels) = 1;
      traj[static_cast<size_t>(b)] = b * 3;
    }
  }
};
}  // namespace

TEST_CASE("team: a U-net trained on 1, 2 or 3 threads ends with the same weights, bit for bit") {
  const nn::ScopedTeamTuning tuning(kSplitEverything);
  // 8 x 16 = 128 columns at the top level: split by columns there, by rows below
  SmallUnetBatch batch(16, true);
  const diffusion::TemporalUnetConfig& cfg = batch.cfg;
  const diffusion::MatF &x = batch.x, &cond = batch.cond;
  const std::vector<double>& traj = batch.traj;
  diffusion::DiffusionConfig dc;
  dc.timesteps = 50;
  std::vector<nn::Matrix<float>> reference;
  for (int threads : {1, 2, 3}) {
    diffusion::TemporalUnet<float> net(cfg, 11);
    nn::Adam<float> adam(net.params(), nn::AdamConfig{1e-3});
    diffusion::GaussianDiffusion diffusion(dc);
    Rng rng(12);
    ThreadTeam team(threads);
    const TeamScope scope(&team);
    for (int step = 0; step < 3; ++step) diffusion.train_step(net, adam, x, &cond, &traj, rng);
    if (threads > 1) CHECK(team.shared_sections() > 100);
    const nn::ParamList<float> params = net.params();
    if (reference.empty()) {
      for (const nn::Param<float>* p : params) reference.push_back(p->value);
      continue;
    }
    REQUIRE(params.size() == reference.size());
    bool identical = true;
    for (size_t i = 0; i < params.size(); ++i)
      identical = identical && same_bits(params[i]->value, reference[i]);
    CHECK(identical);
  }
}

namespace {
struct ShardedRun {
  std::vector<nn::Matrix<float>> weights, grads;  // after the last step; grads: its summed gradient
  float first_loss = 0;
};

// A small U-net trained 3 steps on a fixed batch of 12, by train_step_sharded with `shards` shards on a
// team of `threads` (0: no team), or by train_step (shards 0).
ShardedRun train_small_unet(int shards, int threads, long long* shared_sections = nullptr) {
  SmallUnetBatch batch(12, false);
  const diffusion::TemporalUnetConfig& cfg = batch.cfg;
  const diffusion::MatF &x = batch.x, &cond = batch.cond;
  const std::vector<double>& traj = batch.traj;
  diffusion::DiffusionConfig dc;
  dc.timesteps = 50;
  diffusion::TemporalUnet<float> net(cfg, 11);
  nn::Adam<float> adam(net.params(), nn::AdamConfig{1e-3});
  diffusion::GaussianDiffusion diffusion(dc);
  Rng rng(12);
  std::unique_ptr<ThreadTeam> team = threads > 0 ? std::make_unique<ThreadTeam>(threads) : nullptr;
  std::vector<diffusion::ShardReplica> replicas;
  for (int s = 1; s < shards; ++s) replicas.emplace_back(net);
  ShardedRun run;
  for (int step = 0; step < 3; ++step) {
    const float loss =
        shards > 0 ? diffusion.train_step_sharded(net, replicas, adam, x, &cond, &traj, rng, team.get())
                   : diffusion.train_step(net, adam, x, &cond, &traj, rng);
    if (step == 0) run.first_loss = loss;
  }
  if (shared_sections && team) *shared_sections = team->shared_sections();
  for (const nn::Param<float>* p : net.params())
    run.weights.push_back(p->value), run.grads.push_back(p->grad);
  return run;
}

bool same_bits(const std::vector<nn::Matrix<float>>& a, const std::vector<nn::Matrix<float>>& b) {
  bool same = a.size() == b.size();
  for (size_t i = 0; same && i < a.size(); ++i) same = same_bits(a[i], b[i]);
  return same;
}
}  // namespace

TEST_CASE(
    "team: sharded generator steps give the same weights on any thread count, and one shard is train_step") {
  const ShardedRun plain = train_small_unet(0, 0);
  const ShardedRun one = train_small_unet(1, 0);
  CHECK(same_bits(one.weights, plain.weights));  // the same draws, one pass, the gradient copied
  CHECK(one.first_loss == plain.first_loss);
  // four shards: the same bits alone, on 2 threads and on 3 (4 parts over 3 workers: uneven)
  const ShardedRun four = train_small_unet(4, 0);
  long long shared = 0;
  const ShardedRun four_on_two = train_small_unet(4, 2, &shared);
  CHECK(shared > 0);  // the shards did run on more than one worker
  CHECK(same_bits(four_on_two.weights, four.weights));
  CHECK(same_bits(train_small_unet(4, 3).weights, four.weights));
  // and the shards add up to the batch's loss and gradient (each scaled by its share): within float
  // rounding of the one-pass figures, where an unscaled shard would be 4x off
  CHECK(four.first_loss == doctest::Approx(one.first_loss).epsilon(1e-5));
  double diff = 0, scale = 0;
  for (size_t i = 0; i < one.grads.size(); ++i) {
    diff = std::max(diff, static_cast<double>((four.grads[i] - one.grads[i]).cwiseAbs().maxCoeff()));
    scale = std::max(scale, static_cast<double>(one.grads[i].cwiseAbs().maxCoeff()));
  }
  MESSAGE("4 shards against 1, the third step's gradient: max difference " << diff << " of " << scale);
  CHECK(scale > 0);
  CHECK(diff < 1e-3 * scale);
}
