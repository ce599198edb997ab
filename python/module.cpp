// The Python module's C++ half, turnlab._turnlab (docs/python.md): scenarios, runs with a shipped
// or a Python planner, run folders, and the step API. python/turnlab/__init__.py wraps it; the
// logs cross as the text of their files (logs/outputs.h), so Python reads what a run folder holds.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"
#include "eval/metrics.h"
#include "logs/outputs.h"
#include "logs/run_folder.h"
#include "peer/sumo_peer.h"
#include "sim/embedded_scenarios.h"
#include "sim/planner_plugin.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"
#include "study/study.h"

namespace py = pybind11;

namespace turnlab::python {
namespace {

using planner::PlanningSnapshot;
using planner::PlanResult;

// A plan as Python gives it: a decision and samples of the motion along the nominal path (or
// along the polyline `path_x`, `path_y` when given).
struct PyPlan {
  std::string decision = "yield";
  std::vector<double> t, s, speed, accel, jerk;
  std::vector<double> path_x, path_y;
  std::string message;
};

// The planner's view of the run's intersection (PlannerContext of docs/python.md).
struct Context {
  std::shared_ptr<const world::Intersection> intersection;  // a copy: valid after the run too
  double planning_dt_s = 0.1;
  int seed = 0;
};

// Turns a Python plan into a PlanResult along `intersection`'s nominal path; throws InputError
// naming the field for a malformed plan.
PlanResult ToPlanResult(const PyPlan& p, const world::Intersection& intersection) {
  const auto fail = [](const std::string& what) { throw InputError("turnlab.Plan: " + what); };
  if (p.decision != "go" && p.decision != "yield") {
    fail("decision = " + p.decision + ": expected go or yield");
  }
  const std::size_t n = p.t.size();
  if (n == 0 || p.s.size() != n || p.speed.size() != n ||
      (!p.accel.empty() && p.accel.size() != n) || (!p.jerk.empty() && p.jerk.size() != n)) {
    fail("t, s, speed (and accel, jerk when given) must be non-empty and of one length");
  }
  PlanResult r;
  r.decision = p.decision == "go" ? planner::PlanDecision::kGo : planner::PlanDecision::kYield;
  r.message = p.message;
  if (!p.path_x.empty()) {
    if (p.path_x.size() != p.path_y.size() || p.path_x.size() < 2) {
      fail("path_x and path_y must have one length of at least 2");
    }
    std::vector<Vec2> vertices;
    for (std::size_t i = 0; i < p.path_x.size(); ++i)
      vertices.push_back({p.path_x[i], p.path_y[i]});
    r.trajectory.path = Path::FromPolyline(vertices);
  } else {
    r.trajectory.path = intersection.nominal_path();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && !(p.t[i] > p.t[i - 1])) fail("t must increase");
    const PathPoint q = r.trajectory.path.At(p.s[i]);
    r.trajectory.points.push_back({p.t[i], p.s[i], q.position, q.heading, q.curvature, p.speed[i],
                                   p.accel.empty() ? 0.0 : p.accel[i],
                                   p.jerk.empty() ? 0.0 : p.jerk[i]});
  }
  return r;
}

// turnlab.Planner: Python subclasses implement plan(snapshot) -> Plan and may override
// setup(context); the run loop calls them as it calls a shipped planner.
class PyPlanner : public planner::Planner {
 public:
  virtual ~PyPlanner() = default;
  virtual std::string py_name() const { return "python"; }
  virtual void setup(const Context&) {}
  virtual PyPlan plan(const PlanningSnapshot& snapshot) = 0;

  std::string_view name() const override {
    name_ = py_name();
    return name_;
  }
  PlanResult Plan(const PlanningSnapshot& snapshot) override {
    return ToPlanResult(plan(snapshot), *intersection_);
  }
  void Bind(const world::Intersection& intersection) { intersection_ = &intersection; }

 private:
  const world::Intersection* intersection_ = nullptr;
  mutable std::string name_;
};

class PyPlannerTrampoline : public PyPlanner {
 public:
  // the `name` attribute of the Python object (a class attribute or a property)
  std::string py_name() const override {
    py::gil_scoped_acquire gil;
    const py::object self = py::cast(static_cast<const PyPlanner*>(this));
    const py::object n = py::getattr(self, "name", py::none());
    return py::isinstance<py::str>(n) ? n.cast<std::string>() : std::string("python");
  }
  void setup(const Context& context) override {
    PYBIND11_OVERRIDE(void, PyPlanner, setup, context);
  }
  PyPlan plan(const PlanningSnapshot& snapshot) override {
    PYBIND11_OVERRIDE_PURE(PyPlan, PyPlanner, plan, snapshot);
  }
};

// A non-owning planner that forwards to the Python object (which Python keeps alive).
class Forward : public planner::Planner {
 public:
  explicit Forward(PyPlanner& p) : p_(p) {}
  std::string_view name() const override { return p_.name(); }
  PlanResult Plan(const PlanningSnapshot& s) override { return p_.Plan(s); }

 private:
  PyPlanner& p_;
};

sim::PlannerFactory PythonFactory(PyPlanner& p, const sim::Scenario& scenario) {
  return [&p, &scenario](const world::Intersection& ix) -> std::unique_ptr<planner::Planner> {
    p.Bind(ix);
    p.setup(Context{std::make_shared<world::Intersection>(ix), scenario.simulation.planning_dt_s,
                    scenario.seed});
    return std::make_unique<Forward>(p);
  };
}

sim::Scenario LoadScenario(const std::string& argument) {
  constexpr std::string_view kPrefix = "embedded:";
  if (argument.rfind(kPrefix, 0) == 0)
    return sim::LoadEmbeddedScenario(argument.substr(kPrefix.size()));
  return sim::LoadScenarioFile(argument);
}

// A YAML node as Python: a dict, a list, or a scalar read as int, float, bool or string.
py::object ToPython(const YAML::Node& node) {
  if (node.IsMap()) {
    py::dict d;
    for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = ToPython(kv.second);
    return d;
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& item : node) l.append(ToPython(item));
    return l;
  }
  if (!node.IsScalar()) return py::none();
  const std::string text = node.Scalar();
  if (node.Tag() != "!") {  // plain (unquoted) scalars may be numbers or flags
    long long i = 0;
    double x = 0.0;
    bool b = false;
    if (YAML::convert<long long>::decode(node, i)) return py::int_(i);
    if (YAML::convert<double>::decode(node, x)) return py::float_(x);
    if (YAML::convert<bool>::decode(node, b)) return py::bool_(b);
  }
  return py::str(text);
}

// The value at the dotted path `path` of the scenario (as its scenario.yaml holds it); throws
// InputError naming the path for one that names no field or section.
py::object ScenarioGet(const sim::Scenario& scenario, const std::string& path) {
  YAML::Node node = YAML::Load(sim::SaveScenarioYaml(scenario));
  std::string walked;
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    const std::string key = path.substr(start, dot - start);
    walked += (walked.empty() ? "" : ".") + key;
    if (!node.IsMap() || !node[key]) {
      throw InputError("get(" + path + "): " + walked + ": no such field");
    }
    node = node[key];
    start = dot + 1;
  }
  return ToPython(node);
}

// Checks that the scenario's planner can be made (its options, a user's models): InputError.
void CheckPlanner(const sim::Scenario& s) {
  sim::MakePlanner(s.planner.name, s, sim::MakeIntersection(s));
}

// The step API: the run loop runs on a thread of its own and its planner hands each snapshot to
// Python and waits for Python's plan, so the loop, its checks and its log are the ones of every
// run. Only this thread and the caller touch the fields below, under `mutex_`.
class Stepper {
 public:
  explicit Stepper(sim::Scenario scenario) : scenario_(std::move(scenario)) {
    scenario_.planner.name = "plugin";  // a planner not shipped, as in run_python
  }
  ~Stepper() { Stop(); }

  // Starts a run with `seed`; returns the first snapshot (none when the run ended before it).
  std::optional<PlanningSnapshot> Reset(int seed) {
    Stop();
    scenario_.seed = seed;
    {
      std::lock_guard lock(mutex_);
      state_ = State{};
    }
    thread_ = std::thread([this] {
      sim::RunLog log = sim::RunScenario(scenario_, [this](const world::Intersection& ix) {
        intersection_ = &ix;
        return std::make_unique<Bridge>(*this);
      });
      std::lock_guard lock(mutex_);
      state_.log = std::move(log);
      state_.finished = true;
      cv_.notify_all();
    });
    return WaitSnapshot();
  }

  // Gives the plan of the current cycle; returns the next snapshot, none when the run ended.
  std::optional<PlanningSnapshot> Step(const PyPlan& plan) {
    PlanResult result;
    {
      std::lock_guard lock(mutex_);
      if (!state_.snapshot) throw InputError("turnlab.Env.step: call reset(seed) first");
      result = ToPlanResult(plan, *intersection_);
      state_.plan = std::move(result);
      state_.snapshot.reset();
      cv_.notify_all();
    }
    return WaitSnapshot();
  }

  bool finished() {
    std::lock_guard lock(mutex_);
    return state_.finished;
  }
  const sim::RunLog& log() {
    std::lock_guard lock(mutex_);
    if (!state_.finished) throw InputError("turnlab.Env: the run has not ended");
    return state_.log;
  }
  const sim::Scenario& scenario() const { return scenario_; }
  const world::Intersection* intersection() const { return intersection_; }

 private:
  struct State {
    std::optional<PlanningSnapshot> snapshot;  // waiting for a plan
    std::optional<PlanResult> plan;            // given, not yet taken by the loop
    bool finished = false;
    bool stop = false;
    sim::RunLog log;
  };
  class Bridge : public planner::Planner {
   public:
    explicit Bridge(Stepper& s) : s_(s) {}
    std::string_view name() const override { return "python-step"; }
    PlanResult Plan(const PlanningSnapshot& snapshot) override {
      std::unique_lock lock(s_.mutex_);
      s_.state_.snapshot = snapshot;
      s_.cv_.notify_all();
      s_.cv_.wait(lock, [&] { return s_.state_.plan.has_value() || s_.state_.stop; });
      if (s_.state_.stop) throw RunError("the step run was reset or closed");
      PlanResult r = std::move(*s_.state_.plan);
      s_.state_.plan.reset();
      return r;
    }

   private:
    Stepper& s_;
  };

  std::optional<PlanningSnapshot> WaitSnapshot() {
    py::gil_scoped_release release;
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return state_.snapshot.has_value() || state_.finished; });
    if (state_.finished) return std::nullopt;
    return state_.snapshot;
  }
  void Stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard lock(mutex_);
      state_.stop = true;
      cv_.notify_all();
    }
    py::gil_scoped_release release;
    thread_.join();
  }

  sim::Scenario scenario_;
  const world::Intersection* intersection_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  State state_;
  std::thread thread_;
};

// The files of a run, as text: what WriteRunOutputs writes, and scene.json.
py::dict RunTexts(const sim::RunLog& log, const sim::Scenario& scenario) {
  py::dict d;
  d["scenario.yaml"] = sim::SaveScenarioYaml(log.scenario);
  d["scene.json"] = logs::SceneJson(scenario);
  d["tracks.csv"] = logs::TracksCsv(log);
  d["ego.csv"] = logs::EgoCsv(log);
  d["drivers.csv"] = logs::DriversCsv(log);
  d["plans.jsonl"] = logs::PlansJsonl(log);
  d["summary.json"] = logs::SummaryJson(log);
  return d;
}

// The run handle Python keeps: the log and its scenario, writable as a run folder.
struct Run {
  sim::RunLog log;
  sim::Scenario scenario;
};

void WriteRun(const Run& run, const std::string& dir) {
  std::filesystem::create_directories(dir);
  WriteFileAtomic(std::filesystem::path(dir) / "scene.json", logs::SceneJson(run.scenario));
  logs::WriteRunOutputs(run.log, dir);
}

// A study's runs for turnlab.study (python/turnlab/study.py): expanded once per process (a Dask
// worker keeps it), each run then simulated and turned into the record a local study writes.
class StudyPlan {
 public:
  StudyPlan(const std::string& text, const std::string& source, const std::string& base_dir,
            bool track)
      : spec_(study::LoadStudyText(text, source, base_dir)), runs_(study::ExpandStudy(spec_)) {
    if (track) {  // every plan checked by both vehicle models, as turnlab track does
      for (auto& r : runs_) r.resolved.simulation.check_drivability = true;
    }
  }
  std::vector<std::string> ids() const {
    std::vector<std::string> out;
    for (const auto& r : runs_) out.push_back(r.id);
    return out;
  }
  const std::string& name() const { return spec_.name; }
  const std::string& text() const { return spec_.text; }
  // Whether run `i` is the study's figure case, whose logs go to the study's case/ folder.
  bool IsCase(std::size_t i) const {
    const auto& fc = spec_.figure_case;
    const study::StudyRun& r = runs_.at(i);
    return !fc.planner.empty() && r.cell == fc.cell && r.scenario == fc.scenario &&
           r.planner == fc.planner && r.point == 0;
  }
  // SUMO's left-turner on the run's scenario (peer/sumo_peer.h), in a temporary folder.
  static sim::RunLog RunPeer(const study::StudyRun& run) {
    std::string dir = (std::filesystem::temp_directory_path() / "turnlab_peer_XXXXXX").string();
    if (mkdtemp(dir.data()) == nullptr) throw RunError("cannot create a folder for SUMO's files");
    struct Remove {
      std::string dir;
      ~Remove() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
      }
    } remove{dir};
    return peer::RunSumoPeer(run.resolved, peer::SumoOptions{}, dir);
  }
  // Simulates run `i`: its record (RecordJson) and, when `with_files`, its run folder's files.
  std::pair<std::string, std::optional<std::map<std::string, std::string>>> Run(std::size_t i,
                                                                                bool with_files) {
    const study::StudyRun& run = runs_.at(i);
    study::RunRecord record;
    std::optional<std::map<std::string, std::string>> files;
    try {
      const sim::RunLog log =
          study::IsPeer(run.planner) ? RunPeer(run) : sim::RunScenario(run.resolved);
      record = study::MakeRunRecord(run, log);
      if (with_files) {
        files = std::map<std::string, std::string>{
            {"scene.json", logs::SceneJson(run.resolved)},
            {"scenario.yaml", sim::SaveScenarioYaml(log.scenario)},
            {"tracks.csv", logs::TracksCsv(log)},
            {"ego.csv", logs::EgoCsv(log)},
            {"drivers.csv", logs::DriversCsv(log)},
            {"plans.jsonl", logs::PlansJsonl(log)},
            {"summary.json", logs::SummaryJson(log)}};
      }
    } catch (const std::exception& e) {
      record = study::FailedRunRecord(run, e.what());
    }
    return {study::RecordJson(record), std::move(files)};
  }

 private:
  study::StudySpec spec_;
  std::vector<study::StudyRun> runs_;
};

}  // namespace
}  // namespace turnlab::python

PYBIND11_MODULE(_turnlab, m) {
  using namespace turnlab;
  using namespace turnlab::python;
  m.doc() = "C++ core of the turnlab Python module (use the package turnlab, docs/python.md).";
  m.attr("BUILD_BINARY") = TURNLAB_BUILD_BINARY;  // the turnlab binary of this build

  // InputError (exit status 2 on the command line) is turnlab.InputError, a ValueError
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      input_error(e.what());
    }
  });

  py::class_<Vec2>(m, "Vec2").def_readonly("x", &Vec2::x).def_readonly("y", &Vec2::y);
  py::class_<VehicleState>(m, "VehicleState", "State of a vehicle at one instant (SI units).")
      .def_readonly("t", &VehicleState::t)
      .def_property_readonly("x", [](const VehicleState& s) { return s.position.x; })
      .def_property_readonly("y", [](const VehicleState& s) { return s.position.y; })
      .def_readonly("yaw", &VehicleState::yaw)
      .def_readonly("speed", &VehicleState::speed)
      .def_readonly("accel", &VehicleState::accel)
      .def_readonly("yaw_rate", &VehicleState::yaw_rate)
      .def_readonly("steer", &VehicleState::steer);
  py::class_<planner::OncomingObservation>(m, "OncomingVehicle",
                                           "An oncoming vehicle at the planning instant: lane, "
                                           "front-bumper station s [m] along it, state (footprint "
                                           "centre), length and width [m].")
      .def_readonly("id", &planner::OncomingObservation::id)
      .def_readonly("lane", &planner::OncomingObservation::lane)
      .def_readonly("s", &planner::OncomingObservation::s)
      .def_readonly("state", &planner::OncomingObservation::state)
      .def_property_readonly("length",
                             [](const planner::OncomingObservation& v) { return v.box.length; })
      .def_property_readonly("width",
                             [](const planner::OncomingObservation& v) { return v.box.width; });
  py::class_<planner::PlanningSnapshot>(
      m, "Snapshot",
      "What a planner sees each cycle: time t [s], the ego (rear axle) and vehicles.")
      .def_readonly("t", &planner::PlanningSnapshot::t)
      .def_readonly("ego", &planner::PlanningSnapshot::ego)
      .def_readonly("vehicles", &planner::PlanningSnapshot::vehicles);

  py::class_<world::OncomingLane>(
      m, "OncomingLane",
      "An oncoming lane: its conflict zone in lane stations (zone_in_s, zone_out_s) and in ego "
      "stations along the nominal path (ego_in_s, ego_out_s) [m].")
      .def_readonly("index", &world::OncomingLane::index)
      .def_readonly("zone_in_s", &world::OncomingLane::zone_in_s)
      .def_readonly("zone_out_s", &world::OncomingLane::zone_out_s)
      .def_readonly("conflict_s", &world::OncomingLane::conflict_s)
      .def_readonly("ego_in_s", &world::OncomingLane::ego_in_s)
      .def_readonly("ego_out_s", &world::OncomingLane::ego_out_s)
      .def_readonly("ego_cross_s", &world::OncomingLane::ego_cross_s);
  py::class_<Context>(
      m, "Context",
      "The run's intersection as a planner needs it: the nominal left-turn path (station, "
      "curvature, position), the hold, stop and exit stations [m] and the oncoming lanes.")
      .def_readonly("planning_dt_s", &Context::planning_dt_s)
      .def_readonly("seed", &Context::seed)
      .def_property_readonly("hold_s", [](const Context& c) { return c.intersection->hold_s(); })
      .def_property_readonly("stop_line_s",
                             [](const Context& c) { return c.intersection->ego_stop_line_s(); })
      .def_property_readonly("exit_line_s",
                             [](const Context& c) { return c.intersection->exit_line_s(); })
      .def_property_readonly(
          "path_length", [](const Context& c) { return c.intersection->nominal_path().length(); })
      .def_property_readonly("lanes",
                             [](const Context& c) { return c.intersection->oncoming_lanes(); })
      .def(
          "station",
          [](const Context& c, double x, double y) {
            return c.intersection->nominal_path().Project({x, y}).s;
          },
          py::arg("x"), py::arg("y"))
      .def(
          "curvature",
          [](const Context& c, double s) { return c.intersection->nominal_path().CurvatureAt(s); },
          py::arg("s"))
      .def(
          "position",
          [](const Context& c, double s) {
            const Vec2 p = c.intersection->nominal_path().PositionAt(s);
            return std::pair{p.x, p.y};
          },
          py::arg("s"));

  py::class_<PyPlan>(
      m, "Plan",
      "A plan: decision \"go\" or \"yield\" and samples t [s, absolute], s [m] along the nominal "
      "path (or along the polyline path_x, path_y), speed [m/s], accel [m/s^2], jerk.")
      .def(py::init([](std::string decision, std::vector<double> t, std::vector<double> s,
                       std::vector<double> speed, std::vector<double> accel,
                       std::vector<double> jerk, std::vector<double> path_x,
                       std::vector<double> path_y, std::string message) {
             return PyPlan{std::move(decision), std::move(t),      std::move(s),
                           std::move(speed),    std::move(accel),  std::move(jerk),
                           std::move(path_x),   std::move(path_y), std::move(message)};
           }),
           py::arg("decision"), py::arg("t"), py::arg("s"), py::arg("speed"),
           py::arg("accel") = std::vector<double>{}, py::arg("jerk") = std::vector<double>{},
           py::arg("path_x") = std::vector<double>{}, py::arg("path_y") = std::vector<double>{},
           py::arg("message") = "")
      .def_readonly("decision", &PyPlan::decision)
      .def_readonly("t", &PyPlan::t)
      .def_readonly("s", &PyPlan::s)
      .def_readonly("speed", &PyPlan::speed)
      .def_readonly("message", &PyPlan::message);

  py::class_<PyPlanner, PyPlannerTrampoline>(
      m, "Planner",
      "Subclass it: plan(snapshot) -> Plan runs every planning cycle inside the run loop; "
      "setup(context) before a run; the class attribute name names the runs.")
      .def(py::init<>())
      .def("setup", &PyPlanner::setup, py::arg("context"))
      .def("plan", &PyPlanner::plan, py::arg("snapshot"));

  py::class_<sim::Scenario>(m, "Scenario")
      .def_readonly("name", &sim::Scenario::name)
      .def_readonly("seed", &sim::Scenario::seed)
      .def_readonly("duration_s", &sim::Scenario::duration_s)
      .def_readonly("source", &sim::Scenario::source)
      .def_property_readonly("planner", [](const sim::Scenario& s) { return s.planner.name; })
      .def("yaml", &sim::SaveScenarioYaml)
      .def("get", &ScenarioGet, py::arg("path"));
  m.def("load_scenario", &LoadScenario, py::arg("path"));
  m.def("scenario_from_yaml", &sim::LoadScenarioText, py::arg("yaml"), py::arg("source"));
  m.def("overlay", &sim::OverlayScenarioText, py::arg("base"), py::arg("yaml"), py::arg("source"));
  m.def("check_planner", &CheckPlanner, py::arg("scenario"));
  m.def("embedded_scenarios", [] {
    std::vector<std::string> names;
    for (const auto n : sim::EmbeddedScenarioNames()) names.emplace_back(n);
    return names;
  });
  m.def("planner_names", &sim::PlannerNames);
  m.def("load_planner_lib", &sim::LoadPlannerPlugin, py::arg("path"));

  py::class_<Run>(m, "Run")
      .def_property_readonly("texts", [](const Run& r) { return RunTexts(r.log, r.scenario); })
      .def("write", &WriteRun, py::arg("dir"));
  m.def(
      "run",
      [](const sim::Scenario& scenario) {
        CheckPlanner(scenario);
        py::gil_scoped_release release;
        return Run{sim::RunScenario(scenario), scenario};
      },
      py::arg("scenario"));
  m.def(
      "run_python",
      [](sim::Scenario scenario, PyPlanner& planner) {
        scenario.planner.name = "plugin";  // scenario.yaml must read back: a planner not shipped
        return Run{sim::RunScenario(scenario, PythonFactory(planner, scenario)), scenario};
      },
      py::arg("scenario"), py::arg("planner"));
  m.def(
      "score",
      [](const std::string& dir) {
        return eval::MetricsJson(eval::ComputeMetrics(logs::ReadRunFolder(dir)));
      },
      py::arg("dir"));

  py::class_<StudyPlan>(m, "StudyPlan")
      .def(py::init<std::string, std::string, std::string, bool>(), py::arg("text"),
           py::arg("source"), py::arg("base_dir"), py::arg("track") = false)
      .def_property_readonly("ids", &StudyPlan::ids)
      .def_property_readonly("name", &StudyPlan::name)
      .def_property_readonly("text", &StudyPlan::text)
      .def("is_case", &StudyPlan::IsCase, py::arg("index"))
      .def("run", &StudyPlan::Run, py::arg("index"), py::arg("with_files") = false,
           py::call_guard<py::gil_scoped_release>());

  py::class_<Stepper>(m, "Stepper")
      .def(py::init<sim::Scenario>(), py::arg("scenario"))
      .def("reset", &Stepper::Reset, py::arg("seed"))
      .def("step", &Stepper::Step, py::arg("plan"))
      .def_property_readonly("finished", &Stepper::finished)
      .def_property_readonly("context",
                             [](const Stepper& s) {
                               if (s.intersection() == nullptr) {
                                 throw InputError("turnlab.Env: call reset(seed) first");
                               }
                               return Context{
                                   std::make_shared<world::Intersection>(*s.intersection()),
                                   s.scenario().simulation.planning_dt_s, s.scenario().seed};
                             })
      .def("result", [](Stepper& s) {
        return Run{s.log(), s.scenario()};
      });
}
