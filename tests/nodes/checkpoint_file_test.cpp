// A service's checkpoint file (service::CheckpointFile): what its writer thread keeps reads back
// whole; a file that is missing gives nothing; one from before the host's boot, too large,
// cut or not a checkpoint is refused naming the file and why; a write that cannot be made is
// reported, and the file keeps the last whole checkpoint.
#include "../../services/common/checkpoint_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace monorail::service {
namespace {

namespace fs = std::filesystem;

/// A folder of this test's own, removed after it.
class CheckpointFileTest : public ::testing::Test {
 protected:
  CheckpointFileTest()
      : folder_(fs::temp_directory_path() /
                ("checkpoint-file-" +
                 std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()))) {
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  ~CheckpointFileTest() override { fs::remove_all(folder_); }

  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  static nodes::Checkpoint checkpointAt(std::uint64_t sequence) {
    nodes::Checkpoint c;
    c.kind = nodes::CheckpointKind::kFusion;
    c.crane_id = "crane-3";
    c.fingerprint = 0x5eed;
    c.run_id = 7;
    c.sequence = sequence;
    c.t_ns = static_cast<std::int64_t>(sequence) * 10'000'000;
    c.state = {1, 2, 3, static_cast<std::uint8_t>(sequence)};
    return c;
  }

  static void writeBytes(const std::string& file, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }

  /// The file's checkpoint, expected to be there.
  static nodes::Checkpoint loaded(const CheckpointFile& file) {
    auto checkpoint = file.load();
    EXPECT_TRUE(checkpoint) << checkpoint.error().message;
    EXPECT_TRUE(checkpoint.value().has_value());
    return checkpoint.value().value_or(nodes::Checkpoint{});
  }

  /// Why the file was refused, expected to be.
  static std::string refusal(const CheckpointFile& file) {
    auto checkpoint = file.load();
    EXPECT_FALSE(checkpoint);
    return checkpoint ? "" : checkpoint.error().message;
  }

  fs::path folder_;
};

TEST_F(CheckpointFileTest, AMissingFileGivesNothingToTakeUp) {
  const CheckpointFile file(path("sins.ckpt"));
  auto checkpoint = file.load();
  ASSERT_TRUE(checkpoint) << checkpoint.error().message;
  EXPECT_FALSE(checkpoint.value().has_value());
}

TEST_F(CheckpointFileTest, TheLastCheckpointKeptReadsBackWholeAndNoTemporaryFileIsLeft) {
  {
    CheckpointFile file(path("fusion.ckpt"));
    file.keep(nodes::encodeCheckpoint(checkpointAt(100)));
    file.keep(nodes::encodeCheckpoint(checkpointAt(200)));
  }  // the destructor writes what still waits
  const CheckpointFile file(path("fusion.ckpt"));
  const nodes::Checkpoint c = loaded(file);
  EXPECT_EQ(c.sequence, 200u);
  EXPECT_EQ(c.crane_id, "crane-3");
  EXPECT_EQ(c.state, checkpointAt(200).state);
  EXPECT_EQ(file.lastError(), "");
  EXPECT_FALSE(fs::exists(path("fusion.ckpt.new")));
}

TEST_F(CheckpointFileTest, AFileWrittenBeforeTheHostStartedIsRefusedAsOfAnotherSensorClock) {
  writeBytes(path("sins.ckpt"), nodes::encodeCheckpoint(checkpointAt(100)));
  const timespec long_ago[2] = {{1'000'000, 0}, {1'000'000, 0}};  // 1970: before any boot
  ASSERT_EQ(::utimensat(AT_FDCWD, path("sins.ckpt").c_str(), long_ago, 0), 0);
  const CheckpointFile file(path("sins.ckpt"));
  const std::string why = refusal(file);
  EXPECT_NE(why.find(path("sins.ckpt")), std::string::npos) << why;
  EXPECT_NE(why.find("written before the host last started"), std::string::npos) << why;
}

TEST_F(CheckpointFileTest, AFileLargerThanAnyCheckpointIsRefusedUnreadSayingItsSize) {
  writeBytes(path("sins.ckpt"), std::vector<std::uint8_t>(nodes::kMaxCheckpointBytes + 1, 0));
  const CheckpointFile file(path("sins.ckpt"));
  const std::string why = refusal(file);
  EXPECT_NE(why.find("1048577 bytes, more than a checkpoint's 1048576"), std::string::npos) << why;
}

TEST_F(CheckpointFileTest, ACutFileAndOneOfOtherBytesAreRefusedNamingTheFile) {
  const std::vector<std::uint8_t> whole = nodes::encodeCheckpoint(checkpointAt(100));
  writeBytes(path("cut.ckpt"), {whole.begin(), whole.begin() + whole.size() / 2});
  writeBytes(path("other.ckpt"), {'#', ' ', 'c', 'o', 'n', 'f', 'i', 'g', '\n'});
  for (const char* name : {"cut.ckpt", "other.ckpt"}) {
    const CheckpointFile file(path(name));
    const std::string why = refusal(file);
    EXPECT_EQ(why.rfind(path(name) + ": ", 0), 0u) << why;
  }
}

TEST_F(CheckpointFileTest, AWriteThatCannotBeMadeIsReportedAndTheLastWholeCheckpointStays) {
  {
    CheckpointFile file(path("sins.ckpt"));
    file.keep(nodes::encodeCheckpoint(checkpointAt(100)));
  }
  // The temporary file's name taken by a folder: the next write cannot be made.
  fs::create_directories(path("sins.ckpt.new"));
  CheckpointFile file(path("sins.ckpt"));
  file.keep(nodes::encodeCheckpoint(checkpointAt(200)));
  for (int i = 0; i < 200 && file.lastError().empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_NE(file.lastError().find("cannot write " + path("sins.ckpt.new")), std::string::npos)
      << file.lastError();
  EXPECT_EQ(loaded(file).sequence, 100u);
}

}  // namespace
}  // namespace monorail::service
