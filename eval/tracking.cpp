#include "eval/tracking.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/angles.h"
#include "sim/simulation.h"

namespace turnlab::eval {
using sim::MakeIntersection;
using sim::PlanRecord;
using sim::RunLog;

namespace {

using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

bool InBox(const Vec2& p, double half) { return std::abs(p.x) <= half && std::abs(p.y) <= half; }

ErrorStats Stats(const std::vector<TrackingSample>& samples, double StateError::*field) {
  if (samples.empty()) return {kNaN, kNaN, kNaN};
  double sum = 0.0, sum2 = 0.0, max = 0.0;
  for (const auto& s : samples) {
    const double e = s.error.*field;
    sum += e;
    sum2 += e * e;
    max = std::max(max, std::abs(e));
  }
  const double n = static_cast<double>(samples.size());
  return {std::sqrt(sum2 / n), max, sum / n};
}

PhaseErrors Summarize(const std::vector<TrackingSample>& samples) {
  PhaseErrors p;
  p.samples = static_cast<int>(samples.size());
  p.lateral = Stats(samples, &StateError::lateral);
  p.longitudinal = Stats(samples, &StateError::longitudinal);
  p.heading = Stats(samples, &StateError::heading);
  p.speed = Stats(samples, &StateError::speed);
  return p;
}

void AddColumns(std::vector<std::pair<std::string, double>>& out, const std::string& prefix,
                const PhaseErrors& p) {
  out.emplace_back(prefix + "samples", p.samples);
  auto add = [&](const char* name, const char* unit, const ErrorStats& s) {
    out.emplace_back(prefix + name + "_rms_" + unit, s.rms);
    out.emplace_back(prefix + name + "_max_" + unit, s.max);
    out.emplace_back(prefix + name + "_mean_" + unit, s.mean);
  };
  add("lateral", "m", p.lateral);
  add("longitudinal", "m", p.longitudinal);
  add("heading", "rad", p.heading);
  add("speed", "mps", p.speed);
}

Json PhaseJson(const PhaseErrors& p) {
  auto stats = [](const ErrorStats& s) {
    return Json{{"rms", Num(s.rms)}, {"max", Num(s.max)}, {"mean", Num(s.mean)}};
  };
  return Json{{"samples", p.samples},
              {"lateral_m", stats(p.lateral)},
              {"longitudinal_m", stats(p.longitudinal)},
              {"heading_rad", stats(p.heading)},
              {"speed_mps", stats(p.speed)}};
}

// quantile q of v by linear interpolation between order statistics; NaN when empty
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * (static_cast<double>(v.size()) - 1.0);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

}  // namespace

std::string_view ToString(TurnPhase p) {
  switch (p) {
    case TurnPhase::kApproach:
      return "approach";
    case TurnPhase::kBox:
      return "box";
    case TurnPhase::kExit:
      return "exit";
  }
  return "approach";
}

StateError ErrorAgainstPlan(const VehicleState& executed, const TrajectoryPoint& planned) {
  const Vec2 h = Heading(planned.yaw);
  const Vec2 n{-h.y, h.x};
  const Vec2 d = executed.position - planned.position;
  StateError e;
  e.lateral = Dot(d, n);
  e.longitudinal = -Dot(d, h);
  e.heading = AngleDiff(executed.yaw, planned.yaw);
  e.speed = planned.speed - executed.speed;
  return e;
}

std::vector<TurnPhase> TurnPhases(const std::vector<VehicleState>& states, double box_half,
                                  const vehicles::VehicleParams& vehicle) {
  std::vector<TurnPhase> phases;
  phases.reserve(states.size());
  TurnPhase phase = TurnPhase::kApproach;
  bool rear_entered = false;
  const double front = vehicle.length_m - vehicle.rear_overhang_m;
  for (const VehicleState& s : states) {
    const Vec2 h = Heading(s.yaw);
    if (phase == TurnPhase::kApproach && InBox(s.position + h * front, box_half)) {
      phase = TurnPhase::kBox;
    }
    if (phase == TurnPhase::kBox) {
      // the rear bumper enters after the front, then leaves: the box phase ends there
      const bool rear_in = InBox(s.position - h * vehicle.rear_overhang_m, box_half);
      if (rear_in) rear_entered = true;
      if (rear_entered && !rear_in) phase = TurnPhase::kExit;
    }
    phases.push_back(phase);
  }
  return phases;
}

std::vector<std::pair<std::string, double>> TrackingReport::Columns() const {
  std::vector<std::pair<std::string, double>> out;
  AddColumns(out, "", overall);
  AddColumns(out, "approach_", approach);
  AddColumns(out, "box_", box);
  AddColumns(out, "exit_", exit);
  out.emplace_back("drivability_checked", drivability.checked);
  out.emplace_back("drivability_both_pass", drivability.both_pass);
  out.emplace_back("drivability_kinematic_only", drivability.kinematic_only);
  out.emplace_back("drivability_bullet_only", drivability.bullet_only);
  out.emplace_back("drivability_both_fail", drivability.both_fail);
  const ThresholdSamples t = CollectThresholdSamples(*this);
  auto largest = [](const std::vector<double>& v) {
    return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
  };
  out.emplace_back("position_max_m", largest(t.position_m));
  out.emplace_back("bullet_position_max_m", largest(t.bullet_position_m));
  out.emplace_back("bullet_heading_max_rad", largest(t.bullet_heading_rad));
  return out;
}

TrackingReport SummarizeTracking(std::vector<TrackingSample> samples) {
  TrackingReport r;
  std::vector<TrackingSample> by_phase[3];
  for (const auto& s : samples) by_phase[static_cast<int>(s.phase)].push_back(s);
  r.overall = Summarize(samples);
  r.approach = Summarize(by_phase[0]);
  r.box = Summarize(by_phase[1]);
  r.exit = Summarize(by_phase[2]);
  r.samples = std::move(samples);
  return r;
}

AgreementMatrix CountAgreement(const std::vector<PlanRecord>& plans) {
  AgreementMatrix m;
  for (const PlanRecord& p : plans) {
    if (!p.drivability.checked) continue;
    ++m.checked;
    const bool k = p.drivability.kinematic.passed, b = p.drivability.bullet.passed;
    if (k && b) ++m.both_pass;
    if (k && !b) ++m.kinematic_only;
    if (!k && b) ++m.bullet_only;
    if (!k && !b) ++m.both_fail;
  }
  return m;
}

TrackingReport ComputeTracking(const RunLog& log) {
  std::vector<TrackingSample> samples;
  if (!log.ego.empty() && log.plans.size() >= 2) {
    // the executed state at each planning instant t_k after the first
    std::vector<VehicleState> states;
    std::vector<std::size_t> plan_of;  // index of the plan compared against
    std::size_t e = 0;
    for (std::size_t k = 1; k < log.plans.size(); ++k) {
      const double t = log.plans[k].t;
      while (e < log.ego.size() && log.ego[e].state.t < t - 1e-9) ++e;
      if (e == log.ego.size()) break;
      // the latest plan made strictly before t_k: plans are in increasing time order
      if (log.plans[k - 1].result.trajectory.empty()) continue;
      states.push_back(log.ego[e].state);
      plan_of.push_back(k - 1);
    }
    const world::Intersection intersection = MakeIntersection(log.scenario);
    const std::vector<TurnPhase> phases =
        TurnPhases(states, intersection.box_half(), log.scenario.ego.vehicle);
    for (std::size_t i = 0; i < states.size(); ++i) {
      const PlanRecord& p = log.plans[plan_of[i]];
      TrackingSample s;
      s.t = states[i].t;
      s.plan_t = p.t;
      s.phase = phases[i];
      s.error = ErrorAgainstPlan(states[i], p.result.trajectory.At(states[i].t));
      samples.push_back(s);
    }
  }
  TrackingReport r = SummarizeTracking(std::move(samples));
  r.drivability = CountAgreement(log.plans);
  for (const PlanRecord& p : log.plans) {
    if (!p.drivability.checked) continue;
    const auto& k = p.drivability.kinematic;
    const auto& b = p.drivability.bullet;
    r.plans.push_back({p.t, k.passed, b.passed, k.worst_position_error_m, k.worst_heading_error_rad,
                       b.worst_position_error_m, b.worst_heading_error_rad});
  }
  return r;
}

TrackingReport CompareWithPlan(const std::vector<VehicleState>& executed, const Trajectory& plan,
                               double box_half, const vehicles::VehicleParams& vehicle) {
  std::vector<TrackingSample> samples;
  if (!plan.empty()) {
    const std::vector<TurnPhase> phases = TurnPhases(executed, box_half, vehicle);
    for (std::size_t i = 0; i < executed.size(); ++i) {
      TrackingSample s;
      s.t = executed[i].t;
      s.plan_t = plan.start_time();
      s.phase = phases[i];
      s.error = ErrorAgainstPlan(executed[i], plan.At(executed[i].t));
      samples.push_back(s);
    }
  }
  return SummarizeTracking(std::move(samples));
}

std::string TrackingJson(const TrackingReport& r) {
  Json j;
  j["compared"] =
      "executed rear axle at each planning instant after the first vs the plan made before it";
  j["convention"] =
      "lateral + = car left of plan, longitudinal + = car behind, heading + = car yawed left, "
      "speed + = car slower";
  j["overall"] = PhaseJson(r.overall);
  j["approach"] = PhaseJson(r.approach);
  j["box"] = PhaseJson(r.box);
  j["exit"] = PhaseJson(r.exit);
  const AgreementMatrix& m = r.drivability;
  j["drivability"] = Json{{"checked", m.checked},
                          {"both_pass", m.both_pass},
                          {"kinematic_only", m.kinematic_only},
                          {"bullet_only", m.bullet_only},
                          {"both_fail", m.both_fail}};
  return j.dump();
}

void ThresholdSamples::Append(const ThresholdSamples& o) {
  auto add = [](std::vector<double>& to, const std::vector<double>& from) {
    to.insert(to.end(), from.begin(), from.end());
  };
  add(position_m, o.position_m);
  add(heading_rad, o.heading_rad);
  add(speed_mps, o.speed_mps);
  add(bullet_position_m, o.bullet_position_m);
  add(bullet_heading_rad, o.bullet_heading_rad);
}

ThresholdSamples CollectThresholdSamples(const TrackingReport& r) {
  ThresholdSamples t;
  for (const TrackingSample& s : r.samples) {
    t.position_m.push_back(std::hypot(s.error.lateral, s.error.longitudinal));
    t.heading_rad.push_back(std::abs(s.error.heading));
    t.speed_mps.push_back(std::abs(s.error.speed));
  }
  for (const PlanVerdicts& p : r.plans) {
    if (!p.kinematic_passed) continue;
    t.bullet_position_m.push_back(p.bullet_position_m);
    t.bullet_heading_rad.push_back(p.bullet_heading_rad);
  }
  return t;
}

ThresholdSamples RunMaximaSamples(
    const std::vector<std::vector<std::pair<std::string, double>>>& runs) {
  ThresholdSamples t;
  const std::pair<const char*, std::vector<double>*> fields[] = {
      {"position_max_m", &t.position_m},
      {"heading_max_rad", &t.heading_rad},
      {"speed_max_mps", &t.speed_mps},
      {"bullet_position_max_m", &t.bullet_position_m},
      {"bullet_heading_max_rad", &t.bullet_heading_rad}};
  for (const auto& row : runs) {
    for (const auto& [name, value] : row) {
      for (const auto& [field, into] : fields) {
        if (name == field && std::isfinite(value)) into->push_back(value);
      }
    }
  }
  return t;
}

std::vector<ThresholdProposal> ProposeThresholds(const ThresholdSamples& pooled,
                                                 const planner::DrivabilityOptions& current,
                                                 const ThresholdOptions& options) {
  std::vector<ThresholdProposal> out;
  auto propose = [&](const char* field, const char* basis, const std::vector<double>& values,
                     double now) {
    ThresholdProposal p;
    p.field = field;
    p.basis = basis;
    p.samples = static_cast<int>(values.size());
    p.current = now;
    p.measured = Quantile(values, options.quantile);
    p.proposed = values.empty() ? now : p.measured * (1.0 + options.margin);
    p.ratio = now > 0.0 ? p.proposed / now : kNaN;
    out.push_back(p);
  };
  propose("position_tol_m", "|position error| over one planning period, executed",
          pooled.position_m, current.position_tol_m);
  propose("heading_tol_rad", "|heading error| over one planning period, executed",
          pooled.heading_rad, current.heading_tol_rad);
  propose("speed_tol_mps", "|speed error| over one planning period, executed", pooled.speed_mps,
          current.speed_tol_mps);
  propose("bullet_position_tol_m",
          "worst position error of the Bullet rollout, kinematic-passed plans",
          pooled.bullet_position_m, current.bullet_position_tol_m);
  propose("bullet_heading_tol_rad",
          "worst heading error of the Bullet rollout, kinematic-passed plans",
          pooled.bullet_heading_rad, current.bullet_heading_tol_rad);
  return out;
}

std::vector<ThresholdProposal> ProposeThresholds(const std::vector<TrackingReport>& runs,
                                                 const planner::DrivabilityOptions& current,
                                                 const ThresholdOptions& options) {
  ThresholdSamples pooled;
  for (const TrackingReport& r : runs) pooled.Append(CollectThresholdSamples(r));
  return ProposeThresholds(pooled, current, options);
}

std::string ThresholdsMarkdown(const std::vector<ThresholdProposal>& proposals) {
  std::string out =
      "| threshold | measured from | samples | quantile | proposed | current | proposed / current "
      "|\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  char buf[512];
  for (const auto& p : proposals) {
    std::snprintf(buf, sizeof(buf), "| `%s` | %s | %d | %.4g | %.4g | %.4g | %.2f |\n",
                  p.field.c_str(), p.basis.c_str(), p.samples, p.measured, p.proposed, p.current,
                  p.ratio);
    out += buf;
  }
  return out;
}

}  // namespace turnlab::eval
