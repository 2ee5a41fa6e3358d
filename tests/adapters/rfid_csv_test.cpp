// RFID read files: good reads parse, and every bad line stops the read with file, line and what.
#include "monorail/adapters/rfid_csv.hpp"

#include <gtest/gtest.h>

#include "test_files.hpp"

namespace monorail::adapters {
namespace {

const std::string kHeader = std::string(kRfidCsvHeader) + "\n";

TEST(RfidCsv, ReadsTheSimulatorsFormat) {
  testing::ScratchDirectory dir;
  const auto path = dir.file("rfid.csv", kHeader +
                                             "# a comment\n"
                                             "36.4,1,E28011606000000000000001,1,-49.09\n"
                                             "36.425,1,E28011606000000000000001,2,-50.5\n");
  auto reader = RfidCsvReader::open(path);
  ASSERT_TRUE(reader) << reader.error().message;
  auto first = reader.value().next();
  ASSERT_TRUE(first && first.value());
  EXPECT_EQ(first.value()->t_ns, 36'400'000'000);
  EXPECT_EQ(first.value()->epc, "E28011606000000000000001");
  EXPECT_EQ(first.value()->reader_id, 1);
  EXPECT_DOUBLE_EQ(first.value()->rssi_dbm, -49.09);
  auto second = reader.value().next();
  ASSERT_TRUE(second && second.value());
  EXPECT_EQ(second.value()->antenna, 2);
  auto end = reader.value().next();
  ASSERT_TRUE(end);
  EXPECT_FALSE(end.value());
}

TEST(RfidCsv, RejectsEachBadLineWithFileLineAndWhat) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nan,1,E28011606000000000000001,1,-49", ":2: column 1 (t): expected a finite number"},
      {"1,1,E28011606000000000000001,1,garbage", ":2: column 5 (rssi_dbm)"},
      {"1,1,E2801160600000000000000Z,1,-49", ":2: column 3 (epc)"},
      {"1,1.5,E28011606000000000000001,1,-49", ":2: column 2 (reader_id): expected a whole"},
      {"1,1,E28011606000000000000001", ":2: expected 5 comma-separated fields"},
      {"2,1,E28011606000000000000001,1,-49\n1,1,E28011606000000000000001,1,-49",
       ":3: column 1 (t): time goes backwards"},
  };
  for (const auto& [body, expected] : cases) {
    testing::ScratchDirectory dir;
    const auto path = dir.file("rfid.csv", kHeader + body + "\n");
    auto reader = RfidCsvReader::open(path);
    ASSERT_TRUE(reader);
    navigation::Result<std::optional<navigation::RfidRead>> read = reader.value().next();
    while (read && read.value()) read = reader.value().next();
    ASSERT_FALSE(read) << body;
    EXPECT_NE(read.error().message.find(path + expected), std::string::npos)
        << read.error().message;
  }
}

TEST(RfidCsv, RejectsAWrongHeaderAndAnEmptyFile) {
  testing::ScratchDirectory dir;
  auto wrong = RfidCsvReader::open(dir.file("a.csv", "t,epc\n"));
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find(":1: expected the header"), std::string::npos);
  auto empty = RfidCsvReader::open(dir.file("b.csv", ""));
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("empty file"), std::string::npos);
}

}  // namespace
}  // namespace monorail::adapters
