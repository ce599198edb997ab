// Recorded vehicle tracks in the INTERACTION dataset's format (docs/real-data.md): a CSV file
// with the header columns track_id, frame_id, timestamp_ms, agent_type, x, y, vx, vy, psi_rad,
// length, width (any order; further columns, as SinD/inD-style exports carry, are ignored), one
// row per track and frame, 10 Hz, metres and m/s in the map frame (x east, y north), psi_rad the
// heading counter-clockwise from +x.
//
// The file follows the rules of the dataset's own reader: rows are grouped by track (each
// track's rows contiguous, so a track id never comes back once another began), frames strictly
// increase within a track, and track and frame ids count from 1.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/vec2.h"
#include "datasets/naturalistic_data.h"

namespace turnlab::datasets {

/// One row of a track.
struct TrackSample {
  int frame = 0;
  long long timestamp_ms = 0;  // [ms]
  Vec2 position;               // [m] centre of the vehicle
  Vec2 velocity;               // [m/s]
  double psi = 0.0;            // [rad] heading
};

/// One recorded agent.
struct RecordedTrack {
  int id = 0;
  std::string agent_type;            // "car", "truck", ...
  double length = 0.0;               // [m]
  double width = 0.0;                // [m]
  std::vector<TrackSample> samples;  // by frame
};

/// Reads the tracks of `text`, the content of the file `name` (used in messages). Throws
/// CsvError "NAME:LINE:COLUMN: what was expected" (columns 1-based characters) for an empty
/// text, a missing header column, a row with a different number of fields, an empty or
/// non-numeric field, a non-finite number, an id below 1, a track id that comes back after
/// another track began (the file is not sorted by track_id), a frame not above the previous
/// frame of its track, or a length or width not above 0.
std::vector<RecordedTrack> ParseInteractionTracks(const std::string& text, const std::string& name);

/// ParseInteractionTracks of the file `path`; throws CsvError when it cannot be read.
std::vector<RecordedTrack> LoadInteractionTracks(const std::filesystem::path& path);

}  // namespace turnlab::datasets
