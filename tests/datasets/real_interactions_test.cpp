#include "datasets/real_interactions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/angles.h"
#include "common/format.h"

namespace turnlab::datasets {
namespace {

// A fictional four-arm crossing centred at the origin: stop lines 12 m out on every arm (so the
// intersection disc has radius 15 m) and one approach lanelet from the south, x in [0, 3.5].
std::string CrossingMap(const std::string& south_rule) {
  std::string text = "<?xml version=\"1.0\"?>\n<osm version=\"0.6\">\n";
  int id = 1;
  auto node = [&](double x, double y) {
    text += "  <node id=\"" + std::to_string(id) + "\"><tag k=\"local_x\" v=\"" +
            FormatFixed(x, 2) + "\"/><tag k=\"local_y\" v=\"" + FormatFixed(y, 2) + "\"/></node>\n";
    return id++;
  };
  auto way = [&](int a, int b, const std::string& type) {
    text += "  <way id=\"" + std::to_string(id) + "\"><nd ref=\"" + std::to_string(a) +
            "\"/><nd ref=\"" + std::to_string(b) + "\"/>" +
            (type.empty() ? "" : "<tag k=\"type\" v=\"" + type + "\"/>") + "</way>\n";
    return id++;
  };
  way(node(0, -12), node(3.5, -12), "stop_line");
  way(node(-3.5, 12), node(0, 12), "stop_line");
  way(node(12, 0), node(12, 3.5), "stop_line");
  way(node(-12, -3.5), node(-12, 0), "stop_line");
  const int left = way(node(0, -60), node(0, -12), "");
  const int right = way(node(3.5, -60), node(3.5, -12), "");
  text += "  <relation id=\"900\"><member type=\"way\" ref=\"" + std::to_string(left) +
          "\" role=\"left\"/><member type=\"way\" ref=\"" + std::to_string(right) +
          "\" role=\"right\"/><tag k=\"type\" v=\"lanelet\"/></relation>\n";
  if (!south_rule.empty()) {
    text +=
        "  <relation id=\"901\"><member type=\"relation\" ref=\"900\" role=\"yield\"/>"
        "<tag k=\"type\" v=\"regulatory_element\"/><tag k=\"subtype\" v=\"" +
        south_rule + "\"/></relation>\n";
  }
  return text + "</osm>\n";
}

// Samples of a path at constant speed v from time t0 [s]: x(s), heading(s).
struct Motion {
  int id = 1;
  double t0 = 0.1;
  double v = 8.0;
};

std::string Rows(const Motion& m, double length, Vec2 (*at)(double s, double* psi)) {
  std::string rows;
  for (int k = 0; k < 200; ++k) {
    const double t = m.t0 + 0.1 * k;
    double psi = 0.0;
    const Vec2 p = at(m.v * 0.1 * k, &psi);
    if (!std::isfinite(p.x)) break;
    const long long ms = std::llround(t * 1000.0);
    rows += std::to_string(m.id) + "," + std::to_string(ms / 100) + "," + std::to_string(ms) +
            ",car," + FormatFixed(p.x, 3) + "," + FormatFixed(p.y, 3) + "," +
            FormatFixed(m.v * std::cos(psi), 3) + "," + FormatFixed(m.v * std::sin(psi), 3) + "," +
            FormatFixed(psi, 3) + "," + FormatFixed(length, 2) + ",1.8\n";
  }
  return rows;
}

// The left turn from the south: north along x = 1.75 to y = -5, a quarter circle of radius 6.75
// about (-5, -5), then west along y = 1.75 to x = -40.
Vec2 LeftTurnAt(double s, double* psi) {
  const double arc = 6.75 * kPi / 2.0;
  if (s < 35.0) {
    *psi = kPi / 2.0;
    return {1.75, -40.0 + s};
  }
  if (s < 35.0 + arc) {
    const double a = (s - 35.0) / 6.75;
    *psi = kPi / 2.0 + a;
    return {-5.0 + 6.75 * std::cos(a), -5.0 + 6.75 * std::sin(a)};
  }
  const double x = -5.0 - (s - 35.0 - arc);
  *psi = kPi;
  return x < -40.0 ? Vec2{NAN, NAN} : Vec2{x, 1.75};
}

// Through from the north: south along x = -1.75 from y = 40 to -40.
Vec2 OncomingAt(double s, double* psi) {
  *psi = -kPi / 2.0;
  return s > 80.0 ? Vec2{NAN, NAN} : Vec2{-1.75, 40.0 - s};
}

std::vector<RecordedTrack> Tracks(double oncoming_t0) {
  const std::string text =
      "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n" +
      Rows({1, 0.1, 8.0}, 4.5, LeftTurnAt) + Rows({2, oncoming_t0, 8.0}, 5.0, OncomingAt);
  return ParseInteractionTracks(text, "tracks.csv");
}

// The conflict point: the arc about (-5, -5) meets x = -1.75 at y = -5 + sqrt(6.75^2 - 3.25^2).
const Vec2 kConflict{-1.75, -5.0 + std::sqrt(35.0)};

TEST(RealInteractions, ClassifiesArmsAndManoeuvres) {
  const ImportResult r =
      ImportInteraction(ParseLaneletMap(CrossingMap(""), "m.osm"), {Tracks(0.1)});
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].manoeuvre, Manoeuvre::kLeft);
  EXPECT_FALSE(r.tracks[0].from_map);
  EXPECT_NEAR(r.tracks[0].turning_deg, 90.0, 3.0);
  EXPECT_EQ(r.tracks[0].entry_arm, "S");  // it drives north
  EXPECT_EQ(r.tracks[0].exit_arm, "W");
  EXPECT_EQ(r.tracks[1].manoeuvre, Manoeuvre::kThrough);
  EXPECT_EQ(r.tracks[1].entry_arm, "N");
  EXPECT_EQ(r.tracks[1].exit_arm, "S");
  EXPECT_EQ(r.tracks[0].control, LaneletControl::kPriority);
}

TEST(RealInteractions, ShortAndCutTracksAreNotClassified) {
  std::vector<RecordedTrack> tracks = Tracks(0.1);
  RecordedTrack cut = tracks[0];  // the left turn seen from the middle of its arc on
  cut.samples.erase(cut.samples.begin(), cut.samples.begin() + 48);
  RecordedTrack stub = tracks[1];
  stub.samples.resize(20);  // 15.2 m
  const ImportResult r =
      ImportInteraction(ParseLaneletMap(CrossingMap(""), "m.osm"), {{cut, stub}});
  EXPECT_EQ(r.tracks[0].manoeuvre, Manoeuvre::kPartial);
  EXPECT_EQ(r.tracks[1].manoeuvre, Manoeuvre::kShort);
  EXPECT_TRUE(r.interactions.empty());
}

TEST(RealInteractions, MapTurnDirectionTagsOverrideTheTrajectory) {
  std::string map = CrossingMap("");
  const std::string tag = "<tag k=\"type\" v=\"lanelet\"/>";
  map.replace(map.find(tag), tag.size(), tag + "<tag k=\"turn_direction\" v=\"right\"/>");
  const ImportResult r = ImportInteraction(ParseLaneletMap(map, "m.osm"), {Tracks(0.1)});
  EXPECT_EQ(r.tracks[0].manoeuvre, Manoeuvre::kRight);
  EXPECT_TRUE(r.tracks[0].from_map);
}

TEST(RealInteractions, EarlierOncomingVehiclePreemptsAtTheCrossingOfThePaths) {
  // the left-turner reaches P after 35 m + 6.75 asin(5.916 / 6.75) of arc, about 5.75 s; the
  // oncoming vehicle after 40 - 0.92 m, 4.88 s from its start: starting at 0.1 s it passes first
  const ImportResult r =
      ImportInteraction(ParseLaneletMap(CrossingMap(""), "m.osm"), {Tracks(0.1)});
  ASSERT_EQ(r.interactions.size(), 1u);
  const RealInteraction& x = r.interactions[0];
  EXPECT_NEAR(x.conflict_point.x, kConflict.x, 0.05);
  EXPECT_NEAR(x.conflict_point.y, kConflict.y, 0.05);
  const double s_left = 35.0 + 6.75 * std::asin(std::sqrt(35.0) / 6.75);
  EXPECT_NEAR(x.t_left_s, 0.1 + s_left / 8.0, 0.02);
  EXPECT_NEAR(x.t_oncoming_s, 0.1 + (40.0 - kConflict.y) / 8.0, 0.02);
  EXPECT_TRUE(x.preempt);
  EXPECT_EQ(x.control, "permissive");
  // PET: the left-turner's front reaches P once the oncoming rear has left it
  EXPECT_NEAR(x.pet_s, (s_left - 2.25) / 8.0 - (40.0 - kConflict.y + 2.5) / 8.0, 0.02);
  // decision: the turn start is when the left-turner is 15 m short of P (at 3.5 s, before its
  // heading has turned 10 deg); the oncoming front is then within 4 s of P already
  ASSERT_TRUE(x.scored);
  EXPECT_NEAR(x.t_decision_s, 0.1 + (s_left - 15.0) / 8.0, 0.1);  // within a frame
  EXPECT_NEAR(x.d, (40.0 - kConflict.y) - 8.0 * (x.t_decision_s - 0.1) - 2.5, 0.05);
  EXPECT_DOUBLE_EQ(x.v_s, 8.0);
  EXPECT_NEAR(x.t_l, x.s_l / 8.0, 1e-9);  // constant speed
  EXPECT_NEAR(x.a_c, 2.0 * (x.d - 8.0 * x.t_l) / (x.t_l * x.t_l), 1e-9);
  ASSERT_EQ(r.left_turns.size(), 1u);
  EXPECT_TRUE(r.left_turns[0].stop_line);
  EXPECT_NEAR(r.left_turns[0].entry_speed_mps, 8.0, 1e-9);
  EXPECT_NEAR(r.left_turns[0].peak_lat_accel_mps2, 64.0 / 6.75, 0.5);
  EXPECT_EQ(r.left_turns[0].interactions, 1);
  ASSERT_EQ(r.naturalistic.size(), 1u);
  EXPECT_FALSE(r.naturalistic[0].following);
  EXPECT_NEAR(r.naturalistic[0].v_s, 8.0, 1e-9);
}

TEST(RealInteractions, LeftTurnGeometryAndTheOncomingLanesItCrosses) {
  // two southbound through lanelets (x in [-3.5, 0] and [-7.5, -3.5]), a northbound one the exit
  // crosses (x in [-14, -10.5]) and a southbound one that turns: only the two through lanes count
  std::string map = CrossingMap("");
  std::string extra;
  int id = 5000;
  auto lanelet = [&](std::vector<Vec2> left, std::vector<Vec2> right) {
    auto way = [&](const std::vector<Vec2>& pts) {
      std::string refs;
      for (const Vec2& p : pts) {
        extra += "  <node id=\"" + std::to_string(id) + "\"><tag k=\"local_x\" v=\"" +
                 FormatFixed(p.x, 2) + "\"/><tag k=\"local_y\" v=\"" + FormatFixed(p.y, 2) +
                 "\"/></node>\n";
        refs += "<nd ref=\"" + std::to_string(id++) + "\"/>";
      }
      extra += "  <way id=\"" + std::to_string(id) + "\">" + refs + "</way>\n";
      return id++;
    };
    const int l = way(left), r = way(right);
    extra += "  <relation id=\"" + std::to_string(id++) + "\"><member type=\"way\" ref=\"" +
             std::to_string(l) + "\" role=\"left\"/><member type=\"way\" ref=\"" +
             std::to_string(r) + "\" role=\"right\"/><tag k=\"type\" v=\"lanelet\"/></relation>\n";
  };
  lanelet({{0, 60}, {0, -60}}, {{-3.5, 60}, {-3.5, -60}});
  lanelet({{-3.5, 60}, {-3.5, -60}}, {{-7.5, 60}, {-7.5, -60}});
  lanelet({{-14.0, -60}, {-14.0, 60}}, {{-10.5, -60}, {-10.5, 60}});  // northbound, crossed
  lanelet({{0, 60}, {0, 5}, {-20, -3.5}}, {{-3.5, 60}, {-3.5, 8}, {-20, 0}});  // turning
  map.insert(map.rfind("</osm>"), extra);
  const ImportResult r = ImportInteraction(ParseLaneletMap(map, "m.osm"), {Tracks(0.1)});
  ASSERT_EQ(r.left_turns.size(), 1u);
  const LeftTurnRecord& t = r.left_turns[0];
  EXPECT_EQ(t.lanes_crossed, 2);
  EXPECT_NEAR(t.lane_width_m, (3.5 + 4.0) / 2.0, 1e-6);
  // the turn runs from 10 deg off north to within 10 deg of west on the 6.75 m circle (frames
  // 0.8 m apart)
  EXPECT_NEAR(t.turn_deg, 70.0, 6.0);
  EXPECT_NEAR(t.turn_length_m, 6.75 * DegToRad(t.turn_deg), 0.5);
  EXPECT_NEAR(t.turn_radius_m, 6.75, 0.5);
  // no lanelet crossed: the counts are zero and the width empty
  const ImportResult none =
      ImportInteraction(ParseLaneletMap(CrossingMap(""), "m.osm"), {Tracks(0.1)});
  EXPECT_EQ(none.left_turns[0].lanes_crossed, 0);
  EXPECT_TRUE(std::isnan(none.left_turns[0].lane_width_m));
  EXPECT_NE(LeftTurnsCsvText(none).find(",0,\n"), std::string::npos) << LeftTurnsCsvText(none);
}

TEST(RealInteractions, LaterOncomingVehicleYieldsAndFarOnesAreNoPairs) {
  const LaneletMap map = ParseLaneletMap(CrossingMap(""), "m.osm");
  const ImportResult later = ImportInteraction(map, {Tracks(3.0)});
  ASSERT_EQ(later.interactions.size(), 1u);
  EXPECT_FALSE(later.interactions[0].preempt);
  const ImportResult far = ImportInteraction(map, {Tracks(15.0)});  // passes P 9 s later
  EXPECT_TRUE(far.interactions.empty());
}

TEST(RealInteractions, RegulatoryElementsSetTheClass) {
  const ImportResult stop =
      ImportInteraction(ParseLaneletMap(CrossingMap("right_of_way"), "m.osm"), {Tracks(0.1)});
  EXPECT_EQ(stop.tracks[0].control, LaneletControl::kStop);
  ASSERT_EQ(stop.interactions.size(), 1u);
  EXPECT_EQ(stop.interactions[0].control, "stop");
  const ImportResult aws =
      ImportInteraction(ParseLaneletMap(CrossingMap("all_way_stop"), "m.osm"), {Tracks(0.1)});
  EXPECT_EQ(aws.interactions[0].control, "all_way_stop");
  EXPECT_TRUE(aws.naturalistic.empty());  // the conflict-point rows are of permissive turns only
  EXPECT_NE(InteractionsCsvText(aws).find(",all_way_stop,"), std::string::npos);
}

}  // namespace
}  // namespace turnlab::datasets
