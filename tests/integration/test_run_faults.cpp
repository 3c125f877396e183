// tdgr-run's faults by kind and its exit status (issue 22, case 8): a policy whose outputs overflow used
// to print "faults 600" and exit 0; now each kind is counted, saturation reported beside them, and a run
// that ended with faults exits 3 unless --allow-faults.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "runtime/policy_loop_fixture.hpp"
#include "trainer/atomic_file.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {

// A policy of constant weights `w` and biases `b` (finite in the file).
std::string constant_policy(float w, float b) {
  Learner learner(test::learner_config({8}), 1);
  for (auto* p : learner.params()) p->value.setConstant(p->name.find("bias") != std::string::npos ? b : w);
  return test::policy_bytes(learner);
}

FaultCounts faults_of(const std::string& bytes, int steps) {
  const test::LoadedPolicy policy(bytes);
  LoopOptions lo;
  lo.latency_capacity = 64;
  lo.max_steps = steps;
  lo.stop_at_success = false;
  test::LoopFixture f(policy.model, "push", lo);
  f.loop.run_episode(1);
  return f.loop.faults();
}

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};
Outcome run_tdgr_run(const std::string& args) {
  const std::string dir = std::string(TDGR_TEST_TMP) + "/run-faults";
  const std::string cmd =
      "'" + std::string(TDGR_RUN_BIN) + "' " + args + " >'" + dir + "/out' 2>'" + dir + "/err'";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_file(dir + "/out");
  o.err = read_file(dir + "/err");
  return o;
}

}  // namespace

TEST_CASE("tdgr-run: faults by kind, saturation beside them, and exit 3 for a run that ended with faults") {
  // Outputs of 50 against a clip box of [-1, 1]: every action saturated, nothing non-finite.
  const FaultCounts saturated = faults_of(constant_policy(0.0f, 50.0f), 12);
  CHECK(saturated.saturated_actions == 12);
  CHECK(saturated.total() == 0);
  // 1e30 x 1e30 overflows: non-finite outputs, replaced by the last safe action.
  const FaultCounts overflow = faults_of(constant_policy(1e30f, 1e30f), 12);
  CHECK(overflow.non_finite_action == 12);
  CHECK(overflow.total() == 12);

  const std::string dir = std::string(TDGR_TEST_TMP) + "/run-faults";
  fs::create_directories(dir);
  write_file_atomic(dir + "/overflow.tdgrp", constant_policy(1e30f, 1e30f));
  write_file_atomic(dir + "/saturated.tdgrp", constant_policy(0.0f, 50.0f));
  const std::string common = " --task push --episodes 2 --max-steps 20";

  const Outcome bad = run_tdgr_run("--model '" + dir + "/overflow.tdgrp'" + common);
  CHECK(bad.exit_code == 3);
  CHECK(bad.out.find("faults: 40 non-finite policy outputs") != std::string::npos);
  CHECK(bad.err.find("overflow.tdgrp: the run ended with 40 faults") != std::string::npos);
  CHECK(bad.err.find('\n') == bad.err.size() - 1);  // one line

  const Outcome allowed = run_tdgr_run("--model '" + dir + "/overflow.tdgrp' --allow-faults" + common);
  CHECK(allowed.exit_code == 0);

  const Outcome clipped = run_tdgr_run("--model '" + dir + "/saturated.tdgrp'" + common);
  CHECK(clipped.exit_code == 0);  // saturation is reported, not a fault
  CHECK(clipped.out.find("40 of 40 actions saturated") != std::string::npos);
  CHECK(clipped.out.find("100.0") != std::string::npos);  // the table's sat % column
}
