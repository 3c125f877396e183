// The runtime's description of an exported U-net (tdgr/unet_layout.hpp) against the trainer's own
// net: for every layout and both time paths the same tensors, names, shapes and order, so that the
// generator loader's check cannot drift from what `tdgr export` writes.
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "tdgr/unet_layout.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/replay/window_generator.hpp"

using namespace tdgr;
using diffusion::TemporalUnetConfig;

namespace {

struct Expected {
  std::string name;
  std::uint32_t rows, cols;
};

struct Shape {
  std::vector<std::uint32_t> mults;
  UnetShape u;
};

Shape shape_of(const TemporalUnetConfig& c) {
  Shape s;
  s.mults.assign(c.dim_mults.begin(), c.dim_mults.end());
  s.u.horizon = static_cast<std::uint32_t>(c.horizon);
  s.u.state_channels = static_cast<std::uint32_t>(c.state_channels);
  s.u.cond_channels = static_cast<std::uint32_t>(c.cond_channels);
  s.u.dim = static_cast<std::uint32_t>(c.dim);
  s.u.dim_mults = s.mults.data();
  s.u.levels = static_cast<std::uint32_t>(s.mults.size());
  s.u.attention = c.attention;
  s.u.traj_time = c.traj_time;
  s.u.input_skip = c.input_skip;
  return s;
}

std::vector<Expected> walk(const UnetShape& u) {
  std::vector<Expected> out;
  const Status s = for_each_unet_tensor(
      u,
      [](const UnetTensor& t, void* context) {
        static_cast<std::vector<Expected>*>(context)->push_back({t.name, t.rows, t.cols});
        return Status::success();
      },
      &out);
  REQUIRE_MESSAGE(s.ok(), s.what());
  return out;
}

}  // namespace

TEST_CASE("unet layout: the runtime's tensor list is the trainer's net, for every layout and time path") {
  for (const UnetLayout& layout : unet_layouts()) {
    for (bool traj_time : {true, false}) {
      const TemporalUnetConfig c = layout.config.with_traj_time(traj_time);
      const Shape s = shape_of(c);
      CAPTURE(layout.name);
      CAPTURE(traj_time);
      REQUIRE(check_unet_shape(s.u).ok());
      const std::vector<Expected> runtime = walk(s.u);
      long long count = 0;
      for (const Expected& e : runtime) count += static_cast<long long>(e.rows) * e.cols;
      CHECK(count == c.parameter_count());
      if (std::string(layout.name) == "paper") continue;  // 66 M parameters: its count is enough
      diffusion::TemporalUnet<float> net(c, 1);
      const nn::ParamList<float> params = net.params();
      REQUIRE(params.size() == runtime.size());
      for (size_t i = 0; i < params.size(); ++i) {
        CAPTURE(i);
        CHECK(runtime[i].name == params[i]->name);
        CHECK(runtime[i].rows == static_cast<std::uint32_t>(params[i]->value.rows()));
        CHECK(runtime[i].cols == static_cast<std::uint32_t>(params[i]->value.cols()));
      }
    }
  }
}

TEST_CASE("unet layout: the trainer's layout names are known, others are not") {
  for (const UnetLayout& layout : unet_layouts()) CHECK(is_known_unet_layout(layout.name));
  CHECK(is_known_unet_layout("default"));  // quarter's name in older files
  CHECK(find_unet_layout(current_unet_layout_name("default")) != nullptr);
  CHECK(!is_known_unet_layout("Small"));
  CHECK(!is_known_unet_layout(""));
}

TEST_CASE("unet layout: geometries the trainer cannot build are refused with the field named") {
  Shape s = shape_of(TemporalUnetConfig::quarter_paper());
  REQUIRE(check_unet_shape(s.u).ok());
  auto refused = [](const UnetShape& u, const char* field) {
    const Status st = check_unet_shape(u);
    CHECK_MESSAGE(std::string(st.what()).find(field) != std::string::npos, st.what());
  };
  UnetShape u = s.u;
  u.horizon = 12;  // 4 levels halve it three times
  refused(u, "unet.horizon");
  u = s.u;
  u.dim = 6;
  refused(u, "unet.dim");
  u = s.u;
  u.dim = 1u << 20;
  refused(u, "unet.dim");
  u = s.u;
  u.levels = 0;
  refused(u, "unet.dim_mults");
  std::vector<std::uint32_t> zero{1, 0, 4, 8}, huge{1, 2, 4, 1u << 30};
  for (const auto* mults : {&zero, &huge}) {
    u = s.u;
    u.dim_mults = mults->data();
    refused(u, "unet.dim_mults[");
  }
  u = s.u;
  u.dim = 36;  // 36 x 1 is not a multiple of GroupNorm's 8 groups
  refused(u, "unet.dim_mults[0]");
  u = s.u;
  u.state_channels = 0;
  refused(u, "state_channels");
}
