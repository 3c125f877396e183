// Replays the loader fuzzer's corpus (tests/runtime/fuzz_corpus/, see scripts/fuzz.sh) in CI, under the
// ci and asan builds: every input gives a status and no crash, and the valid seeds load.
// TDGR_WRITE_FUZZ_SEEDS=DIR writes the seed files again (small policies and a generator, their truncations).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "runtime/fuzz_loader.hpp"
#include "runtime/policy_test_util.hpp"
#include "schema/generator_generated.h"
#include "tdgr/unet_layout.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {

// The smallest U-net the loader accepts (dim 8, one level, 3 state and 2 task channels), its tensors
// listed by the runtime's own layout walk.
std::string tiny_generator() {
  flatbuffers::FlatBufferBuilder b;
  std::vector<flatbuffers::Offset<fb::GeneratorTensor>> ws;
  std::vector<std::uint32_t> mults{1};
  UnetShape shape;
  shape.horizon = 2;
  shape.state_channels = 3;
  shape.cond_channels = 2;
  shape.dim = 8;
  shape.dim_mults = mults.data();
  shape.levels = 1;
  struct Context {
    flatbuffers::FlatBufferBuilder* b;
    std::vector<flatbuffers::Offset<fb::GeneratorTensor>>* ws;
  } context{&b, &ws};
  const Status listed = for_each_unet_tensor(
      shape,
      [](const UnetTensor& t, void* c) {
        auto* at = static_cast<Context*>(c);
        const std::vector<float> data(static_cast<std::size_t>(t.rows) * t.cols, 0.25f);
        at->ws->push_back(fb::CreateGeneratorTensor(*at->b, at->b->CreateString(t.name), t.rows, t.cols,
                                                    at->b->CreateVector(data)));
        return Status::success();
      },
      &context);
  REQUIRE(listed.ok());
  auto unet = fb::CreateUnetConfig(b, b.CreateString("tiny"), shape.horizon, shape.state_channels,
                                   shape.cond_channels, shape.dim, b.CreateVector(mults), false, false);
  auto sched = fb::CreateSchedule(b, b.CreateString("cosine"), 10, 0.008, 0.9999, b.CreateString("epsilon"),
                                  b.CreateString("l1"), true, b.CreateString("ddim"), 4);
  std::vector<flatbuffers::Offset<flatbuffers::String>> tasks{b.CreateString("a"), b.CreateString("b")};
  std::vector<std::uint32_t> lengths{5, 0};
  auto root =
      fb::CreateGenerator(b, kGeneratorSchemaVersion, b.CreateString("test"), b.CreateString("temporal_unet"),
                          unet, sched, fb::CreateNormalization(b, false), b.CreateVector(tasks),
                          b.CreateVector(lengths), 3, 0.995, b.CreateVector(ws));
  fb::FinishSizePrefixedGeneratorBuffer(b, root);
  return std::string(reinterpret_cast<const char*>(b.GetBufferPointer()), b.GetSize());
}

void write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace

TEST_CASE("fuzz corpus: (re)write the seeds when asked") {
  const char* dir = std::getenv("TDGR_WRITE_FUZZ_SEEDS");
  if (!dir || !*dir) return;
  fs::create_directories(dir);
  Learner a(test::learner_config({8}), 1), b(test::learner_config({4, 4}), 2);
  const std::string pa = test::policy_bytes(a), pb = test::policy_bytes(b), g = tiny_generator();
  write(std::string(dir) + "/valid-policy-8", pa);
  write(std::string(dir) + "/valid-policy-4x4", pb);
  write(std::string(dir) + "/valid-generator", g);
  write(std::string(dir) + "/truncated-policy", pa.substr(0, pa.size() / 2));
  write(std::string(dir) + "/truncated-generator", g.substr(0, g.size() - 7));
  write(std::string(dir) + "/text", "this is not a FlatBuffer, just text");
}

TEST_CASE("fuzz corpus: every input gives a status and no crash, and the valid seeds load") {
  int files = 0, valid = 0;
  for (const auto& e : fs::directory_iterator(TDGR_FUZZ_CORPUS)) {
    std::ifstream f(e.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const test::FuzzOutcome r =
        test::fuzz_one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const std::string name = e.path().filename().string();
    CAPTURE(name);
    if (name.rfind("valid-policy", 0) == 0) CHECK(r.policy_ok);
    if (name.rfind("valid-generator", 0) == 0) CHECK(r.generator_ok);
    if (name.rfind("valid-", 0) != 0) CHECK(!(r.policy_ok && r.generator_ok));
    valid += r.policy_ok || r.generator_ok;
    ++files;
  }
  MESSAGE(files << " corpus inputs, " << valid << " of them valid");
  CHECK(files >= 6);
  CHECK(valid >= 3);
}
