#include "trainer/sweep_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

#include "trainer/atomic_file.hpp"
#include "trainer/metrics.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace tdgr {

namespace {

std::string join_quoted(const std::string& binary, const std::vector<std::string>& args) {
  std::string line = shell_quote(binary);
  for (const std::string& a : args) line += " " + shell_quote(a);
  return line;
}

// The last non-empty line of a log, for a failed run's one-line reason.
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// Starts binary args... with stdin from /dev/null and stdout and stderr appended to log.
pid_t spawn_logged(const std::string& binary, const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> words{binary};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error(binary + ": cannot start: " + std::strerror(rc));
  return pid;
}

std::string status_text(const RunStatus& st) {
  if (st.state == RunState::complete) return "complete, success " + percent_text(st.average_success) + " %";
  if (st.state == RunState::stopped)
    return "stopped after " + std::to_string(st.stages_done) + " of " + std::to_string(st.stages) + " stages";
  return "not started";
}

// A sweep stopped by a signal passes it on to its runs (each stops where it is and resumes next time)
// and waits for them, rather than leaving them running without it.
volatile std::sig_atomic_t g_stop_signal = 0;
constexpr int kMaxChildren = 256;  // --jobs' upper bound
volatile pid_t g_children[kMaxChildren];

void forward_signal(int sig) {
  g_stop_signal = sig;
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] > 0) kill(g_children[i], sig);
}

class SignalForwarding {
 public:
  SignalForwarding() {
    struct sigaction sa {};
    sa.sa_handler = forward_signal;
    sigemptyset(&sa.sa_mask);
    for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &sa, &old_[k]);
  }
  ~SignalForwarding() {
    for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &old_[k], nullptr);
  }
  static void track(pid_t pid) {
    for (int i = 0; i < kMaxChildren; ++i)
      if (g_children[i] <= 0) {
        g_children[i] = pid;
        return;
      }
  }
  static void forget(pid_t pid) {
    for (int i = 0; i < kMaxChildren; ++i)
      if (g_children[i] == pid) g_children[i] = 0;
  }

 private:
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3];
};

}  // namespace

SweepLayout SweepLayout::at(const std::string& dir) {
  SweepLayout l{fs::absolute(dir).lexically_normal().string()};
  while (l.out.size() > 1 && l.out.back() == '/') l.out.pop_back();
  return l;
}

int threads_per_run(int threads, int jobs) {
  const int total =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, total / std::max(1, jobs));
}

std::string own_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("tdgr sweep: cannot find its own binary (/proc/self/exe): " + ec.message());
  return p.string();
}

std::vector<std::string> sweep_commands(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                        const SweepLayout& layout, const std::string& binary, int threads) {
  std::vector<std::string> lines;
  for (const SweepPoint& p : points) {
    const std::string run = join_quoted(binary, train_arguments(spec, p, layout.run_dir(p), threads));
    lines.push_back("mkdir -p " + shell_quote(layout.out + "/logs") + " && " + run + " >> " +
                    shell_quote(layout.log_path(p)) + " 2>&1");
  }
  return lines;
}

int run_sweep_locally(const SweepSpec& spec, const std::vector<SweepPoint>& points, const SweepLayout& layout,
                      const std::string& binary, int jobs, int threads, std::FILE* table) {
  fs::create_directories(layout.out + "/logs");
  fs::create_directories(layout.out + "/runs");
  std::vector<size_t> todo;
  int refused = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (const std::string other = other_configuration(points[i], layout.run_dir(points[i])); !other.empty()) {
      std::fprintf(stderr, "tdgr sweep: %s: holds a run of another configuration (%s); not run\n",
                   layout.run_dir(points[i]).c_str(), other.c_str());
      ++refused;
      continue;
    }
    if (run_status(layout.run_dir(points[i])).state == RunState::complete) continue;
    todo.push_back(i);
  }
  std::fprintf(stderr, "tdgr sweep: %zu runs, %zu complete, %zu to run (%d at a time, %d thread%s each)\n",
               points.size(), points.size() - todo.size() - refused, todo.size(), jobs, threads,
               threads == 1 ? "" : "s");
  struct Running {
    size_t point;
    std::chrono::steady_clock::time_point start;
  };
  std::map<pid_t, Running> running;
  size_t next = 0, done = 0;
  g_stop_signal = 0;
  const SignalForwarding forwarding;
  while ((next < todo.size() && !g_stop_signal) || !running.empty()) {
    while (next < todo.size() && !g_stop_signal && static_cast<int>(running.size()) < jobs) {
      const SweepPoint& p = points[todo[next++]];
      const RunStatus before = run_status(layout.run_dir(p));
      const pid_t pid =
          spawn_logged(binary, train_arguments(spec, p, layout.run_dir(p), threads), layout.log_path(p));
      running[pid] = {todo[next - 1], std::chrono::steady_clock::now()};
      SignalForwarding::track(pid);
      std::fprintf(stderr, "tdgr sweep: %s: %s (log %s)\n", p.name.c_str(),
                   before.state == RunState::stopped ? "resumed" : "started", layout.log_path(p).c_str());
    }
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("tdgr sweep: waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    SignalForwarding::forget(pid);
    const SweepPoint& p = points[it->second.point];
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running.erase(it);
    ++done;
    const RunStatus st = run_status(layout.run_dir(p));
    const bool ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0 && st.state == RunState::complete;
    std::string how = ok                     ? status_text(st)
                      : WIFSIGNALED(wstatus) ? "killed by signal " + std::to_string(WTERMSIG(wstatus))
                                             : "exit " + std::to_string(WEXITSTATUS(wstatus));
    if (!ok) how += ", " + status_text(st);
    if (const std::string why = last_line(layout.log_path(p)); !ok && !why.empty()) how += ": " + why;
    std::fprintf(stderr, "tdgr sweep: [%zu/%zu] %s: %s (%.0f s)\n", done, todo.size(), p.name.c_str(),
                 how.c_str(), seconds);
  }
  if (g_stop_signal)
    std::fprintf(stderr, "tdgr sweep: stopped by signal %d; the same command resumes the sweep\n",
                 static_cast<int>(g_stop_signal));
  print_sweep_status(points, layout, table);
  int unfinished = refused;
  for (const SweepPoint& p : points)
    unfinished += other_configuration(p, layout.run_dir(p)).empty() &&
                  run_status(layout.run_dir(p)).state != RunState::complete;
  return unfinished;
}

int write_slurm_script(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                       const SweepLayout& layout, const std::string& binary, int threads,
                       const SlurmOptions& slurm) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < points.size(); ++i) {
    if (const std::string other = other_configuration(points[i], layout.run_dir(points[i])); !other.empty())
      throw std::runtime_error(layout.run_dir(points[i]) + ": holds a run of another configuration (" +
                               other + "); move it away or sweep into another --out");
    if (run_status(layout.run_dir(points[i])).state != RunState::complete) todo.push_back(i);
  }
  if (todo.empty()) {
    std::error_code ec;
    fs::remove(layout.slurm_script(), ec);  // a stale script would rerun finished points' tasks
    return 0;
  }
  fs::create_directories(layout.out + "/logs");
  fs::create_directories(layout.out + "/runs");
  std::string array;
  for (size_t i : todo) array += (array.empty() ? "" : ",") + std::to_string(i);
  const std::string logs = layout.out + "/logs";
  std::string s = "#!/usr/bin/env bash\n";
  s += "# Written by tdgr sweep --slurm: " + std::to_string(todo.size()) + " of " +
       std::to_string(points.size()) + " runs not complete. Submit with `sbatch " + layout.slurm_script() +
       "`; writing it again (tdgr sweep ... --slurm [--submit]) lists only what is still unfinished.\n";
  s += "#SBATCH --job-name=" + slurm.job_name + "\n";
  s += "#SBATCH --array=" + array + "\n";  // the task id is the point's index in the sweep
  s += "#SBATCH --time=" + slurm.time_limit + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(threads > 0 ? threads : 1) + "\n";
  s += "#SBATCH --ntasks=1\n";
  if (!slurm.partition.empty()) s += "#SBATCH --partition=" + slurm.partition + "\n";
  s += "#SBATCH --output=" + logs + "/slurm-%A_%a.out\n";
  s += "#SBATCH --open-mode=append\n";
  s += "#SBATCH --requeue\n";
  s += "#SBATCH --signal=B:USR1@" + std::to_string(slurm.requeue_before_s) + "\n";
  s += "set -u\n";
  s += "case \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (size_t i : todo) {
    const SweepPoint& p = points[i];
    std::string cmd = "(" + shell_quote(binary);
    for (const std::string& a : train_arguments(spec, p, layout.run_dir(p), threads))
      cmd += " " + shell_quote(a);
    s += "  " + std::to_string(i) + ") name=" + shell_quote(p.name) + "; cmd=" + cmd + ") ;;\n";
  }
  s += "  *) echo \"tdgr sweep: no run has index $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n";
  s += "esac\n";
  s += "log=" + shell_quote(logs) + "/\"$name\".log\n";
  s += "echo \"== $(date -u +%FT%TZ) slurm job $SLURM_JOB_ID (task "
       "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}, "
       "restart ${SLURM_RESTART_COUNT:-0}) on $(hostname)\" >> \"$log\"\n";
  s += "# Slurm sends USR1 before the time limit (--signal): stop the run, which resumes from its newest\n"
       "# checkpoint, and requeue this task.\n";
  s += "requeue() {\n"
       "  echo \"== $(date -u +%FT%TZ) near the time limit: stopping and requeueing\" >> \"$log\"\n"
       "  kill -TERM \"$pid\" 2>/dev/null; wait \"$pid\"\n"
       "  scontrol requeue \"$SLURM_JOB_ID\"\n"
       "  exit 0\n"
       "}\n";
  s += "trap requeue USR1\n";
  s += "\"${cmd[@]}\" >> \"$log\" 2>&1 &\n";
  s += "pid=$!\n";
  s += "wait \"$pid\"\n";
  write_file_atomic(layout.slurm_script(), s);
  fs::permissions(layout.slurm_script(), fs::perms::owner_exec | fs::perms::group_exec,
                  fs::perm_options::add);
  return static_cast<int>(todo.size());
}

void print_sweep_status(const std::vector<SweepPoint>& points, const SweepLayout& layout, std::FILE* to) {
  size_t width = 4;
  for (const SweepPoint& p : points) width = std::max(width, p.name.size());
  std::fprintf(to, "%-*s  %s\n", static_cast<int>(width), "run", "state");
  int complete = 0;
  for (const SweepPoint& p : points) {
    const RunStatus st = run_status(layout.run_dir(p));
    const std::string other = other_configuration(p, layout.run_dir(p));
    complete += st.state == RunState::complete && other.empty();
    std::fprintf(to, "%-*s  %s\n", static_cast<int>(width), p.name.c_str(),
                 other.empty() ? status_text(st).c_str() : ("another configuration: " + other).c_str());
  }
  std::fprintf(to, "%d of %zu complete; tdgr report %s/runs/*\n", complete, points.size(),
               layout.out.c_str());
}

}  // namespace tdgr
