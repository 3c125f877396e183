// Damage tried on each kind of file the project writes, and what the loaders made of it (issue 22):
// bit flips in each tenth of the file, zeroed 4 KiB blocks, truncation, and a NaN written by a producer
// (the checksum written again over it, so that the value checks must catch it). Every outcome is one of
// refused by the checksum, refused by another check (structure, shapes, values), loaded with the same
// content as the original, or loaded with different content: the last is the one to fear.
//   tdgr_bench_damage --policy P.tdgrp --generator G.tdgrg --checkpoint C.tdgrc --dataset D.tdgrd
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_cli.hpp"
#include "schema/generator_generated.h"
#include "tdgr/checksum.hpp"
#include "tdgr/generator_file.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/rng.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/dataset.hpp"

namespace {

// A file kind's loader: on success, a fingerprint of what the file means (weights, actions, contents);
// on refusal, the error text.
struct Loaded {
  bool ok = false;
  std::string fingerprint, error;
};
using Loader = std::function<Loaded(const std::string& bytes)>;

std::string float_bytes(const float* p, std::size_t n) {
  return std::string(reinterpret_cast<const char*>(p), n * 4);
}

// The loaders want 8-byte aligned buffers, as a file read into a caller's block is.
std::vector<std::uint64_t> aligned_copy(const std::string& bytes) {
  std::vector<std::uint64_t> words(bytes.size() / 8 + 1);
  std::memcpy(words.data(), bytes.data(), bytes.size());
  return words;
}

Loaded load_policy_file(const std::string& bytes) {
  const std::vector<std::uint64_t> words = aligned_copy(bytes);
  tdgr::PolicyModel m;
  const tdgr::Status s = tdgr::load_policy(words.data(), bytes.size(), &m);
  if (!s) return {false, "", s.what()};
  // What it means: its actions for every task on fixed inputs.
  std::vector<float> in(static_cast<std::size_t>(m.input_dim())), out(static_cast<std::size_t>(m.action_dim)),
      scratch(m.mlp.scratch_floats());
  std::string fp;
  tdgr::Rng rng(5);
  for (int k = 0; k < m.num_tasks; ++k)
    for (int trial = 0; trial < 4; ++trial) {
      for (int i = 0; i < m.input_dim(); ++i)
        in[static_cast<std::size_t>(i)] = static_cast<float>(rng.uniform(-1, 1));
      for (int i = m.obs_dim; i < m.input_dim(); ++i)
        in[static_cast<std::size_t>(i)] = i - m.onehot_offset == k;
      tdgr::mlp_forward(m.mlp, in.data(), out.data(), scratch.data(), m.owner_limit(k));
      fp += float_bytes(out.data(), out.size());
    }
  return {true, fp, ""};
}

Loaded load_generator_file(const std::string& bytes) {
  const std::vector<std::uint64_t> words = aligned_copy(bytes);
  tdgr::GeneratorInfo g;
  const tdgr::Status s = tdgr::load_generator(words.data(), bytes.size(), &g);
  if (!s) return {false, "", s.what()};
  std::string fp;
  for (const tdgr::fb::GeneratorTensor* t : *g.root->weights())
    fp += float_bytes(t->data()->data(), t->data()->size());
  return {true, fp, ""};
}

Loaded load_checkpoint_file(const std::string& bytes, const std::string& scratch_path) {
  try {
    tdgr::write_file_atomic(scratch_path, bytes);
    const tdgr::CheckpointData c = tdgr::load_checkpoint(scratch_path);
    std::string fp = c.config_json + c.metrics_json + std::to_string(c.stages_done);
    for (const tdgr::ModelState& m : c.models)
      for (const auto* list : {&m.params, &m.first_moments, &m.second_moments, &m.buffers})
        for (const tdgr::TensorData& t : *list) fp += t.name + float_bytes(t.data.data(), t.data.size());
    return {true, fp, ""};
  } catch (const std::exception& e) {
    return {false, "", e.what()};
  }
}

Loaded load_dataset_file(const std::string& bytes) {
  try {
    const tdgr::Dataset d = tdgr::parse_dataset(bytes, "dataset");
    return {true, tdgr::serialize_dataset(d), ""};
  } catch (const std::exception& e) {
    return {false, "", e.what()};
  }
}

struct Tally {
  int checksum = 0, other = 0, same = 0, different = 0;
  std::string example;  // one refusal's message
};

void count(Tally& t, const Loaded& l, const std::string& original) {
  if (!l.ok) {
    (l.error.find("checksum mismatch") != std::string::npos ? t.checksum : t.other)++;
    if (t.example.empty() || l.error.find("checksum") == std::string::npos) t.example = l.error;
  } else {
    (l.fingerprint == original ? t.same : t.different)++;
  }
}

void reseal(std::string& b) {
  std::uint8_t footer[tdgr::kChecksumFooterBytes];
  tdgr::write_checksum_footer(tdgr::crc32c(b.data(), b.size() - 8), footer);
  std::memcpy(&b[b.size() - 8], footer, 8);
}

void row(const char* file, const std::string& damage, const Tally& t) {
  std::string ex = t.example.substr(0, 70);
  for (char& c : ex)
    if (c == '|' || c == '\n') c = ' ';
  std::printf("| %-10s | %-28s | %5d | %5d | %5d | %5d | %s |\n", file, damage.c_str(), t.checksum, t.other,
              t.same, t.different, ex.c_str());
  std::fflush(stdout);
}

void try_file(const char* kind, const std::string& path, const Loader& load, int trials) {
  const std::string good = tdgr::read_file(path);
  const Loaded base = load(good);
  if (!base.ok) throw std::runtime_error(path + ": " + base.error);
  const bool sealed =
      tdgr::check_checksum_footer(reinterpret_cast<const std::uint8_t*>(good.data()), good.size()).state ==
      tdgr::ChecksumCheck::verified;
  tdgr::Rng rng(tdgr::derive_seed(1, kind));
  const std::size_t n = good.size();
  for (int decile = 0; decile < 10; ++decile) {
    Tally t;
    for (int i = 0; i < trials; ++i) {
      std::string b = good;
      const std::size_t at = n * decile / 10 + rng.next_u64() % std::max<std::size_t>(1, n / 10);
      b[std::min(at, n - 1)] ^= static_cast<char>(1u << (rng.next_u64() % 8));
      count(t, load(b), base.fingerprint);
    }
    row(kind, "1 bit flipped, tenth " + std::to_string(decile + 1), t);
  }
  Tally zero, cut, nan;
  for (int i = 0; i < trials; ++i) {
    std::string b = good;
    const std::size_t at = rng.next_u64() % n;
    std::memset(&b[at], 0, std::min<std::size_t>(4096, n - at));
    count(zero, load(b), base.fingerprint);
    count(cut, load(good.substr(0, rng.next_u64() % n)), base.fingerprint);
    b = good;  // a NaN where a float may be, written by the producer: the checksum is right
    const std::size_t f = (n / 4 + rng.next_u64() % (n / 2)) & ~std::size_t{3};
    const float q = std::nanf("");
    std::memcpy(&b[f], &q, 4);
    if (sealed) reseal(b);
    count(nan, load(b), base.fingerprint);
  }
  row(kind, "4 KiB zeroed", zero);
  row(kind, "truncated at a random length", cut);
  row(kind, sealed ? "a NaN, checksum rewritten" : "a NaN (no checksum)", nan);
}

}  // namespace

int main(int argc, char** argv) {
  std::string policy, generator, checkpoint, dataset;
  int trials = 200;
  CLI::App app{"damage tried on each file kind, and what the loaders made of it", "tdgr_bench_damage"};
  app.add_option("--policy", policy, "an exported policy (.tdgrp)")->required();
  app.add_option("--generator", generator, "an exported generator (.tdgrg)")->required();
  app.add_option("--checkpoint", checkpoint, "a run's checkpoint (.tdgrc)")->required();
  app.add_option("--dataset", dataset, "a dataset (.tdgrd)")->required();
  app.add_option("--trials", trials, "tries of each damage")->check(kPositive);
  if (const int code = parse_bench_flags(app, argc, argv); code >= 0) return code;
  const std::string scratch = checkpoint + ".damage-scratch";
  std::fflush(stderr);
  const int saved_stderr = dup(2);  // the loaders' notes for files without a footer would flood it
  if (!std::freopen("/dev/null", "w", stderr)) return 1;
  std::printf(
      "| file       | damage                       | refused: checksum | refused: other check | loaded, same "
      "| "
      "loaded, DIFFERENT | a refusal's message |\n|---|---|---|---|---|---|---|\n");
  int rc = 0;
  try {
    try_file("policy", policy, load_policy_file, trials);
    try_file("generator", generator, load_generator_file, trials);
    try_file(
        "checkpoint", checkpoint, [&](const std::string& b) { return load_checkpoint_file(b, scratch); },
        trials / 4);
    try_file("dataset", dataset, load_dataset_file, trials / 4);
  } catch (const std::exception& e) {
    dup2(saved_stderr, 2);
    std::fprintf(stderr, "tdgr_bench_damage: %s\n", e.what());
    rc = 1;
  }
  std::remove(scratch.c_str());
  return rc;
}
