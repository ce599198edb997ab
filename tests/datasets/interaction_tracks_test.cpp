#include "datasets/interaction_tracks.h"

#include <gtest/gtest.h>

#include <string>

namespace turnlab::datasets {
namespace {

const char* kHeader = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";

std::string Error(const std::string& text) {
  try {
    ParseInteractionTracks(text, "t.csv");
  } catch (const CsvError& e) {
    return e.what();
  }
  return "no error";
}

TEST(InteractionTracks, ReadsTracksInFileOrder) {
  const std::string text = std::string(kHeader) +
                           "1,1,100,car,10.0,20.0,1.0,0.0,0.0,4.5,1.8\n"
                           "1,2,200,car,10.1,20.0,1.0,0.0,0.0,4.5,1.8\r\n"
                           "2,2,200,truck,-5,3,0,-2,-1.5708,9.0,2.5\n";
  const auto tracks = ParseInteractionTracks(text, "t.csv");
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  ASSERT_EQ(tracks[0].samples.size(), 2u);
  EXPECT_EQ(tracks[0].samples[1].frame, 2);
  EXPECT_EQ(tracks[0].samples[1].timestamp_ms, 200);
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].position.x, 10.1);
  EXPECT_EQ(tracks[1].agent_type, "truck");
  EXPECT_DOUBLE_EQ(tracks[1].length, 9.0);
  EXPECT_DOUBLE_EQ(tracks[1].samples[0].velocity.y, -2.0);
  EXPECT_DOUBLE_EQ(tracks[1].samples[0].psi, -1.5708);
}

TEST(InteractionTracks, ColumnsAreFoundByNameAndExtraColumnsIgnored) {
  const std::string text =
      "frame_id,track_id,extra,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n"
      "7,3,zz,700,car,1,2,3,4,0.5,4,2\n";
  const auto tracks = ParseInteractionTracks(text, "t.csv");
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].id, 3);
  EXPECT_EQ(tracks[0].samples[0].frame, 7);
  EXPECT_DOUBLE_EQ(tracks[0].samples[0].velocity.y, 4.0);
}

TEST(InteractionTracks, UnsortedFileNamesLineColumnAndFirstLine) {
  const std::string text = std::string(kHeader) +
                           "1,1,100,car,0,0,0,0,0,4,2\n"
                           "2,1,100,car,0,0,0,0,0,4,2\n"
                           "1,2,200,car,0,0,0,0,0,4,2\n";
  EXPECT_EQ(Error(text),
            "t.csv:4:1: track 1 already began at line 2: the file is not sorted by track_id and "
            "then frame_id");
}

TEST(InteractionTracks, BadFieldsNameLineAndColumn) {
  EXPECT_EQ(Error(std::string(kHeader) + "1,1,100,car,0,abc,0,0,0,4,2\n"),
            "t.csv:2:15: column \"y\": \"abc\" is not a number");
  EXPECT_EQ(Error(std::string(kHeader) + "1,1,100,car,0,0,0,0,nan,4,2\n"),
            "t.csv:2:21: column \"psi_rad\": \"nan\" is not a finite number");
  EXPECT_EQ(Error(std::string(kHeader) + "0,1,100,car,0,0,0,0,0,4,2\n"),
            "t.csv:2:1: column \"track_id\": \"0\" is not an integer of at least 1");
  EXPECT_EQ(Error(std::string(kHeader) + "1,1,100,car,0,0,0,0,0,4\n"),
            "t.csv:2:1: 10 fields, expected 11 as in the header");
  EXPECT_EQ(Error(std::string(kHeader) + "1,1,100,car,0,0,0,0,0,-4,2\n"),
            "t.csv:2:23: column \"length\": expected > 0");
  EXPECT_EQ(Error(std::string(kHeader) + "1,2,100,car,0,0,0,0,0,4,2\n1,2,200,car,0,0,0,0,0,4,2\n"),
            "t.csv:3:3: frame 2 of track 1 follows frame 2: frames must increase within a track");
}

TEST(InteractionTracks, MissingHeaderColumnAndEmptyFile) {
  EXPECT_EQ(Error("track_id,frame_id\n1,1\n").substr(0, 32), "t.csv:1:1: no column \"timestamp_");
  EXPECT_EQ(Error(""), "t.csv:1:1: empty file, expected a header of column names");
  EXPECT_THROW(LoadInteractionTracks("/nonexistent/tracks.csv"), CsvError);
}

}  // namespace
}  // namespace turnlab::datasets
