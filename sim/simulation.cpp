#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <stdexcept>

#include "common/error.h"
#include "common/random.h"
#include "planner/drivability.h"
#include "planner/path_speed_profile.h"
#include "planner/signal_gate.h"
#include "vehicles/bullet_world.h"
#include "vehicles/tracking_controller.h"
#include "world/traffic.h"

namespace turnlab::sim {

std::string_view ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kCollision:
      return "collision";
    case RunStatus::kTimeout:
      return "timeout";
    case RunStatus::kError:
      return "error";
  }
  return "error";
}

world::Intersection MakeIntersection(const Scenario& scenario) {
  const auto& v = scenario.ego.vehicle;
  return world::Intersection(scenario.intersection, v.box(), v.rear_overhang_m);
}

world::Traffic MakeTraffic(const Scenario& scenario, const world::Intersection& intersection) {
  return world::Traffic(intersection, scenario.traffic, RandomStream(scenario.seed).Fork("traffic"),
                        scenario.duration_s, scenario.signal, scenario.simulation.physics_dt_s);
}

namespace {

constexpr double kBoxHeight = 1.5;  // [m] of the oncoming vehicles' collision boxes

// The run's changing state; the scenario and intersection stay constant.
class Run {
 public:
  Run(const Scenario& scenario, const PlannerFactory& factory, RunLog& log)
      : scenario_(scenario),
        log_(log),
        intersection_(MakeIntersection(scenario)),
        traffic_(MakeTraffic(scenario, intersection_)),
        world_(scenario.simulation.physics_dt_s, 2),
        controller_(scenario.ego.controller, scenario.ego.vehicle),
        planner_(factory ? factory(intersection_)
                         : MakePlanner(scenario.planner.name, scenario, intersection_)) {
    const VehicleState start =
        intersection_.EgoStart(scenario.ego.distance_to_stop_line_m, scenario.ego.speed_mps);
    ego_ = &world_.AddEgo(scenario.ego.vehicle, start);
    if (scenario.signal.enabled) {  // every planner obeys the signal (planner/signal_gate.h)
      planner_ = std::make_unique<planner::SignalGate>(std::move(planner_), intersection_,
                                                       scenario.signal, scenario.planner.signal);
    }
    log_.planner = std::string(planner_->name());
    if (scenario.simulation.check_drivability) MakeCheckers();
  }

  void Execute() {
    const double dt = scenario_.simulation.physics_dt_s;
    const int plan_every = static_cast<int>(std::lround(scenario_.simulation.planning_dt_s / dt));
    const int record_every = static_cast<int>(std::lround(scenario_.simulation.record_dt_s / dt));
    const int steps = static_cast<int>(std::lround(scenario_.duration_s / dt));
    Observe(ego_->state());
    for (int k = 0; k <= steps; ++k) {
      const double t = k * dt;
      const VehicleState ego = ego_->state();
      if (!ego_->IsHealthy() || !IsFinite(ego)) {
        Finish(RunStatus::kError, t, "non-finite ego state at t = " + std::to_string(t) + " s");
        return;
      }
      if (k % plan_every == 0 && !running_out_) PlanCycle(t, ego);
      if (k % record_every == 0) Record(t);
      RecordEgo(ego);
      if (!running_out_ && Crossed(ego)) {
        log_.travel_time = t;
        if (scenario_.simulation.run_out_m <= 0.0) {
          Finish(RunStatus::kCompleted, t, "ego crossed the exit line");
          return;
        }
        StartRunOut(t, ego);
      }
      if (running_out_ && path_s_ >= intersection_.exit_line_s() + scenario_.simulation.run_out_m) {
        Finish(RunStatus::kCompleted, t, "ego crossed the exit line and ran out");
        return;
      }
      if (k == steps) break;
      ApplyControls(ego, dt);
      traffic_.Step(t, dt, history_, EgoFootprint(ego));
      SyncBoxes();
      world_.Step();
      if (Collided()) {
        Record(world_.time());
        Finish(RunStatus::kCollision, world_.time(), "collision with an oncoming vehicle");
        return;
      }
      Observe(ego_->state());
    }
    Finish(RunStatus::kTimeout, scenario_.duration_s,
           running_out_ ? "the ego did not finish its run-out within duration_s"
                        : "the ego did not cross within duration_s");
  }

  void Finish(RunStatus status, double t, std::string message) {
    log_.status = status;
    log_.end_time = t;
    log_.message = std::move(message);
    CollectDrivers();
  }

  void CollectDrivers() {
    log_.drivers.clear();
    for (const auto& v : traffic_.vehicles()) {
      if (!v.active && !v.exited) continue;  // never entered
      DriverOutcome d;
      d.id = v.id;
      d.lane = v.lane;
      d.spawn_time = v.spawn_time;
      d.traits = v.traits;
      d.actual = v.memory.actual;
      d.actual_time = v.memory.actual_time;
      d.interacted = interacted_.count(v.id) > 0;
      log_.drivers.push_back(d);
    }
  }

 private:
  // the ego as the drivers see it, with its station on the nominal path
  void Observe(const VehicleState& s) {
    const Path& path = intersection_.nominal_path();
    path_s_ = history_.empty() ? path.Project(s.position).s
                               : path.Project(s.position, path_s_ - 5.0, path_s_ + 10.0).s;
    history_.Push({s.t, s.position, s.yaw, s.speed, s.accel, path_s_});
  }

  world::EgoNow EgoFootprint(const VehicleState& s) const {
    const auto& v = scenario_.ego.vehicle;
    return {world::Intersection::Footprint(s.pose(), v.box(), v.rear_overhang_m), s.velocity()};
  }

  void PlanCycle(double t, const VehicleState& ego) {
    planner::PlanningSnapshot snap;
    snap.t = t;
    snap.ego = ego;
    for (const auto& v : traffic_.vehicles()) {
      if (!v.active) continue;
      snap.vehicles.push_back({v.id, v.lane, v.s, traffic_.StateOf(v, t), v.box});
    }
    const auto start = std::chrono::steady_clock::now();
    plan_ = planner_->Plan(snap);
    const auto stop = std::chrono::steady_clock::now();
    plan_.solve_time_ms = std::chrono::duration<double, std::milli>(stop - start).count();
    log_.plans.push_back({t, plan_, {}});
    if (kinematic_checker_) CheckDrivability(log_.plans.back());
  }

  // both vehicle models under the planner's thresholds, every pair evaluated (full report)
  void MakeCheckers() {
    planner::DrivabilityOptions o = scenario_.planner.icmp.drivability;
    o.stop_at_first_failure = false;
    o.model = planner::DrivabilityModel::kKinematic;
    kinematic_checker_ =
        planner::MakeVehicleModelChecker(o, scenario_.ego.vehicle, scenario_.ego.controller);
    o.model = planner::DrivabilityModel::kBullet;
    bullet_checker_ =
        planner::MakeVehicleModelChecker(o, scenario_.ego.vehicle, scenario_.ego.controller);
  }

  // records both verdicts on a new plan; a plan the same as the last checked one is not checked
  // again (a planner that keeps its plan), nor one with fewer than two states
  void CheckDrivability(PlanRecord& record) {
    const Trajectory& plan = record.result.trajectory;
    if (plan.points.size() < 2 || plan.path.empty() || SameMotion(plan, last_checked_)) return;
    record.drivability.checked = true;
    record.drivability.kinematic = kinematic_checker_->Check(plan);
    record.drivability.bullet = bullet_checker_->Check(plan);
    last_checked_ = plan;
  }

  static bool SameMotion(const Trajectory& a, const Trajectory& b) {
    if (a.points.size() != b.points.size()) return false;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const TrajectoryPoint &p = a.points[i], &q = b.points[i];
      if (p.t != q.t || p.position.x != q.position.x || p.position.y != q.position.y ||
          p.yaw != q.yaw || p.speed != q.speed || p.accel != q.accel) {
        return false;
      }
    }
    return true;
  }

  void Record(double t) {
    log_.record_times.push_back(t);
    for (const auto& v : traffic_.vehicles()) {
      if (!v.active) continue;
      log_.vehicles.push_back({t, v.id, v.lane, v.s, traffic_.StateOf(v, t), v.box, v.memory});
      if (v.memory.interacting) interacted_.insert({v.id, true});
    }
  }

  void RecordEgo(const VehicleState& ego) {
    EgoSample s;
    s.state = ego;
    s.controls = ego_->controls();
    s.chassis = ego_->chassis_pose();
    s.wheels = ego_->wheel_poses();
    s.reference = plan_.trajectory.At(ego.t);
    s.errors = controller_.errors();
    s.path_s = path_s_;
    log_.ego.push_back(s);
  }

  bool Crossed(const VehicleState& ego) const {
    // the reference point is past the exit line D on the exit leg
    const Vec2 d = intersection_.destination();
    return ego.position.x <= d.x && ego.position.y > 0.0;
  }

  // past D the planner is done: the fastest profile along the exit lane (simulation.run_out_m)
  void StartRunOut(double t, const VehicleState& ego) {
    const SimulationSpec& sim = scenario_.simulation;
    const planner::PathSpeedLimits limits{sim.run_out_speed_mps, 2.5, sim.run_out_accel_mps2, 2.0};
    plan_ = planner::PlanResult{};
    plan_.decision = planner::PlanDecision::kGo;
    plan_.trajectory =
        planner::FastestAlongPath(intersection_.nominal_path(), path_s_, std::max(ego.speed, 0.0),
                                  limits, t, scenario_.duration_s - t + 1.0);
    running_out_ = true;
  }

  void ApplyControls(const VehicleState& ego, double dt) {
    if (plan_.trajectory.empty()) {
      ego_->SetControls({-scenario_.ego.vehicle.max_decel_mps2 / 2.0, 0.0});
      return;
    }
    ego_->SetControls(controller_.Compute(plan_.trajectory, ego, dt));
  }

  void SyncBoxes() {
    for (const auto& v : traffic_.vehicles()) {
      const auto it = boxes_.find(v.id);
      if (v.active) {
        const Pose2 pose = traffic_.StateOf(v, 0.0).pose();
        if (it == boxes_.end()) {
          const int box = world_.AddKinematicBox(v.box, kBoxHeight, pose);
          boxes_[v.id] = box;
          box_to_vehicle_[box] = v.id;
        } else {
          world_.SetKinematicPose(it->second, pose);
        }
      } else if (it != boxes_.end()) {
        world_.RemoveKinematicBox(it->second);
        boxes_.erase(it);
      }
    }
  }

  bool Collided() {
    const auto contacts = world_.TakeContacts();
    for (const auto& c : contacts) {
      CollisionRecord r;
      r.t = c.t;
      r.vehicle_id = box_to_vehicle_.count(c.box_id) ? box_to_vehicle_.at(c.box_id) : -1;
      r.point = c.point;
      r.ego_speed = ego_->state().speed;
      for (const auto& v : traffic_.vehicles()) {
        if (v.id == r.vehicle_id) r.vehicle_speed = v.speed;
      }
      log_.collisions.push_back(r);
    }
    return !contacts.empty();
  }

  const Scenario& scenario_;
  RunLog& log_;
  world::Intersection intersection_;
  world::Traffic traffic_;
  vehicles::BulletWorld world_;
  vehicles::RaycastVehicle* ego_ = nullptr;
  vehicles::TrackingController controller_;
  std::unique_ptr<planner::Planner> planner_;
  planner::PlanResult plan_;
  std::unique_ptr<planner::VehicleModelChecker> kinematic_checker_;  // set: check_drivability
  std::unique_ptr<planner::VehicleModelChecker> bullet_checker_;
  Trajectory last_checked_;
  world::EgoHistory history_;
  double path_s_ = 0.0;
  bool running_out_ = false;           // past D, on the run-out profile
  std::map<int, int> boxes_;           // vehicle id -> Bullet box id
  std::map<int, int> box_to_vehicle_;  // Bullet box id -> vehicle id
  std::map<int, bool> interacted_;
};

}  // namespace

RunLog RunScenario(const Scenario& scenario, const PlannerFactory& factory) {
  RunLog log;
  log.scenario = scenario;
  log.planner = scenario.planner.name;
  std::unique_ptr<Run> run;
  try {
    run = std::make_unique<Run>(scenario, factory, log);
    run->Execute();
  } catch (const std::exception& e) {
    log.status = RunStatus::kError;
    log.message = e.what();
    log.end_time = log.ego.empty() ? 0.0 : log.ego.back().state.t;
    if (run) run->CollectDrivers();
  }
  return log;
}

}  // namespace turnlab::sim
