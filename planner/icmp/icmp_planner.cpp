#include "planner/icmp/icmp_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "common/angles.h"
#include "common/format.h"
#include "planner/cooperation.h"
#include "planner/icmp/conflict_features.h"
#include "planner/prediction.h"
#include "planner/station_tracker.h"
#include "planner/ttc.h"
#include "world/driver_model.h"

namespace turnlab::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPlanDt = 0.1;        // [s] sampling of planned trajectories
constexpr double kExitExtension = 40;  // [m] straight beyond D so the plan holds after it
constexpr double kSweepStep = 0.25;    // [m] station step of the footprint sweep

// Where a path's swept ego footprint overlaps one oncoming lane strip.
struct LaneCrossing {
  bool crosses = false;
  double ego_in = kInf, ego_out = -kInf;    // [m] path stations (reference point)
  double lane_in = kInf, lane_out = -kInf;  // [m] lane stations of the overlapped stretch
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
  StationTracker station;     // the ego station on the nominal path, cycle after cycle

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

  // the path from the ego through P_c to D and on along the exit lane
  struct BuiltPath {
    Path path;
    double conflict_s = 0.0;  // [m] L_p
    bool ok = false;
    std::string reason;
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
    req.destination = nominal.PositionAt(x.exit_line_s() + opt.exit_join_m);
    req.exit_heading = nominal.HeadingAt(x.exit_line_s() + opt.exit_join_m);
    BezierPathOptions popt = opt.path;
    popt.max_curvature = std::min(popt.max_curvature, vehicle.max_curvature());
    const BezierPathResult r = PlanBezierPath(req, popt);
    if (r.status != PathStatus::kOk) {
      b.reason = std::string("path: ") + ToString(r.status) + " " + r.message;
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
    }
    if (has_last_pc && last_coop == v.id) ds.push_back(lane.StationOf(last_pc) - v.s);
    for (double& d : ds) d = Bound(d, lo, hi);
    std::sort(ds.begin(), ds.end());
    ds.erase(std::unique(ds.begin(), ds.end(),
                         [](double a, double b) { return std::abs(a - b) < 0.05; }),
             ds.end());
    return ds;
  }

  // --- one planning attempt ---------------------------------------------------------------

  struct Attempt {
    bool feasible = false;
    Trajectory trajectory;
    double cost = kInf;
    Vec2 pc;
    double t_e = 0.0, t_p = kInf, t_f = 0.0, a_c = 0.0;
    double t_clear_j = 0.0;  // [s, absolute] the plan has the ego clear of j's lane
    std::vector<Vec2> points;
    std::string reason;
  };

  // Tries to pass before vehicle `j` (index into snap.vehicles, -1: no candidate) with the
  // vehicles in `obstacles` going first and `later` after the ego.
  // With `clearing`, the ego is already inside a conflict zone and must get out: no order or
  // TTC constraints, only a drivable motion to D (docs/design.md, ICMP step 11).
  Attempt Try(const PlanningSnapshot& snap, double ego_nominal_s, double a0, int j,
              const std::vector<int>& obstacles, const std::vector<int>& later,
              const std::vector<bool>& cleared, const OncomingObservation* preceding_of_j,
              bool clearing = false) {
    Attempt out;
    const auto& lanes = x.oncoming_lanes();
    const int j_id = j >= 0 ? snap.vehicles[j].id : 0;
    const TrafficPrediction pred = PredictTraffic(snap, opt.prediction_idm, j_id,
                                                  opt.threshold_h_mps2, kInf, opt.t_max_s + 5.0);
    // conflict points
    std::vector<Vec2> pcs;
    std::vector<double> ds;
    if (j >= 0) {
      const OncomingObservation& v = snap.vehicles[j];
      ds = ConflictDistances(snap, j, preceding_of_j);
      for (const double d : ds) pcs.push_back(lanes[v.lane].PositionAt(v.s + d));
    } else {
      // no candidate: shape the path through the nominal crossing of the middle lane, or a
      // point of the nominal path ahead once the ego is past it
      const Path& nominal = x.nominal_path();
      const double s_mid = lanes[lanes.size() / 2].ego_cross_s;
      pcs.push_back(nominal.PositionAt(std::max(s_mid, ego_nominal_s + 2.0 * opt.min_lead_m)));
    }
    // a conflict point must lie ahead of the ego
    const Vec2 h = Heading(snap.ego.yaw);
    pcs.erase(std::remove_if(
                  pcs.begin(), pcs.end(),
                  [&](const Vec2& p) { return Dot(p - snap.ego.position, h) < opt.min_lead_m; }),
              pcs.end());
    out.points = pcs;

    // a cheap necessary condition before any path: the obstacles in lanes crossed up to j's
    // must have cleared (nominal zones, less a slack for the path's own) before T_p of the
    // latest conflict point
    double t_f_min = 0.0;  // lower bound of T_f over this candidate's conflict points
    if (j >= 0 && !pcs.empty()) {
      const OncomingObservation& v = snap.vehicles[j];
      double t_p_max = 0.0;
      for (const Vec2& pc : pcs) {
        const double d = std::max(lanes[v.lane].StationOf(pc) - v.s, 1e-3);
        t_p_max = std::max(
            t_p_max, CooperationTimeRange(d, std::max(v.state.speed, 0.0),
                                          opt.threshold_h_mps2 + opt.planning_margin_mps2, kInf));
      }
      for (const int oi : obstacles) {
        const OncomingObservation& ob = snap.vehicles[oi];
        if (ob.lane > v.lane || cleared[ob.lane]) continue;
        const world::OncomingLane& l = lanes[ob.lane];
        t_f_min = std::max(t_f_min, pred.TimeAtStation(oi, l.zone_out_s + ob.box.length) - snap.t +
                                        opt.t_pet_min_s - 0.5);
      }
      if (t_f_min >= std::min(t_p_max, opt.t_max_s)) {
        out.t_p = t_p_max;
        out.t_f = t_f_min;
        out.reason = "T_f " + FormatG(t_f_min, 3) + " s >= T_p " + FormatG(t_p_max, 3) + " s";
        return out;
      }
    }

    // path, stations and speed problem per conflict point
    struct Option {
      // into this cycle's path cache (std::map nodes stay put while it grows)
      const BuiltPath* path = nullptr;
      const std::vector<LaneCrossing>* lanes = nullptr;
      SpeedProblem problem;
      double t_p = kInf, t_f = 0.0, d = 0.0;
      bool ok = false;
      std::string reason;
    };
    std::vector<Option> options(pcs.size());
    const double v0 = std::max(snap.ego.speed, 0.0);
    const SpeedLimits& lim = opt.speed.limits;
    for (std::size_t k = 0; k < pcs.size(); ++k) {
      Option& o = options[k];
      // the same necessary condition per conflict point, before its path is built
      if (j >= 0) {
        const OncomingObservation& v = snap.vehicles[j];
        const double d = std::max(lanes[v.lane].StationOf(pcs[k]) - v.s, 1e-3);
        o.t_p = CooperationTimeRange(d, std::max(v.state.speed, 0.0),
                                     opt.threshold_h_mps2 + opt.planning_margin_mps2, kInf);
        if (t_f_min >= std::min(o.t_p, opt.t_max_s)) {
          o.reason = "T_f " + FormatG(t_f_min, 3) + " s >= T_p " + FormatG(o.t_p, 3) + " s";
          continue;
        }
      }
      // paths depend only on the ego and P_c: candidates of one cycle share them
      const std::pair<long, long> key{std::lround(pcs[k].x * 100.0), std::lround(pcs[k].y * 100.0)};
      auto cached = path_cache.find(key);
      if (cached == path_cache.end()) {
        BuiltPath built = BuildPath(snap.ego, ego_nominal_s, pcs[k]);
        std::vector<LaneCrossing> crossings;
        if (built.ok) crossings = Sweep(built.path, 0.0);
        cached =
            path_cache.emplace(key, std::make_pair(std::move(built), std::move(crossings))).first;
      }
      o.path = &cached->second.first;
      if (!o.path->ok) {
        o.reason = o.path->reason;
        continue;
      }
      o.lanes = &cached->second.second;
      const double lp = o.path->conflict_s;
      // T_f: obstacles' rear clears their zone + t_PET before the ego enters their lane
      double t_f = 0.0;
      for (const int oi : obstacles) {
        const OncomingObservation& ob = snap.vehicles[oi];
        const LaneCrossing& c = (*o.lanes)[ob.lane];
        if (!c.crosses || cleared[ob.lane]) continue;
        const double t_clear = pred.TimeAtStation(oi, c.lane_out + ob.box.length) - snap.t;
        double bound = t_clear + opt.t_pet_min_s;
        if (c.ego_in > lp) bound -= (c.ego_in - lp) / std::max(lim.v_max, 1.0);
        t_f = std::max(t_f, bound);
      }
      o.t_f = t_f;
      // cooperation time range of j, with the planning margin (eqs. 4-5)
      if (j >= 0) {
        const OncomingObservation& v = snap.vehicles[j];
        o.d = lanes[v.lane].StationOf(pcs[k]) - v.s;
        o.t_p = CooperationTimeRange(std::max(o.d, 1e-3), std::max(v.state.speed, 0.0),
                                     opt.threshold_h_mps2 + opt.planning_margin_mps2, kInf);
      }
      const double t_kin = MinTime(v0, lp, lim);
      const double t_lo = std::max({t_f, t_kin, 0.2});
      const double t_hi = std::min(o.t_p, opt.t_max_s);
      if (!(t_lo < t_hi)) {
        o.reason = "T_lo " + FormatG(t_lo, 3) + " s >= T_hi " + FormatG(t_hi, 3) + " s";
        continue;
      }
      // the end speed must suit the curvature at and just after P_c (the exit starts at it)
      const CurvatureTable exit_start = Curvature(o.path->path, lp, lp + 3.0);
      const double kappa_c = std::max(std::abs(o.path->path.CurvatureAt(lp)), exit_start.Max());
      SpeedProblem& p = o.problem;
      p.v0 = v0;
      p.a0 = Bound(a0, lim.a_min, lim.a_max);
      p.length = lp;
      p.t_lo = t_lo;
      p.t_hi = t_hi;
      p.v_end_min = opt.v_c_min_mps;
      p.v_end_max = std::min(lim.v_max, kappa_c > 1e-9 ? std::sqrt(lim.a_lat_max / kappa_c) : kInf);
      p.curvature = Curvature(o.path->path, 0.0, lp);
      o.ok = true;
    }
    std::vector<SpeedProblem> problems;
    for (const Option& o : options) {
      if (o.ok) problems.push_back(o.problem);
    }
    if (problems.empty()) {
      out.reason = options.empty() ? "no conflict point" : options.front().reason;
      return out;
    }
    const SpeedNormalisation norm = PoolNormalisation(problems, opt.speed);

    // speed per point, then the expensive checks in order of cost
    struct Solved {
      std::size_t k;
      SpeedResult r;
    };
    std::vector<Solved> solved;
    std::string first_reason;
    for (std::size_t k = 0; k < options.size(); ++k) {
      if (!options[k].ok) {
        if (first_reason.empty()) first_reason = options[k].reason;
        continue;
      }
      SpeedResult r = SolveSpeed(options[k].problem, norm, opt.speed);
      if (r.status == SpeedStatus::kOk) {
        solved.push_back({k, std::move(r)});
      } else if (first_reason.empty()) {
        first_reason = std::string("speed: ") + ToString(r.check.worst) + " " + r.message;
      }
    }
    std::sort(solved.begin(), solved.end(),
              [](const Solved& a, const Solved& b) { return a.r.cost < b.r.cost; });
    for (Solved& s : solved) {
      Option& o = options[s.k];
      const double lp = o.path->conflict_s;
      // an obstacle still in its lane when the ego would enter it: arrive later, and retry
      for (int repair = 0; repair < 3; ++repair) {
        const double late = ObstacleLateness(snap, pred, s.r, *o.lanes, obstacles, cleared);
        if (late <= 0.0) break;
        o.problem.t_lo = std::max(o.problem.t_lo, s.r.t_e + late + 0.1);
        if (!(o.problem.t_lo < o.problem.t_hi)) break;
        SpeedResult again = SolveSpeed(o.problem, norm, opt.speed);
        if (again.status != SpeedStatus::kOk) break;
        s.r = std::move(again);
      }
      // a later vehicle in another lane arrives before the ego has left it: arrive earlier
      for (int repair = 0; repair < 2; ++repair) {
        const double early = LaterLateness(snap, s.r, o, j, later, cleared);
        if (early <= 0.0) break;
        o.problem.t_hi = std::min(o.problem.t_hi, s.r.t_e - early - 0.1);
        if (!(o.problem.t_lo < o.problem.t_hi)) break;
        SpeedResult again = SolveSpeed(o.problem, norm, opt.speed);
        if (again.status != SpeedStatus::kOk) break;
        s.r = std::move(again);
      }
      SpeedPlan plan;
      plan.Append(s.r.profile);
      const double exit_len = x.exit_line_s() > 0 ? o.path->path.length() - lp : 0.0;
      const SpeedPlanResult exit =
          PlanExitSpeed(s.r.v_end, exit_len, opt.exit_speed_mps,
                        Curvature(o.path->path, lp, o.path->path.length()), opt.speed.limits);
      if (exit.status != SpeedStatus::kOk) {
        if (first_reason.empty()) first_reason = "exit speed: " + exit.message;
        continue;
      }
      for (const Quintic& q : exit.plan.pieces) plan.Append(q);
      Trajectory traj = SampleTrajectory(plan, o.path->path, snap.t, kPlanDt, 1.0);
      while (traj.points.size() > 2 && traj.points.back().s > o.path->path.length() - 1.0) {
        traj.points.pop_back();
      }
      // s-t constraints at the lanes' stations
      std::string why =
          clearing ? "" : CheckOrder(snap, pred, traj, *o.lanes, obstacles, later, j, cleared);
      if (why.empty()) why = CheckDrivable(traj);
      if (why.empty() && !clearing) why = CheckTtc(snap, pred, traj);
      if (!why.empty()) {
        if (first_reason.empty()) first_reason = why;
        continue;
      }
      out.feasible = true;
      if (j >= 0) {
        const LaneCrossing& cj = (*o.lanes)[snap.vehicles[j].lane];
        out.t_clear_j = cj.crosses ? traj.TimeAtStation(cj.ego_out) : snap.t;
      }
      out.trajectory = std::move(traj);
      out.cost = s.r.cost;
      out.pc = pcs[s.k];
      out.t_e = s.r.t_e;
      out.t_p = o.t_p;
      out.t_f = o.t_f;
      if (j >= 0) {
        out.a_c = CooperativeAcceleration(std::max(o.d, 1e-3),
                                          std::max(snap.vehicles[j].state.speed, 0.0), s.r.t_e);
      }
      return out;
    }
    out.reason = first_reason.empty() ? "no feasible speed profile" : first_reason;
    if (!options.empty() && options.front().ok) {
      out.t_p = options.front().t_p;
      out.t_f = options.front().t_f;
    }
    return out;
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
  template <class Option>
  double LaterLateness(const PlanningSnapshot& snap, const SpeedResult& r, const Option& o, int j,
                       const std::vector<int>& later, const std::vector<bool>& cleared) const {
    double early = 0.0;
    const int j_lane = j >= 0 ? snap.vehicles[j].lane : -1;
    const double lp = o.path->conflict_s;
    for (const int wi : later) {
      const OncomingObservation& w = snap.vehicles[wi];
      const LaneCrossing& c = (*o.lanes)[w.lane];
      if (w.lane == j_lane || !c.crosses || cleared[w.lane]) continue;
      const double t_arrive = std::max(c.lane_in - w.s, 0.0) / std::max(w.state.speed, 0.1);
      const double t_out = r.t_e + std::max(c.ego_out - lp, 0.0) / std::max(r.v_end, 0.5);
      early = std::max(early, t_out + opt.t_pet_min_s - t_arrive);
    }
    return early;
  }

  // obstacles clear each lane t_PET before the ego enters it; j and the later vehicles arrive
  // t_PET after the ego has left it
  std::string CheckOrder(const PlanningSnapshot& snap, const TrafficPrediction& pred,
                         const Trajectory& traj, const std::vector<LaneCrossing>& lanes,
                         const std::vector<int>& obstacles, const std::vector<int>& later, int j,
                         const std::vector<bool>& cleared) const {
    for (const int oi : obstacles) {
      const OncomingObservation& o = snap.vehicles[oi];
      const LaneCrossing& c = lanes[o.lane];
      if (!c.crosses || cleared[o.lane]) continue;
      const double t_clear = pred.TimeAtStation(oi, c.lane_out + o.box.length);
      const double t_in = traj.TimeAtStation(c.ego_in);
      if (t_in < t_clear + opt.t_pet_min_s) {
        return "PET to obstacle " + std::to_string(o.id) + ": ego enters lane " +
               std::to_string(o.lane) + " at " + FormatG(t_in - snap.t, 3) + " s, it clears at " +
               FormatG(t_clear - snap.t, 3) + " s";
      }
    }
    // vehicles arriving later in lanes other than j's (docs/design.md, ICMP step 2): at their free
    // speed; j and those behind it are covered by T_p and the TTC check
    const int j_lane = j >= 0 ? snap.vehicles[j].lane : -1;
    for (const int wi : later) {
      const OncomingObservation& w = snap.vehicles[wi];
      if (w.lane == j_lane) continue;
      const LaneCrossing& c = lanes[w.lane];
      if (!c.crosses || cleared[w.lane]) continue;
      const double v = std::max(w.state.speed, 0.1);
      const double t_arrive = snap.t + std::max(c.lane_in - w.s, 0.0) / v;
      const double t_out = traj.TimeAtStation(c.ego_out);
      if (t_out + opt.t_pet_min_s > t_arrive) {
        return "PET to later vehicle " + std::to_string(w.id) + ": ego leaves lane " +
               std::to_string(w.lane) + " at " + FormatG(t_out - snap.t, 3) + " s, it arrives at " +
               FormatG(t_arrive - snap.t, 3) + " s";
      }
    }
    return "";
  }

  std::string CheckDrivable(const Trajectory& traj) const {
    const DrivabilityReport r = checker->Check(traj);
    return r.passed ? "" : "drivability: " + r.message;
  }

  std::string CheckTtc(const PlanningSnapshot& snap, const TrafficPrediction& pred,
                       const Trajectory& traj) const {
    if (snap.vehicles.empty()) return "";
    std::vector<VehicleBox> boxes;
    for (const auto& v : snap.vehicles) boxes.push_back(v.box);
    TtcOptions ttc;
    ttc.horizon_s = opt.ttc_horizon_s;
    ttc.inflate_m = opt.ttc_inflate_m;
    ttc.stop_below_s = opt.ttc_min_s;
    // only up to D: the plan's stretch beyond the exit line is not part of the crossing
    // the samples up to D only (MinTtcAlong reads the samples, not the path)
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
    if (m.ttc < opt.ttc_min_s) {
      return "TTC " + FormatG(m.ttc, 3) + " s to vehicle " +
             std::to_string(m.vehicle >= 0 ? snap.vehicles[m.vehicle].id : -1) + " at " +
             FormatG(m.t - snap.t, 3) + " s";
    }
    return "";
  }

  // --- the yield plan ---------------------------------------------------------------------

  Trajectory StopPlan(const PlanningSnapshot& snap, double a0, bool& feasible) const {
    // along the previous path when the ego has left the nominal one, else the nominal path
    const Path& nominal = x.nominal_path();
    const PathProjection pn =
        nominal.Project(snap.ego.position, station.last() - StationTracker::kBehind_m,
                        station.last() + StationTracker::kAhead_m);
    const bool off_nominal = std::abs(pn.lateral) > 0.5 && !last_plan.empty();
    const Path& path = off_nominal ? last_plan.path : nominal;
    const double s_ego = off_nominal ? path.Project(snap.ego.position).s : pn.s;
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
    SpeedPlanResult stop =
        PlanComfortableStop(v0, Bound(a0, opt.speed.limits.a_min, opt.speed.limits.a_max), dist,
                            curv, opt.speed.limits);
    feasible = stop.status == SpeedStatus::kOk;
    if (!feasible && to_zone > dist) {  // too close for the hold point: the zone's edge
      stop = PlanComfortableStop(v0, Bound(a0, opt.speed.limits.a_min, opt.speed.limits.a_max),
                                 to_zone, curv, opt.speed.limits);
      feasible = stop.status == SpeedStatus::kOk;
    }
    if (!feasible) {  // brake as hard as the car may
      SpeedLimits hard = opt.speed.limits;
      hard.a_min = -vehicle.max_decel_mps2;
      hard.jerk_min = -20.0;
      hard.jerk_max = 20.0;
      stop = PlanComfortableStop(v0, Bound(a0, hard.a_min, hard.a_max), std::max(dist, to_zone),
                                 curv, hard);
      feasible = stop.status == SpeedStatus::kOk;
    }
    if (!feasible && snap.ego.speed < 0.1) {
      // a car that practically stands, short of the lanes, can always stay where it is
      // (the quintic stop cannot start from a creep with a positive a_0 within millimetres)
      feasible = true;
      Trajectory stand;
      stand.path = path;
      const PathPoint q = path.At(s_ego);
      for (double t = 0.0; t <= 3.0 + 1e-9; t += kPlanDt) {
        stand.points.push_back(
            {snap.t + t, s_ego, q.position, q.heading, q.curvature, 0.0, 0.0, 0.0});
      }
      return stand;
    }
    // re-base the plan's stations onto the path (the plan starts at station 0)
    Trajectory traj = SampleTrajectory(stop.plan, path, snap.t, kPlanDt, 3.0);
    for (auto& p : traj.points) {
      p.s += s_ego;
      const PathPoint q = path.At(p.s);
      p.position = q.position;
      p.yaw = q.heading;
      p.curvature = q.curvature;
    }
    return traj;
  }

  // --- the cycle --------------------------------------------------------------------------

  PlanResult Plan(const PlanningSnapshot& snap) {
    PlanResult result;
    path_cache.clear();
    const Path& nominal = x.nominal_path();
    const double ego_s = station.Update(nominal, snap.ego.position);
    // a_0 from the previous plan while the tracking error is small (docs/design.md, ICMP step 6)
    double a0 = snap.ego.accel;
    if (!last_plan.empty()) {
      const TrajectoryPoint ref = last_plan.At(snap.t);
      if (Distance(ref.position, snap.ego.position) < opt.replan_error_m) a0 = ref.accel;
    }
    std::vector<bool> entered, cleared;
    LaneProgress(snap.ego, entered, cleared);
    const bool in_zone = InsideLane(snap.ego, kCommitDepthM);

    // vehicles that still matter: not past the ego's path, in lanes the ego has not cleared
    const auto& lanes = x.oncoming_lanes();
    std::vector<int> relevant;
    std::vector<double> arrival(snap.vehicles.size(), kInf);
    std::vector<bool> committed(snap.vehicles.size(), false);
    for (std::size_t i = 0; i < snap.vehicles.size(); ++i) {
      const OncomingObservation& v = snap.vehicles[i];
      if (cleared[v.lane]) continue;
      // the reference point is past this lane's centreline: the ego is clearing it, and the
      // vehicles there can only be checked by TTC, not planned around
      const bool past_centre = entered[v.lane] && snap.ego.position.x < lanes[v.lane].center_x;
      const world::OncomingLane& lane = lanes[v.lane];
      if (v.s - v.box.length > lane.zone_out_s) continue;
      const double d_entry = lane.zone_in_s - v.s;
      const double speed = std::max(v.state.speed, 0.0);
      arrival[i] = d_entry <= 0.0 ? 0.0 : speed > 0.1 ? d_entry / speed : kInf;
      const double free_run = d_entry - speed * opt.candidate_reaction_s;
      committed[i] =
          d_entry <= 0.0 || speed * speed / (2.0 * opt.candidate_stop_decel_mps2) >= free_run;
      if (past_centre) continue;
      relevant.push_back(static_cast<int>(i));
    }
    // rolling safety (step 11): the cooperating vehicle is not slowing as predicted
    bool mismatch = false;
    if (last_go && last_coop != 0 && snap.t - go_time >= opt.mismatch_grace_s) {
      for (const int i : relevant) {
        const OncomingObservation& v = snap.vehicles[i];
        if (v.id != last_coop || !has_last_pc) continue;
        const double d = lanes[v.lane].StationOf(last_pc) - v.s;
        const double t_v = world::TimeToTravel(d, v.state.speed, v.state.accel, 40.0);
        if (d > 0.0 && t_v < last_clear_j - snap.t + opt.t_pet_min_s) {
          mismatch = true;
          committed[i] = true;  // count on it no longer: an obstacle
        }
      }
    }
    std::stable_sort(relevant.begin(), relevant.end(),
                     [&](int a, int b) { return arrival[a] < arrival[b]; });
    std::vector<int> candidates;
    for (const int i : relevant) {
      if (!committed[i] && static_cast<int>(candidates.size()) < opt.max_candidates) {
        candidates.push_back(i);
      }
    }
    // preceding vehicle (not past the ego's path) of each vehicle in its lane
    auto preceding = [&](int i) -> const OncomingObservation* {
      const OncomingObservation& v = snap.vehicles[i];
      const OncomingObservation* best = nullptr;
      for (const int k : relevant) {
        const OncomingObservation& o = snap.vehicles[k];
        if (o.lane == v.lane && o.s > v.s && (best == nullptr || o.s < best->s)) best = &o;
      }
      return best;
    };

    // try the candidates in order of arrival (step 10)
    Attempt chosen;
    int chosen_index = -1;
    std::vector<int> tried;
    auto attempt_for = [&](int c_pos) {
      const int j = c_pos >= 0 ? candidates[c_pos] : -1;
      std::vector<int> obstacles, later;
      const double arrival_j = j >= 0 ? arrival[j] : kInf;
      for (const int i : relevant) {
        if (i == j) continue;
        if (committed[i] || arrival[i] < arrival_j) {
          obstacles.push_back(i);
        } else {
          later.push_back(i);
        }
      }
      Attempt a =
          Try(snap, ego_s, a0, j, obstacles, later, cleared, j >= 0 ? preceding(j) : nullptr);
      CandidateRecord rec;
      rec.vehicle_id = j >= 0 ? snap.vehicles[j].id : 0;
      rec.lane = j >= 0 ? snap.vehicles[j].lane : -1;
      rec.feasible = a.feasible;
      rec.t_p = a.t_p;
      rec.t_f = a.t_f;
      rec.t_e = a.t_e;
      rec.a_c = a.a_c;
      rec.conflict_points = a.points;
      rec.reason = a.reason;
      result.candidates.push_back(rec);
      return a;
    };
    if (candidates.empty()) {
      chosen = attempt_for(-1);
    } else {
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        chosen = attempt_for(static_cast<int>(c));
        if (chosen.feasible) {
          chosen_index = candidates[c];
          break;
        }
        tried.push_back(candidates[c]);
      }
    }

    // no new plan, but the previous GO still checks out against what is seen now: keep it
    // (plans converge instead of flickering between GO and YIELD; step 11 re-plans on mismatch)
    if (!chosen.feasible && last_go && last_coop != 0 && !mismatch && !last_plan.empty() &&
        Distance(last_plan.At(snap.t).position, snap.ego.position) < opt.replan_error_m) {
      int j = -1;
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (snap.vehicles[candidates[c]].id == last_coop) j = candidates[c];
      }
      if (j >= 0) {
        std::vector<int> obstacles, later;
        for (const int i : relevant) {
          if (i == j) continue;
          (committed[i] || arrival[i] < arrival[j] ? obstacles : later).push_back(i);
        }
        const TrafficPrediction pred = PredictTraffic(
            snap, opt.prediction_idm, last_coop, opt.threshold_h_mps2, kInf, opt.t_max_s + 5.0);
        Trajectory rest = last_plan;
        rest.points.erase(
            std::remove_if(rest.points.begin(), rest.points.end(),
                           [&](const TrajectoryPoint& p) { return p.t < snap.t - 1e-9; }),
            rest.points.end());
        const auto crossings = Sweep(rest.path, rest.points.empty() ? 0.0 : rest.points[0].s);
        if (rest.points.size() > 2 &&
            CheckOrder(snap, pred, rest, crossings, obstacles, later, j, cleared).empty() &&
            CheckTtc(snap, pred, rest).empty()) {
          chosen.feasible = true;
          chosen.trajectory = std::move(rest);
          chosen.pc = last_pc;
          chosen.t_clear_j = last_clear_j;
          chosen_index = j;
          tried.clear();
          for (const int i : candidates) {
            if (i == j) break;
            tried.push_back(i);
          }
          result.message = "keep the previous plan: it still checks out";
        }
      }
    }

    if (chosen.feasible) {
      result.decision = PlanDecision::kGo;
      result.trajectory = chosen.trajectory;
      result.cooperating_vehicle = chosen_index >= 0 ? snap.vehicles[chosen_index].id : 0;
      for (const int i : tried) result.predicted_preempt.push_back(snap.vehicles[i].id);
      if (result.message.empty()) {
        result.message = chosen_index >= 0
                             ? "go before vehicle " + std::to_string(result.cooperating_vehicle)
                             : "go: no cooperation candidate";
      }
      if (!last_go || last_coop != result.cooperating_vehicle) go_time = snap.t;
      last_go = true;
      last_coop = result.cooperating_vehicle;
      last_pc = chosen.pc;
      has_last_pc = chosen_index >= 0;
      last_clear_j = chosen.t_clear_j;
    } else {
      // no feasible GO: stop before the first conflict zone if the ego still can; inside a lane
      // (or too close to stop short of it) the ego continues and clears (step 11)
      bool stop_ok = false;
      Trajectory stop = StopPlan(snap, a0, stop_ok);
      Attempt clear;
      if (in_zone || !stop_ok) {
        clear = Try(snap, ego_s, a0, -1, {}, {}, cleared, nullptr, /*clearing=*/true);
        if (!clear.feasible && last_go && !last_plan.empty()) {
          clear.feasible = true;
          clear.trajectory = last_plan;
        }
      }
      if (clear.feasible) {
        result.decision = PlanDecision::kGo;
        result.trajectory = std::move(clear.trajectory);
        result.cooperating_vehicle = last_coop;
        result.message = in_zone ? "inside a conflict zone: continue and clear"
                                 : "too close to stop before the conflict zone: continue and clear";
      } else {
        result.decision = PlanDecision::kYield;
        result.trajectory = std::move(stop);
        for (const int i : tried) result.predicted_preempt.push_back(snap.vehicles[i].id);
        result.message = stop_ok ? "yield: no feasible candidate" : "yield: emergency stop";
        last_go = false;
        last_coop = 0;
        has_last_pc = false;
      }
    }
    if (mismatch) result.message += " (rolling-safety mismatch)";
    result.rolling_mismatch = mismatch;
    last_plan = result.trajectory;
    return result;
  }
};

namespace {

struct EmbeddedModel {
  std::string_view name;
  std::string_view text;
};

// {"leading", R"turnlab_embed(...)turnlab_embed"}, {"following", ...}: assets/models/*.yaml
constexpr EmbeddedModel kEmbeddedModels[] = {
#include "planner/icmp/embedded_models_data.inc"
};

GaussianMixture EmbeddedModelNamed(std::string_view name) {
  for (const auto& m : kEmbeddedModels) {
    if (m.name == name) {
      return ParseGmmYaml(std::string(m.text), "<embedded>/models/" + std::string(name) + ".yaml");
    }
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
