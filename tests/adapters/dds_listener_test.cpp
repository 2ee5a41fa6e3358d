// dds::DataListener in one process on loopback (the test's CYCLONEDDS_URI): a writer and a
// reader on a domain of their own, the listener taking what arrives on Cyclone's thread.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "monorail/adapters/dds/endpoints.hpp"
#include "monorail/adapters/dds/listener.hpp"

namespace monorail::dds {
namespace {

constexpr dds_domainid_t kDomain = MONORAIL_TEST_DOMAIN;  // tests/CMakeLists.txt
constexpr auto kPatience = std::chrono::seconds(10);

/// Each test its own crane (partition and key): ctest may run them side by side.
std::string craneOfThisTest() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

monorail_RfidRead readNumbered(const std::string& crane, std::uint64_t sequence) {
  monorail_RfidRead read{};
  std::strncpy(read.crane_id, crane.c_str(), sizeof read.crane_id - 1);
  std::strncpy(read.epc, "E2801160600000000000000A", sizeof read.epc - 1);
  read.sequence_number = sequence;
  read.t_ns = static_cast<std::int64_t>(sequence) * 25'000'000;
  return read;
}

class DataListenerTest : public ::testing::Test {
 protected:
  DataListenerTest()
      : participant_(kDomain, MONORAIL_LOOPBACK_CONFIG),
        crane_(craneOfThisTest()),
        writer_(participant_, crane_),
        reader_(participant_, crane_) {}

  /// Writes samples first..last once the reader is matched, and waits for their acknowledgement.
  void writeNumbered(std::uint64_t first, std::uint64_t last) {
    const auto deadline = std::chrono::steady_clock::now() + kPatience;
    while (writer_.matchedReaders() < 1 && std::chrono::steady_clock::now() < deadline) {
      dds_sleepfor(DDS_MSECS(10));
    }
    ASSERT_EQ(writer_.matchedReaders(), 1);
    for (std::uint64_t k = first; k <= last; ++k)
      ASSERT_EQ(writer_.write(readNumbered(crane_, k)), "");
    ASSERT_EQ(dds_wait_for_acks(writer_.handle(), DDS_SECS(10)), DDS_RETCODE_OK);
  }

  /// Takes what is there, in the listener; the sequence numbers it saw, in order.
  void takeInListener() {
    reader_.takeAll([&](const monorail_RfidRead& read, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      const std::lock_guard lock(mutex_);
      seen_.push_back(read.sequence_number);
      seen_changed_.notify_all();
    });
  }

  bool waitUntilSeen(std::size_t count) {
    std::unique_lock lock(mutex_);
    return seen_changed_.wait_for(lock, kPatience, [&] { return seen_.size() >= count; });
  }

  Participant participant_;
  std::string crane_;
  Writer<monorail_RfidRead> writer_;
  Reader<monorail_RfidRead> reader_;
  std::mutex mutex_;
  std::condition_variable seen_changed_;
  std::vector<std::uint64_t> seen_;
};

TEST_F(DataListenerTest, EverySampleReachesTheCallbackOnceAndInOrder) {
  DataListener listener(
      reader_.handle(), [&] { takeInListener(); }, [](const std::string& what) { FAIL() << what; });
  writeNumbered(1, 200);
  ASSERT_TRUE(waitUntilSeen(200));
  const std::lock_guard lock(mutex_);
  ASSERT_EQ(seen_.size(), 200u);
  for (std::size_t i = 0; i < seen_.size(); ++i) EXPECT_EQ(seen_[i], i + 1);
}

TEST_F(DataListenerTest, AnExceptionInTheCallbackGoesToOnFailureAndTheNextSampleStillComes) {
  int calls = 0;
  std::optional<std::string> failure;
  DataListener listener(
      reader_.handle(),
      [&] {
        if (++calls == 1) {
          takeInListener();
          throw std::runtime_error("the node refused it");
        }
        takeInListener();
      },
      [&](const std::string& what) {
        const std::lock_guard lock(mutex_);
        failure = what;
      });
  writeNumbered(1, 1);
  ASSERT_TRUE(waitUntilSeen(1));
  writeNumbered(2, 2);
  ASSERT_TRUE(waitUntilSeen(2));
  const std::lock_guard lock(mutex_);
  EXPECT_EQ(failure, "the node refused it");
}

TEST_F(DataListenerTest, AfterTheListenerIsGoneSamplesWaitInTheReader) {
  {
    DataListener listener(
        reader_.handle(), [&] { takeInListener(); },
        [](const std::string& what) { FAIL() << what; });
    writeNumbered(1, 3);
    ASSERT_TRUE(waitUntilSeen(3));
  }
  writeNumbered(4, 6);
  {
    const std::lock_guard lock(mutex_);
    EXPECT_EQ(seen_.size(), 3u);
  }
  takeInListener();
  const std::lock_guard lock(mutex_);
  EXPECT_EQ(seen_, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6}));
}

}  // namespace
}  // namespace monorail::dds
