// tdgr sweep's expansion (trainer/sweep.hpp): stable folder names from the axis values, the product in
// order, every point's config resolved, and one clear line for every kind of bad sweep.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "trainer/sweep.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {

std::string write_sweep(const std::string& name, const std::string& text) {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/sweep";
  fs::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("sweep: the product of the axes, first axis slowest, each point named by its values") {
  const SweepSpec spec = load_sweep_file(write_sweep("a.json", R"({"preset": "smoke",
      "settings": {"eval-episodes": 2, "--replay-ratio": 0.5},
      "axes": {"method": ["tdgr", "dgr"], "seed": [1, 2, 3]}})"));
  CHECK(spec.preset == "smoke");
  const std::vector<SweepPoint> points = expand_sweep(spec);
  REQUIRE(points.size() == 6);
  CHECK(points[0].name == "method-tdgr_seed-1");
  CHECK(points[2].name == "method-tdgr_seed-3");
  CHECK(points[3].name == "method-dgr_seed-1");
  CHECK(points[4].config.method == "dgr");
  CHECK(points[4].config.seed == 2);
  CHECK(points[4].config.eval.episodes == 2);
  CHECK(points[4].config.replay.ratio == 0.5);
  CHECK(points[4].config.learner.epochs_per_stage == preset_config("smoke").learner.epochs_per_stage);
  // The command runs the same point again, resumes it or reads it back: --continue, never --resume.
  const std::vector<std::string> args = train_arguments(spec, points[4], "/x/runs/" + points[4].name, 1);
  const std::vector<std::string> want{
      "train",          "--continue", "--out",           "/x/runs/method-dgr_seed-2",
      "--preset",       "smoke",      "--eval-episodes", "2",
      "--replay-ratio", "0.5",        "--method",        "dgr",
      "--seed",         "2",          "--threads",       "1",
      "--quiet"};
  CHECK(args == want);
}

TEST_CASE("sweep: a value added to an axis keeps the other points' names, and an axis overrides a setting") {
  SweepSpec spec;
  spec.preset = "smoke";
  spec.settings.push_back(make_setting("seed", json::Value(9), "test"));
  spec.axes.push_back(parse_axis("replay-ratio=0.5,0.9"));
  spec.axes.push_back(parse_axis("--seed=1,2"));
  std::vector<SweepPoint> before = expand_sweep(spec);
  CHECK(before[1].name == "replay-ratio-0.5_seed-2");
  CHECK(before[1].config.seed == 2);  // the axis, not the setting's 9
  for (const SweepSetting& s : before[1].settings) CHECK(!(s.flag == "--seed" && s.value.as_int() == 9));
  spec.axes[1] = parse_axis("seed=1,2,3");
  const std::vector<SweepPoint> after = expand_sweep(spec);
  CHECK(after.size() == 6);
  CHECK(after[1].name == before[1].name);
  CHECK(after[3].name == "replay-ratio-0.9_seed-1");
  SweepSpec none;
  none.preset = "smoke";
  CHECK(expand_sweep(none).at(0).name == "run");
}

TEST_CASE("sweep: an axis value that sets several flags at once (the sampler study's ddim:K)") {
  const SweepSpec spec = load_sweep_file(write_sweep("compound.json", R"({"preset": "smoke",
      "axes": {"sampler": [{"sampler": "ddpm"}, {"sampler": "ddim", "ddim-steps": 10}], "seed": [4]}})"));
  const std::vector<SweepPoint> points = expand_sweep(spec);
  REQUIRE(points.size() == 2);
  CHECK(points[0].name == "sampler-ddpm_seed-4");
  CHECK(points[1].name == "sampler-ddim-10_seed-4");
  CHECK(points[1].config.replay.sampler == Sampler::DDIM);
  CHECK(points[1].config.replay.ddim_steps == 10);
  CHECK(points[1].config.seed == 4);
  auto refused = [](const std::string& text, const std::string& message) {
    try {
      expand_sweep(load_sweep_file(write_sweep("compound-bad.json", text)));
      FAIL("accepted: " << text);
    } catch (const std::runtime_error& e) {
      CHECK_MESSAGE(std::string(e.what()).find(message) != std::string::npos, std::string(e.what()));
    }
  };
  refused(R"({"axes": {"s": [{"ddim-steps": "ten"}]}})",
          "axes.s[0].ddim-steps: --ddim-steps expects a number");
  refused(R"({"axes": {"s": [{}]}})", "axes.s[0]: expected flags and their values");
  refused(R"({"axes": {"s": [{"seed": 1}], "seed": [2]}})", "two axes set --seed");
}

TEST_CASE("sweep: paths are made absolute, and a string flag keeps its text") {
  const SweepAxis a = parse_axis("data=relative/demos.tdgrd");
  REQUIRE(a.values.size() == 1);
  CHECK(fs::path(a.values[0].as_string()).is_absolute());
  CHECK(parse_axis("method=tdgr,dgr").values[1].as_string() == "dgr");
}

TEST_CASE("sweep: bad sweeps are refused with one line naming the file, key and what was expected") {
  auto refused = [](const std::string& text, const std::string& message) {
    const std::string path = write_sweep("bad.json", text);
    try {
      expand_sweep(load_sweep_file(path));
      FAIL("accepted: " << text);
    } catch (const std::runtime_error& e) {
      CHECK_MESSAGE(std::string(e.what()).find(message) != std::string::npos, std::string(e.what()));
    }
  };
  refused(R"({"axes": {"sede": [1]}})", "axes.sede[0]: '--sede' is not a flag of tdgr train");
  refused(R"({"axes": {"seed": []}})", "axes.seed: expected a non-empty array");
  refused(R"({"axes": {"seed": ["one"]}})", "axes.seed[0]: --seed expects a number");
  refused(R"({"axes": {"method": [3]}})", "--method expects a string");
  refused(R"({"axes": {"seed": [1.5]}})", "axes.seed[0]: --seed:");
  refused(R"({"settings": {"threads": 4}})", "--threads is the sweep's to split");
  refused(R"({"preset": "smoke", "axes": {"method": ["tdgr", "nope"]}})", "point method-nope:");
  refused(R"({"axes": {"data": ["/d/a b", "/d/a/b"]}})", "two points are both named 'data--d-a-b'");
  refused(R"({"axis": {}})", "axis: unknown key; expected preset, settings and axes");
  refused(R"([1, 2])", "expected a JSON object");
  CHECK_THROWS_WITH_AS(parse_axis("seed"), doctest::Contains("expected FLAG=VALUE,VALUE"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(parse_axis("seed=1,x"), doctest::Contains("'x' is not a number"), std::runtime_error);
  SweepSpec twice;
  twice.axes = {parse_axis("seed=1"), parse_axis("seed=2")};
  CHECK_THROWS_WITH_AS(expand_sweep(twice), doctest::Contains("the axis --seed is given twice"),
                       std::runtime_error);
}

TEST_CASE("sweep: shell quoting leaves plain words alone and quotes the rest") {
  CHECK(shell_quote("--seed") == "--seed");
  CHECK(shell_quote("/a/b-c_d.json") == "/a/b-c_d.json");
  CHECK(shell_quote("a b") == "'a b'");
  CHECK(shell_quote("it's") == "'it'\\''s'");
  CHECK(shell_quote("") == "''");
}
