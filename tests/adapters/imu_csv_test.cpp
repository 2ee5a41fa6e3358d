#include "monorail/adapters/imu_csv.hpp"

#include <gtest/gtest.h>

#include "test_files.hpp"

namespace monorail::adapters {
namespace {

const std::string kHeader = std::string(kImuCsvHeader) + "\n";

TEST(ImuCsvReader, ReadsSamplesSkippingCommentsAndCarriageReturns) {
  testing::ScratchDirectory dir;
  const auto path = dir.file("imu.csv", "# made by hand\n" + kHeader +
                                            "0.01,1e-6,2e-6,3e-6,0.001,0.002,0.098\r\n"
                                            "\n# pause\n"
                                            "0.02, 1e-6 ,2e-6,3e-6,0.001,0.002,0.098");
  auto reader = ImuCsvReader::open(path);
  ASSERT_TRUE(reader) << reader.error().message;
  auto first = reader.value().next();
  ASSERT_TRUE(first && first.value());
  EXPECT_EQ(first.value()->t_ns, 10'000'000);
  EXPECT_EQ(first.value()->dtheta_b, Eigen::Vector3d(1e-6, 2e-6, 3e-6));
  EXPECT_EQ(first.value()->dv_b, Eigen::Vector3d(0.001, 0.002, 0.098));
  auto second = reader.value().next();
  ASSERT_TRUE(second && second.value());  // the last line has no newline
  EXPECT_EQ(second.value()->t_ns, 20'000'000);
  EXPECT_EQ(reader.value().where(), path + ":6");
  auto end = reader.value().next();
  ASSERT_TRUE(end);
  EXPECT_FALSE(end.value());
}

struct BadRecord {
  const char* line;
  const char* expected_message;
};

void PrintTo(const BadRecord& record, std::ostream* out) {
  *out << record.line;
}

class ImuCsvBadRecord : public ::testing::TestWithParam<BadRecord> {};

TEST_P(ImuCsvBadRecord, NamesFileLineAndWhatWasExpected) {
  testing::ScratchDirectory dir;
  const auto path =
      dir.file("imu.csv", kHeader + "0.01,0,0,0,0,0,0.098\n" + GetParam().line + "\n");
  auto reader = ImuCsvReader::open(path);
  ASSERT_TRUE(reader);
  ASSERT_TRUE(reader.value().next());
  auto bad = reader.value().next();
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, path + ":3: " + GetParam().expected_message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ImuCsvBadRecord,
    ::testing::Values(
        BadRecord{"0.02,0,0,abc,0,0,0.098",
                  "column 4 (dtheta_z): expected a finite number, got 'abc'"},
        BadRecord{"0.02,0,0,0,0,0", "expected 7 comma-separated fields, got 6"},
        BadRecord{"0.02,0,0,0,0,0,0.098,7", "expected 7 comma-separated fields, got 8"},
        BadRecord{"0.02,nan,0,0,0,0,0.098",
                  "column 2 (dtheta_x): expected a finite number, got 'nan'"},
        BadRecord{"0.02,0,0,0,inf,0,0.098", "column 5 (dv_x): expected a finite number, got 'inf'"},
        BadRecord{"0.02,0,0,0,0,,0.098", "column 6 (dv_y): expected a finite number, got ''"},
        BadRecord{"1e300,0,0,0,0,0,0.098",
                  "column 1 (t): expected a time within +-9.2e9 s, got 1e+300"},
        BadRecord{"\x01\xff\xfe", "expected 7 comma-separated fields, got 1"}));

TEST(ImuCsvReader, RejectsAWrongHeaderAndAnEmptyFile) {
  testing::ScratchDirectory dir;
  const auto wrong = dir.file("wrong.csv", "t,gx,gy,gz,ax,ay,az\n");
  auto reader = ImuCsvReader::open(wrong);
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.error().message,
            wrong + ":1: expected the header '" + kImuCsvHeader + "', got 't,gx,gy,gz,ax,ay,az'");
  const auto empty = dir.file("empty.csv", "# nothing\n");
  auto empty_reader = ImuCsvReader::open(empty);
  ASSERT_FALSE(empty_reader);
  EXPECT_NE(empty_reader.error().message.find("empty file"), std::string::npos);
}

TEST(ImuCsvReader, ReportsAFileThatCannotBeOpened) {
  auto reader = ImuCsvReader::open("/nonexistent/imu.csv");
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.error().message,
            "/nonexistent/imu.csv: cannot open for reading: No such file or directory");
}

TEST(ImuCsv, WriterAndReaderRoundTripBitForBit) {
  testing::ScratchDirectory dir;
  const auto path = dir.path("imu.csv");
  auto writer = ImuCsvWriter::create(path);
  ASSERT_TRUE(writer);
  const navigation::ImuSample sample{
      123'456'789, {1.0 / 3.0, -2e-9, 7.123456789012345e-5}, {0.1, 1e-300, -9.80665 / 100.0}};
  writer.value().write(sample);
  ASSERT_TRUE(writer.value().close());
  auto reader = ImuCsvReader::open(path);
  ASSERT_TRUE(reader);
  auto back = reader.value().next();
  ASSERT_TRUE(back && back.value());
  EXPECT_EQ(back.value()->t_ns, sample.t_ns);
  EXPECT_EQ(back.value()->dtheta_b, sample.dtheta_b);
  EXPECT_EQ(back.value()->dv_b, sample.dv_b);
}

TEST(ImuCsvWriter, ReportsAnUnwritablePath) {
  auto writer = ImuCsvWriter::create("/nonexistent/imu.csv");
  ASSERT_FALSE(writer);
  EXPECT_NE(writer.error().message.find("cannot open for writing"), std::string::npos);
}

}  // namespace
}  // namespace monorail::adapters
