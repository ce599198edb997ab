// Left turns and their interactions with oncoming traffic in recorded tracks (INTERACTION
// format) on a Lanelet2 map: `turnlab data import` (docs/real-data.md, where every definition
// below is spelled out with its reasons).
//
// - Manoeuvre: from the turn_direction tag of a lanelet the track drives through when the map has
//   one, else from the track's heading change summed along its path resampled every metre: left
//   above +45 deg, right below -45 deg, through within +-30 deg, U-turn beyond +-150 deg. A track
//   shorter than min_length_m is short; one whose first 5 m turn by more than 15 deg began inside
//   its manoeuvre and is partial (a track cut later keeps what it turned by then).
// - Arms: the compass sector (8 of 45 deg) a track comes from (its first heading reversed) and
//   drives to (its last heading). The map's x is east.
// - Turn: from the first sample whose path heading is 10 deg off the approach heading to the first
//   one after it within 10 deg of the exit heading.
// - Control: the strongest control (all-way stop > stop > priority, ControlOf) of the lanelets a
//   track enters (sampled every 0.5 s: inside the lanelet, nearest to the first half of its
//   centreline and heading along it within 30 deg, since a yield lanelet begins at its stop line
//   and crosses the priority road) within 40 m before its turn starts (anywhere along a through
//   track), and for a pair within 40 m before each vehicle reaches P (a map such as GL holds
//   several junctions). A pair is all_way_stop when either vehicle is, else stop when either is,
//   else permissive.
// - Pair: a complete left turn and a complete through vehicle whose approach heading is within
//   opposite_tolerance_deg of opposite to the left-turner's, whose centre paths cross (the first
//   crossing along the left-turner's path is the conflict point P) and whose centres pass P
//   within max_gap_s of each other.
// - Decision instant t_d: the left-turner's turn start t_0 is the first frame at which its path
//   heading differs from its approach heading by decision_heading_deg or its centre is within
//   decision_distance_m of P along its path; t_d is the first frame from t_0 on at which the
//   oncoming vehicle is recorded and its front bumper is within decision_time_s at its current
//   speed of P, or within decision_distance_m. Quantities at t_d use only the two states of t_d
//   (and the left-turner's speed 1 s before for its acceleration), never a later one.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "datasets/interaction_tracks.h"
#include "datasets/lanelet_map.h"
#include "datasets/naturalistic_data.h"

namespace turnlab::datasets {

struct ImportOptions {
  double max_gap_s = 8.0;                // [s] pairs whose centres pass P within this
  double left_min_deg = 45.0;            // [deg] heading change of a left turn, at least
  double through_max_deg = 30.0;         // [deg] heading change of a through track, at most
  double u_turn_min_deg = 150.0;         // [deg]
  double opposite_tolerance_deg = 35.0;  // [deg] oncoming: approach heading within this of opposite
  double min_length_m = 20.0;            // [m] shorter tracks are not classified
  double decision_heading_deg = 10.0;    // [deg] turn start
  double decision_distance_m = 15.0;     // [m]
  double decision_time_s = 4.0;          // [s]
  double h_mps2 = -0.15;                 // [m/s^2] H of the T_p column (eq. 4)
  double max_speed_mps = 15.0;           // [m/s] speed clamp of the T_l extrapolation
  double following_range_m = 60.0;       // [m] naturalistic rows: following when the gap is below
  double max_distance_m = 100.0;         // [m] naturalistic rows: d at most this
};

/// What a track does at the intersection.
enum class Manoeuvre { kLeft, kThrough, kRight, kUTurn, kOther, kPartial, kShort };
const char* ManoeuvreName(Manoeuvre m);
const char* ControlName(LaneletControl c);

struct TrackManoeuvre {
  int file = 0;  // index of the track file in the order given
  int track = 0;
  std::string agent_type;
  Manoeuvre manoeuvre = Manoeuvre::kShort;
  bool from_map = false;     // the manoeuvre came from a turn_direction tag
  double turning_deg = 0.0;  // [deg] summed heading change (+ left)
  std::string entry_arm;     // compass sector it comes from ("S": it drives north), or empty
  std::string exit_arm;      // compass sector it drives to
  LaneletControl control = LaneletControl::kPriority;
};

/// One left-turner / oncoming pair.
struct RealInteraction {
  int file = 0;
  int left_track = 0;
  int oncoming_track = 0;
  std::string control;        // permissive, stop, all_way_stop
  Vec2 conflict_point;        // [m]
  double t_left_s = 0.0;      // [s] the left-turner's centre passes P (file time)
  double t_oncoming_s = 0.0;  // [s]
  bool preempt = false;       // the oncoming vehicle passed P first
  double pet_s = 0.0;   // [s] second's front reaches P - first's rear leaves it (NaN: not seen)
  bool scored = false;  // a decision instant exists (both short of P then)
  double t_decision_s = 0.0;  // [s]
  double d = 0.0;             // [m] oncoming front bumper to P along its path
  double v_s = 0.0;           // [m/s] oncoming speed
  double v_l = 0.0;           // [m/s] left-turner speed
  double a_l = 0.0;           // [m/s^2] left-turner acceleration (backward difference over 1 s)
  double s_l = 0.0;           // [m] left-turner centre to P along its path
  double t_l = 0.0;           // [s] T_l extrapolated (infinity: it would not get there)
  double a_c = 0.0;           // [m/s^2] eq. 3 (its limit 0 for T_l = infinity)
  double a_c_physical = 0.0;  // [m/s^2] ã_c
  double t_p = 0.0;           // [s] eq. 4 with h_mps2 (infinity: it stops short)
};

/// Per left turn (docs/real-data.md, left_turns.csv).
struct LeftTurnRecord {
  int file = 0;
  int track = 0;
  std::string entry_arm, exit_arm, control;
  bool stop_line = false;            // entry is a map stop line (else the turn start)
  double entry_speed_mps = 0.0;      // [m/s] at the entry
  double min_speed_mps = 0.0;        // [m/s] between entry and exit
  double exit_speed_mps = 0.0;       // [m/s] at the turn end
  double entry_to_exit_s = 0.0;      // [s]
  double peak_lat_accel_mps2 = 0.0;  // [m/s^2] largest |v x a| / |v| at > 2 m/s in the turn
  double waiting_s = 0.0;            // [s] below 0.5 m/s from 30 m before the entry to the exit
  int interactions = 0;              // pairs with oncoming vehicles
  // geometry: the centre path from the turn start to the turn end
  double turn_length_m = 0.0;  // [m] its length
  double turn_deg = 0.0;       // [deg] heading change over it (+ left)
  double turn_radius_m = 0.0;  // [m] mean radius, turn_length / turn angle
  // oncoming lanes crossed: map lanelets running straight (within through_max_deg end to end)
  // whose centreline the centre path crosses at a heading within opposite_tolerance_deg of
  // opposite to the approach; crossings within 2 m of each other along the path are one lane
  int lanes_crossed = 0;
  double lane_width_m =
      std::numeric_limits<double>::quiet_NaN();  // [m] mean width (bound to bound) of those lanes
                                                 // at the crossing
};

struct ImportResult {
  std::vector<TrackManoeuvre> tracks;
  std::vector<RealInteraction> interactions;
  std::vector<LeftTurnRecord> left_turns;
  std::vector<InteractionRow> naturalistic;  // rows of the synthetic schema, permissive pairs
};

/// Imports the tracks of `files` (each one recording on `map`). Deterministic.
ImportResult ImportInteraction(const LaneletMap& map,
                               const std::vector<std::vector<RecordedTrack>>& files,
                               const ImportOptions& options = {});

/// CSV texts of the import (docs/real-data.md lists the columns).
std::string InteractionsCsvText(const ImportResult& r);
std::string LeftTurnsCsvText(const ImportResult& r);
std::string ManoeuvresCsvText(const ImportResult& r);
/// Counts per control class: tracks, complete, left, through, right, pairs, scored, yields,
/// preempts.
std::string CountsText(const ImportResult& r);

}  // namespace turnlab::datasets
