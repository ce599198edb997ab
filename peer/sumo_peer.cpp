#include "peer/sumo_peer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "peer/sumo_export.h"
#include "peer/sumo_outputs.h"

extern char** environ;

namespace turnlab::peer {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last lines of a child's output, for a failure's message.
std::string Tail(const fs::path& log, std::size_t lines = 8) {
  const std::string text = ReadText(log);
  std::size_t pos = text.size(), count = 0;
  while (pos > 0 && count <= lines) {
    pos = text.rfind('\n', pos - 1);
    if (pos == std::string::npos) {
      pos = 0;
      break;
    }
    ++count;
  }
  std::string tail = text.substr(pos);
  while (!tail.empty() && (tail.front() == '\n')) tail.erase(0, 1);
  return tail.empty() ? "(no output)" : tail;
}

// Runs `argv` in `dir` with its stdout and stderr into `log`; kills it after `limit_s` [s] of
// wall time. Throws RunError when it cannot start, fails or overruns.
void RunChild(const std::vector<std::string>& argv, const fs::path& dir, const fs::path& log,
              double limit_s) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // the child runs in `dir` (glibc's addchdir), so the relative names it is given land there
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  const std::string name = fs::path(argv[0]).filename().string();
  if (rc != 0) throw RunError("cannot start " + argv[0] + ": " + std::strerror(rc));
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) throw RunError("lost the " + name + " process");
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > limit_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      throw RunError(name + " did not finish within " + FormatG(limit_s, 6) +
                     " s (--time-limit); its inputs and output are in " + dir.string() +
                     "; last output:\n" + Tail(log));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status)
                                ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status));
    throw RunError(name + " " + how + "; its inputs and output are in " + dir.string() +
                   "; last output:\n" + Tail(log));
  }
}

}  // namespace

std::string FindTool(const std::string& tool, const std::string& flag) {
  const std::string install =
      "install Debian's package sumo (scripts/install-deps.sh does) or pass " + flag + " PATH";
  if (tool.find('/') != std::string::npos) {
    if (access(tool.c_str(), X_OK) != 0) {
      throw InputError(flag + " " + tool + ": no such executable; " + install);
    }
    return fs::absolute(tool).string();
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / tool;
    if (access(candidate.c_str(), X_OK) == 0) return fs::absolute(candidate).string();
  }
  throw InputError(tool + ": not found on the PATH; " + install);
}

sim::RunLog RunSumoPeer(const sim::Scenario& scenario, const SumoOptions& options,
                        const fs::path& work_dir) {
  const std::string netconvert = FindTool(options.netconvert, "--netconvert");
  const std::string sumo = FindTool(options.sumo, "--sumo");
  const SumoExport input = ExportScenario(scenario);  // exit 2 before anything is written

  // the inputs, as SUMO reads them
  fs::create_directories(work_dir);
  const fs::path dir = fs::absolute(work_dir);
  WriteFileAtomic(dir / "net.nod.xml", input.nodes);
  WriteFileAtomic(dir / "net.edg.xml", input.edges);
  WriteFileAtomic(dir / "net.con.xml", input.connections);
  WriteFileAtomic(dir / "routes.rou.xml", input.routes);
  std::vector<std::string> build = {
      netconvert,    "--node-files",       "net.nod.xml", "--edge-files",
      "net.edg.xml", "--connection-files", "net.con.xml", "--offset.disable-normalization",
      "true",        "--no-turnarounds",   "true",        "--xml-validation",
      "never",       "--output-file",      "net.net.xml"};
  if (!input.tls.empty()) {
    WriteFileAtomic(dir / "net.tll.xml", input.tls);
    build.insert(build.end() - 2, {"--tllogic-files", "net.tll.xml"});
  }
  RunChild(build, dir, dir / "netconvert.log", options.time_limit_s);

  // the run: SSM and FCD on, collisions inside the junction checked and only reported
  const double dt = scenario.simulation.physics_dt_s;
  std::vector<std::string> run = {sumo,
                                  "--net-file",
                                  "net.net.xml",
                                  "--route-files",
                                  "routes.rou.xml",
                                  "--step-length",
                                  FormatExact(dt),
                                  "--begin",
                                  "0",
                                  "--end",
                                  FormatExact(scenario.duration_s),
                                  "--seed",
                                  std::to_string(scenario.seed),
                                  "--fcd-output",
                                  "fcd.xml",
                                  "--fcd-output.acceleration",
                                  "true",
                                  "--fcd-output.attributes",
                                  "x,y,angle,speed,acceleration",
                                  "--device.ssm.explicit",
                                  "ego",
                                  "--device.ssm.measures",
                                  "TTC DRAC PET",
                                  "--device.ssm.file",
                                  "ssm.xml",
                                  "--collision.check-junctions",
                                  "true",
                                  "--collision.action",
                                  "warn",
                                  "--collision-output",
                                  "collisions.xml",
                                  "--time-to-teleport",
                                  "-1",
                                  "--xml-validation",
                                  "never",
                                  "--no-step-log",
                                  "true"};
  if (!input.additional.empty()) {
    WriteFileAtomic(dir / "signal.add.xml", input.additional);
    run.insert(run.end(), {"--additional-files", "signal.add.xml"});
  }
  // SUMO cannot stop when its ego is done: it runs to a horizon, doubled (same seed, same first
  // seconds) until the ego has finished or duration_s is reached
  const auto end_arg =
      static_cast<std::size_t>(std::find(run.begin(), run.end(), "--end") - run.begin()) + 1;
  double horizon =
      std::min(scenario.duration_s,
               options.first_horizon_s + (scenario.signal.enabled ? scenario.signal.cycle_s : 0.0));
  while (true) {
    run[end_arg] = FormatExact(horizon);
    RunChild(run, dir, dir / "sumo.log", options.time_limit_s);
    sim::RunLog log = ReadSumoRun(scenario, ReadText(dir / "fcd.xml"),
                                  ReadText(dir / "collisions.xml"), (dir / "fcd.xml").string());
    const bool ego_left = log.ego.back().state.t < horizon - 1.0;
    if (log.status != sim::RunStatus::kTimeout || ego_left || horizon >= scenario.duration_s) {
      return log;
    }
    horizon = std::min(scenario.duration_s, 2.0 * horizon);
  }
}

}  // namespace turnlab::peer
