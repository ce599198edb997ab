// Lanelet2 maps (.osm, OSM XML) as the INTERACTION dataset ships them (docs/real-data.md):
// nodes (lat/lon, or local_x/local_y tags), ways (polylines with type/subtype tags), relations of
// type lanelet (a left and a right bound way; an optional turn_direction tag; regulatory_element
// members) and of type regulatory_element (subtype right_of_way with right_of_way and yield
// lanelets, all_way_stop with yield lanelets, both with ref_line stop lines).
//
// Coordinates are the INTERACTION tools' projection: UTM (WGS84) in the zone of lon = 0 (zone
// 31), minus the projection of lat = lon = 0, so that map and tracks share one metric frame (x
// east, y north). A node with local_x and local_y tags uses them instead.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/vec2.h"

namespace turnlab::datasets {

/// Bad map input: "FILE:LINE:COLUMN: what was expected".
class MapError : public InputError {
 public:
  using InputError::InputError;
};

/// A way of the map with its tags.
struct MapLine {
  long long id = 0;
  std::string type;          // tag "type" ("stop_line", "curbstone", ...), empty when untagged
  std::string subtype;       // tag "subtype"
  std::vector<Vec2> points;  // [m]
};

/// One lanelet: its bounds in driving direction and the centreline between them.
struct Lanelet {
  long long id = 0;
  std::vector<Vec2> left;        // [m] left bound, in driving direction
  std::vector<Vec2> right;       // [m] right bound, in driving direction
  std::vector<Vec2> centreline;  // [m] mean of the bounds resampled at equal arc fractions
  std::string turn_direction;    // tag "turn_direction" (left, right, straight) or empty
  std::vector<long long> regulatory_elements;  // relation ids
};

/// A regulatory element (right of way, all-way stop, speed limit, ...).
struct RegulatoryElement {
  long long id = 0;
  std::string subtype;                  // "right_of_way", "all_way_stop", ...
  std::vector<long long> right_of_way;  // lanelet ids with priority
  std::vector<long long> yield;         // lanelet ids that must yield (stop)
  std::vector<long long> ref_lines;     // way ids of its stop lines
};

struct LaneletMap {
  std::vector<Lanelet> lanelets;
  std::vector<MapLine> stop_lines;  // ways of type stop_line
  std::vector<RegulatoryElement> regulatory_elements;
};

/// How a lanelet is controlled by the map's regulatory elements.
enum class LaneletControl { kPriority, kStop, kAllWayStop };

/// The control of lanelet `id`: kAllWayStop when it is a yield lanelet of an all_way_stop
/// element, kStop when it is a yield lanelet of a right_of_way element, else kPriority.
LaneletControl ControlOf(const LaneletMap& map, long long id);

/// Whether `p` lies inside the lanelet's polygon (left bound, then the right bound reversed).
bool InsideLanelet(const Lanelet& lanelet, const Vec2& p);

/// INTERACTION's map projection of (lat, lon) [deg] to metres (see the header comment).
Vec2 ProjectLatLon(double lat_deg, double lon_deg);

/// Parses `text`, the content of file `name` (used in messages). Throws MapError naming the
/// line and column for malformed XML, a missing <osm> root, a node without coordinates or with a
/// non-numeric one, a way referring to an unknown node or with fewer than two nodes, a lanelet
/// without exactly one left and one right bound or referring to an unknown way, and a
/// regulatory element or lanelet member referring to an unknown relation.
LaneletMap ParseLaneletMap(const std::string& text, const std::string& name);

/// ParseLaneletMap of the file `path`; throws MapError when it cannot be read.
LaneletMap LoadLaneletMap(const std::filesystem::path& path);

}  // namespace turnlab::datasets
