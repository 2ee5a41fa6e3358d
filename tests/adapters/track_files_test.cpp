#include "monorail/adapters/track_files.hpp"

#include <gtest/gtest.h>

#include "test_files.hpp"

namespace monorail::adapters {
namespace {

const std::string kTrack = std::string(kTrackCsvHeader) +
                           "\n0,39.9,116.3,0\n1,39.90000900,116.3,0\n2,39.90001800,116.3,0\n";

TEST(LoadTrackMap, ReadsTrackAndTagsWithOrWithoutSigma) {
  testing::ScratchDirectory dir;
  const auto track = dir.file("track.csv", kTrack);
  const auto tags = dir.file("tags.csv", "epc,chainage_m\nE28011606000000000000001,1.0\n");
  auto map = loadTrackMap(track, tags);
  ASSERT_TRUE(map) << map.error().message;
  EXPECT_EQ(map.value().tags().size(), 1u);
  EXPECT_EQ(map.value().tags()[0].sigma_m, 0.01);
  const auto with_sigma = dir.file("sigma.csv", "epc,chainage_m,sigma_m\nABCD,1.5,0.03\n");
  auto map_sigma = loadTrackMap(track, with_sigma);
  ASSERT_TRUE(map_sigma) << map_sigma.error().message;
  EXPECT_EQ(map_sigma.value().findTag("ABCD")->sigma_m, 0.03);
}

TEST(LoadTrackMap, NamesFileAndLineOfABadRecord) {
  testing::ScratchDirectory dir;
  const auto track = dir.file("track.csv", kTrack);
  const auto tags = dir.file("tags.csv", "epc,chainage_m\nABCD,1.0\nABCD,1.5\n");
  auto duplicate = loadTrackMap(track, tags);
  ASSERT_FALSE(duplicate);
  EXPECT_EQ(duplicate.error().message, tags + ":3: tag 1 (ABCD): duplicate EPC, first at tag 0");

  const auto not_hex = dir.file("bad.csv", "epc,chainage_m\nTAG-1,1.0\n");
  auto bad_epc = loadTrackMap(track, not_hex);
  ASSERT_FALSE(bad_epc);
  EXPECT_EQ(bad_epc.error().message.rfind(not_hex + ":2: column 1 (epc): expected hexadecimal", 0),
            0u);

  const auto backwards = dir.file(
      "back.csv", std::string(kTrackCsvHeader) + "\n0,39.9,116.3,0\n# note\n0,39.9,116.3,0\n");
  auto bad_track = loadTrackMap(backwards, tags);
  ASSERT_FALSE(bad_track);
  EXPECT_EQ(bad_track.error().message.rfind(backwards + ":4: vertex 1: chainage 0", 0), 0u);

  const auto nan = dir.file("nan.csv", std::string(kTrackCsvHeader) + "\n0,nan,116.3,0\n");
  auto bad_number = loadTrackMap(nan, tags);
  ASSERT_FALSE(bad_number);
  EXPECT_EQ(bad_number.error().message,
            nan + ":2: column 2 (lat_deg): expected a finite number, got 'nan'");
}

TEST(LoadTrackMap, RefusesAWrongHeaderAndAnEmptyFile) {
  testing::ScratchDirectory dir;
  const auto track = dir.file("track.csv", "chainage,lat,lon,h\n0,39.9,116.3,0\n");
  const auto tags = dir.file("tags.csv", "epc,chainage_m\n");
  auto wrong = loadTrackMap(track, tags);
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().message,
            track + ":1: expected the header '" + kTrackCsvHeader + "', got 'chainage,lat,lon,h'");
  const auto empty = dir.file("empty.csv", "# nothing surveyed\n");
  auto nothing = loadTrackMap(empty, tags);
  ASSERT_FALSE(nothing);
  EXPECT_EQ(nothing.error().message,
            empty + ": empty file; expected the header '" + kTrackCsvHeader + "'");
}

}  // namespace
}  // namespace monorail::adapters
