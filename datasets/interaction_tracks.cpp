#include "datasets/interaction_tracks.h"

#include <array>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "common/numbers.h"

namespace turnlab::datasets {
namespace {

constexpr std::array<const char*, 11> kColumns = {
    "track_id", "frame_id", "timestamp_ms", "agent_type", "x",    "y",
    "vx",       "vy",       "psi_rad",      "length",     "width"};

struct Field {
  std::string_view text;
  int column = 1;  // 1-based character column of its first character
};

std::vector<Field> SplitFields(std::string_view line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    fields.push_back({line.substr(start, end - start), static_cast<int>(start) + 1});
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// Reads the rows of one file, each field addressed by its header column.
class TrackRows {
 public:
  TrackRows(const std::string& text, std::string name) : name_(std::move(name)), text_(text) {}

  [[noreturn]] void Fail(int line, int column, const std::string& what) const {
    throw CsvError(name_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what);
  }

  // Finds the header's columns; throws naming the first missing one.
  void ReadHeader(std::string_view header) {
    const std::vector<Field> fields = SplitFields(header);
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      index_[c] = -1;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].text == kColumns[c]) index_[c] = static_cast<int>(i);
      }
      if (index_[c] < 0) {
        std::string expected;
        for (const char* k : kColumns) expected += (expected.empty() ? "" : ",") + std::string(k);
        Fail(1, 1,
             std::string("no column \"") + kColumns[c] + "\" (expected a header with " + expected +
                 ")");
      }
    }
    header_fields_ = fields.size();
  }

  double Number(const std::vector<Field>& row, int line, std::size_t c) const {
    const Field& f = row[index_[c]];
    double v = 0.0;
    const NumberParse p = ParseNumber(f.text, v);
    if (p == NumberParse::kNotANumber) {
      Fail(line, f.column,
           std::string("column \"") + kColumns[c] + "\": \"" + std::string(f.text) +
               "\" is not a number");
    }
    if (p == NumberParse::kNonFinite) {
      Fail(line, f.column,
           std::string("column \"") + kColumns[c] + "\": \"" + std::string(f.text) +
               "\" is not a finite number");
    }
    return v;
  }

  long long Id(const std::vector<Field>& row, int line, std::size_t c, long long min) const {
    const Field& f = row[index_[c]];
    long long v = 0;
    if (!ParseInteger(f.text, v) || v < min) {
      Fail(line, f.column,
           std::string("column \"") + kColumns[c] + "\": \"" + std::string(f.text) +
               "\" is not an integer of at least " + std::to_string(min));
    }
    return v;
  }

  std::vector<RecordedTrack> Read() {
    std::vector<RecordedTrack> tracks;
    std::unordered_map<long long, int> first_line;  // track id -> line where it began
    std::istringstream in(text_);
    std::string line_text;
    int line = 0;
    while (std::getline(in, line_text)) {
      ++line;
      if (!line_text.empty() && line_text.back() == '\r') line_text.pop_back();
      if (line == 1) {
        if (line_text.empty()) Fail(1, 1, "empty file, expected a header of column names");
        ReadHeader(line_text);
        continue;
      }
      if (line_text.empty()) continue;
      const std::vector<Field> row = SplitFields(line_text);
      if (row.size() != header_fields_) {
        Fail(line, 1,
             std::to_string(row.size()) + " fields, expected " + std::to_string(header_fields_) +
                 " as in the header");
      }
      const long long id = Id(row, line, 0, 1);
      const long long frame = Id(row, line, 1, 1);
      if (tracks.empty() || tracks.back().id != id) {
        const auto [it, added] = first_line.emplace(id, line);
        if (!added) {
          Fail(line, row[index_[0]].column,
               "track " + std::to_string(id) + " already began at line " +
                   std::to_string(it->second) +
                   ": the file is not sorted by track_id and then frame_id");
        }
        RecordedTrack t;
        t.id = static_cast<int>(id);
        t.agent_type = std::string(row[index_[3]].text);
        t.length = Number(row, line, 9);
        t.width = Number(row, line, 10);
        if (t.length <= 0.0) Fail(line, row[index_[9]].column, "column \"length\": expected > 0");
        if (t.width <= 0.0) Fail(line, row[index_[10]].column, "column \"width\": expected > 0");
        tracks.push_back(std::move(t));
      } else if (frame <= tracks.back().samples.back().frame) {
        Fail(line, row[index_[1]].column,
             "frame " + std::to_string(frame) + " of track " + std::to_string(id) +
                 " follows frame " + std::to_string(tracks.back().samples.back().frame) +
                 ": frames must increase within a track");
      }
      TrackSample s;
      s.frame = static_cast<int>(frame);
      s.timestamp_ms = Id(row, line, 2, 0);
      s.position = {Number(row, line, 4), Number(row, line, 5)};
      s.velocity = {Number(row, line, 6), Number(row, line, 7)};
      s.psi = Number(row, line, 8);
      tracks.back().samples.push_back(s);
    }
    if (line == 0) Fail(1, 1, "empty file, expected a header of column names");
    return tracks;
  }

 private:
  std::string name_;
  const std::string& text_;
  std::array<int, kColumns.size()> index_{};
  std::size_t header_fields_ = 0;
};

}  // namespace

std::vector<RecordedTrack> ParseInteractionTracks(const std::string& text,
                                                  const std::string& name) {
  return TrackRows(text, name).Read();
}

std::vector<RecordedTrack> LoadInteractionTracks(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path.string() + ": cannot open the file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseInteractionTracks(text.str(), path.string());
}

}  // namespace turnlab::datasets
