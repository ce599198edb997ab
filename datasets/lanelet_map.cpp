#include "datasets/lanelet_map.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>
#include <unordered_map>

#include "common/numbers.h"

namespace turnlab::datasets {
namespace {

// Transverse Mercator of WGS84 by Krueger's series to third order in n (Karney 2011, eqs. 7-11):
// millimetre accuracy within a UTM zone and well beyond.
Vec2 Utm(double lat_deg, double lon_deg, double lon0_deg) {
  constexpr double kA = 6378137.0, kF = 1.0 / 298.257223563, kK0 = 0.9996;
  constexpr double kPi = 3.14159265358979323846;
  const double n = kF / (2.0 - kF);
  const double big_a = kA / (1.0 + n) * (1.0 + n * n / 4.0 + n * n * n * n / 64.0);
  const double alpha[3] = {n / 2.0 - 2.0 * n * n / 3.0 + 5.0 * n * n * n / 16.0,
                           13.0 * n * n / 48.0 - 3.0 * n * n * n / 5.0, 61.0 * n * n * n / 240.0};
  const double e = 2.0 * std::sqrt(n) / (1.0 + n);
  const double phi = lat_deg * kPi / 180.0, lambda = (lon_deg - lon0_deg) * kPi / 180.0;
  const double t = std::sinh(std::atanh(std::sin(phi)) - e * std::atanh(e * std::sin(phi)));
  const double xi = std::atan2(t, std::cos(lambda));
  const double eta = std::atanh(std::sin(lambda) / std::sqrt(1.0 + t * t));
  double x = eta, y = xi;
  for (int j = 1; j <= 3; ++j) {
    x += alpha[j - 1] * std::cos(2.0 * j * xi) * std::sinh(2.0 * j * eta);
    y += alpha[j - 1] * std::sin(2.0 * j * xi) * std::cosh(2.0 * j * eta);
  }
  return {500000.0 + kK0 * big_a * x, kK0 * big_a * y};
}

double PolylineLength(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) s += Distance(p[i - 1], p[i]);
  return s;
}

// The point at arc fraction u in [0, 1] of polyline p (at least two points).
Vec2 AtFraction(const std::vector<Vec2>& p, double u) {
  const double total = PolylineLength(p);
  double target = u * total, s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double seg = Distance(p[i - 1], p[i]);
    if (s + seg >= target && seg > 0.0) return p[i - 1] + (p[i] - p[i - 1]) * ((target - s) / seg);
    s += seg;
  }
  return p.back();
}

// Orients the bounds in driving direction (both the same way, the left one on the left) as
// Lanelet2 does for bounds stored against each other, and returns the centreline.
std::vector<Vec2> OrientAndCentre(std::vector<Vec2>& left, std::vector<Vec2>& right) {
  if (Distance(left.front(), right.front()) + Distance(left.back(), right.back()) >
      Distance(left.front(), right.back()) + Distance(left.back(), right.front())) {
    std::reverse(right.begin(), right.end());
  }
  const Vec2 dir = (left.back() - left.front()) + (right.back() - right.front());
  const Vec2 across = AtFraction(left, 0.5) - AtFraction(right, 0.5);
  if (Cross(dir, across) < 0.0) {
    std::reverse(left.begin(), left.end());
    std::reverse(right.begin(), right.end());
  }
  constexpr int kPoints = 20;
  std::vector<Vec2> centre;
  for (int i = 0; i < kPoints; ++i) {
    const double u = static_cast<double>(i) / (kPoints - 1);
    centre.push_back((AtFraction(left, u) + AtFraction(right, u)) * 0.5);
  }
  return centre;
}

class MapReader {
 public:
  MapReader(const std::string& text, std::string name) : name_(std::move(name)), text_(text) {}

  // Line and column (1-based) of a byte offset of the text.
  std::string Where(std::ptrdiff_t offset) const {
    int line = 1, column = 1;
    for (std::ptrdiff_t i = 0; i < offset && i < static_cast<std::ptrdiff_t>(text_.size()); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return name_ + ":" + std::to_string(line) + ":" + std::to_string(column);
  }

  [[noreturn]] void Fail(const pugi::xml_node& at, const std::string& what) const {
    throw MapError(Where(at.offset_debug() - 1) + ": " + what);  // at its "<"
  }

  static std::string Tag(const pugi::xml_node& element, const char* key) {
    for (const auto& tag : element.children("tag")) {
      if (std::string(tag.attribute("k").value()) == key) return tag.attribute("v").value();
    }
    return "";
  }

  double Coordinate(const pugi::xml_node& node, const char* attribute, bool is_tag) const {
    const std::string text = is_tag ? Tag(node, attribute) : node.attribute(attribute).value();
    double v = 0.0;
    if (ParseNumber(text, v) != NumberParse::kOk) {
      Fail(node, std::string("node ") + node.attribute("id").value() + ": " + attribute + " \"" +
                     text + "\" is not a finite number");
    }
    return v;
  }

  long long Id(const pugi::xml_node& element, const char* attribute) const {
    long long id = 0;
    if (!ParseInteger(element.attribute(attribute).value(), id)) {
      Fail(element, std::string("<") + element.name() + "> " + attribute + " \"" +
                        element.attribute(attribute).value() + "\" is not an integer");
    }
    return id;
  }

  LaneletMap Read() {
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(text_.data(), text_.size());
    if (!parsed) {
      throw MapError(Where(parsed.offset) + ": malformed XML: " + parsed.description());
    }
    const pugi::xml_node osm = doc.child("osm");
    if (!osm) throw MapError(name_ + ":1:1: expected an <osm> root element");
    ReadNodes(osm);
    ReadWays(osm);
    for (const auto& rel : osm.children("relation")) relations_[Id(rel, "id")] = rel;
    LaneletMap map;
    for (const auto& rel : osm.children("relation")) {
      const std::string type = Tag(rel, "type");
      if (type == "lanelet") map.lanelets.push_back(ReadLanelet(rel));
      if (type == "regulatory_element") map.regulatory_elements.push_back(ReadRegulatory(rel));
    }
    for (const auto& [id, line] : ways_) {
      if (line.type == "stop_line") map.stop_lines.push_back(line);
    }
    std::sort(map.stop_lines.begin(), map.stop_lines.end(),
              [](const MapLine& a, const MapLine& b) { return a.id < b.id; });
    return map;
  }

 private:
  void ReadNodes(const pugi::xml_node& osm) {
    for (const auto& node : osm.children("node")) {
      const bool local = !Tag(node, "local_x").empty() && !Tag(node, "local_y").empty();
      Vec2 p;
      if (local) {
        p = {Coordinate(node, "local_x", true), Coordinate(node, "local_y", true)};
      } else {
        if (!node.attribute("lat") || !node.attribute("lon")) {
          Fail(node, std::string("node ") + node.attribute("id").value() +
                         ": expected lat and lon attributes (or local_x and local_y tags)");
        }
        p = ProjectLatLon(Coordinate(node, "lat", false), Coordinate(node, "lon", false));
      }
      nodes_[Id(node, "id")] = p;
    }
  }

  void ReadWays(const pugi::xml_node& osm) {
    for (const auto& way : osm.children("way")) {
      MapLine line;
      line.id = Id(way, "id");
      line.type = Tag(way, "type");
      line.subtype = Tag(way, "subtype");
      for (const auto& nd : way.children("nd")) {
        const auto it = nodes_.find(Id(nd, "ref"));
        if (it == nodes_.end()) {
          Fail(nd,
               "way " + std::to_string(line.id) + ": unknown node " + nd.attribute("ref").value());
        }
        line.points.push_back(it->second);
      }
      if (line.points.size() < 2) {
        Fail(way, "way " + std::to_string(line.id) + ": expected at least two <nd> nodes");
      }
      ways_[line.id] = line;
    }
  }

  Lanelet ReadLanelet(const pugi::xml_node& rel) {
    Lanelet ll;
    ll.id = Id(rel, "id");
    ll.turn_direction = Tag(rel, "turn_direction");
    int lefts = 0, rights = 0;
    for (const auto& m : rel.children("member")) {
      const std::string role = m.attribute("role").value();
      const std::string type = m.attribute("type").value();
      if (role == "left" || role == "right") {
        const auto it = ways_.find(Id(m, "ref"));
        if (type != "way" || it == ways_.end()) {
          Fail(m, "lanelet " + std::to_string(ll.id) + ": " + role + " bound \"" +
                      m.attribute("ref").value() + "\" is not a way of the map");
        }
        (role == "left" ? ll.left : ll.right) = it->second.points;
        ++(role == "left" ? lefts : rights);
      } else if (role == "regulatory_element") {
        ll.regulatory_elements.push_back(RelationRef(m));
      }
    }
    if (lefts != 1 || rights != 1) {
      Fail(rel, "lanelet " + std::to_string(ll.id) +
                    ": expected one left and one right bound, got " + std::to_string(lefts) +
                    " and " + std::to_string(rights));
    }
    ll.centreline = OrientAndCentre(ll.left, ll.right);
    return ll;
  }

  long long RelationRef(const pugi::xml_node& m) const {
    const long long ref = Id(m, "ref");
    if (relations_.count(ref) == 0) {
      Fail(m, std::string("member ") + m.attribute("role").value() + ": unknown relation " +
                  std::to_string(ref));
    }
    return ref;
  }

  RegulatoryElement ReadRegulatory(const pugi::xml_node& rel) const {
    RegulatoryElement re;
    re.id = Id(rel, "id");
    re.subtype = Tag(rel, "subtype");
    for (const auto& m : rel.children("member")) {
      const std::string role = m.attribute("role").value();
      const bool lanelet = std::string(m.attribute("type").value()) == "relation";
      // (a way in a lanelet role, as some published maps have, names no lanelet: skipped)
      if (lanelet && role == "right_of_way") re.right_of_way.push_back(RelationRef(m));
      if (lanelet && role == "yield") re.yield.push_back(RelationRef(m));
      if (role == "ref_line") re.ref_lines.push_back(Id(m, "ref"));
    }
    return re;
  }

  std::string name_;
  const std::string& text_;
  std::unordered_map<long long, Vec2> nodes_;
  std::unordered_map<long long, MapLine> ways_;
  std::unordered_map<long long, pugi::xml_node> relations_;
};

}  // namespace

Vec2 ProjectLatLon(double lat_deg, double lon_deg) {
  constexpr double kZone31CentralMeridian = 3.0;  // [deg]
  return Utm(lat_deg, lon_deg, kZone31CentralMeridian) - Utm(0.0, 0.0, kZone31CentralMeridian);
}

LaneletControl ControlOf(const LaneletMap& map, long long id) {
  LaneletControl control = LaneletControl::kPriority;
  for (const auto& re : map.regulatory_elements) {
    if (std::find(re.yield.begin(), re.yield.end(), id) == re.yield.end()) continue;
    if (re.subtype == "all_way_stop") return LaneletControl::kAllWayStop;
    if (re.subtype == "right_of_way") control = LaneletControl::kStop;
  }
  return control;
}

bool InsideLanelet(const Lanelet& lanelet, const Vec2& p) {
  std::vector<Vec2> polygon = lanelet.left;
  polygon.insert(polygon.end(), lanelet.right.rbegin(), lanelet.right.rend());
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

LaneletMap ParseLaneletMap(const std::string& text, const std::string& name) {
  return MapReader(text, name).Read();
}

LaneletMap LoadLaneletMap(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path.string() + ": cannot open the file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseLaneletMap(text.str(), path.string());
}

}  // namespace turnlab::datasets
