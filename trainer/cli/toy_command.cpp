// tdgr toy: the paper's figure 1 (autoregressive vs i.i.d. vs timestep-conditioned replay on a 2-D path).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "trainer/atomic_file.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/json.hpp"

namespace tdgr {

int run_toy(const ToyArgs& args) {
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) throw std::runtime_error(args.out + ": cannot create directory: " + ec.message());
  const std::string svg = args.out + "/toy.svg", js = args.out + "/toy.json";
  // Refuse unwritable outputs now, in one line, rather than after the experiment's minute of work.
  for (const std::string& path : {svg, js})
    if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory");
  const std::string probe = args.out + "/.toy-write-check";
  write_file_atomic(probe, "");
  std::filesystem::remove(probe, ec);
  std::fprintf(stderr, "toy: %d timesteps, %d noisy demonstrations, three replays (seed %llu)\n",
               args.options.timesteps, args.options.demos,
               static_cast<unsigned long long>(args.options.seed));
  const ToyResult r = run_toy_experiment(
      args.options, [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); });
  write_file_atomic(svg, toy_svg(r, args.options));
  json::write_file(js, r.to_json(args.options));

  std::printf("%-30s %10s %10s %10s %8s\n", "replay", "path dist", "time dist", "uncovered", "max gap");
  for (const ToyMethodResult& m : r.methods) {
    if (m.reference && m.key == r.methods[3].key)
      std::printf("reference (real data instead of a generator):\n");
    char td[32] = "-";
    if (m.time_dist >= 0) std::snprintf(td, sizeof td, "%.3f", m.time_dist);
    std::printf("%-30s %10.3f %10s %9.1f%% %8.1f\n", m.label.c_str(), m.path_dist, td, 100 * m.uncovered,
                m.longest_gap);
  }
  std::printf(
      "path dist: mean distance of generated points to the true path; time dist: mean |g_t - p(t)|;\n"
      "uncovered: share of true timesteps with no generated point within r = %.3g; max gap: longest run\n"
      "of uncovered timesteps. Means over %d replays of %d points.\n",
      args.options.radius, args.options.replays, args.options.timesteps);
  std::printf("wrote %s and %s (%.1f s)\n", svg.c_str(), js.c_str(), r.seconds);
  return 0;
}

}  // namespace tdgr
