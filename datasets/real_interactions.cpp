#include "datasets/real_interactions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "common/angles.h"
#include "common/format.h"
#include "planner/cooperation.h"
#include "world/driver_model.h"

namespace turnlab::datasets {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kControlReach = 40.0;  // [m] a stop line counts this far before a turn or P

// A track with what the import derives from it once.
struct TrackPath {
  const RecordedTrack* track = nullptr;
  int file = 0;
  std::vector<double> t;      // [s] per sample
  std::vector<double> s;      // [m] arc length of the centre per sample
  std::vector<double> speed;  // [m/s]
  std::vector<Vec2> path;     // centre resampled every metre of arc (with its stations)
  std::vector<double> path_s;
  double start_heading = 0.0;  // [rad] of the first metre
  double end_heading = 0.0;    // [rad] of the last metre
  int turn_start = -1;         // first sample 10 deg off the approach heading (-1: none)
  int turn_end = -1;           // first sample after it within 10 deg of the exit heading
  std::vector<std::pair<double, LaneletControl>> controls;  // controlled lanelets entered, at s
  TrackManoeuvre summary;
};

// Heading of path segment i (at least two points).
double SegmentHeading(const std::vector<Vec2>& p, std::size_t i) {
  const Vec2 d = p[i + 1] - p[i];
  return std::atan2(d.y, d.x);
}

TrackPath MakePath(const RecordedTrack& track, int file) {
  TrackPath tp;
  tp.track = &track;
  tp.file = file;
  double s = 0.0;
  for (std::size_t i = 0; i < track.samples.size(); ++i) {
    const TrackSample& x = track.samples[i];
    if (i > 0) s += Distance(track.samples[i - 1].position, x.position);
    tp.t.push_back(static_cast<double>(x.timestamp_ms) / 1000.0);
    tp.s.push_back(s);
    tp.speed.push_back(Norm(x.velocity));
  }
  // resample every metre of arc
  double next = 0.0;
  for (std::size_t i = 0; i < tp.s.size(); ++i) {
    while (tp.s[i] >= next) {
      Vec2 p = track.samples[i].position;
      if (i > 0 && tp.s[i] > tp.s[i - 1]) {
        const double u = (next - tp.s[i - 1]) / (tp.s[i] - tp.s[i - 1]);
        p = track.samples[i - 1].position + (p - track.samples[i - 1].position) * u;
      }
      tp.path.push_back(p);
      tp.path_s.push_back(next);
      next += 1.0;
    }
  }
  return tp;
}

// The first time the centre reaches station `target` (linear between samples); NaN if never.
double TimeAtStation(const TrackPath& tp, double target) {
  if (target <= 0.0) return tp.t.front();
  for (std::size_t i = 1; i < tp.s.size(); ++i) {
    if (tp.s[i] >= target && tp.s[i] > tp.s[i - 1]) {
      const double u = (target - tp.s[i - 1]) / (tp.s[i] - tp.s[i - 1]);
      return tp.t[i - 1] + u * (tp.t[i] - tp.t[i - 1]);
    }
  }
  return kNaN;
}

// Index of the sample at time t (exact frames of one file), or -1.
int SampleAt(const TrackPath& tp, double t) {
  const auto it = std::lower_bound(tp.t.begin(), tp.t.end(), t - 1e-6);
  if (it == tp.t.end() || std::abs(*it - t) > 1e-6) return -1;
  return static_cast<int>(it - tp.t.begin());
}

// First crossing of polylines a and b along a: stations on both; false when none.
bool FirstCrossing(const std::vector<Vec2>& a, const std::vector<double>& a_s,
                   const std::vector<Vec2>& b, const std::vector<double>& b_s, Vec2* point,
                   double* sa, double* sb) {
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    const Vec2 p = a[i], r = a[i + 1] - a[i];
    for (std::size_t j = 0; j + 1 < b.size(); ++j) {
      const Vec2 q = b[j], w = b[j + 1] - b[j];
      const double den = Cross(r, w);
      if (den == 0.0) continue;
      const double u = Cross(q - p, w) / den, v = Cross(q - p, r) / den;
      if (u < 0.0 || u >= 1.0 || v < 0.0 || v >= 1.0) continue;
      *point = p + r * u;
      *sa = a_s[i] + u * (a_s[i + 1] - a_s[i]);
      *sb = b_s[j] + v * (b_s[j + 1] - b_s[j]);
      return true;
    }
  }
  return false;
}

double DistanceToPolyline(const std::vector<Vec2>& p, const Vec2& x) {
  double best = kInf;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec2 d = p[i + 1] - p[i];
    const double len2 = SquaredNorm(d);
    const double u = len2 > 0.0 ? std::clamp(Dot(x - p[i], d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, Distance(x, p[i] + d * u));
  }
  return best;
}

std::string CompassName(double bearing) {
  static const char* names[8] = {"E", "NE", "N", "NW", "W", "SW", "S", "SE"};
  const int k = static_cast<int>(std::lround(WrapAngle(bearing) / (kPi / 4.0)));
  return names[(k + 8) % 8];
}

// Heading of the resampled path at station s.
double HeadingAt(const TrackPath& tp, double s) {
  const auto k = static_cast<std::size_t>(std::max(0.0, s));
  return SegmentHeading(tp.path, std::min(k, tp.path.size() - 2));
}

// Whether a vehicle at p with heading `heading`, inside the lanelet, drives along its first half
// (where a yield lanelet begins at its stop line) rather than across it or along its end.
bool EntersLanelet(const Lanelet& ll, const Vec2& p, double heading) {
  const auto& c = ll.centreline;
  std::size_t k = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (Distance(c[i], p) < Distance(c[k], p)) k = i;
  }
  if (2 * k >= c.size()) return false;
  const Vec2 d = c[k + 1] - c[k];
  return std::abs(AngleDiff(std::atan2(d.y, d.x), heading)) < DegToRad(30.0);
}

// The strongest control the track entered from `reach` metres before station s to s.
LaneletControl ControlBefore(const TrackPath& tp, double s, double reach) {
  LaneletControl c = LaneletControl::kPriority;
  for (const auto& [at, control] : tp.controls) {
    if (at <= s && at >= s - reach && static_cast<int>(control) > static_cast<int>(c)) c = control;
  }
  return c;
}

// Manoeuvre, turning, arms and control of one track (header comment).
void Classify(const LaneletMap& map, const ImportOptions& o, TrackPath* tp) {
  TrackManoeuvre& m = tp->summary;
  const RecordedTrack& track = *tp->track;
  m.file = tp->file;
  m.track = track.id;
  m.agent_type = track.agent_type;
  const std::size_t n = tp->path.size();
  if (n < static_cast<std::size_t>(o.min_length_m)) return;  // kShort
  tp->start_heading = SegmentHeading(tp->path, 0);
  tp->end_heading = SegmentHeading(tp->path, n - 2);
  double turning = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    turning += AngleDiff(SegmentHeading(tp->path, i), SegmentHeading(tp->path, i - 1));
  }
  m.turning_deg = RadToDeg(turning);
  constexpr int kStart = 5;  // [m] the approach is straight over its first metres
  if (std::abs(AngleDiff(SegmentHeading(tp->path, kStart), tp->start_heading)) > DegToRad(15.0)) {
    m.manoeuvre = Manoeuvre::kPartial;
    return;
  }
  const double a = std::abs(m.turning_deg);
  m.manoeuvre = a > o.u_turn_min_deg              ? Manoeuvre::kUTurn
                : m.turning_deg > o.left_min_deg  ? Manoeuvre::kLeft
                : m.turning_deg < -o.left_min_deg ? Manoeuvre::kRight
                : a <= o.through_max_deg          ? Manoeuvre::kThrough
                                                  : Manoeuvre::kOther;
  m.entry_arm = CompassName(tp->start_heading + kPi);
  m.exit_arm = CompassName(tp->end_heading);
  for (std::size_t i = 0; i < track.samples.size(); ++i) {
    const double h = HeadingAt(*tp, tp->s[i]);
    if (tp->turn_start < 0) {
      if (std::abs(AngleDiff(h, tp->start_heading)) >= DegToRad(10.0)) {
        tp->turn_start = static_cast<int>(i);
      }
    } else if (std::abs(AngleDiff(h, tp->end_heading)) <= DegToRad(10.0)) {
      tp->turn_end = static_cast<int>(i);
      break;
    }
  }
  // the map: turn_direction tags, and the control of the lanelets before the turn (every 0.5 s)
  bool tagged = false;
  for (std::size_t i = 0; i < track.samples.size(); i += 5) {
    const Vec2 p = track.samples[i].position;
    for (const auto& ll : map.lanelets) {
      if (!InsideLanelet(ll, p)) continue;
      if (!tagged && !ll.turn_direction.empty()) {
        tagged = true;
        m.from_map = true;
        const std::string& d = ll.turn_direction;
        m.manoeuvre = d == "left"    ? Manoeuvre::kLeft
                      : d == "right" ? Manoeuvre::kRight
                                     : Manoeuvre::kThrough;
      }
      const LaneletControl c = ControlOf(map, ll.id);
      if (c != LaneletControl::kPriority && EntersLanelet(ll, p, HeadingAt(*tp, tp->s[i]))) {
        tp->controls.push_back({tp->s[i], c});
      }
    }
  }
  m.control = tp->turn_start < 0 ? ControlBefore(*tp, tp->s.back(), kInf)
                                 : ControlBefore(*tp, tp->s[tp->turn_start], kControlReach);
}

std::string PairControl(LaneletControl a, LaneletControl b) {
  const auto c = std::max(static_cast<int>(a), static_cast<int>(b));
  return c == static_cast<int>(LaneletControl::kAllWayStop) ? "all_way_stop"
         : c == static_cast<int>(LaneletControl::kStop)     ? "stop"
                                                            : "permissive";
}

// The decision quantities of a pair at the first qualifying frame (header comment).
void Decide(const TrackPath& left, const TrackPath& onc, double s_left_p, double s_onc_p,
            const ImportOptions& o, RealInteraction* x) {
  const RecordedTrack& lt = *left.track;
  int i0 = -1;
  for (std::size_t i = 0; i < lt.samples.size(); ++i) {
    const std::size_t k =
        std::min<std::size_t>(static_cast<std::size_t>(left.s[i]), left.path.size() - 2);
    const double heading = SegmentHeading(left.path, k);
    if (std::abs(AngleDiff(heading, left.start_heading)) >= DegToRad(o.decision_heading_deg) ||
        s_left_p - left.s[i] <= o.decision_distance_m) {
      i0 = static_cast<int>(i);
      break;
    }
  }
  if (i0 < 0) return;
  for (std::size_t i = static_cast<std::size_t>(i0); i < lt.samples.size(); ++i) {
    const int j = SampleAt(onc, left.t[i]);
    if (j < 0) continue;
    const double d = s_onc_p - (onc.s[j] + onc.track->length / 2.0);
    const double v_s = onc.speed[j];
    if (d > v_s * o.decision_time_s && d > o.decision_distance_m) continue;
    const double s_l = s_left_p - left.s[i];
    if (d <= 0.0 || s_l <= 0.0) return;  // one of them is at P already: no decision left
    x->scored = true;
    x->t_decision_s = left.t[i];
    x->d = d;
    x->v_s = v_s;
    x->v_l = left.speed[i];
    const int back = SampleAt(left, left.t[i] - 1.0);
    x->a_l = back >= 0 ? left.speed[i] - left.speed[back] : 0.0;
    x->s_l = s_l;
    x->t_l = world::TimeToTravel(s_l, x->v_l, x->a_l, o.max_speed_mps);
    x->a_c = std::isfinite(x->t_l) ? planner::CooperativeAcceleration(d, v_s, x->t_l) : 0.0;
    x->a_c_physical = planner::PhysicalCooperativeAcceleration(d, v_s, x->t_l);
    x->t_p = planner::CooperationTimeRange(d, v_s, o.h_mps2, kInf);
    return;
  }
}

// Rear axle of a sample, 0.3 length behind the centre (turnlab's reference point).
Vec2 RearAxle(const RecordedTrack& t, std::size_t i) {
  return t.samples[i].position - Heading(t.samples[i].psi) * (0.3 * t.length);
}

// The synthetic schema's row of a scored pair (datasets/naturalistic_data.h), or false.
bool NaturalisticRow(const TrackPath& left, const TrackPath& onc, const RealInteraction& x,
                     InteractionRow* row) {
  const RecordedTrack& lt = *left.track;
  const int i = SampleAt(left, x.t_decision_s);
  const int j = SampleAt(onc, x.t_decision_s);
  std::vector<Vec2> axle;
  std::vector<double> axle_s;
  for (std::size_t k = static_cast<std::size_t>(i); k < lt.samples.size(); ++k) {
    axle.push_back(RearAxle(lt, k));
    axle_s.push_back(static_cast<double>(axle.size()));
  }
  Vec2 p;
  double sa = 0.0, sb = 0.0;
  if (axle.size() < 2 || !FirstCrossing(axle, axle_s, onc.path, onc.path_s, &p, &sa, &sb)) {
    return false;
  }
  const Vec2 front = onc.track->samples[j].position +
                     Heading(onc.track->samples[j].psi) * (onc.track->length / 2.0);
  const Vec2 rel = Rotate(front - RearAxle(lt, i), -left.start_heading);
  row->v_l = x.v_l;
  row->b_l = WrapAngle(lt.samples[i].psi - left.start_heading);
  row->dx = rel.x;
  row->dy = rel.y;
  row->v_s = x.v_s;
  row->d = sb - (onc.s[j] + onc.track->length / 2.0);
  row->vehicle = onc.track->id;
  return true;
}

// Left-turn record of a complete left turn (header of LeftTurnRecord).
// The oncoming lanes the left turn crosses and their widths (LeftTurnRecord). The whole path
// counts: before its turn a left-turner runs beside the oncoming lanes, after it across the
// lanes of the road it enters, so only the oncoming lanes are crossed at an opposite heading.
void CrossedLanes(const LaneletMap& map, const ImportOptions& o, const TrackPath& tp,
                  LeftTurnRecord* rec) {
  const std::vector<Vec2>& turn = tp.path;
  const std::vector<double>& turn_s = tp.path_s;
  if (turn.size() < 2) return;
  const double opposite = tp.start_heading + kPi;
  std::vector<std::pair<double, double>> crossings;  // station on the turn, lane width
  for (const Lanelet& ll : map.lanelets) {
    const auto& c = ll.centreline;
    if (c.size() < 3 || ll.left.size() < 2 || ll.right.size() < 2) continue;
    if (std::abs(AngleDiff(SegmentHeading(c, 0), SegmentHeading(c, c.size() - 2))) >
        DegToRad(o.through_max_deg)) {
      continue;  // a turning lanelet
    }
    std::vector<double> c_s;
    for (std::size_t k = 0; k < c.size(); ++k) c_s.push_back(static_cast<double>(k));
    Vec2 p;
    double sa = 0.0, sb = 0.0;
    if (!FirstCrossing(turn, turn_s, c, c_s, &p, &sa, &sb)) continue;
    const std::size_t seg = std::min(static_cast<std::size_t>(sb), c.size() - 2);
    if (std::abs(AngleDiff(SegmentHeading(c, seg), opposite)) >
        DegToRad(o.opposite_tolerance_deg)) {
      continue;
    }
    crossings.push_back({sa, DistanceToPolyline(ll.left, p) + DistanceToPolyline(ll.right, p)});
  }
  std::sort(crossings.begin(), crossings.end());
  double width_sum = 0.0, last = -kInf;
  int in_lane = 0;
  std::vector<double> widths;
  for (const auto& [at, width] : crossings) {
    if (at - last > 2.0 && in_lane > 0) {
      widths.push_back(width_sum / in_lane);
      width_sum = 0.0;
      in_lane = 0;
    }
    width_sum += width;
    ++in_lane;
    last = at;
  }
  if (in_lane > 0) widths.push_back(width_sum / in_lane);
  rec->lanes_crossed = static_cast<int>(widths.size());
  if (!widths.empty()) {
    rec->lane_width_m = 0.0;
    for (const double w : widths) rec->lane_width_m += w / static_cast<double>(widths.size());
  }
}

LeftTurnRecord LeftTurn(const LaneletMap& map, const ImportOptions& o, const TrackPath& tp) {
  const RecordedTrack& t = *tp.track;
  LeftTurnRecord rec;
  rec.file = tp.file;
  rec.track = t.id;
  rec.entry_arm = tp.summary.entry_arm;
  rec.exit_arm = tp.summary.exit_arm;
  rec.control = ControlName(tp.summary.control);
  const std::size_t start = static_cast<std::size_t>(tp.turn_start);
  const std::size_t end =
      tp.turn_end >= 0 ? static_cast<std::size_t>(tp.turn_end) : tp.t.size() - 1;
  double entry_t = tp.t[start], entry_s = tp.s[start];
  for (const auto& line : map.stop_lines) {
    std::vector<double> line_s;
    for (std::size_t k = 0; k < line.points.size(); ++k) line_s.push_back(static_cast<double>(k));
    Vec2 p;
    double sa = 0.0, sb = 0.0;
    // a stop line of the approach: crossed within 40 m before the turn starts
    if (FirstCrossing(tp.path, tp.path_s, line.points, line_s, &p, &sa, &sb) && sa <= tp.s[start] &&
        sa >= tp.s[start] - 40.0 && (!rec.stop_line || sa > entry_s)) {
      rec.stop_line = true;
      entry_s = sa;
      entry_t = TimeAtStation(tp, sa);
    }
  }
  const double exit_t = tp.t[end];
  rec.entry_to_exit_s = exit_t - entry_t;
  rec.min_speed_mps = kInf;
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    if (tp.t[i] >= entry_t - 0.05 && tp.t[i] <= exit_t) {
      rec.min_speed_mps = std::min(rec.min_speed_mps, tp.speed[i]);
    }
    if (tp.t[i] <= entry_t + 0.05) rec.entry_speed_mps = tp.speed[i];
    if (tp.s[i] >= entry_s - 30.0 && tp.t[i] <= exit_t && tp.speed[i] < 0.5 && i > 0) {
      rec.waiting_s += tp.t[i] - tp.t[i - 1];
    }
    if (i > 0 && i + 1 < t.samples.size() && i >= start && i <= end && tp.speed[i] > 2.0) {
      const Vec2 a =
          (t.samples[i + 1].velocity - t.samples[i - 1].velocity) / (tp.t[i + 1] - tp.t[i - 1]);
      rec.peak_lat_accel_mps2 = std::max(rec.peak_lat_accel_mps2,
                                         std::abs(Cross(t.samples[i].velocity, a)) / tp.speed[i]);
    }
  }
  rec.exit_speed_mps = tp.speed[end];
  rec.turn_length_m = tp.s[end] - tp.s[start];
  rec.turn_deg = RadToDeg(AngleDiff(HeadingAt(tp, tp.s[end]), HeadingAt(tp, tp.s[start])));
  rec.turn_radius_m = rec.turn_deg > 0.0 ? rec.turn_length_m / DegToRad(rec.turn_deg) : kNaN;
  CrossedLanes(map, o, tp, &rec);
  return rec;
}

std::string Num(double x, int decimals) {
  return std::isfinite(x) ? FormatFixed(x, decimals) : std::string();
}

}  // namespace

const char* ManoeuvreName(Manoeuvre m) {
  switch (m) {
    case Manoeuvre::kLeft:
      return "left";
    case Manoeuvre::kThrough:
      return "through";
    case Manoeuvre::kRight:
      return "right";
    case Manoeuvre::kUTurn:
      return "u_turn";
    case Manoeuvre::kOther:
      return "other";
    case Manoeuvre::kPartial:
      return "partial";
    case Manoeuvre::kShort:
      return "short";
  }
  return "";
}

const char* ControlName(LaneletControl c) {
  switch (c) {
    case LaneletControl::kPriority:
      return "priority";
    case LaneletControl::kStop:
      return "stop";
    case LaneletControl::kAllWayStop:
      return "all_way_stop";
  }
  return "";
}

ImportResult ImportInteraction(const LaneletMap& map,
                               const std::vector<std::vector<RecordedTrack>>& files,
                               const ImportOptions& o) {
  ImportResult r;
  std::vector<TrackPath> paths;
  for (std::size_t f = 0; f < files.size(); ++f) {
    for (const auto& t : files[f]) {
      if (t.agent_type.find("pedestrian") != std::string::npos ||
          t.agent_type.find("bicycle") != std::string::npos)
        continue;
      paths.push_back(MakePath(t, static_cast<int>(f)));
      Classify(map, o, &paths.back());
    }
  }
  for (const auto& tp : paths) r.tracks.push_back(tp.summary);

  // oncoming flow per file and arm [veh/h]: through vehicles over the file's duration
  std::map<std::pair<int, std::string>, double> flow;
  std::map<int, std::pair<double, double>> span;
  for (const auto& tp : paths) {
    auto& sp = span.try_emplace(tp.file, kInf, -kInf).first->second;
    sp = {std::min(sp.first, tp.t.front()), std::max(sp.second, tp.t.back())};
    if (tp.summary.manoeuvre == Manoeuvre::kThrough) flow[{tp.file, tp.summary.entry_arm}] += 1.0;
  }

  int run = 0;
  for (const auto& left : paths) {
    if (left.summary.manoeuvre != Manoeuvre::kLeft || left.turn_start < 0) continue;
    LeftTurnRecord rec = LeftTurn(map, o, left);
    std::vector<RealInteraction> pairs;
    std::vector<const TrackPath*> partners;
    for (const auto& onc : paths) {
      if (onc.file != left.file || onc.summary.manoeuvre != Manoeuvre::kThrough ||
          std::abs(AngleDiff(onc.start_heading, left.start_heading + kPi)) >
              DegToRad(o.opposite_tolerance_deg))
        continue;
      if (onc.t.back() < left.t.front() - o.max_gap_s ||
          onc.t.front() > left.t.back() + o.max_gap_s)
        continue;
      RealInteraction x;
      double s_l = 0.0, s_o = 0.0;
      if (!FirstCrossing(left.path, left.path_s, onc.path, onc.path_s, &x.conflict_point, &s_l,
                         &s_o))
        continue;
      x.t_left_s = TimeAtStation(left, s_l);
      x.t_oncoming_s = TimeAtStation(onc, s_o);
      if (!(std::abs(x.t_left_s - x.t_oncoming_s) <= o.max_gap_s)) continue;
      x.file = left.file;
      x.left_track = left.track->id;
      x.oncoming_track = onc.track->id;
      x.control = PairControl(ControlBefore(left, s_l, kControlReach),
                              ControlBefore(onc, s_o, kControlReach));
      x.preempt = x.t_oncoming_s < x.t_left_s;
      const TrackPath& first = x.preempt ? onc : left;
      const TrackPath& second = x.preempt ? left : onc;
      const double s_first = x.preempt ? s_o : s_l, s_second = x.preempt ? s_l : s_o;
      x.pet_s = TimeAtStation(second, s_second - second.track->length / 2.0) -
                TimeAtStation(first, s_first + first.track->length / 2.0);
      Decide(left, onc, s_l, s_o, o, &x);
      pairs.push_back(x);
      partners.push_back(&onc);
    }
    rec.interactions = static_cast<int>(pairs.size());
    r.left_turns.push_back(rec);
    // naturalistic rows: the scored pairs, following when a partner ahead shares the lane
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      InteractionRow row;
      if (!pairs[k].scored || pairs[k].control != "permissive" ||
          !NaturalisticRow(left, *partners[k], pairs[k], &row) || row.d > o.max_distance_m)
        continue;
      row.run = run;
      row.seed = left.file;
      const auto& sp = span[left.file];
      row.flow_rate_vph = flow[{left.file, partners[k]->summary.entry_arm}] /
                          std::max((sp.second - sp.first) / 3600.0, 1e-9);
      const int j = SampleAt(*partners[k], pairs[k].t_decision_s);
      const Vec2 me = partners[k]->track->samples[j].position;
      double best_gap = kInf;
      for (std::size_t m = 0; m < pairs.size(); ++m) {
        const int jm = SampleAt(*partners[m], pairs[k].t_decision_s);
        if (m == k || jm < 0 || DistanceToPolyline(partners[m]->path, me) > 1.8) continue;
        const TrackPath& ahead = *partners[m];
        const double gap = Distance(ahead.track->samples[jm].position, me) -
                           (ahead.track->length + partners[k]->track->length) / 2.0;
        const bool in_front = Dot(ahead.track->samples[jm].position - me,
                                  Heading(partners[k]->track->samples[j].psi)) > 0.0;
        const bool not_cleared =
            pairs[m].t_oncoming_s > pairs[k].t_decision_s;  // its centre not yet past P
        if (in_front && not_cleared && gap < best_gap) {
          best_gap = gap;
          row.v_f = ahead.speed[jm];
        }
      }
      row.following = best_gap <= o.following_range_m;
      row.d_f = row.following ? best_gap : 0.0;
      if (!row.following) row.v_f = 0.0;
      r.naturalistic.push_back(row);
    }
    r.interactions.insert(r.interactions.end(), pairs.begin(), pairs.end());
    ++run;
  }
  return r;
}

std::string InteractionsCsvText(const ImportResult& r) {
  std::string s =
      "file,left_track,oncoming_track,control,conflict_x,conflict_y,t_left_s,t_oncoming_s,"
      "first,outcome,preempt,pet_s,scored,t_decision_s,d,v_s,v_l,a_l,s_l,T_l,a_c,a_c_physical,T_"
      "p\n";
  for (const auto& x : r.interactions) {
    s += std::to_string(x.file) + "," + std::to_string(x.left_track) + "," +
         std::to_string(x.oncoming_track) + "," + x.control + "," + Num(x.conflict_point.x, 3) +
         "," + Num(x.conflict_point.y, 3) + "," + Num(x.t_left_s, 3) + "," +
         Num(x.t_oncoming_s, 3) + "," + (x.preempt ? "oncoming" : "left") + "," +
         (x.preempt ? "preempt,1" : "yield,0") + "," + Num(x.pet_s, 3) + "," +
         (x.scored ? "1" : "0");
    if (x.scored) {
      s += "," + Num(x.t_decision_s, 3) + "," + Num(x.d, 4) + "," + Num(x.v_s, 4) + "," +
           Num(x.v_l, 4) + "," + Num(x.a_l, 4) + "," + Num(x.s_l, 4) + "," + Num(x.t_l, 4) + "," +
           Num(x.a_c, 6) + "," + Num(x.a_c_physical, 6) + "," + Num(x.t_p, 4) + "\n";
    } else {
      s += ",,,,,,,,,,\n";
    }
  }
  return s;
}

std::string LeftTurnsCsvText(const ImportResult& r) {
  std::string s =
      "file,track_id,entry_arm,exit_arm,control,entry,entry_speed_mps,min_speed_mps,"
      "exit_speed_mps,entry_to_exit_s,peak_lat_accel_mps2,waiting_s,interactions,turn_length_m,"
      "turn_deg,turn_radius_m,lanes_crossed,lane_width_m\n";
  for (const auto& x : r.left_turns) {
    s += std::to_string(x.file) + "," + std::to_string(x.track) + "," + x.entry_arm + "," +
         x.exit_arm + "," + x.control + "," + (x.stop_line ? "stop_line" : "turn_start") + "," +
         Num(x.entry_speed_mps, 3) + "," + Num(x.min_speed_mps, 3) + "," +
         Num(x.exit_speed_mps, 3) + "," + Num(x.entry_to_exit_s, 3) + "," +
         Num(x.peak_lat_accel_mps2, 3) + "," + Num(x.waiting_s, 1) + "," +
         std::to_string(x.interactions) + "," + Num(x.turn_length_m, 2) + "," + Num(x.turn_deg, 1) +
         "," + Num(x.turn_radius_m, 2) + "," + std::to_string(x.lanes_crossed) + "," +
         Num(x.lane_width_m, 2) + "\n";
  }
  return s;
}

std::string ManoeuvresCsvText(const ImportResult& r) {
  std::string s =
      "file,track_id,agent_type,manoeuvre,source,turning_deg,entry_arm,exit_arm,control\n";
  for (const auto& m : r.tracks) {
    s += std::to_string(m.file) + "," + std::to_string(m.track) + "," + m.agent_type + "," +
         ManoeuvreName(m.manoeuvre) + "," + (m.from_map ? "map" : "trajectory") + "," +
         Num(m.turning_deg, 1) + "," + m.entry_arm + "," + m.exit_arm + "," +
         ControlName(m.control) + "\n";
  }
  return s;
}

std::string CountsText(const ImportResult& r) {
  std::map<std::string, std::array<int, 9>> c;  // per control class
  for (const auto& m : r.tracks) {
    auto& row = c[ControlName(m.control)];
    ++row[0];
    if (m.manoeuvre != Manoeuvre::kShort && m.manoeuvre != Manoeuvre::kPartial) ++row[1];
    if (m.manoeuvre == Manoeuvre::kLeft) ++row[2];
    if (m.manoeuvre == Manoeuvre::kThrough) ++row[3];
    if (m.manoeuvre == Manoeuvre::kRight) ++row[4];
  }
  std::map<std::string, std::array<int, 4>> p;  // per pair class
  for (const auto& x : r.interactions) {
    auto& row = p[x.control];
    ++row[0];
    row[1] += x.scored ? 1 : 0;
    row[2] += x.preempt ? 0 : 1;
    row[3] += x.preempt ? 1 : 0;
  }
  std::string s = "tracks by approach control: control,tracks,complete,left,through,right\n";
  for (const auto& [name, row] : c) {
    s += "  " + name;
    for (int k = 0; k < 5; ++k) s += "," + std::to_string(row[k]);
    s += "\n";
  }
  s += "pairs by class: control,pairs,scored,yields,preempts\n";
  for (const auto& [name, row] : p) {
    s += "  " + name;
    for (int k = 0; k < 4; ++k) s += "," + std::to_string(row[k]);
    s += "\n";
  }
  // left turns: medians and 10-90 % ranges per approach control
  std::map<std::string, std::array<std::vector<double>, 5>> turns;
  for (const auto& t : r.left_turns) {
    auto& v = turns[t.control];
    v[0].push_back(t.entry_to_exit_s);
    v[1].push_back(t.entry_speed_mps);
    v[2].push_back(t.min_speed_mps);
    v[3].push_back(t.exit_speed_mps);
    v[4].push_back(t.peak_lat_accel_mps2);
  }
  s += "left turns by approach control: control,turns,median [p10, p90] of entry_to_exit_s,"
       "entry_speed_mps,min_speed_mps,exit_speed_mps,peak_lat_accel_mps2\n";
  for (auto& [name, v] : turns) {
    s += "  " + name + "," + std::to_string(v[0].size());
    for (auto& x : v) {
      std::sort(x.begin(), x.end());
      auto q = [&](double u) { return x[static_cast<std::size_t>(u * (x.size() - 1) + 0.5)]; };
      s += "," + FormatFixed(q(0.5), 2) + " [" + FormatFixed(q(0.1), 2) + ", " +
           FormatFixed(q(0.9), 2) + "]";
    }
    s += "\n";
  }
  return s;
}

}  // namespace turnlab::datasets
