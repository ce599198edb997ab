#include "datasets/lanelet_map.h"

#include <gtest/gtest.h>

#include <string>

namespace turnlab::datasets {
namespace {

std::string Node(int id, double x, double y) {
  return "  <node id=\"" + std::to_string(id) + "\"><tag k=\"local_x\" v=\"" + std::to_string(x) +
         "\"/><tag k=\"local_y\" v=\"" + std::to_string(y) + "\"/></node>\n";
}

// A straight lanelet northwards, bounds stored against each other, a stop line and two
// regulatory elements.
std::string SmallMap() {
  return "<?xml version=\"1.0\"?>\n<osm version=\"0.6\">\n" + Node(1, -2, 0) + Node(2, -2, 10) +
         Node(3, 2, 0) + Node(4, 2, 10) + Node(5, -2, 8) + Node(6, 2, 8) +
         "  <way id=\"10\"><nd ref=\"1\"/><nd ref=\"2\"/></way>\n"
         "  <way id=\"11\"><nd ref=\"4\"/><nd ref=\"3\"/></way>\n"
         "  <way id=\"12\"><nd ref=\"5\"/><nd ref=\"6\"/><tag k=\"type\" v=\"stop_line\"/></way>\n"
         "  <relation id=\"30\"><member type=\"way\" ref=\"10\" role=\"left\"/>"
         "<member type=\"way\" ref=\"11\" role=\"right\"/>"
         "<member type=\"relation\" ref=\"50\" role=\"regulatory_element\"/>"
         "<tag k=\"type\" v=\"lanelet\"/><tag k=\"turn_direction\" v=\"straight\"/></relation>\n"
         "  <relation id=\"50\"><member type=\"relation\" ref=\"30\" role=\"yield\"/>"
         "<member type=\"way\" ref=\"12\" role=\"ref_line\"/>"
         "<tag k=\"type\" v=\"regulatory_element\"/><tag k=\"subtype\" v=\"right_of_way\"/>"
         "</relation>\n</osm>\n";
}

// `text` with the first `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

std::string Error(const std::string& text) {
  try {
    ParseLaneletMap(text, "m.osm");
  } catch (const MapError& e) {
    return e.what();
  }
  return "no error";
}

TEST(LaneletMap, ReadsBoundsCentrelineTagsAndRegulatoryElements) {
  const LaneletMap map = ParseLaneletMap(SmallMap(), "m.osm");
  ASSERT_EQ(map.lanelets.size(), 1u);
  const Lanelet& ll = map.lanelets[0];
  EXPECT_EQ(ll.turn_direction, "straight");
  // the right bound was stored north to south; it is turned to the left bound's direction
  EXPECT_DOUBLE_EQ(ll.right.front().y, 0.0);
  EXPECT_DOUBLE_EQ(ll.right.back().y, 10.0);
  ASSERT_EQ(ll.centreline.size(), 20u);
  EXPECT_NEAR(ll.centreline.front().x, 0.0, 1e-9);
  EXPECT_NEAR(ll.centreline.back().y, 10.0, 1e-9);
  EXPECT_TRUE(InsideLanelet(ll, {0.5, 5.0}));
  EXPECT_FALSE(InsideLanelet(ll, {2.5, 5.0}));
  ASSERT_EQ(map.stop_lines.size(), 1u);
  EXPECT_EQ(map.stop_lines[0].id, 12);
  ASSERT_EQ(map.regulatory_elements.size(), 1u);
  EXPECT_EQ(map.regulatory_elements[0].ref_lines, std::vector<long long>{12});
  EXPECT_EQ(ControlOf(map, 30), LaneletControl::kStop);
  EXPECT_EQ(ControlOf(map, 31), LaneletControl::kPriority);
}

TEST(LaneletMap, BoundsDrivenLeftOfTheirDirectionAreReversed) {
  // left bound on the east side: the lanelet runs southwards
  const std::string text =
      Replaced(Replaced(SmallMap(), "ref=\"10\" role=\"left\"", "ref=\"10\" role=\"right\""),
               "ref=\"11\" role=\"right\"", "ref=\"11\" role=\"left\"");
  const LaneletMap map = ParseLaneletMap(text, "m.osm");
  EXPECT_GT(map.lanelets[0].centreline.front().y, map.lanelets[0].centreline.back().y);
}

TEST(LaneletMap, ProjectionIsInteractionsUtmFrame) {
  EXPECT_NEAR(ProjectLatLon(0.0, 0.0).x, 0.0, 1e-6);
  EXPECT_NEAR(ProjectLatLon(0.0, 0.0).y, 0.0, 1e-6);
  EXPECT_NEAR(ProjectLatLon(0.0, 0.009).y, 0.0, 1e-6);  // the equator maps to y = 0
  // 0.009 deg at 3 deg from the central meridian: the UTM scale 0.9996 (1 + 0.05236^2 / 2)
  EXPECT_NEAR(ProjectLatLon(0.0, 0.009).x, 0.009 * 111319.49 * 1.000970, 0.05);
  EXPECT_NEAR(ProjectLatLon(0.009, 0.0).y, 0.009 * 110574.3 * 1.000970, 0.5);
}

TEST(LaneletMap, MalformedFilesNameLineAndColumn) {
  EXPECT_EQ(Error("<osm>\n  <node id=\"1\">\n</osm>\n"),
            "m.osm:3:3: malformed XML: Start-end tags mismatch");
  EXPECT_EQ(Error("<map/>"), "m.osm:1:1: expected an <osm> root element");
  EXPECT_EQ(Error("<osm>\n<node id=\"1\" lat=\"x\" lon=\"0\"/>\n</osm>"),
            "m.osm:2:1: node 1: lat \"x\" is not a finite number");
  EXPECT_EQ(Error("<osm>\n<node id=\"1\"/>\n</osm>"),
            "m.osm:2:1: node 1: expected lat and lon attributes (or local_x and local_y tags)");
  std::string text = Replaced(SmallMap(), "<nd ref=\"2\"/>", "<nd ref=\"9\"/>");
  EXPECT_NE(Error(text).find("m.osm:9:29: way 10: unknown node 9"), std::string::npos)
      << Error(text);
  text = Replaced(SmallMap(), "<member type=\"way\" ref=\"11\" role=\"right\"/>", "");
  EXPECT_NE(Error(text).find(": lanelet 30: expected one left and one right bound, got 1 and 0"),
            std::string::npos)
      << Error(text);
  text = Replaced(SmallMap(), "ref=\"30\" role=\"yield\"", "ref=\"31\" role=\"yield\"");
  EXPECT_NE(Error(text).find(": member yield: unknown relation 31"), std::string::npos)
      << Error(text);
  EXPECT_THROW(LoadLaneletMap("/nonexistent/map.osm"), MapError);
}

}  // namespace
}  // namespace turnlab::datasets
