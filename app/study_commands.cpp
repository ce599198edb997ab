// turnlab study / track STUDY.yaml and their merge: runs a study's scenarios x planners in
// parallel run processes, one record per finished run, and builds the study's tables, figures
// and report from the records (docs/studies.md). The run processes isolate the runs from the
// study: a crash or an abort in one becomes that run's "error" record (and its process is
// replaced), and a study interrupted at any point keeps every record already written, so a rerun
// only does what is missing.
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "app/cli.h"
#include "app/render_flags.h"
#include "common/atomic_file.h"
#include "common/embedded_file.h"
#include "logs/outputs.h"
#include "peer/sumo_peer.h"
#include "planner/icmp/icmp_planner.h"
#include "sim/planner_plugin.h"
#include "sim/simulation.h"
#include "study/study.h"
#include "study/study_report.h"
#include "study/track_report.h"

namespace turnlab::app {
namespace {

namespace fs = std::filesystem;

struct StudyFlags {
  bool track = false;  // turnlab track: both drivability models on every plan, tracking figures
  std::string study;
  std::string out;
  int jobs = 0;  // 0: one per core
  std::string shard;
  std::vector<std::string> only;  // run or scenario ids: run only these
  bool keep_logs = false;
  bool figures = true;
  std::string planner_lib;  // the planner "plugin" of the study's planners (docs/plugins.md)
  std::string dask;         // a Dask scheduler's address: the runs go there (docs/cluster.md)
};

struct MergeFlags {
  bool track = false;
  std::vector<std::string> dirs;
  std::string out;
  bool figures = true;
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// "I/N" -> (I, N), 1 <= I <= N.
std::pair<int, int> ParseShard(const std::string& text) {
  int i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n) {
    throw BadInput("--shard " + text + ": expected I/N with 1 <= I <= N, e.g. 2/8");
  }
  return {i, n};
}

// Progress of a study: a bar on a terminal, a plain line every 5 % otherwise.
class Progress {
 public:
  Progress(int total, int skipped) : total_(total), done_(skipped), tty_(isatty(2) != 0) {
    start_ = std::chrono::steady_clock::now();
    if (skipped > 0) {
      std::printf("%d of %d runs already finished in the study folder\n", skipped, total);
      std::fflush(stdout);
    }
  }
  void Finished(bool failed) {
    ++done_;
    failed_ += failed ? 1 : 0;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (tty_) {
      const int width = 30;
      const int filled = total_ > 0 ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d runs, %d failed, %.0f s",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   done_, total_, failed_, elapsed);
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      const int step = std::max(1, total_ / 20);
      if (done_ % step == 0 || done_ == total_) {
        std::printf("study: %d/%d runs, %d failed, %.1f s\n", done_, total_, failed_, elapsed);
        std::fflush(stdout);
      }
    }
  }

 private:
  int total_;
  int done_;
  int failed_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

fs::path RecordPath(const fs::path& out, const std::string& id) {
  return out / "runs" / (id + ".json");
}

// SUMO's left-turner on the run's scenario (peer/sumo_peer.h), its SUMO files kept in
// runs/RUN_ID/sumo/ with --keep-logs and removed otherwise.
sim::RunLog RunPeer(const study::StudyRun& run, const fs::path& out, bool keep_logs) {
  const fs::path work =
      keep_logs ? out / "runs" / run.id / "sumo" : out / "runs" / (run.id + ".sumo");
  sim::RunLog log = peer::RunSumoPeer(run.resolved, peer::SumoOptions{}, work);
  std::error_code ec;
  if (!keep_logs) fs::remove_all(work, ec);
  return log;
}

// The body of one run's process: simulate, score, write the record (and the logs of the case
// run, or of every run with --keep-logs).
void RunOne(const study::StudyRun& run, const fs::path& out, bool keep_logs, bool is_case) {
  study::RunRecord record;
  try {
    const sim::RunLog log =
        study::IsPeer(run.planner) ? RunPeer(run, out, keep_logs) : sim::RunScenario(run.resolved);
    record = study::MakeRunRecord(run, log);
    for (const auto& [dir, wanted] :
         {std::pair{out / "case", is_case}, std::pair{out / "runs" / run.id, keep_logs}}) {
      if (!wanted) continue;
      fs::create_directories(dir);
      WriteFileAtomic(dir / "scene.json", logs::SceneJson(run.resolved));
      logs::WriteRunOutputs(log, dir);
    }
  } catch (const std::exception& e) {
    record = study::FailedRunRecord(run, e.what());
  }
  try {  // a full disk leaves no record (never half of one): the run is redone on a rerun
    WriteFileAtomic(RecordPath(out, run.id), study::RecordJson(record));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run %s: no record written: %s\n", run.id.c_str(), e.what());
  }
}

// Whether the record of `run` exists, reads back and says it did not fail.
bool RecordOk(const fs::path& out, const study::StudyRun& run) {
  const fs::path p = RecordPath(out, run.id);
  if (!fs::exists(p)) return false;
  try {
    const study::RunRecord r = study::ParseRecordJson(ReadText(p), p.string());
    for (const auto& [k, v] : r.row) {
      if (k == "status" && v == "error") return false;
    }
    return true;
  } catch (const std::runtime_error&) {  // not a record: redone like a missing one
    return false;
  }
}

// An exclusive lock on a study folder (flock on DIR/.lock), held while the object lives and
// by the run processes it forks, so two studies never write into one folder at once.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    fs::create_directories(dir);
    const fs::path file = dir / ".lock";
    fd_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
    }
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw BadInput(dir.string() +
                     " is in use by another study (its .lock is held); wait until that study "
                     "ends or use another --out");
    }
  }
  ~FolderLock() { close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// A run process: it reads run indices from `down`, runs each and answers one byte on `up`.
struct Worker {
  pid_t pid = -1;
  int down = -1;     // parent's write end
  int up = -1;       // parent's read end
  int current = -1;  // index of the run it is on, -1 when idle
};

// Runs `runs` in `jobs` worker processes; returns how many failed. A worker runs one run after
// another (so it reuses its memory), and a worker that dies (crash, abort, kill) turns its run
// into an "error" record and is replaced.
int RunPool(const std::vector<study::StudyRun>& runs, const fs::path& out, int jobs, bool keep_logs,
            const study::StudyCase& figure_case, Progress& progress) {
  std::signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe must not kill the study
  std::vector<Worker> workers;
  const auto is_case = [&](const study::StudyRun& run) {
    return !figure_case.planner.empty() && run.cell == figure_case.cell &&
           run.scenario == figure_case.scenario && run.planner == figure_case.planner &&
           run.point == 0;
  };
  const auto start_worker = [&]() {
    int down[2], up[2];
    if (pipe(down) != 0 || pipe(up) != 0) throw std::runtime_error("cannot create a pipe");
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("cannot start a run process (fork failed)");
    if (pid == 0) {
      for (const Worker& w : workers) {  // other workers' pipes: theirs to close
        close(w.down);
        close(w.up);
      }
      close(down[1]);
      close(up[0]);
      int index = 0;
      while (read(down[0], &index, sizeof(index)) == static_cast<ssize_t>(sizeof(index))) {
        const study::StudyRun& run = runs[static_cast<std::size_t>(index)];
        RunOne(run, out, keep_logs, is_case(run));
        const char done = 1;
        if (write(up[1], &done, 1) != 1) break;
      }
      std::_Exit(0);
    }
    close(down[0]);
    close(up[1]);
    workers.push_back({pid, down[1], up[0], -1});
  };
  std::size_t next = 0;
  int failed = 0;
  const auto finish = [&](Worker& w, bool died, int status) {
    const study::StudyRun& run = runs[static_cast<std::size_t>(w.current)];
    if (died && !fs::exists(RecordPath(out, run.id))) {
      const std::string why = WIFSIGNALED(status) ? "the run's process died of signal " +
                                                        std::to_string(WTERMSIG(status))
                                                  : "the run's process exited without a record";
      try {  // on a full disk the run stays without a record and is redone on a rerun
        WriteFileAtomic(RecordPath(out, run.id),
                        study::RecordJson(study::FailedRunRecord(run, why)));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "run %s: %s; no record written: %s\n", run.id.c_str(), why.c_str(),
                     e.what());
      }
    }
    const bool ok = RecordOk(out, run);
    failed += ok ? 0 : 1;
    progress.Finished(!ok);
    w.current = -1;
  };
  const auto assign = [&](Worker& w) {
    if (next >= runs.size()) {
      close(w.down);  // no more work: the worker exits
      w.down = -1;
      return;
    }
    const int index = static_cast<int>(next++);
    w.current = index;
    if (write(w.down, &index, sizeof(index)) != static_cast<ssize_t>(sizeof(index))) {
      // it died meanwhile: poll() sees its pipe close and gives the run an error record
    }
  };
  const int count =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs), runs.size()));
  for (int i = 0; i < count; ++i) start_worker();
  for (Worker& w : workers) assign(w);
  while (!workers.empty()) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.up, POLLIN, 0});
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed while waiting for the runs");
    }
    for (std::size_t i = workers.size(); i-- > 0;) {
      if (fds[i].revents == 0) continue;
      Worker& w = workers[i];
      char done = 0;
      if (read(w.up, &done, 1) == 1) {
        finish(w, false, 0);
        assign(w);
        continue;
      }
      // the worker has gone: after its last run (pipe closed) or dead in the middle of one
      close(w.up);
      if (w.down >= 0) close(w.down);
      int status = 0;
      waitpid(w.pid, &status, 0);
      const bool had_run = w.current >= 0;
      if (had_run) finish(w, true, status);
      workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(i));
      if (had_run && next < runs.size()) {
        start_worker();
        assign(workers.back());
      }
    }
  }
  return failed;
}

// Every record in the study folder `dir`, checked against the study's run ids.
std::vector<study::RunRecord> ReadRecords(const fs::path& dir) {
  std::vector<study::RunRecord> records;
  if (!fs::is_directory(dir / "runs")) return records;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) records.push_back(study::ParseRecordJson(ReadText(f), f.string()));
  return records;
}

// The figures scripts of scripts/, compiled in: {"study_figures", R"turnlab_embed(...)..."}, ...
constexpr EmbeddedFile kScripts[] = {
#include "app/embedded_scripts_data.inc"
};

std::string_view ScriptText(std::string_view name) {
  if (const auto text = FindEmbedded(kScripts, name)) return *text;
  throw std::logic_error("no embedded script " + std::string(name));
}

// Runs `argv` (argv[0] looked up on the PATH unless it holds a slash) with no shell between, so
// no character of a path can become a command; returns its exit status, or -1 when it could not
// be started or was killed.
int RunProgram(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs the figures script `name` on the study folder with `python3 -c TEXT DIR ARGS...`; a
// missing interpreter or matplotlib is a warning, the tables stay.
void RunFiguresScript(std::string_view name, const fs::path& dir,
                      const std::vector<std::string>& args = {}) {
  // Debian's interpreter, where python3-matplotlib lives, before any other on the PATH
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> argv = {python, "-c", std::string(ScriptText(name)), dir.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  if (RunProgram(argv) != 0) {
    std::fprintf(stderr, "warning: the figures script %s.py failed: tables written, no figures\n",
                 std::string(name).c_str());
  }
}

// Writes the study's tables, figures and report from the records in `dir`.
void BuildOutputs(const fs::path& dir, const study::StudySpec& spec, bool figures, bool track) {
  const std::vector<study::RunRecord> records = ReadRecords(dir);
  WriteFileAtomic(dir / "results.csv", study::ResultsCsv(records));
  WriteFileAtomic(dir / "timing.csv", study::TimingCsv(records));
  WriteFileAtomic(dir / "samples.csv", study::SamplesCsv(records));
  WriteFileAtomic(dir / "cycles.csv", study::CyclesCsv(records));
  WriteFileAtomic(dir / "table.md", study::StudyTables(spec, records));
  WriteFileAtomic(dir / "track.csv", study::TrackCsv(spec, records));
  WriteFileAtomic(dir / "track.md", study::TrackTables(spec, records));
  if (figures) {
    // Fig. 12 needs the case run, which a study without `case` does not keep
    std::vector<std::string> only;
    if (!fs::exists(dir / "case" / "drivers.csv")) only = {"--only", "fig13,fig14,fig15,fig16"};
    RunFiguresScript("study_figures", dir, only);
    if (track) RunFiguresScript("track_figures", dir);
  }
  std::vector<std::string> figure_files;
  if (fs::is_directory(dir / "figures")) {
    for (const auto& e : fs::directory_iterator(dir / "figures")) {
      if (e.path().extension() == ".png") figure_files.push_back(e.path().filename().string());
    }
    std::sort(figure_files.begin(), figure_files.end());
  }
  const std::string tables =
      ReadText(dir / "table.md") + (track ? "\n" + ReadText(dir / "track.md") : std::string());
  WriteFileAtomic(dir / "report.html", study::StudyReportHtml(spec, records, tables, figure_files));
  std::printf(
      "study %s: %zu runs in %s: results.csv, timing.csv, samples.csv, cycles.csv, track.csv, "
      "table.md, track.md, %zu figures, report.html\n",
      spec.name.c_str(), records.size(), dir.string().c_str(), figure_files.size());
}

// Prepares the study folder: the study file copied in, or the same one found there.
void PrepareFolder(const fs::path& out, const study::StudySpec& spec) {
  fs::create_directories(out / "runs");
  const fs::path copy = out / "study.yaml";
  if (fs::exists(copy)) {
    if (ReadText(copy) != spec.text) {
      throw BadInput(out.string() +
                     " holds the runs of a different study (its study.yaml differs"
                     " from " +
                     spec.source + "); use another --out or remove the folder");
    }
  } else {
    WriteFileAtomic(copy, spec.text);
  }
}

// The shard of a Slurm job array's task (SLURM_ARRAY_TASK_ID among SLURM_ARRAY_TASK_COUNT tasks
// from SLURM_ARRAY_TASK_MIN, docs/cluster.md) when --shard is not given; "" outside one.
std::string SlurmShard() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr || count == nullptr) return "";
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const auto number = [](const char* name, const char* text) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < 0 || v > 1000000) {
      throw BadInput(std::string(name) + "=" + text + ": expected a whole number");
    }
    return static_cast<int>(v);
  };
  const int i = number("SLURM_ARRAY_TASK_ID", id) -
                (min != nullptr ? number("SLURM_ARRAY_TASK_MIN", min) : 0) + 1;
  const std::string shard =
      std::to_string(i) + "/" + std::to_string(number("SLURM_ARRAY_TASK_COUNT", count));
  std::printf("study: shard %s from SLURM_ARRAY_TASK_ID\n", shard.c_str());
  ParseShard(shard);  // within 1..N, else bad input naming it
  return shard;
}

// `--only ID,...`: the runs whose run id (CELL-KKK-PLANNER) or scenario id (CELL-KKK, every
// planner of it) is listed; an id that names no run of the study (or shard) is bad input.
std::vector<study::StudyRun> OnlyRuns(std::vector<study::StudyRun> runs,
                                      const std::vector<std::string>& ids) {
  const std::set<std::string> wanted(ids.begin(), ids.end());
  std::set<std::string> found;
  std::vector<study::StudyRun> kept;
  for (auto& r : runs) {
    const std::string scenario = r.id.substr(0, r.id.size() - r.planner.size() - 1);
    for (const std::string& id : {r.id, scenario}) {
      if (wanted.count(id) > 0) found.insert(id);
    }
    if (wanted.count(r.id) > 0 || wanted.count(scenario) > 0) kept.push_back(std::move(r));
  }
  for (const std::string& id : wanted) {
    if (found.count(id) == 0) {
      throw BadInput("--only " + id +
                     ": no run or scenario of the study has this id (run ids "
                     "are CELL-KKK-PLANNER, scenario ids CELL-KKK, as in "
                     "results.csv)");
    }
  }
  return kept;
}

// `--dask ADDRESS`: the study runs on that Dask cluster through the Python module
// (python/turnlab/study.py), which this binary's build or install carries.
int RunStudyOnDask(const StudyFlags& f, const std::string& shard) {
  if (!f.planner_lib.empty()) throw BadInput("--planner-lib: not available with --dask");
  if (!f.only.empty()) throw BadInput("--only: not available with --dask");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::string pythonpath;
  for (const fs::path dir :
       {exe.parent_path() / TURNLAB_PYTHON_INSTALL_DIR, fs::path(TURNLAB_PYTHON_BUILD_DIR)}) {
    if (fs::exists(dir / "turnlab" / "study.py", ec)) {
      pythonpath = dir.lexically_normal().string();
      break;
    }
  }
  if (pythonpath.empty()) {
    throw RunError("--dask needs the Python module turnlab, found neither installed nor built");
  }
  if (const char* old = std::getenv("PYTHONPATH"); old != nullptr && *old != '\0') {
    pythonpath += ":" + std::string(old);
  }
  setenv("PYTHONPATH", pythonpath.c_str(), 1);
  if (!exe.empty()) setenv("TURNLAB_BINARY", exe.c_str(), 1);  // the merge runs this binary
  std::vector<std::string> argv = {fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3",
                                   "-m",
                                   "turnlab.study",
                                   f.study,
                                   "--dask",
                                   f.dask};
  if (!f.out.empty()) argv.insert(argv.end(), {"--out", f.out});
  if (!shard.empty()) argv.insert(argv.end(), {"--shard", shard});
  if (f.keep_logs) argv.push_back("--keep-logs");
  if (!f.figures) argv.push_back("--no-figures");
  if (f.track) argv.push_back("--track");
  std::fflush(stdout);
  const int code = RunProgram(argv);
  return code < 0 ? kExitRunError : code;
}

int RunStudy(const StudyFlags& f) {
  const std::string shard = f.shard.empty() ? SlurmShard() : f.shard;
  if (!f.dask.empty()) return RunStudyOnDask(f, shard);
  if (!f.planner_lib.empty())
    sim::LoadPlannerPlugin(f.planner_lib);  // the run processes inherit it
  const study::StudySpec spec = study::LoadStudyFile(f.study);
  if (std::count(spec.planners.begin(), spec.planners.end(), "plugin") > 0 &&
      !sim::PlannerPluginLoaded()) {
    throw BadInput(f.study + ": planners lists plugin: pass --planner-lib PATH.so");
  }
  std::vector<study::StudyRun> runs = study::ExpandStudy(spec);
  if (f.track) {  // every plan checked by both vehicle models (docs/tracking.md)
    for (auto& r : runs) r.resolved.simulation.check_drivability = true;
  }
  const std::size_t total = runs.size();
  if (!shard.empty()) {
    const auto [i, n] = ParseShard(shard);
    runs = study::ShardOf(std::move(runs), i, n);
  }
  if (!f.only.empty()) runs = OnlyRuns(std::move(runs), f.only);
  const fs::path out = !f.out.empty() ? fs::path(f.out)
                       : f.track      ? fs::path("out") / "track" / spec.name
                                      : fs::path("out") / "studies" / spec.name;
  const FolderLock lock(out);
  PrepareFolder(out, spec);
  // to run: the runs without a valid record, and those whose record is an error (retried)
  std::vector<study::StudyRun> pending;
  for (const auto& r : runs) {
    if (RecordOk(out, r)) continue;
    std::error_code ec;
    fs::remove(RecordPath(out, r.id), ec);
    pending.push_back(r);
  }
  const int jobs =
      f.jobs > 0 ? f.jobs : std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  std::printf("study %s: %zu runs (%zu scenarios x %zu planners%s), %zu to run, %d jobs\n",
              spec.name.c_str(), runs.size(), total / spec.planners.size(), spec.planners.size(),
              shard.empty() ? "" : (", shard " + shard + " of them").c_str(), pending.size(), jobs);
  (void)planner::DefaultConflictModels();  // loaded once, shared by the run processes
  Progress progress(static_cast<int>(runs.size()), static_cast<int>(runs.size() - pending.size()));
  const auto start = std::chrono::steady_clock::now();
  const int failed_now = RunPool(pending, out, jobs, f.keep_logs, spec.figure_case, progress);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("study %s: %zu runs done in %.1f s wall, %d failed\n", spec.name.c_str(),
              pending.size(), wall, failed_now);
  BuildOutputs(out, spec, f.figures, f.track);
  // the exit status is that of every run of the study (or shard): an error or a missing record
  const auto failed = std::count_if(runs.begin(), runs.end(),
                                    [&](const study::StudyRun& r) { return !RecordOk(out, r); });
  if (failed > 0) {
    std::printf("study %s: %td of %zu runs failed or have no record; rerun to retry them\n",
                spec.name.c_str(), failed, runs.size());
  }
  return failed > 0 ? kExitRunError : kExitOk;
}

int MergeStudies(const MergeFlags& f) {
  const fs::path out = f.out.empty() ? fs::path(f.dirs.front()) : fs::path(f.out);
  std::string text;
  for (const auto& d : f.dirs) {
    const fs::path copy = fs::path(d) / "study.yaml";
    if (!fs::exists(copy)) throw BadInput(d + ": not a study folder (no study.yaml)");
    const std::string t = ReadText(copy);
    if (!text.empty() && t != text) {
      throw BadInput(d + ": holds a different study than " + f.dirs.front() +
                     " (study.yaml differs)");
    }
    text = t;
  }
  // the study file is read back from the copy, so relative scenario paths must still resolve:
  // they are resolved against the current folder
  const study::StudySpec spec = study::LoadStudyText(
      text, (fs::path(f.dirs.front()) / "study.yaml").string(), fs::current_path());
  const FolderLock lock(out);
  fs::create_directories(out / "runs");
  if (!fs::exists(out / "study.yaml")) WriteFileAtomic(out / "study.yaml", text);
  int copied = 0;
  for (const auto& d : f.dirs) {
    if (fs::equivalent(fs::path(d), out)) continue;
    for (const auto& rec : ReadRecords(d)) {
      WriteFileAtomic(RecordPath(out, rec.id), study::RecordJson(rec));
      ++copied;
    }
    if (fs::exists(fs::path(d) / "case") && !fs::exists(out / "case")) {
      fs::copy(fs::path(d) / "case", out / "case", fs::copy_options::recursive);
    }
  }
  std::printf("merged %d run records into %s\n", copied, out.string().c_str());
  BuildOutputs(out, spec, f.figures, f.track);
  return kExitOk;
}

}  // namespace

namespace {

// `study` and `track` take the same study files and flags; `track` also checks every plan
// with both vehicle models and draws error against each swept parameter.
void AddStudyLikeCommand(CLI::App& app, Action& action, bool track) {
  auto flags = std::make_shared<StudyFlags>();
  flags->track = track;
  CLI::App* study = app.add_subcommand(
      track ? "track" : "study",
      track ? "Run a tracking-error study: executed vs planned motion over swept parameters"
            : "Run a study (scenarios x planners) in parallel and build its tables and report");
  study->add_option(
      "study", flags->study,
      track ? "Study file (YAML, docs/tracking.md)" : "Study file (YAML, docs/studies.md)");
  study->add_option("--out", flags->out,
                    track ? "Study folder (default out/track/<study name>)"
                          : "Study folder (default out/studies/<study name>)");
  study->add_option("--jobs", flags->jobs, "Runs at a time (default: one per core)")
      ->check(CLI::Range(1, 256));
  study->add_option("--shard", flags->shard, "Run only slice I of N (1-based), e.g. 2/8");
  study
      ->add_option("--only", flags->only,
                   "Run only these runs or scenarios (ids as in results.csv, comma-separated)")
      ->delimiter(',');
  study->add_flag("--keep-logs", flags->keep_logs, "Write every run's logs into runs/<run id>/");
  study->add_option("--planner-lib", flags->planner_lib,
                    "Planner plug-in (docs/plugins.md), the study's planner plugin");
  study->add_option("--dask", flags->dask,
                    "Run on the Dask cluster of this scheduler address (docs/cluster.md)");
  study->add_flag("!--no-figures", flags->figures, "Skip the matplotlib figures");

  auto merge = std::make_shared<MergeFlags>();
  merge->track = track;
  CLI::App* merge_cmd =
      study->add_subcommand("merge", "Join the folders of study shards and rebuild the outputs");
  merge_cmd->add_option("dirs", merge->dirs, "Study folders of the same study")->required();
  merge_cmd->add_option("--out", merge->out, "Merged folder (default: the first folder)");
  merge_cmd->add_flag("!--no-figures", merge->figures, "Skip the matplotlib figures");
  merge_cmd->callback([&action, merge] { action = [merge] { return MergeStudies(*merge); }; });

  study->callback([&action, flags, study] {
    if (study->got_subcommand("merge")) return;
    if (flags->study.empty()) throw CLI::RequiredError("study");
    action = [flags] { return RunStudy(*flags); };
  });
}

}  // namespace

void AddStudyCommands(CLI::App& app, Action& action) {
  AddStudyLikeCommand(app, action, /*track=*/false);
  AddStudyLikeCommand(app, action, /*track=*/true);
}

}  // namespace turnlab::app
