#include "planner/icmp/icmp_planner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/angles.h"
#include "common/embedded_file.h"
#include "common/format.h"
#include "planner/cooperation.h"
#include "planner/icmp/comfort_profile.h"
#include "planner/icmp/conflict_features.h"
#include "planner/prediction.h"
#include "planner/station_tracker.h"
#include "planner/ttc.h"
#include "world/driver_model.h"

namespace turnlab::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPlanDt = 0.1;        // [s] sampling of planned trajectories
constexpr double kExitExtension = 40;  // [m] straight beyond D so the plan holds after it
constexpr double kSweepStep = 0.25;    // [m] station step of the footprint sweep

// Where a path's swept ego footprint overlaps one oncoming lane strip.
struct LaneCrossing {
  bool crosses = false;
  double ego_in = kInf, ego_out = -kInf;    // [m] path stations (reference point)
  double lane_in = kInf, lane_out = -kInf;  // [m] lane stations of the overlapped stretch
  // where the reference point crosses the lane's centreline: path station and lane station
  double ego_centre = kInf, lane_centre = kInf;  // [m]
};

// A vehicle a GO plan counts on to yield, as rolling safety (step 11) watches it: it should not
// reach `pc` (where the ego's path crosses its lane) before the ego has cleared its lane.
struct Cooperator {
  int id = 0;
  Vec2 pc;
  double t_clear = 0.0;  // [s, absolute] the plan has the ego clear of the vehicle's lane
};

// Footprint x/y range of the ego at a pose.
struct Extent {
  double x_lo, x_hi, y_lo, y_hi;
};
Extent FootprintExtent(const Pose2& pose, const VehicleBox& box, double rear) {
  Extent e{1e300, -1e300, 1e300, -1e300};
  for (const Vec2& c : world::Intersection::Footprint(pose, box, rear)) {
    e.x_lo = std::min(e.x_lo, c.x);
    e.x_hi = std::max(e.x_hi, c.x);
    e.y_lo = std::min(e.y_lo, c.y);
    e.y_hi = std::max(e.y_hi, c.y);
  }
  return e;
}

double Bound(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

// |kappa| along [s_begin, s_end] of `path`, raised where the curvature changes faster than the
// steering can follow: with a road-wheel rate limit r [rad/s] the curvature rate is at most
// r / L [1/(m s)] (dkappa/ddelta >= 1/L), i.e. v |dkappa/ds| <= r / L. That bound reads
// v^2 kappa_eff <= a_lat with kappa_eff = a_lat (L dkappa/ds / r)^2, so the speed planner's
// lateral check enforces both limits through kappa_eff = max(|kappa|, that).
// Path::CurvatureAt for non-decreasing stations: the segment is walked forward instead of
// searched (the same interpolation, so the same numbers).
class CurvatureCursor {
 public:
  explicit CurvatureCursor(const Path& path) : path_(path), pts_(path.points()) {}
  double At(double s) {
    if (pts_.size() < 2) return path_.CurvatureAt(s);
    while (seg_ + 2 < pts_.size() && pts_[seg_ + 1].s <= s) ++seg_;
    const PathPoint& a = pts_[seg_];
    const PathPoint& b = pts_[seg_ + 1];
    const double ds = b.s - a.s;
    const double u = ds > 0.0 ? std::clamp((s - a.s) / ds, 0.0, 1.0) : 0.0;
    return a.curvature + (b.curvature - a.curvature) * u;
  }

 private:
  const Path& path_;
  const std::vector<PathPoint>& pts_;
  std::size_t seg_ = 0;
};

CurvatureTable EffectiveCurvature(const Path& path, double s_begin, double s_end, double a_lat,
                                  double steer_rate, double wheelbase) {
  CurvatureTable t = CurvatureTable::FromPath(path, s_begin, s_end);
  const std::size_t n = t.s.size();
  if (n < 2 || steer_rate <= 0.0) return t;
  constexpr double kHalfWindow = 0.5;  // [m] curvature rate by central differences over 1 m
  CurvatureCursor behind(path), ahead(path);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = s_begin + t.s[i];
    const double k0 = behind.At(s - kHalfWindow);
    const double k1 = ahead.At(s + kHalfWindow);
    const double rate = wheelbase * std::abs(k1 - k0) / (2.0 * kHalfWindow) / steer_rate;
    t.abs_kappa[i] = std::max(t.abs_kappa[i], a_lat * rate * rate);
  }
  return t;
}

}  // namespace

struct IcmpPlanner::Impl {
  const world::Intersection& x;
  vehicles::VehicleParams vehicle;
  IcmpOptions opt;
  ConflictModels models;
  std::unique_ptr<VehicleModelChecker> checker;
  std::optional<GmmConditioner> leading, following;
  std::vector<std::string> leading_inputs, following_inputs;
  std::vector<double> quantile_levels;
  // memory across cycles
  Trajectory last_plan;
  bool last_go = false;
  int last_coop = 0;
  double go_time = -kInf;
  Vec2 last_pc;
  bool has_last_pc = false;
  double last_clear_j = 0.0;  // [s] when the last GO plan clears the cooperating vehicle's lane
  std::vector<Cooperator> last_also;  // the last GO's other vehicles predicted to yield
  StationTracker station;             // the ego station on the nominal path, cycle after cycle

  Impl(const world::Intersection& intersection, const vehicles::VehicleParams& vp,
       const vehicles::ControllerParams& cp, const IcmpOptions& o, ConflictModels m)
      : x(intersection), vehicle(vp), opt(o), models(std::move(m)) {
    if (const auto errors = ValidateFields(opt); !errors.empty()) {
      throw std::invalid_argument("icmp options: " + errors.front());
    }
    checker = MakeVehicleModelChecker(opt.drivability, vehicle, cp);
    if (opt.conflict_model == ConflictModel::kGmm) {
      leading.emplace(MakeConditioner(models.leading, "leading", leading_inputs));
      following.emplace(MakeConditioner(models.following, "following", following_inputs));
    }
    const int q = std::max(opt.conflict_points - 2, 0);
    for (int i = 0; i < q; ++i) quantile_levels.push_back((i + 1.0) / (q + 1.0));
  }

  static GmmConditioner MakeConditioner(const GaussianMixture& g, const char* which,
                                        std::vector<std::string>& inputs) {
    if (const auto errors = CheckGmm(g); !errors.empty()) {
      throw std::invalid_argument(std::string(which) + " conflict model: " + errors.front());
    }
    std::vector<int> in, out;
    for (int i = 0; i < static_cast<int>(g.dims.size()); ++i) {
      if (g.dims[i] == "d") {
        out.push_back(i);
      } else if (ConflictFeatures{}.Get(g.dims[i]) == ConflictFeatures{}.Get(g.dims[i])) {
        in.push_back(i);
        inputs.push_back(g.dims[i]);
      } else {
        throw std::invalid_argument(std::string(which) + " conflict model: unknown dim \"" +
                                    g.dims[i] + "\"");
      }
    }
    if (out.size() != 1 || in.empty()) {
      throw std::invalid_argument(std::string(which) +
                                  " conflict model: expected input dims and one output \"d\"");
    }
    return GmmConditioner(g, in, out);
  }

  // --- geometry helpers -------------------------------------------------------------------

  std::vector<LaneCrossing> Sweep(const Path& path, double s_from) const {
    const auto& lanes = x.oncoming_lanes();
    const double w = x.params().lane_width_m;
    std::vector<LaneCrossing> out(lanes.size());
    const double reach = vehicle.length_m + 1.0;
    const std::vector<PathPoint>& pts = path.points();
    std::size_t seg = 0;  // Path::At's segment of s, walked forward as s increases
    for (double s = s_from; s <= path.length(); s += kSweepStep) {
      // Path::At(s), position first: the heading only for samples near the box
      PathPoint p;
      double u = 0.0;
      if (pts.size() < 2) {
        p = path.At(s);
      } else {
        while (seg + 2 < pts.size() && pts[seg + 1].s <= s) ++seg;
        const PathPoint& a = pts[seg];
        const PathPoint& b = pts[seg + 1];
        const double ds = b.s - a.s;
        u = ds > 0.0 ? std::clamp((s - a.s) / ds, 0.0, 1.0) : 0.0;
        p.position = a.position + (b.position - a.position) * u;
      }
      if (p.position.y < -x.box_half() - reach || p.position.y > x.box_half() + reach ||
          p.position.x > x.box_half() + reach || p.position.x < -x.box_half() - reach) {
        continue;
      }
      if (pts.size() >= 2) {
        p.heading = pts[seg].heading + AngleDiff(pts[seg + 1].heading, pts[seg].heading) * u;
      }
      const Extent e =
          FootprintExtent({p.position, p.heading}, vehicle.box(), vehicle.rear_overhang_m);
      if (e.y_hi < -x.box_half() || e.y_lo > x.box_half()) continue;
      for (std::size_t l = 0; l < lanes.size(); ++l) {
        const double lo = lanes[l].center_x - w / 2.0, hi = lanes[l].center_x + w / 2.0;
        if (e.x_hi < lo || e.x_lo > hi) continue;
        LaneCrossing& c = out[l];
        c.crosses = true;
        if (!std::isfinite(c.ego_centre) && p.position.x <= lanes[l].center_x) {
          c.ego_centre = s;
          c.lane_centre = lanes[l].StationOf(p.position);
        }
        c.ego_in = std::min(c.ego_in, s);
        c.ego_out = std::max(c.ego_out, s + kSweepStep);
        c.lane_in = std::min(c.lane_in, lanes[l].StationOf({lanes[l].center_x, e.y_hi}));
        c.lane_out = std::max(c.lane_out, lanes[l].StationOf({lanes[l].center_x, e.y_lo}));
      }
    }
    return out;
  }

  // which lanes the ego's footprint has entered / cleared now
  void LaneProgress(const VehicleState& ego, std::vector<bool>& entered,
                    std::vector<bool>& cleared) const {
    const auto& lanes = x.oncoming_lanes();
    const double w = x.params().lane_width_m;
    const Extent e = FootprintExtent(ego.pose(), vehicle.box(), vehicle.rear_overhang_m);
    const bool in_box = e.y_hi > -x.box_half();
    entered.assign(lanes.size(), false);
    cleared.assign(lanes.size(), false);
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      entered[l] = in_box && e.x_lo < lanes[l].center_x + w / 2.0;
      cleared[l] = in_box && e.x_hi < lanes[l].center_x - w / 2.0;
    }
  }

  // The ego's footprint reaches more than `depth` [m] into an oncoming lane (within the box).
  // Commitment to clear (step 11) counts from kCommitDepthM: a car that crept a few millimetres
  // over the lane's edge while standing still can and should stay put rather than cross in
  // front of a vehicle; the oncoming car passes it with its lateral clearance.
  static constexpr double kCommitDepthM = 0.3;
  // [m] a footprint this close to the band a vehicle sweeps is in its way (a driver stops for a
  // car this close to its side; design.md, "Braking for a car in the lane")
  static constexpr double kInWayM = 0.3;
  bool InsideLane(const VehicleState& ego, double depth) const {
    const Extent e = FootprintExtent(ego.pose(), vehicle.box(), vehicle.rear_overhang_m);
    if (e.y_hi <= -x.box_half()) return false;
    const double w = x.params().lane_width_m;
    for (const auto& lane : x.oncoming_lanes()) {
      if (e.x_lo < lane.center_x + w / 2.0 - depth && e.x_hi > lane.center_x - w / 2.0) {
        return true;
      }
    }
    return false;
  }

  // sum of |heading change| along `path` [rad]
  static double TotalTurning(const Path& path) {
    const std::vector<PathPoint>& pts = path.points();
    double sum = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      sum += std::abs(AngleDiff(pts[i].heading, pts[i - 1].heading));
    }
    return sum;
  }
  static constexpr double kMaxTurningRad = 2.6;  // 150 degrees: a quarter turn and corrections

  // the path from the ego through P_c to D and on along the exit lane
  struct BuiltPath {
    Path path;
    double conflict_s = 0.0;  // [m] L_p
    bool ok = false;
    Rejection rejection;  // why no path was found
    // the comfortable profile along the whole path from the ego's state (speed_to_d: comfort):
    // it depends on the path and the ego only, so the candidates of a cycle share it; built on
    // first use (a path whose time window is empty never needs it); one braking firmly ahead of
    // curves, one legibly for plans that count on a yield (BrakeShare)
    mutable std::array<std::optional<SpeedPlan>, 2> comfort;
    mutable std::array<bool, 2> comfort_built{};
  };
  // paths and their lane crossings of this cycle, by conflict point [cm]
  std::map<std::pair<long, long>, std::pair<BuiltPath, std::vector<LaneCrossing>>> path_cache;
  BuiltPath BuildPath(const VehicleState& ego, double ego_nominal_s, const Vec2& pc) const {
    BuiltPath b;
    const Path& nominal = x.nominal_path();
    // before the turn starts (the south edge of the box), the path follows the approach lane
    const double lead_end = x.ego_stop_line_s() + (vehicle.length_m - vehicle.rear_overhang_m) +
                            x.params().crosswalk_width_m + x.params().stop_line_gap_m;
    BezierPathRequest req;
    Path lead;
    if (ego_nominal_s < lead_end - 0.5 &&
        std::abs(AngleDiff(ego.yaw, nominal.HeadingAt(0))) < 0.05) {
      std::vector<Vec2> pts;
      for (double s = ego_nominal_s; s < lead_end; s += 1.0) pts.push_back(nominal.PositionAt(s));
      pts.push_back(nominal.PositionAt(lead_end));
      if (pts.size() >= 2 && Distance(pts.front(), pts.back()) > 1e-3) {
        pts.front() = ego.position;
        lead = Path::FromPolyline(pts);
      }
      req.start = nominal.PositionAt(lead_end);
      req.start_heading = nominal.HeadingAt(lead_end);
      req.initial_curvature = 0.0;  // G2 with the straight lead-in
    } else {
      req.start = ego.position;
      req.start_heading = ego.yaw;
      // start with the current curvature while moving (a standing car steers in place)
      if (ego.speed > 0.5) {
        const double k_max = 0.95 * std::min(opt.path.max_curvature, vehicle.max_curvature());
        req.initial_curvature = Bound(std::tan(ego.steer) / vehicle.wheelbase_m, -k_max, k_max);
      }
    }
    req.conflict_point = pc;
    if (opt.path_tangent == PathTangent::kTurn) {  // P_c as a point of the turn (step 5)
      req.conflict_heading = nominal.HeadingAt(nominal.Project(pc).s);
    }
    req.destination = nominal.PositionAt(x.exit_line_s() + opt.exit_join_m);
    req.exit_heading = nominal.HeadingAt(x.exit_line_s() + opt.exit_join_m);
    BezierPathOptions popt = opt.path;
    popt.max_curvature = std::min(popt.max_curvature, vehicle.max_curvature());
    const BezierPathResult r = PlanBezierPath(req, popt);
    if (r.status != PathStatus::kOk) {
      b.rejection = {PlanStep::kPath,
                     RejectReason::kPathFailed,
                     0,
                     -1,
                     kNaN,
                     kNaN,
                     std::string(ToString(r.status)) + " " + r.message};
      return b;
    }
    // a left turn turns by about a quarter turn; a path that turns by more than kMaxTurningRad
    // in all is a loop, within kappa_max but out of the intersection (the soak's
    // middle_lane_heavy-1316 drove 20 m up the oncoming lanes along one)
    if (const double turning = TotalTurning(r.path); turning > kMaxTurningRad) {
      b.rejection = {PlanStep::kPath,
                     RejectReason::kPathFailed,
                     0,
                     -1,
                     kNaN,
                     kNaN,
                     "loop: the path turns by " + FormatFixed(turning, 2) + " rad in all"};
      return b;
    }
    b.path = lead;
    const double offset = lead.empty() ? 0.0 : lead.length();
    if (b.path.empty()) {
      b.path = r.path;
    } else {
      b.path.Append(r.path);
    }
    b.conflict_s = offset + r.conflict_station;
    const Vec2 d = req.destination;
    const Vec2 dir = Heading(req.exit_heading);
    b.path.Append(
        Path::FromPolyline({d, d + dir * (kExitExtension / 2), d + dir * kExitExtension}));
    b.ok = true;
    return b;
  }

  // --- conflict points --------------------------------------------------------------------

  // d values (distance from the vehicle's front bumper to P_c along its lane) for vehicle j
  std::vector<double> ConflictDistances(const PlanningSnapshot& snap, int j_index,
                                        const OncomingObservation* preceding) const {
    const OncomingObservation& v = snap.vehicles[j_index];
    const world::OncomingLane& lane = x.oncoming_lanes()[v.lane];
    const double d_nom = lane.conflict_s - v.s;
    const double lo = std::max(d_nom - opt.crossing_band_m, lane.zone_in_s - v.s + 0.5);
    const double hi = d_nom + opt.crossing_band_m;
    std::vector<double> ds;
    if (opt.conflict_model == ConflictModel::kNominal) {
      ds.push_back(d_nom);
    } else {
      const ConflictFeatures f = ComputeConflictFeatures(snap.ego, v, preceding, x);
      const bool use_following = f.following;
      const GmmConditioner& c = use_following ? *following : *leading;
      const auto& names = use_following ? following_inputs : leading_inputs;
      Eigen::VectorXd in(static_cast<int>(names.size()));
      for (std::size_t i = 0; i < names.size(); ++i) in[static_cast<int>(i)] = f.Get(names[i]);
      const GaussianMixture cond = c.Condition(in);
      ds.push_back(GmmMean(cond)[0]);
      for (const double p : quantile_levels) ds.push_back(GmmQuantile(cond, p));
      // and the lane's nominal crossing, a point of the turn itself: the GMM's points may all
      // lie where the path from the ego must hook (a lane-0 point 4 m early from far up the
      // approach: kappa 0 to 0.22 within 2 m, crawled through at 1 m/s)
      ds.push_back(d_nom);
    }
    if (has_last_pc && last_coop == v.id) ds.push_back(lane.StationOf(last_pc) - v.s);
    for (double& d : ds) d = Bound(d, lo, hi);
    std::sort(ds.begin(), ds.end());
    ds.erase(std::unique(ds.begin(), ds.end(),
                         [](double a, double b) { return std::abs(a - b) < 0.05; }),
             ds.end());
    return ds;
  }

  // --- one cooperation candidate (steps 3-9) ----------------------------------------------

  // How the cycle frames candidate j (index into snap.vehicles; -1: no candidate): the vehicles
  // that go first (obstacles) and those that come after the ego (later).
  struct CandidateFrame {
    int j = -1;
    std::vector<int> obstacles, later;
    const OncomingObservation* preceding = nullptr;  // j's leader in its lane (the GMM's input)
    bool clearing = false;  // inside a zone: no order or TTC checks, a drivable motion to D
  };

  // One conflict point: its path, the lane crossings of that path and the speed problem to it.
  struct PointOption {
    const BuiltPath* path = nullptr;  // into this cycle's path cache (map nodes stay put)
    const std::vector<LaneCrossing>* lanes = nullptr;
    SpeedProblem problem;
    double t_p = kInf, t_f = 0.0, d = 0.0;
    bool ok = false;
    Rejection rejection;
  };

  struct SolvedProfile {
    std::size_t k;  // into CandidateWork::options
    SpeedResult r;  // the quintic to P_c; for a whole motion only t_e, v_end, jerk and cost
    std::optional<SpeedPlan> to_d;  // the comfortable profile as the whole motion to D
  };

  // What the steps of one candidate share.
  struct CandidateWork {
    const CandidateFrame& frame;
    TrafficPrediction pred;  // j slows at H, the others follow IDM (step 7)
    std::vector<Vec2> pcs;
    double t_f_min = 0.0;  // [s] lower bound of T_f over the candidate's conflict points
    std::vector<PointOption> options;
    SpeedNormalisation norm;
    std::vector<SolvedProfile> solved;  // feasible speed profiles, cheapest first
    Rejection first;                    // the first rejection met, if no profile passes
  };

  // The outcome of one candidate.
  struct Attempt {
    bool feasible = false;
    Trajectory trajectory;
    double cost = kInf;
    Vec2 pc;
    double t_e = 0.0, t_p = kInf, t_f = 0.0, a_c = 0.0;
    double t_clear_j = 0.0;        // [s, absolute] the plan has the ego clear of j's lane
    std::vector<Cooperator> also;  // later vehicles the plan counts on to yield too (kMulti)
    std::vector<Vec2> points;
    Rejection rejection;
  };

  // The steps of a cycle, timed into PlanResult::step_times (the per-candidate steps add up
  // over the candidates tried).
  enum class Step {
    kObserve,
    kVehicles,
    kRollingSafety,
    kSelectCandidates,
    kPredict,
    kConflictPoints,
    kTimeBounds,
    kPaths,
    kSpeedProfiles,
    kChecks,
    kKeepPrevious,
    kDecide,
    kCount
  };
  static constexpr std::array<std::string_view, static_cast<std::size_t>(Step::kCount)> kStepNames =
      {"observe",        "vehicles",        "rolling_safety", "select_candidates",
       "predict",        "conflict_points", "time_bounds",    "paths",
       "speed_profiles", "checks",          "keep_previous",  "decide"};

  static_assert(std::none_of(kStepNames.begin(), kStepNames.end(),
                             [](std::string_view n) { return n.empty(); }),
                "every Step has a name");

  // What the steps of one cycle share.
  struct Cycle {
    const PlanningSnapshot& snap;
    double ego_s = 0.0;                  // [m] ego station on the nominal path
    double a0 = 0.0;                     // [m/s^2] a_0 of the speed profiles (step 6)
    std::vector<bool> entered, cleared;  // per oncoming lane, by the ego's footprint now
    bool in_zone = false;                // committed: deeper than kCommitDepthM into a lane
    std::vector<int> relevant;           // vehicles that still matter, by arrival
    std::vector<double> arrival;         // [s] at the conflict zone, per vehicle
    std::vector<bool> committed;         // can no longer stop comfortably: an obstacle
    bool mismatch = false;               // rolling safety (step 11)
    std::vector<int> candidates;         // the leading max_candidates uncommitted vehicles
    std::vector<int> tried;              // candidates before the chosen one (predicted preempt)
    TrafficPrediction traffic;           // every vehicle by the IDM, no one yielding (step 7)
    Attempt chosen;
    int chosen_index = -1;  // into snap.vehicles; -1: no cooperating vehicle
    PlanResult result;
    std::array<double, static_cast<std::size_t>(Step::kCount)> step_ms{};
  };

  // Adds the wall time of its scope to the cycle's step.
  class Timed {
   public:
    Timed(Cycle& c, Step s) : ms_(c.step_ms[static_cast<std::size_t>(s)]) {}
    ~Timed() { ms_ += std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }
    Timed(const Timed&) = delete;
    Timed& operator=(const Timed&) = delete;

   private:
    using Clock = std::chrono::steady_clock;
    double& ms_;
    Clock::time_point start_ = Clock::now();
  };

  // Steps 3-9 for one candidate: conflict points, the time bounds, a path and a speed problem
  // per point, the speed profiles, then the profiles in cost order through the order, exit,
  // drivability and TTC checks; the first that passes is the candidate's plan.
  Attempt TryCandidate(Cycle& c, const CandidateFrame& f) {
    const int j_id = f.j >= 0 ? c.snap.vehicles[f.j].id : 0;
    CandidateWork w{f, [&] {
                      const Timed t(c, Step::kPredict);
                      return j_id == 0 ? c.traffic : YieldingPrediction(c, j_id);
                    }()};
    Attempt out;
    {
      const Timed t(c, Step::kConflictPoints);
      ConflictPoints(c, w);
    }
    out.points = w.pcs;
    {
      const Timed t(c, Step::kTimeBounds);
      if (TimeBounds(c, w, out)) return out;
    }
    {
      const Timed t(c, Step::kPaths);
      PointOptions(c, w);
    }
    const bool any_ok =
        std::any_of(w.options.begin(), w.options.end(), [](const PointOption& o) { return o.ok; });
    if (!any_ok) {
      out.rejection = w.options.empty()
                          ? Rejection{PlanStep::kConflictPoints, RejectReason::kNoConflictPoint}
                          : w.options.front().rejection;
      return out;
    }
    {
      const Timed t(c, Step::kSpeedProfiles);
      SpeedProfiles(c, w);
    }
    {
      const Timed t(c, Step::kChecks);
      for (SolvedProfile& s : w.solved) {
        if (CheckProfile(c, w, s, out)) return out;
      }
    }
    out.rejection = w.first.rejected()
                        ? w.first
                        : Rejection{PlanStep::kSpeed, RejectReason::kNoFeasibleProfile};
    if (!w.options.empty() && w.options.front().ok) {
      out.t_p = w.options.front().t_p;
      out.t_f = w.options.front().t_f;
    }
    return out;
  }

  // Step 3: the conflict points of j (the GMM's, or the nominal crossing), or with no candidate
  // the nominal crossing of the middle lane (a point of the nominal path ahead once the ego is
  // past it); only points at least min_lead_m ahead of the ego.
  void ConflictPoints(const Cycle& c, CandidateWork& w) const {
    const auto& lanes = x.oncoming_lanes();
    const int j = w.frame.j;
    if (j >= 0) {
      const OncomingObservation& v = c.snap.vehicles[j];
      for (const double d : ConflictDistances(c.snap, j, w.frame.preceding)) {
        w.pcs.push_back(lanes[v.lane].PositionAt(v.s + d));
      }
    } else {
      // no cooperating vehicle: P_c where the turn has crossed every oncoming lane, so eq. 16.a
      // weighs the time of the whole crossing (through the middle lane's crossing, a quintic
      // reaching it with almost no jerk beat the comfortable motion, which braked for the
      // turn's peak first: 9.38 s of free flow against 8.58 s now)
      const double s_end = lanes.back().ego_cross_s;
      w.pcs.push_back(x.nominal_path().PositionAt(std::max(s_end, c.ego_s + 2.0 * opt.min_lead_m)));
    }
    const Vec2 h = Heading(c.snap.ego.yaw);
    std::erase_if(w.pcs,
                  [&](const Vec2& p) { return Dot(p - c.snap.ego.position, h) < opt.min_lead_m; });
  }

  // Step 7's prediction with vehicle `id` slowing at H: the cycle's traffic with its lane
  // predicted again from it backwards.
  TrafficPrediction YieldingPrediction(const Cycle& c, int id) const {
    return WithYielding(c.traffic, c.snap, opt.prediction_idm, id, opt.threshold_h_mps2, kInf);
  }

  // T_p of j at conflict point `pc` with the planning margin (eqs. 4-5).
  double TpAt(const PlanningSnapshot& snap, int j, const Vec2& pc) const {
    const OncomingObservation& v = snap.vehicles[j];
    const double d = std::max(x.oncoming_lanes()[v.lane].StationOf(pc) - v.s, 1e-3);
    return CooperationTimeRange(d, std::max(v.state.speed, 0.0),
                                opt.threshold_h_mps2 + opt.planning_margin_mps2, kInf);
  }

  // Steps 2 and 4, before any path: the obstacles in the lanes up to j's must clear them (the
  // nominal zones, less a slack for the path's own) before T_p of the latest conflict point.
  // Returns true when that fails (the candidate is rejected, `out` says why).
  bool TimeBounds(const Cycle& c, CandidateWork& w, Attempt& out) const {
    const int j = w.frame.j;
    if (j < 0 || w.pcs.empty()) return false;
    const auto& lanes = x.oncoming_lanes();
    const OncomingObservation& v = c.snap.vehicles[j];
    double t_p_max = 0.0;
    for (const Vec2& pc : w.pcs) t_p_max = std::max(t_p_max, TpAt(c.snap, j, pc));
    for (const int oi : w.frame.obstacles) {
      const OncomingObservation& ob = c.snap.vehicles[oi];
      if (ob.lane > v.lane || c.cleared[ob.lane]) continue;
      const world::OncomingLane& l = lanes[ob.lane];
      w.t_f_min = std::max(w.t_f_min, w.pred.TimeAtStation(oi, l.zone_out_s + ob.box.length) -
                                          c.snap.t + opt.t_pet_min_s - 0.5);
    }
    if (w.t_f_min < std::min(t_p_max, opt.t_max_s)) return false;
    out.t_p = t_p_max;
    out.t_f = w.t_f_min;
    out.rejection = TfNotBelowTp(v, w.t_f_min, t_p_max);
    return true;
  }

  static Rejection TfNotBelowTp(const OncomingObservation& v, double t_f, double t_p) {
    return {PlanStep::kTimeBounds, RejectReason::kTfNotBelowTp, v.id, v.lane, t_f, t_p};
  }

  // Step 5 and the speed problem of each conflict point: its path (shared by the candidates of a
  // cycle), lane crossings, T_f from the obstacles, T_p of j, and the window [T_lo, T_hi].
  void PointOptions(const Cycle& c, CandidateWork& w) {
    w.options.resize(w.pcs.size());
    for (std::size_t k = 0; k < w.pcs.size(); ++k) {
      PointOption& o = w.options[k];
      const int j = w.frame.j;
      if (j >= 0) {  // the time bound per point, before its path is built
        o.t_p = TpAt(c.snap, j, w.pcs[k]);
        if (w.t_f_min >= std::min(o.t_p, opt.t_max_s)) {
          o.rejection = TfNotBelowTp(c.snap.vehicles[j], w.t_f_min, o.t_p);
          continue;
        }
      }
      const auto& cached = CachedPath(c, w.pcs[k]);
      o.path = &cached.first;
      if (!o.path->ok) {
        o.rejection = o.path->rejection;
        continue;
      }
      o.lanes = &cached.second;
      o.t_f = ObstacleBound(c, w, *o.lanes, o.path->conflict_s);
      if (j >= 0) {
        const OncomingObservation& v = c.snap.vehicles[j];
        o.d = x.oncoming_lanes()[v.lane].StationOf(w.pcs[k]) - v.s;
        o.t_p = CooperationTimeRange(std::max(o.d, 1e-3), std::max(v.state.speed, 0.0),
                                     opt.threshold_h_mps2 + opt.planning_margin_mps2, kInf);
      }
      o.ok = SpeedProblemTo(c, o);
    }
  }

  // The path to `pc` and its lane crossings, built once per cycle (paths depend only on the ego
  // and P_c, so the candidates of one cycle share them).
  const std::pair<BuiltPath, std::vector<LaneCrossing>>& CachedPath(const Cycle& c,
                                                                    const Vec2& pc) {
    const std::pair<long, long> key{std::lround(pc.x * 100.0), std::lround(pc.y * 100.0)};
    auto cached = path_cache.find(key);
    if (cached == path_cache.end()) {
      BuiltPath built = BuildPath(c.snap.ego, c.ego_s, pc);
      std::vector<LaneCrossing> crossings;
      if (built.ok) crossings = Sweep(built.path, 0.0);
      cached =
          path_cache.emplace(key, std::make_pair(std::move(built), std::move(crossings))).first;
    }
    return cached->second;
  }

  // T_f: every obstacle's rear has cleared its lane + t_PET before the ego enters it (step 2).
  double ObstacleBound(const Cycle& c, const CandidateWork& w,
                       const std::vector<LaneCrossing>& crossings, double lp) const {
    double t_f = 0.0;
    for (const int oi : w.frame.obstacles) {
      const OncomingObservation& ob = c.snap.vehicles[oi];
      const LaneCrossing& lc = crossings[ob.lane];
      if (!lc.crosses || c.cleared[ob.lane]) continue;
      const double t_clear = w.pred.TimeAtStation(oi, lc.lane_out + ob.box.length) - c.snap.t;
      double bound = t_clear + opt.t_pet_min_s;
      if (lc.ego_in > lp) bound -= (lc.ego_in - lp) / std::max(opt.speed.limits.v_max, 1.0);
      t_f = std::max(t_f, bound);
    }
    return t_f;
  }

  // The speed problem to P_c (eqs. 14-16): T_e in [max(T_f, T_kin), min(T_p, T_max)], the end
  // speed within the curvature limit at and just after P_c. False (with the reason) when the
  // window is empty.
  bool SpeedProblemTo(const Cycle& c, PointOption& o) const {
    const SpeedLimits& lim = opt.speed.limits;
    const double v0 = std::max(c.snap.ego.speed, 0.0);
    const double lp = o.path->conflict_s;
    const double t_lo = std::max({o.t_f, MinTime(v0, lp, lim), 0.2});
    const double t_hi = std::min(o.t_p, opt.t_max_s);
    if (!(t_lo < t_hi)) {
      o.rejection = {PlanStep::kTimeBounds, RejectReason::kWindowEmpty, 0, -1, t_lo, t_hi};
      return false;
    }
    const CurvatureTable exit_start = Curvature(o.path->path, lp, lp + 3.0);
    const double kappa_c = std::max(std::abs(o.path->path.CurvatureAt(lp)), exit_start.Max());
    SpeedProblem& p = o.problem;
    p.v0 = v0;
    p.a0 = Bound(c.a0, lim.a_min, lim.a_max);
    p.length = lp;
    p.t_lo = t_lo;
    p.t_hi = t_hi;
    p.v_end_min = opt.v_c_min_mps;
    p.v_end_max = std::min(lim.v_max, kappa_c > 1e-9 ? std::sqrt(lim.a_lat_max / kappa_c) : kInf);
    p.curvature = Curvature(o.path->path, 0.0, lp);
    return true;
  }

  // Step 6: the quintic of each conflict point under the candidate's pooled normalisation, the
  // feasible ones sorted by cost.
  void SpeedProfiles(const Cycle& c, CandidateWork& w) const {
    std::vector<SpeedProblem> problems;
    for (const PointOption& o : w.options) {
      if (o.ok) problems.push_back(o.problem);
    }
    w.norm = Normalisation(problems, opt.speed);
    for (std::size_t k = 0; k < w.options.size(); ++k) {
      const PointOption& o = w.options[k];
      if (!o.ok) {
        if (!w.first.rejected()) w.first = o.rejection;
        continue;
      }
      if (opt.speed_to_d == SpeedToD::kComfort) {
        const std::size_t legible = w.frame.j >= 0 ? 1 : 0;
        if (!o.path->comfort_built[legible]) {
          o.path->comfort[legible] = ComfortAlong(c, *o.path, BrakeShare(w.frame));
          o.path->comfort_built[legible] = true;
        }
        if (auto whole = ComfortToD(k, o, o.path->comfort[legible], w.norm)) {
          w.solved.push_back(std::move(*whole));
        }
      }
      SpeedResult r = SolveSpeed(o.problem, w.norm, opt.speed);
      if (r.status == SpeedStatus::kOk) {
        w.solved.push_back({k, std::move(r), std::nullopt});
      } else if (!w.first.rejected()) {
        w.first = {PlanStep::kSpeed,
                   RejectReason::kSpeedFailed,
                   0,
                   -1,
                   kNaN,
                   kNaN,
                   std::string(ToString(r.check.worst)) + " " + r.message};
      }
    }
    std::sort(w.solved.begin(), w.solved.end(),
              [](const SolvedProfile& a, const SolvedProfile& b) { return a.r.cost < b.r.cost; });
  }

  // How firmly the comfortable profile brakes ahead of a curve: a plan that counts on a vehicle
  // yielding brakes at legible_brake_share of |a_min|. Drivers extrapolate the ego's observed
  // deceleration (design.md, driver model): the profile's 2.25 m/s^2 before the turn reads as a
  // stop short of their lane, and they stop yielding in the middle of the crossing.
  double BrakeShare(const CandidateFrame& f) const {
    return f.j >= 0 ? opt.legible_brake_share : kComfortBrakeShare;
  }

  // The comfortable profile along the whole of `b`'s path from the ego's state; standing, it
  // sets off from rest (and may wait before it does, ComfortToD).
  std::optional<SpeedPlan> ComfortAlong(const Cycle& c, const BuiltPath& b,
                                        double brake_share) const {
    const SpeedLimits& lim = opt.speed.limits;
    const double v0 = std::max(c.snap.ego.speed, 0.0), a0 = Bound(c.a0, lim.a_min, lim.a_max);
    const bool standing = Standing(v0, a0);
    SpeedPlanResult plan = PlanComfortProfile(
        standing ? 0.0 : v0, standing ? 0.0 : a0, b.path.length(),
        Curvature(b.path, 0.0, b.path.length()), opt.max_speed_mps, lim, brake_share);
    if (plan.status != SpeedStatus::kOk) return std::nullopt;
    return std::move(plan.plan);
  }

  // The comfortable profile along the whole path as one more candidate profile: kept when it
  // passes P_c inside the window [T_lo, T_hi] at v_c,min or faster, costed by eq. 16.a on its
  // motion up to P_c like the quintics.
  std::optional<SolvedProfile> ComfortToD(std::size_t k, const PointOption& o,
                                          const std::optional<SpeedPlan>& comfort,
                                          const SpeedNormalisation& norm) const {
    if (!comfort) return std::nullopt;
    const SpeedProblem& p = o.problem;
    SolvedProfile s{k, {}, *comfort};
    double t_e = TimeAtStation(*s.to_d, p.length);
    // standing, wait for the window rather than crawl along a quintic to a late T_e
    if (t_e < p.t_lo && Standing(p.v0, p.a0)) {
      s.to_d = Delayed(*s.to_d, p.t_lo - t_e);
      t_e = p.t_lo;
    }
    if (!(t_e >= p.t_lo && t_e <= p.t_hi)) return std::nullopt;
    s.r.status = SpeedStatus::kOk;
    s.r.t_e = t_e;
    s.r.v_end = s.to_d->At(t_e).v;
    if (s.r.v_end < p.v_end_min) return std::nullopt;
    s.r.jerk_integral = JerkIntegralUntil(*s.to_d, t_e);
    s.r.cost = SpeedCost(s.r.jerk_integral, t_e, norm, opt.speed.alpha);
    return s;
  }

  // The ego stands and is not setting off (a comfortable profile may then start later). An ego
  // that the last plan has begun to set off (a0 > 0) continues from its state: planning it from
  // rest again each cycle would have the controller brake it back to rest each time.
  static bool Standing(double v0, double a0) { return v0 < 0.05 && a0 > -0.3 && a0 < 0.05; }

  // `plan` after `delay` seconds standing at its start.
  static SpeedPlan Delayed(const SpeedPlan& plan, double delay) {
    SpeedPlan d;
    Quintic stand;
    stand.duration = delay;
    d.Append(stand);
    for (const Quintic& q : plan.pieces) d.Append(q);
    return d;
  }

  // A comfortable motion from standstill that failed on an obstacle still in its lane or on
  // TTC: how much later it should set off (0: no repair), within the window.
  double RepairDelay(const SpeedProblem& p, const SolvedProfile& s, const Rejection& why) const {
    if (!s.to_d || !Standing(p.v0, p.a0)) return 0.0;
    double delay = 0.0;
    if (why.reason == RejectReason::kPetToObstacle) delay = why.b + opt.t_pet_min_s - why.a + 0.1;
    if (why.reason == RejectReason::kTtcBelowMin) delay = 0.5;
    return s.r.t_e + delay <= p.t_hi ? std::max(delay, 0.0) : 0.0;
  }

  // One profile through the checks: arrival repaired for obstacles (later) and later vehicles
  // (earlier), the exit profile to D, then order, drivability and TTC on the whole plan. True
  // when it passes (`out` is the plan); else the first rejection is kept in `w`.
  bool CheckProfile(const Cycle& c, CandidateWork& w, SolvedProfile& s, Attempt& out) const {
    PointOption& o = w.options[s.k];
    if (!s.to_d) RepairArrival(c, w, o, s.r);
    std::optional<Trajectory> traj;
    std::vector<int> also;
    for (int repair = 0;; ++repair) {
      traj = s.to_d ? Sampled(c, o, *s.to_d) : WithExit(c, o, s.r, BrakeShare(w.frame), w.first);
      if (!traj) return false;
      Rejection why;
      also.clear();
      if (!w.frame.clearing) {
        why = CheckOrder(c.snap, w.pred, *traj, *o.lanes, w.frame, c.cleared, also);
      }
      if (!why.rejected()) why = CheckDrivable(*traj);
      // clearing, the quintic goes without the TTC check (it must leave the lane); the whole
      // comfortable motion, faster, only with it
      if (!why.rejected() && (!w.frame.clearing || s.to_d)) {
        why = CheckTtc(c.snap, w.pred, *traj);
      }
      if (!why.rejected()) break;
      const double delay = repair < 3 ? RepairDelay(o.problem, s, why) : 0.0;
      if (delay <= 0.0) {
        if (!w.first.rejected()) w.first = why;
        return false;
      }
      *s.to_d = Delayed(*s.to_d, delay);
      s.r.t_e += delay;
      s.r.cost = SpeedCost(s.r.jerk_integral, s.r.t_e, w.norm, opt.speed.alpha);
    }
    const int j = w.frame.j;
    out.feasible = true;
    if (j >= 0) {
      const LaneCrossing& cj = (*o.lanes)[c.snap.vehicles[j].lane];
      out.t_clear_j = cj.crosses ? traj->TimeAtStation(cj.ego_out) : c.snap.t;
    }
    out.also = Cooperators(c.snap, *traj, *o.lanes, also);
    out.trajectory = std::move(*traj);
    out.cost = s.r.cost;
    out.pc = w.pcs[s.k];
    out.t_e = s.r.t_e;
    out.t_p = o.t_p;
    out.t_f = o.t_f;
    if (j >= 0) {
      out.a_c = CooperativeAcceleration(std::max(o.d, 1e-3),
                                        std::max(c.snap.vehicles[j].state.speed, 0.0), s.r.t_e);
    }
    return true;
  }

  // The order repairs of step 2: an obstacle still in its lane when the ego would enter it means
  // arrive later (up to 3 times), a later vehicle arriving before the ego has left its lane means
  // arrive earlier (up to 2 times); each re-solves the quintic in the narrowed window.
  void RepairArrival(const Cycle& c, const CandidateWork& w, PointOption& o, SpeedResult& r) const {
    for (int repair = 0; repair < 3; ++repair) {
      const double late =
          ObstacleLateness(c.snap, w.pred, r, *o.lanes, w.frame.obstacles, c.cleared);
      if (late <= 0.0) break;
      o.problem.t_lo = std::max(o.problem.t_lo, r.t_e + late + 0.1);
      if (!(o.problem.t_lo < o.problem.t_hi)) break;
      SpeedResult again = SolveSpeed(o.problem, w.norm, opt.speed);
      if (again.status != SpeedStatus::kOk) break;
      r = std::move(again);
    }
    for (int repair = 0; repair < 2; ++repair) {
      const double early = LaterLateness(c.snap, r, o, w.frame.j, w.frame.later, c.cleared);
      if (early <= 0.0) break;
      o.problem.t_hi = std::min(o.problem.t_hi, r.t_e - early - 0.1);
      if (!(o.problem.t_lo < o.problem.t_hi)) break;
      SpeedResult again = SolveSpeed(o.problem, w.norm, opt.speed);
      if (again.status != SpeedStatus::kOk) break;
      r = std::move(again);
    }
  }

  // The quintic to P_c joined with the exit profile to D, sampled along the path; nullopt (the
  // reason kept in `first` unless it holds one) when no exit profile fits.
  std::optional<Trajectory> WithExit(const Cycle& c, const PointOption& o, const SpeedResult& r,
                                     double brake_share, Rejection& first) const {
    const double lp = o.path->conflict_s;
    SpeedPlan plan;
    plan.Append(r.profile);
    const double exit_len = x.exit_line_s() > 0 ? o.path->path.length() - lp : 0.0;
    const CurvatureTable exit_curvature = Curvature(o.path->path, lp, o.path->path.length());
    const SpeedPlanResult exit =
        opt.speed_to_d == SpeedToD::kComfort
            ? PlanComfortProfile(r.v_end, 0.0, exit_len, exit_curvature, opt.max_speed_mps,
                                 opt.speed.limits, brake_share)
            : PlanExitSpeed(r.v_end, exit_len, opt.exit_speed_mps, exit_curvature,
                            opt.speed.limits);
    if (exit.status != SpeedStatus::kOk) {
      if (!first.rejected()) {
        first = {PlanStep::kExitSpeed, RejectReason::kExitSpeedFailed, 0, -1, kNaN, kNaN,
                 exit.message};
      }
      return std::nullopt;
    }
    for (const Quintic& q : exit.plan.pieces) plan.Append(q);
    return Sampled(c, o, plan);
  }

  // `plan` sampled along the point's path, up to 1 m before the path's end.
  Trajectory Sampled(const Cycle& c, const PointOption& o, const SpeedPlan& plan) const {
    Trajectory traj = SampleTrajectory(plan, o.path->path, c.snap.t, kPlanDt, 1.0);
    while (traj.points.size() > 2 && traj.points.back().s > o.path->path.length() - 1.0) {
      traj.points.pop_back();
    }
    return traj;
  }

  CurvatureTable Curvature(const Path& path, double s_begin, double s_end) const {
    return EffectiveCurvature(path, s_begin, s_end, opt.speed.limits.a_lat_max,
                              opt.drivability.max_steer_rate_radps, vehicle.wheelbase_m);
  }

  static double MinTime(double v0, double length, const SpeedLimits& lim) {
    // accelerate at a_max up to v_max, then cruise
    const double a = lim.a_max, vm = lim.v_max;
    const double t_up = std::max(vm - v0, 0.0) / a;
    const double d_up = v0 * t_up + 0.5 * a * t_up * t_up;
    if (length <= d_up) return 2.0 * length / (v0 + std::sqrt(v0 * v0 + 2.0 * a * length));
    return t_up + (length - d_up) / vm;
  }

  // how much later [s] the quintic must reach its end so that every obstacle has cleared its lane
  // t_PET before the ego enters it (0 when none is violated)
  double ObstacleLateness(const PlanningSnapshot& snap, const TrafficPrediction& pred,
                          const SpeedResult& r, const std::vector<LaneCrossing>& lanes,
                          const std::vector<int>& obstacles,
                          const std::vector<bool>& cleared) const {
    double late = 0.0;
    for (const int oi : obstacles) {
      const OncomingObservation& o = snap.vehicles[oi];
      const LaneCrossing& c = lanes[o.lane];
      if (!c.crosses || cleared[o.lane] || c.ego_in > r.profile.Position(r.t_e)) continue;
      const double t_clear = pred.TimeAtStation(oi, c.lane_out + o.box.length) - snap.t;
      // time at which the quintic reaches the lane entry (bisection: s(t) is increasing)
      double lo = 0.0, hi = r.t_e;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (r.profile.Position(mid) < c.ego_in ? lo : hi) = mid;
      }
      late = std::max(late, t_clear + opt.t_pet_min_s - hi);
    }
    return late;
  }

  // how much earlier [s] the ego must be at P_c so that it has left the lane of every later
  // vehicle (other lanes than j's) t_PET before that vehicle arrives at its free speed. The time
  // to leave a lane after P_c is estimated at the end speed (the exit only accelerates).
  double LaterLateness(const PlanningSnapshot& snap, const SpeedResult& r, const PointOption& o,
                       int j, const std::vector<int>& later,
                       const std::vector<bool>& cleared) const {
    double early = 0.0;
    const int j_lane = j >= 0 ? snap.vehicles[j].lane : -1;
    const double lp = o.path->conflict_s;
    for (const int wi : later) {
      const OncomingObservation& w = snap.vehicles[wi];
      const LaneCrossing& c = (*o.lanes)[w.lane];
      if (w.lane == j_lane || !c.crosses || cleared[w.lane]) continue;
      const double t_arrive = std::max(c.lane_in - w.s, 0.0) / std::max(w.state.speed, 0.1);
      const double v_end = std::max(r.v_end, 0.5);
      const double t_out = r.t_e + std::max(c.ego_out - lp, 0.0) / v_end;
      if (t_out + opt.t_pet_min_s <= t_arrive) continue;
      if (CanYieldToo(snap, wi, c, r.t_e + (std::min(c.ego_centre, c.ego_out) - lp) / v_end)) {
        continue;
      }
      early = std::max(early, t_out + opt.t_pet_min_s - t_arrive);
    }
    return early;
  }

  // Multi-vehicle cooperation (step 10, cooperation: multi): later vehicle k, in another lane than
  // j's, may yield too when the ego passes its lane's centreline at `t_centre` [s from t_0]
  // before T_p of k there (eqs. 4-5 with the planning margin, as for j).
  bool CanYieldToo(const PlanningSnapshot& snap, int k, const LaneCrossing& lc,
                   double t_centre) const {
    if (opt.cooperation != Cooperation::kMulti || !std::isfinite(lc.lane_centre)) return false;
    const OncomingObservation& v = snap.vehicles[k];
    const double d = lc.lane_centre - v.s;
    if (d <= 0.0) return false;
    return t_centre < CooperationTimeRange(d, std::max(v.state.speed, 0.0),
                                           opt.threshold_h_mps2 + opt.planning_margin_mps2, kInf);
  }

  // The later vehicles `also` (indices) that `traj` counts on to yield, as rolling safety
  // watches them.
  std::vector<Cooperator> Cooperators(const PlanningSnapshot& snap, const Trajectory& traj,
                                      const std::vector<LaneCrossing>& lanes,
                                      const std::vector<int>& also) const {
    std::vector<Cooperator> out;
    for (const int k : also) {
      const OncomingObservation& v = snap.vehicles[k];
      const LaneCrossing& lc = lanes[v.lane];
      out.push_back({v.id, x.oncoming_lanes()[v.lane].PositionAt(lc.lane_centre),
                     traj.TimeAtStation(lc.ego_out)});
    }
    return out;
  }

  // Step 2 on the whole plan: obstacles clear each lane t_PET before the ego enters it; the later
  // vehicles in lanes other than j's arrive (at their free speed) t_PET after the ego has left
  // it, or, with cooperation: multi, yield too (CanYieldToo; collected in `also`); j and those
  // behind it are covered by T_p and the TTC check.
  Rejection CheckOrder(const PlanningSnapshot& snap, const TrafficPrediction& pred,
                       const Trajectory& traj, const std::vector<LaneCrossing>& lanes,
                       const CandidateFrame& f, const std::vector<bool>& cleared,
                       std::vector<int>& also) const {
    for (const int oi : f.obstacles) {
      const OncomingObservation& o = snap.vehicles[oi];
      const LaneCrossing& c = lanes[o.lane];
      if (!c.crosses || cleared[o.lane]) continue;
      const double t_clear = pred.TimeAtStation(oi, c.lane_out + o.box.length);
      const double t_in = traj.TimeAtStation(c.ego_in);
      if (t_in < t_clear + opt.t_pet_min_s) {
        return {PlanStep::kOrder, RejectReason::kPetToObstacle, o.id, o.lane, t_in - snap.t,
                t_clear - snap.t};
      }
    }
    const int j_lane = f.j >= 0 ? snap.vehicles[f.j].lane : -1;
    for (const int wi : f.later) {
      const OncomingObservation& w = snap.vehicles[wi];
      if (w.lane == j_lane) continue;
      const LaneCrossing& c = lanes[w.lane];
      if (!c.crosses || cleared[w.lane]) continue;
      const double v = std::max(w.state.speed, 0.1);
      const double t_arrive = snap.t + std::max(c.lane_in - w.s, 0.0) / v;
      const double t_out = traj.TimeAtStation(c.ego_out);
      if (t_out + opt.t_pet_min_s > t_arrive) {
        const double t_centre = traj.TimeAtStation(std::min(c.ego_centre, c.ego_out)) - snap.t;
        if (CanYieldToo(snap, wi, c, t_centre)) {
          also.push_back(wi);
          continue;
        }
        return {PlanStep::kOrder, RejectReason::kPetToLaterVehicle, w.id, w.lane, t_out - snap.t,
                t_arrive - snap.t};
      }
    }
    return {};
  }

  // Step 8 with the planner's vehicle model.
  Rejection CheckDrivable(const Trajectory& traj) const {
    const DrivabilityReport r = checker->Check(traj);
    if (r.passed) return {};
    return {PlanStep::kDrivability, RejectReason::kNotDrivable, 0, -1, kNaN, kNaN, r.message};
  }

  // Step 9 (eq. 18): TTC_k >= TTC_min against every predicted vehicle, every 0.1 s up to D.
  Rejection CheckTtc(const PlanningSnapshot& snap, const TrafficPrediction& pred,
                     const Trajectory& traj) const {
    if (snap.vehicles.empty()) return {};
    std::vector<VehicleBox> boxes;
    for (const auto& v : snap.vehicles) boxes.push_back(v.box);
    TtcOptions ttc;
    ttc.horizon_s = opt.ttc_horizon_s;
    ttc.inflate_m = opt.ttc_inflate_m;
    ttc.stop_below_s = opt.ttc_min_s;
    // only up to D: the plan's stretch beyond the exit line is not part of the crossing
    // (MinTtcAlong reads the samples, not the path)
    const double d_time = traj.TimeAtStation(traj.path.length() - kExitExtension);
    Trajectory to_d;
    for (const TrajectoryPoint& p : traj.points) {
      if (to_d.points.size() >= 2 && p.t > d_time) break;
      to_d.points.push_back(p);
    }
    const MinTtc m = MinTtcAlong(
        to_d, vehicle.box(), vehicle.center_offset_m(), boxes,
        [&](double t, std::vector<VehicleState>& states) {
          states.resize(boxes.size());
          for (std::size_t i = 0; i < boxes.size(); ++i) {
            states[i] = pred.StateAt(x, static_cast<int>(i), t);
          }
        },
        ttc);
    if (m.ttc >= opt.ttc_min_s) return {};
    const int id = m.vehicle >= 0 ? snap.vehicles[m.vehicle].id : -1;
    return {PlanStep::kTtc, RejectReason::kTtcBelowMin, id, -1, m.ttc, m.t - snap.t};
  }

  // --- the yield plan ---------------------------------------------------------------------

  struct StopPlan {
    Trajectory trajectory;
    bool feasible = false;  // a stop short of the first conflict zone within the car's limits
  };

  // The path the ego follows once it is more than 0.5 m off the nominal one: the last plan's;
  // null while it is on the nominal path.
  const Path* OwnPath(const Vec2& ego) const {
    if (last_plan.empty() || std::abs(OnNominal(ego).lateral) <= kOffNominalM) return nullptr;
    return &last_plan.path;
  }
  static constexpr double kOffNominalM = 0.5;
  static constexpr double kNearerM = 0.05;  // [m] nearer to the last plan's path by this
  // the ego's projection on the nominal path, near the station tracked cycle after cycle
  PathProjection OnNominal(const Vec2& ego) const {
    return x.nominal_path().Project(ego, station.last() - StationTracker::kBehind_m,
                                    station.last() + StationTracker::kAhead_m);
  }

  // Stop at the hold point (step 10), or, once the ego has crept past it, at the edge of the
  // first conflict zone; comfortably if it can, else as hard as the car may.
  StopPlan PlanStop(const PlanningSnapshot& snap, double a0) const {
    // along the path the ego is on: the last plan's once the ego has left the nominal path or
    // is nearer to the last plan's (a stop along the nominal path from beside it would start
    // up to 0.5 m from the car, and the controller would steer it across), else the nominal one
    const PathProjection pn = OnNominal(snap.ego.position);
    const PathProjection pl =
        last_plan.empty() ? PathProjection{} : last_plan.path.Project(snap.ego.position);
    const bool off_nominal =
        !last_plan.empty() && (std::abs(pn.lateral) > kOffNominalM ||
                               std::abs(pl.lateral) + kNearerM < std::abs(pn.lateral));
    const Path& path = off_nominal ? last_plan.path : x.nominal_path();
    const double s_ego = off_nominal ? pl.s : pn.s;
    double hold;
    if (off_nominal) {
      const auto lanes = Sweep(path, 0.0);
      hold = lanes.front().crosses ? lanes.front().ego_in - opt.hold_margin_m : s_ego;
    } else {
      hold = x.hold_s(opt.hold_margin_m);
    }
    // the hold point, or, once the ego has crept past it, the edge of the first conflict zone
    // (hold_margin_m further, less 5 cm): short of the zone the ego can still stop, and must
    // rather than cross in front of a vehicle (docs/design.md, ICMP step 10)
    const double to_zone = hold + opt.hold_margin_m - 0.05 - s_ego;
    const double dist = hold >= s_ego ? hold - s_ego : std::max(to_zone, 0.0);
    double v0 = std::max(snap.ego.speed, 0.0);
    if (dist <= 1e-3 && v0 < 0.05) v0 = 0.0;  // creeping at the line: stand
    const CurvatureTable curv =
        CurvatureTable::FromPath(path, s_ego, s_ego + std::max(dist, to_zone) + 1.0);
    const SpeedLimits& lim = opt.speed.limits;
    SpeedPlanResult stop;
    if (hold >= s_ego && opt.approach_speed_mps > 0.0) {
      if (std::optional<SpeedPlan> roll = RollToHold(v0, a0, dist, path, s_ego)) {
        return {Rebased(*roll, path, s_ego, snap.t), true};
      }
      // within the roll's stop: that stop, not the least-jerk one, which creeps the last metres
      // (the natural stop's remaining time is at most 2 dist / v)
      if (v0 > 0.1) {
        stop = PlanComfortableStop(v0, Bound(a0, lim.a_min, lim.a_max), dist, curv, lim,
                                   std::max(2.0 * dist / v0, 0.2));
      }
    }
    if (stop.status != SpeedStatus::kOk) {
      stop = PlanComfortableStop(v0, Bound(a0, lim.a_min, lim.a_max), dist, curv, lim);
    }
    if (stop.status != SpeedStatus::kOk && to_zone > dist) {  // too close: the zone's edge
      stop = PlanComfortableStop(v0, Bound(a0, lim.a_min, lim.a_max), to_zone, curv, lim);
    }
    if (stop.status != SpeedStatus::kOk) {  // brake as hard as the car may
      const SpeedLimits hard = HardBrakeLimits();
      stop = PlanComfortableStop(v0, Bound(a0, hard.a_min, hard.a_max), std::max(dist, to_zone),
                                 curv, hard);
      if (stop.status != SpeedStatus::kOk && opt.clearing == Clearing::kChecked &&
          snap.ego.speed >= 0.1) {  // (a car that practically stands stands, below)
        // not within the zone's edge either: the shortest smooth stop; it may end in the first
        // lane, which beats crossing it unchecked. The emergency stays reported
        // (StopPlan::feasible false).
        if (std::optional<SpeedPlan> shortest =
                ShortestStop(v0, a0, std::max(dist, to_zone), path, s_ego)) {
          return {Rebased(*shortest, path, s_ego, snap.t), false};
        }
      }
    }
    if (stop.status != SpeedStatus::kOk && snap.ego.speed < 0.1) {
      // a car that practically stands, short of the lanes, can always stay where it is
      // (the quintic stop cannot start from a creep with a positive a_0 within millimetres)
      return {Stand(snap.t, path, s_ego), true};
    }
    return {Rebased(stop.plan, path, s_ego, snap.t), stop.status == SpeedStatus::kOk};
  }

  // The YIELD approach (step 10): slow comfortably to approach_speed_mps at the point from
  // which the comfortable stop at that speed ends at the hold point `dist` ahead, roll, and stop
  // there. At that speed every path within kappa_max keeps v^2 kappa within a_lat,max, so a gap
  // that opens finds the ego rolling rather than standing (T_kin,min of step 6 from 3.5 m/s, not
  // from rest). None when the option is 0, the approach is too short or the slow-down is not
  // comfortable: then the least-jerk stop at the hold point (PlanStop).
  std::optional<SpeedPlan> RollToHold(double v0, double a0, double dist, const Path& path,
                                      double s_ego) const {
    constexpr double kLeastRollM = 1.0;  // shorter, the stop alone
    const SpeedLimits& lim = opt.speed.limits;
    const double v_roll = opt.approach_speed_mps;
    if (!(v_roll > 0.0)) return std::nullopt;
    // the natural quintic stop from v (T = 2 d / v, no creep at its end) peaks at 0.9375 v^2 / d of
    // deceleration and 1.443 v^3 / d^2 of jerk: long enough for the comfortable brake and half the
    // jerk bound
    const double d_stop =
        std::max(0.9375 * v_roll * v_roll / (kComfortBrakeShare * -lim.a_min),
                 std::sqrt(1.443 * v_roll * v_roll * v_roll / (0.5 * lim.jerk_max)));
    const double d_roll = dist - d_stop;
    if (d_roll < kLeastRollM) return std::nullopt;
    const SpeedPlanResult slow =
        PlanComfortableArrival(v0, Bound(a0, lim.a_min, lim.a_max), d_roll, v_roll,
                               CurvatureTable::FromPath(path, s_ego, s_ego + d_roll + 1.0), lim);
    if (slow.status != SpeedStatus::kOk) return std::nullopt;
    // the natural stop itself: the least-jerk duration would creep the last metres
    const SpeedPlanResult stop = PlanComfortableStop(
        v_roll, 0.0, d_stop, CurvatureTable::FromPath(path, s_ego + d_roll, s_ego + dist + 1.0),
        lim, 2.0 * d_stop / v_roll);
    if (stop.status != SpeedStatus::kOk) return std::nullopt;
    SpeedPlan plan = slow.plan;
    for (const Quintic& q : stop.plan.pieces) plan.Append(q);
    return plan;
  }

  // `plan` (stations from 0) sampled along `path` from station s0 at time t0, holding `hold`
  // seconds after its end (stations clamped to the path).
  static Trajectory Rebased(const SpeedPlan& plan, const Path& path, double s0, double t0,
                            double hold = 3.0) {
    return SampleAlongPath(path, t0, t0 + plan.duration() + hold, kPlanDt, [&](double t) {
      MotionSample m = plan.At(t);
      m.s = std::min(m.s + s0, path.length());
      return m;
    });
  }

  // Continue and clear along the previous plan's path with the comfortable profile from the
  // ego's state (step 11, clearing: checked); nullopt when that path is (almost) used up or the
  // profile cannot follow it.
  std::optional<Trajectory> ClearAlongPrevious(const Cycle& c) const {
    if (last_plan.empty()) return std::nullopt;
    const Path& path = last_plan.path;
    const double s0 = path.Project(c.snap.ego.position).s;
    if (path.length() - s0 < 2.0) return std::nullopt;
    const SpeedLimits& lim = opt.speed.limits;
    const SpeedPlanResult plan = PlanComfortProfile(
        std::max(c.snap.ego.speed, 0.0), Bound(c.a0, lim.a_min, lim.a_max), path.length() - s0,
        Curvature(path, s0, path.length()), opt.max_speed_mps, lim);
    if (plan.status != SpeedStatus::kOk) return std::nullopt;
    return Rebased(plan.plan, path, s0, c.snap.t, 1.0);
  }

  // Inside a conflict zone, clearing: when continuing along `along` would cross a lane the ego has
  // not entered yet within t_PET of a vehicle predicted there, a stop short of that lane's zone, if
  // the car can make it (it then waits in the lane it is in, where the drivers behind brake for it,
  // rather than cross in front).
  std::optional<Trajectory> HoldBeforeNextLane(const Cycle& c, const Trajectory& along) const {
    if (along.empty()) return std::nullopt;
    const Path& path = along.path;
    const double s0 = path.Project(c.snap.ego.position).s;
    const std::vector<LaneCrossing> lanes = Sweep(path, 0.0);
    const TrafficPrediction& pred = c.traffic;
    double next_in = kInf;
    bool threatened = false;
    constexpr double kGap = 0.3;  // [m] the footprint waits this far short of the lane's zone
    const Extent e = FootprintExtent(c.snap.ego.pose(), vehicle.box(), vehicle.rear_overhang_m);
    // in the way of a vehicle: within the band it sweeps, widened by kInWayM, where its driver
    // has to stop for the ego; outside it the vehicle passes, and the ego stays there if it comes
    const auto in_way = [&](std::size_t l, double width) {
      const double cx = x.oncoming_lanes()[l].center_x, half = width / 2.0 + kInWayM;
      return e.x_lo <= cx + half && e.x_hi >= cx - half;
    };
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      // the lanes ahead: not yet in the way of a car of the ego's width there
      if (!lanes[l].crosses || c.cleared[l] || in_way(l, vehicle.width_m)) continue;
      next_in = std::min(next_in, lanes[l].ego_in);
    }
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      if (!lanes[l].crosses || c.cleared[l]) continue;
      const double t_in = along.TimeAtStation(lanes[l].ego_in);
      const double t_out = along.TimeAtStation(lanes[l].ego_out);
      for (const int i : c.relevant) {
        const OncomingObservation& v = c.snap.vehicles[i];
        // a vehicle the ego is already in the way of stops for it: clearing its lane is the way;
        // one the last GO counts on that slows as predicted yields (rolling safety watches it)
        if (v.lane != static_cast<int>(l) || in_way(l, v.box.width) || YieldingAsPredicted(v)) {
          continue;
        }
        const double v_in = pred.TimeAtStation(i, lanes[l].lane_in);
        const double v_out = pred.TimeAtStation(i, lanes[l].lane_out + v.box.length);
        if (v_in < t_out + opt.t_pet_min_s && v_out + opt.t_pet_min_s > t_in) threatened = true;
      }
    }
    if (!threatened || !std::isfinite(next_in)) return std::nullopt;
    return StopWithin(c, path, s0, std::max(next_in - kGap - s0, kAlreadyThereM));
  }

  // [m] the shortest stop distance asked of StopWithin: the ego is there already
  static constexpr double kAlreadyThereM = 0.05;

  // A stop `dist` metres ahead along `path` from station s0 (comfortably, else at the car's
  // deceleration, else the shortest smooth stop, which may run a few centimetres further);
  // standing where it is when the car practically stands; nullopt when the car cannot stop.
  std::optional<Trajectory> StopWithin(const Cycle& c, const Path& path, double s0,
                                       double dist) const {
    const double v0 = std::max(c.snap.ego.speed, 0.0);
    // already there (the callers' 5 cm floor) and practically standing: stand. A 5 cm stop
    // re-planned every cycle crept the nose into the lane ahead, in the way of a vehicle too
    // close to stop for it (a soak collision, far_lane_heavy-553)
    if (v0 < 0.1 && dist <= kAlreadyThereM + 1e-9) return Stand(c.snap.t, path, s0);
    const CurvatureTable curv = CurvatureTable::FromPath(path, s0, s0 + dist + 1.0);
    SpeedPlanResult stop;
    for (const SpeedLimits& lim : {opt.speed.limits, HardBrakeLimits()}) {
      stop = PlanComfortableStop(v0, Bound(c.a0, lim.a_min, lim.a_max), dist, curv, lim);
      if (stop.status == SpeedStatus::kOk) break;
    }
    if (stop.status != SpeedStatus::kOk && v0 >= 0.1) {
      // too close for either: the shortest smooth stop (PlanStop's), which may end a little
      // further, beats driving on into a lane ahead of its vehicle or into a standing one
      if (std::optional<SpeedPlan> shortest = ShortestStop(v0, c.a0, dist, path, s0)) {
        return Rebased(*shortest, path, s0, c.snap.t);
      }
    }
    if (stop.status != SpeedStatus::kOk) {
      return v0 < 0.1 ? std::optional<Trajectory>(Stand(c.snap.t, path, s0)) : std::nullopt;
    }
    return Rebased(stop.plan, path, s0, c.snap.t);
  }

  // The shortest smooth stop from (v0, a0) at station s0 of `path`, at least `at_least` long: at
  // 3/4 of the car's deceleration (a quintic from v_0 to rest peaks at 1.875 v_0 / T over
  // 0.5 v_0 T, so it needs 0.9375 v_0^2 / a), lengthened until the hard limits admit it.
  std::optional<SpeedPlan> ShortestStop(double v0, double a0, double at_least, const Path& path,
                                        double s0) const {
    const SpeedLimits hard = HardBrakeLimits();
    const double d_min =
        0.9375 * v0 * v0 / (0.75 * vehicle.max_decel_mps2) + 0.05 + std::max(a0, 0.0) * 0.2;
    for (const double f : {1.0, 1.5, 2.0, 3.0}) {
      const double d = std::max(at_least, f * d_min);
      SpeedPlanResult shortest =
          PlanComfortableStop(v0, Bound(a0, hard.a_min, hard.a_max), d,
                              CurvatureTable::FromPath(path, s0, s0 + d + 1.0), hard);
      if (shortest.status == SpeedStatus::kOk) return std::move(shortest.plan);
    }
    return std::nullopt;
  }

  // Continuing along `along` would drive the footprint into a vehicle that stands now (below
  // 0.5 m/s), held where it stands (a driver stopped in the ego's path, most often for the ego
  // itself): a stop 0.5 m short of the first such contact, if the car can make it.
  std::optional<Trajectory> StopForStandingVehicle(const Cycle& c, const Trajectory& along) const {
    if (along.empty()) return std::nullopt;
    std::vector<OrientedBox> standing;
    for (const OncomingObservation& v : c.snap.vehicles) {
      if (v.state.speed < 0.5) standing.push_back(FootprintBox(v.state, v.box));
    }
    if (standing.empty()) return std::nullopt;
    const VehicleBox box = vehicle.box();
    for (const TrajectoryPoint& p : along.points) {
      const OrientedBox ego{p.position + Heading(p.yaw) * vehicle.center_offset_m(), p.yaw,
                            box.length, box.width};
      for (const OrientedBox& b : standing) {
        if (TimeToCollision(ego, Vec2{}, b, Vec2{}, 0.0, 0.1) == 0.0) {
          const double s0 = along.path.Project(c.snap.ego.position).s;
          return StopWithin(c, along.path, s0, std::max(p.s - 0.5 - s0, kAlreadyThereM));
        }
      }
    }
    return std::nullopt;
  }

  // The speed limits of a stop as hard as the car may brake (the car's deceleration, jerk
  // bounds wide open).
  SpeedLimits HardBrakeLimits() const {
    SpeedLimits hard = opt.speed.limits;
    hard.a_min = -vehicle.max_decel_mps2;
    hard.jerk_min = -20.0;
    hard.jerk_max = 20.0;
    return hard;
  }

  // A yield: no GO to keep, nor its cooperating vehicle or P_c.
  void ForgetGo() {
    last_go = false;
    last_coop = 0;
    has_last_pc = false;
    last_also.clear();
  }

  // Standing at station s of `path` for 3 s from t.
  static Trajectory Stand(double t, const Path& path, double s) {
    Trajectory stand;
    stand.path = path;
    const PathPoint q = path.At(s);
    for (double dt = 0.0; dt <= 3.0 + 1e-9; dt += kPlanDt) {
      stand.points.push_back({t + dt, s, q.position, q.heading, q.curvature, 0.0, 0.0, 0.0});
    }
    return stand;
  }

  // --- the cycle --------------------------------------------------------------------------

  // One 10 Hz cycle: observe, select the vehicles that matter, rolling safety, the candidates in
  // order of arrival until one has a feasible plan, else keep a previous GO that still checks
  // out, then decide GO, continue-and-clear or YIELD.
  PlanResult Plan(const PlanningSnapshot& snap) {
    Cycle c{snap};
    path_cache.clear();
    Run(c, Step::kObserve, [&] { Observe(c); });
    Run(c, Step::kVehicles, [&] { SelectVehicles(c); });
    Run(c, Step::kRollingSafety, [&] { RollingSafety(c); });
    Run(c, Step::kSelectCandidates, [&] { SelectCandidates(c); });
    Run(c, Step::kPredict, [&] {
      c.traffic = PredictTraffic(c.snap, opt.prediction_idm, 0, opt.threshold_h_mps2, kInf,
                                 opt.t_max_s + 5.0);
    });
    TryCandidates(c);
    Run(c, Step::kKeepPrevious, [&] { KeepPreviousPlan(c); });
    Run(c, Step::kDecide, [&] { Decide(c); });
    if (c.mismatch) c.result.message += " (rolling-safety mismatch)";
    c.result.rolling_mismatch = c.mismatch;
    for (std::size_t s = 0; s < c.step_ms.size(); ++s) {
      c.result.step_times.push_back({kStepNames[s], c.step_ms[s]});
    }
    last_plan = c.result.trajectory;
    return std::move(c.result);
  }

  template <class F>
  static void Run(Cycle& c, Step s, F&& step) {
    const Timed t(c, s);
    step();
  }

  // The ego's station and a_0 (from the previous plan while the tracking error is small, step 6),
  // the lanes its footprint has entered and cleared, and whether it is committed to a lane.
  void Observe(Cycle& c) {
    c.ego_s = station.Update(x.nominal_path(), c.snap.ego.position);
    c.a0 = c.snap.ego.accel;
    if (!last_plan.empty()) {
      const TrajectoryPoint ref = last_plan.At(c.snap.t);
      if (Distance(ref.position, c.snap.ego.position) < opt.replan_error_m) c.a0 = ref.accel;
    }
    LaneProgress(c.snap.ego, c.entered, c.cleared);
    c.in_zone = InsideLane(c.snap.ego, kCommitDepthM);
  }

  // Step 2: the vehicles that still matter (not past the ego's path, in lanes the ego has not
  // cleared), their arrival at the conflict zone and whether they are committed.
  void SelectVehicles(Cycle& c) const {
    const auto& lanes = x.oncoming_lanes();
    // where the ego leaves each lane's strip: the nominal zone's end, or further along the lane
    // where the ego's own path crosses it once the ego has left the nominal path (a vehicle past
    // the nominal zone may still be in the ego's way there)
    std::vector<double> zone_out(lanes.size());
    for (std::size_t l = 0; l < lanes.size(); ++l) zone_out[l] = lanes[l].zone_out_s;
    if (const Path* own = OwnPath(c.snap.ego.position)) {
      const std::vector<LaneCrossing> crossings = Sweep(*own, own->Project(c.snap.ego.position).s);
      for (std::size_t l = 0; l < lanes.size(); ++l) {
        if (crossings[l].crosses) zone_out[l] = std::max(zone_out[l], crossings[l].lane_out);
      }
    }
    const std::size_t n = c.snap.vehicles.size();
    c.arrival.assign(n, kInf);
    c.committed.assign(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      const OncomingObservation& v = c.snap.vehicles[i];
      if (c.cleared[v.lane]) continue;
      // the reference point is past this lane's centreline: the ego is clearing it, and the
      // vehicles there can only be checked by TTC, not planned around
      const bool past_centre = c.entered[v.lane] && c.snap.ego.position.x < lanes[v.lane].center_x;
      const world::OncomingLane& lane = lanes[v.lane];
      if (v.s - v.box.length > zone_out[v.lane]) continue;
      const double d_entry = lane.zone_in_s - v.s;
      const double speed = std::max(v.state.speed, 0.0);
      c.arrival[i] = d_entry <= 0.0 ? 0.0 : speed > 0.1 ? d_entry / speed : kInf;
      const double free_run = d_entry - speed * opt.candidate_reaction_s;
      c.committed[i] =
          d_entry <= 0.0 || speed * speed / (2.0 * opt.candidate_stop_decel_mps2) >= free_run;
      // a vehicle the last GO counts on and that slows as predicted (at H or harder) has made
      // its choice: it stays a candidate, watched by rolling safety, rather than become an
      // obstacle the ego must now wait for in the middle of its crossing
      if (c.committed[i] && d_entry > 0.0 && YieldingAsPredicted(v)) c.committed[i] = false;
      if (past_centre) continue;
      c.relevant.push_back(static_cast<int>(i));
    }
  }

  // The last GO counts on `v` to yield, and it slows as predicted (at H or harder).
  bool YieldingAsPredicted(const OncomingObservation& v) const {
    if (!last_go || v.state.accel > opt.threshold_h_mps2) return false;
    if (v.id == last_coop) return true;
    return std::any_of(last_also.begin(), last_also.end(),
                       [&](const Cooperator& k) { return k.id == v.id; });
  }

  // Step 11: once the grace time after GO has passed, a vehicle the plan counts on to yield (j,
  // and with cooperation: multi the others) reaching its conflict point before the ego has
  // cleared its lane + mismatch_margin_s (at its constant-acceleration extrapolation) is a
  // mismatch; that vehicle is then an obstacle.
  void RollingSafety(Cycle& c) const {
    if (!last_go || c.snap.t - go_time < opt.mismatch_grace_s) return;
    std::vector<Cooperator> watched = last_also;
    if (last_coop != 0 && has_last_pc) watched.push_back({last_coop, last_pc, last_clear_j});
    const auto& lanes = x.oncoming_lanes();
    for (const int i : c.relevant) {
      const OncomingObservation& v = c.snap.vehicles[i];
      for (const Cooperator& k : watched) {
        if (v.id != k.id) continue;
        const double d = lanes[v.lane].StationOf(k.pc) - v.s;
        const double t_v = world::TimeToTravel(d, v.state.speed, v.state.accel, 40.0);
        if (d > 0.0 && t_v < k.t_clear - c.snap.t + opt.mismatch_margin_s) {
          c.mismatch = true;
          c.committed[i] = true;  // count on it no longer: an obstacle
        }
      }
    }
  }

  // Step 2: the relevant vehicles by arrival; the leading max_candidates uncommitted ones are
  // the cooperation candidates (§5.4).
  void SelectCandidates(Cycle& c) const {
    std::stable_sort(c.relevant.begin(), c.relevant.end(),
                     [&](int a, int b) { return c.arrival[a] < c.arrival[b]; });
    for (const int i : c.relevant) {
      if (!c.committed[i] && static_cast<int>(c.candidates.size()) < opt.max_candidates) {
        c.candidates.push_back(i);
      }
    }
  }

  // How candidate j (-1: none) is framed: every committed vehicle and every one arriving before
  // j goes first, the others after the ego; j's leader in its lane feeds the following GMM.
  CandidateFrame FrameOf(const Cycle& c, int j) const {
    CandidateFrame f;
    f.j = j;
    const double arrival_j = j >= 0 ? c.arrival[j] : kInf;
    for (const int i : c.relevant) {
      if (i == j) continue;
      (c.committed[i] || c.arrival[i] < arrival_j ? f.obstacles : f.later).push_back(i);
    }
    if (j >= 0) {
      const OncomingObservation& v = c.snap.vehicles[j];
      for (const int k : c.relevant) {
        const OncomingObservation& o = c.snap.vehicles[k];
        if (o.lane == v.lane && o.s > v.s && (f.preceding == nullptr || o.s < f.preceding->s)) {
          f.preceding = &o;
        }
      }
    }
    return f;
  }

  // Step 10: the candidates in order of arrival; the first with a feasible plan is the
  // cooperating vehicle, those before it are predicted to preempt. Every attempt is logged.
  void TryCandidates(Cycle& c) {
    const auto attempt = [&](int j) {
      Attempt a = TryCandidate(c, FrameOf(c, j));
      CandidateRecord rec;
      rec.vehicle_id = j >= 0 ? c.snap.vehicles[j].id : 0;
      rec.lane = j >= 0 ? c.snap.vehicles[j].lane : -1;
      rec.feasible = a.feasible;
      rec.t_p = a.t_p;
      rec.t_f = a.t_f;
      rec.t_e = a.t_e;
      rec.a_c = a.a_c;
      rec.conflict_points = a.points;
      rec.rejection = a.rejection;
      rec.reason = a.rejection.Message();
      c.result.candidates.push_back(std::move(rec));
      return a;
    };
    if (c.candidates.empty()) {
      c.chosen = attempt(-1);
      return;
    }
    for (const int j : c.candidates) {
      c.chosen = attempt(j);
      if (c.chosen.feasible) {
        c.chosen_index = j;
        return;
      }
      c.tried.push_back(j);
    }
  }

  // No new plan, but the previous GO still checks out against what is seen now: keep it (plans
  // converge instead of flickering between GO and YIELD; step 11 re-plans on a mismatch).
  void KeepPreviousPlan(Cycle& c) const {
    if (c.chosen.feasible || !last_go || last_coop == 0 || c.mismatch || last_plan.empty() ||
        Distance(last_plan.At(c.snap.t).position, c.snap.ego.position) >= opt.replan_error_m) {
      return;
    }
    int j = -1;
    for (const int i : c.candidates) {
      if (c.snap.vehicles[i].id == last_coop) j = i;
    }
    if (j < 0) return;
    CandidateFrame f = FrameOf(c, j);
    const TrafficPrediction pred = YieldingPrediction(c, last_coop);
    Trajectory rest = last_plan;
    std::erase_if(rest.points, [&](const TrajectoryPoint& p) { return p.t < c.snap.t - 1e-9; });
    const auto crossings = Sweep(rest.path, rest.points.empty() ? 0.0 : rest.points[0].s);
    std::vector<int> also;
    if (rest.points.size() <= 2 ||
        CheckOrder(c.snap, pred, rest, crossings, f, c.cleared, also).rejected() ||
        CheckTtc(c.snap, pred, rest).rejected()) {
      return;
    }
    c.chosen.feasible = true;
    c.chosen.also = Cooperators(c.snap, rest, crossings, also);
    c.chosen.trajectory = std::move(rest);
    c.chosen.pc = last_pc;
    c.chosen.t_clear_j = last_clear_j;
    c.chosen_index = j;
    c.tried.clear();
    for (const int i : c.candidates) {
      if (i == j) break;
      c.tried.push_back(i);
    }
    c.result.message = "keep the previous plan: it still checks out";
  }

  // Step 10's decision: GO with the chosen plan; else stop before the first conflict zone if the
  // ego still can, or, inside a lane or too close to stop short of it, continue and clear
  // (step 11).
  void Decide(Cycle& c) {
    PlanResult& r = c.result;
    if (c.chosen.feasible) {
      r.decision = PlanDecision::kGo;
      r.trajectory = c.chosen.trajectory;
      r.cooperating_vehicle = c.chosen_index >= 0 ? c.snap.vehicles[c.chosen_index].id : 0;
      for (const Cooperator& k : c.chosen.also) r.also_yielding.push_back(k.id);
      for (const int i : c.tried) r.predicted_preempt.push_back(c.snap.vehicles[i].id);
      if (r.message.empty()) {
        r.message = c.chosen_index >= 0
                        ? "go before vehicle " + std::to_string(r.cooperating_vehicle)
                        : "go: no cooperation candidate";
      }
      if (!last_go || last_coop != r.cooperating_vehicle) go_time = c.snap.t;
      last_go = true;
      last_coop = r.cooperating_vehicle;
      last_pc = c.chosen.pc;
      has_last_pc = c.chosen_index >= 0;
      last_clear_j = c.chosen.t_clear_j;
      last_also = c.chosen.also;
      return;
    }
    StopPlan stop = PlanStop(c.snap, c.a0);
    Attempt clear;
    const bool checked = opt.clearing == Clearing::kChecked;
    const bool in_no_lane =
        std::none_of(c.entered.begin(), c.entered.end(), [](bool e) { return e; });
    if (!stop.feasible && checked && in_no_lane) {
      // not yet in a lane: only a plan that passes every check, after every relevant vehicle;
      // else the shortest smooth stop the car can make (PlanStop)
      clear = TryCandidate(c, FrameOf(c, -1));
    } else if (c.in_zone || !stop.feasible) {
      CandidateFrame f;
      f.clearing = true;
      clear = TryCandidate(c, f);
      if (!clear.feasible && checked) {
        if (std::optional<Trajectory> along = ClearAlongPrevious(c)) {
          clear.feasible = true;
          clear.trajectory = std::move(*along);
        }
      } else if (!clear.feasible && last_go && !last_plan.empty()) {
        clear.feasible = true;
        clear.trajectory = last_plan;
      }
    }
    if (clear.feasible && checked) {
      if (std::optional<Trajectory> wait = StopForStandingVehicle(c, clear.trajectory)) {
        Yield(r, std::move(*wait), "a vehicle stands in the path: wait for it");
        return;
      }
    }
    if (clear.feasible && checked && c.in_zone) {
      if (std::optional<Trajectory> hold = HoldBeforeNextLane(c, clear.trajectory)) {
        Yield(r, std::move(*hold), "inside a conflict zone: hold before the next lane");
        return;
      }
    }
    if (clear.feasible) {
      r.decision = PlanDecision::kGo;
      r.trajectory = std::move(clear.trajectory);
      r.cooperating_vehicle = last_coop;
      for (const Cooperator& k : last_also) r.also_yielding.push_back(k.id);
      r.message = c.in_zone ? "inside a conflict zone: continue and clear"
                            : "too close to stop before the conflict zone: continue and clear";
      return;
    }
    for (const int i : c.tried) r.predicted_preempt.push_back(c.snap.vehicles[i].id);
    Yield(r, std::move(stop.trajectory),
          stop.feasible ? "yield: no feasible candidate" : "yield: emergency stop");
  }

  // A YIELD with `trajectory`: no GO is kept.
  void Yield(PlanResult& r, Trajectory trajectory, std::string message) {
    r.decision = PlanDecision::kYield;
    r.trajectory = std::move(trajectory);
    r.message = std::move(message);
    ForgetGo();
  }
};

namespace {

// {"leading", R"turnlab_embed(...)turnlab_embed"}, {"following", ...}: assets/models/*.yaml
constexpr EmbeddedFile kEmbeddedModels[] = {
#include "planner/icmp/embedded_models_data.inc"
};

GaussianMixture EmbeddedModelNamed(std::string_view name) {
  if (const auto text = FindEmbedded(kEmbeddedModels, name)) {
    return ParseGmmYaml(std::string(*text), "<embedded>/models/" + std::string(name) + ".yaml");
  }
  throw std::logic_error("no embedded conflict-point model " + std::string(name));
}

}  // namespace

ConflictModels DefaultConflictModels() {
  // parsed once per process: the shipped models fitted on assets/data (docs/naturalistic-data.md)
  static const ConflictModels models{EmbeddedModelNamed("leading"),
                                     EmbeddedModelNamed("following")};
  return models;
}

ConflictModels LoadConflictModels(const std::filesystem::path& dir) {
  return ConflictModels{LoadGmmYaml(dir / "leading.yaml"), LoadGmmYaml(dir / "following.yaml")};
}

IcmpPlanner::IcmpPlanner(const world::Intersection& intersection,
                         const vehicles::VehicleParams& vehicle,
                         const vehicles::ControllerParams& controller, const IcmpOptions& options,
                         ConflictModels models)
    : impl_(std::make_unique<Impl>(intersection, vehicle, controller, options, std::move(models))) {
}

IcmpPlanner::~IcmpPlanner() = default;

PlanResult IcmpPlanner::Plan(const PlanningSnapshot& snapshot) { return impl_->Plan(snapshot); }

}  // namespace turnlab::planner
