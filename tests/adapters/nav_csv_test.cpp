#include "monorail/adapters/nav_csv.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "test_files.hpp"

namespace monorail::adapters {
namespace {

TEST(NavCsv, EarthRowsRoundTripBitForBit) {
  testing::ScratchDirectory dir;
  const auto path = dir.path("nav.csv");
  navigation::EarthNavState state;
  state.t_ns = 150'040'000'000;
  state.q_nb = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
  state.v_n = {2.000000001, -1e-7, 3e-9};
  state.position = {0.6969457863, 2.0303757, 50.25};
  auto writer = NavCsvWriter::createEarth(path);
  ASSERT_TRUE(writer);
  writer.value().write(state);
  ASSERT_TRUE(writer.value().close());

  std::ifstream file(path);
  std::string header;
  std::getline(file, header);
  EXPECT_EQ(header, kEarthNavCsvHeader);

  auto reader = NavCsvReader::open(path);
  ASSERT_TRUE(reader) << reader.error().message;
  EXPECT_EQ(reader.value().frame(), NavCsvReader::Frame::kEarth);
  auto row = reader.value().next();
  ASSERT_TRUE(row && row.value());
  EXPECT_EQ(row.value()->t_ns, state.t_ns);
  EXPECT_EQ(row.value()->q_nb.coeffs(), state.q_nb.coeffs());
  EXPECT_EQ(row.value()->velocity, state.v_n);
  EXPECT_EQ(row.value()->position.x(), state.position.lat_rad * 180.0 / std::numbers::pi);
  EXPECT_EQ(row.value()->position.z(), state.position.h_m);
}

TEST(NavCsvReader, ReadsTheSimulatorsTruthAsAnEarthFile) {
  testing::ScratchDirectory dir;
  const auto path = dir.file("truth.csv", std::string(kTruthCsvHeader) +
                                              "\n1.5,12.5,2,1,0,0,0,39.9,116.3,-1.4,2,0.1,0.01\n");
  auto reader = NavCsvReader::open(path);
  ASSERT_TRUE(reader);
  EXPECT_EQ(reader.value().frame(), NavCsvReader::Frame::kEarth);
  auto row = reader.value().next();
  ASSERT_TRUE(row && row.value());
  EXPECT_EQ(row.value()->t_ns, 1'500'000'000);
  EXPECT_EQ(row.value()->velocity, Eigen::Vector3d(2.0, 0.1, 0.01));
  EXPECT_EQ(row.value()->position, Eigen::Vector3d(39.9, 116.3, -1.4));
}

TEST(NavCsvReader, RejectsUnknownHeadersAndBadRows) {
  testing::ScratchDirectory dir;
  const auto unknown = dir.file("unknown.csv", "a,b,c\n");
  auto reader = NavCsvReader::open(unknown);
  ASSERT_FALSE(reader);
  EXPECT_NE(reader.error().message.find(unknown + ":1: expected the header"), std::string::npos);

  const auto bad =
      dir.file("bad.csv", std::string(kInertialNavCsvHeader) + "\n1,1,0,0,0,0,0,0,0,0,x\n");
  auto bad_reader = NavCsvReader::open(bad);
  ASSERT_TRUE(bad_reader);
  auto row = bad_reader.value().next();
  ASSERT_FALSE(row);
  EXPECT_EQ(row.error().message, bad + ":2: column 11: expected a finite number, got 'x'");
}

}  // namespace
}  // namespace monorail::adapters
