// The dataset file: FlatBuffers round trip through the Verifier, and clear errors for bad files.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "trainer/atomic_file.hpp"
#include "trainer/dataset.hpp"

using namespace tdgr;

namespace {
Dataset small_dataset() {
  Dataset ds;
  ds.seed = 7;
  ds.tasks = {"push", "hammer"};
  for (int k = 0; k < 3; ++k) {
    Trajectory t;
    t.task = ds.tasks[k % 2];
    t.task_index = k % 2;
    t.seed = 100 + k;
    t.length = 2 + k;
    t.success = true;
    for (int i = 0; i < t.length * 39; ++i) t.observations.push_back(0.001f * i + k);
    for (int i = 0; i < t.length * 4; ++i) t.actions.push_back(-0.5f + 0.01f * i);
    t.final_observation.assign(39, 0.25f);
    ds.trajectories.push_back(t);
  }
  return ds;
}

std::string tmp_path(const char* name) {
  std::filesystem::create_directories(TDGR_TEST_TMP);
  return std::string(TDGR_TEST_TMP) + "/" + name;
}

std::string error_of(const std::string& bytes) {
  try {
    parse_dataset(bytes, "f.tdgrd");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("dataset: round trip through a file and the Verifier") {
  const Dataset ds = small_dataset();
  const std::string path = tmp_path("roundtrip.tdgrd");
  save_dataset(path, ds);
  const Dataset back = load_dataset(path);
  CHECK(back.seed == 7);
  CHECK(back.tasks == ds.tasks);
  REQUIRE(back.trajectories.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(back.trajectories[i].task == ds.trajectories[i].task);
    CHECK(back.trajectories[i].seed == ds.trajectories[i].seed);
    CHECK(back.trajectories[i].observations == ds.trajectories[i].observations);
    CHECK(back.trajectories[i].actions == ds.trajectories[i].actions);
    CHECK(back.trajectories[i].final_observation == ds.trajectories[i].final_observation);
  }
  CHECK(serialize_dataset(back) == serialize_dataset(ds));
  // no temporary file is left beside it
  for (const auto& entry : std::filesystem::directory_iterator(TDGR_TEST_TMP))
    CHECK(entry.path().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("dataset: the reset observation mode round trips, and fresh is not stored") {
  Dataset ds = small_dataset();
  const std::string fresh = serialize_dataset(ds);
  CHECK(parse_dataset(fresh, "f.tdgrd").reset_obs == ResetObs::fresh);
  ds.reset_obs = ResetObs::metaworld;
  const std::string mw = serialize_dataset(ds);
  CHECK(mw != fresh);
  CHECK(parse_dataset(mw, "f.tdgrd").reset_obs == ResetObs::metaworld);
}

TEST_CASE("dataset: a damaged file is refused by its checksum, one written before checksums still loads") {
  const std::string good = serialize_dataset(small_dataset());
  // A flipped bit in an observation is well-formed and in range: only the checksum can see it.
  const std::string payload = good.substr(0, good.size() - 8);
  std::string flipped = good;
  const std::size_t at = good.find(std::string("\x00\x00\x80\x3e", 4));  // 0.25f, a final observation
  REQUIRE(at != std::string::npos);
  flipped[at + 2] ^= 0x01;
  CHECK(error_of(flipped).find("f.tdgrd: checksum mismatch: the dataset is damaged (stored crc32c") == 0);
  std::string unprotected = payload;  // before: the same flip in a file without a footer loads
  unprotected[at + 2] ^= 0x01;
  CHECK(error_of(unprotected).empty());
  CHECK(error_of(payload).empty());  // a file written before checksums
  std::string zeroed = good;         // a block zeroed mid-file
  std::fill(zeroed.begin() + static_cast<long>(good.size() / 3),
            zeroed.begin() + static_cast<long>(good.size() / 2), '\0');
  CHECK(error_of(zeroed).find("checksum mismatch") != std::string::npos);
}

TEST_CASE("dataset: truncated, foreign and inconsistent files give one clear error") {
  const std::string good = serialize_dataset(small_dataset());
  CHECK(error_of(good).empty());
  CHECK(error_of(good.substr(0, good.size() / 2)).find("truncated") != std::string::npos);
  CHECK(error_of("").find("identifier") != std::string::npos);
  std::string foreign = good.substr(0, good.size() - 8);  // no checksum footer, as a foreign file
  foreign[4] = 'X';                                       // the identifier sits at bytes 4..7
  CHECK(error_of(foreign).find("identifier 'TDGD'") != std::string::npos);

  Dataset wrong = small_dataset();
  wrong.trajectories[1].actions.pop_back();
  CHECK(error_of(serialize_dataset(wrong)) ==
        "f.tdgrd: trajectories[1].actions: expected 12 numbers, found 11");
  wrong = small_dataset();
  wrong.trajectories[0].task_index = 1;
  CHECK(error_of(serialize_dataset(wrong)).find("trajectories[0].task_index") != std::string::npos);
  wrong = small_dataset();
  wrong.trajectories[2].observations[5] = std::numeric_limits<float>::quiet_NaN();
  CHECK(
      error_of(serialize_dataset(wrong)).find("trajectories[2].observations[5]: expected a finite number") !=
      std::string::npos);
  // Well-formed, finite, and still wrong: values no arithmetic survives (every loss NaN from the start)
  wrong = small_dataset();
  wrong.trajectories[1].observations[7] = 3e38f;
  CHECK(error_of(serialize_dataset(wrong))
            .find("trajectories[1].observations[7]: expected a finite number "
                  "within +-100 (positions in metres, quaternions, the gripper), "
                  "found 3e+38") != std::string::npos);
  wrong = small_dataset();
  REQUIRE(wrong.actions_clipped);
  wrong.trajectories[0].actions[2] = 1e30f;
  CHECK(error_of(serialize_dataset(wrong))
            .find("trajectories[0].actions[2]: expected a finite number within "
                  "+-1 (actions marked clipped to [-1, 1]), found 1e+30") != std::string::npos);
  wrong.trajectories[0].actions[2] = 1.5f;  // clipped means clipped
  CHECK(error_of(serialize_dataset(wrong)).find("found 1.5") != std::string::npos);
  wrong.actions_clipped = false;  // raw expert commands may be larger
  CHECK(error_of(serialize_dataset(wrong)).empty());

  CHECK_THROWS_WITH_AS(load_dataset(tmp_path("does-not-exist.tdgrd")),
                       doctest::Contains("does-not-exist.tdgrd: cannot open"), std::runtime_error);
}
