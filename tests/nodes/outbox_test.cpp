// The outbox of the writers of Cyclone's receive thread, over a writer whose history fills and
// empties on the test's word: what waits keeps its order, the capacity drops the oldest and
// counts it, a failure is reported and not retried.
#include "../../services/common/outbox.hpp"

#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

namespace monorail::service {
namespace {

struct FakeWriter {
  using Sample = int;
  bool history_full = false;
  bool fail = false;
  std::vector<int> written;
  int ack_waits = 0;

  dds::WriteOutcome tryWrite(const int& sample, std::string& error) {
    if (fail) {
      error = "writing FakeTopic: Error (-1)";
      return dds::WriteOutcome::kFailed;
    }
    if (history_full) return dds::WriteOutcome::kHistoryFull;
    written.push_back(sample);
    return dds::WriteOutcome::kWritten;
  }
  bool waitForAcks(dds_duration_t) {
    ++ack_waits;
    return !history_full;
  }
};

struct Box {
  FakeWriter writer;
  nodes::Report report;
  int wakes = 0;
  std::mutex guard;
  Outbox<FakeWriter> outbox{writer, report, [this] { ++wakes; }};
};

TEST(OutboxTest, WritesAtOnceWhileTheHistoryHasRoom) {
  Box box;
  box.outbox.send(1);
  box.outbox.send(2);
  EXPECT_EQ(box.writer.written, (std::vector<int>{1, 2}));
  EXPECT_EQ(box.report.samples_out, 2u);
  EXPECT_EQ(box.wakes, 0);
  box.outbox.drain(box.guard, DDS_MSECS(100));
  EXPECT_EQ(box.writer.ack_waits, 0);  // nothing waits: the service's thread does not wait
}

TEST(OutboxTest, ASampleThatFindsTheHistoryFullWaitsWithEveryOneAfterItInOrder) {
  Box box;
  box.outbox.send(1);
  box.writer.history_full = true;
  box.outbox.send(2);
  EXPECT_EQ(box.wakes, 1);  // the service's thread is called once, by the first that waits
  box.writer.history_full = false;
  box.outbox.send(3);  // room again, but 2 waits: 3 goes behind it
  EXPECT_EQ(box.writer.written, (std::vector<int>{1}));
  EXPECT_EQ(box.outbox.waiting(), 2u);
  box.outbox.drain(box.guard, DDS_MSECS(100));
  EXPECT_EQ(box.writer.ack_waits, 1);
  EXPECT_EQ(box.writer.written, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(box.report.samples_out, 3u);
  EXPECT_EQ(box.report.samples_lost, 0u);
}

TEST(OutboxTest, DrainingStopsWhereTheHistoryIsFullAgain) {
  Box box;
  box.writer.history_full = true;
  for (int i = 1; i <= 3; ++i) box.outbox.send(i);
  box.outbox.drain(box.guard, DDS_MSECS(100));  // no acknowledgement came: all still wait
  EXPECT_TRUE(box.writer.written.empty());
  EXPECT_EQ(box.outbox.waiting(), 3u);
}

TEST(OutboxTest, PastItsCapacityTheOldestIsDroppedAndCountedLost) {
  Box box;
  box.writer.history_full = true;
  const int sent = static_cast<int>(Outbox<FakeWriter>::kCapacity) + 2;
  for (int i = 1; i <= sent; ++i) box.outbox.send(i);
  EXPECT_EQ(box.outbox.waiting(), Outbox<FakeWriter>::kCapacity);
  EXPECT_EQ(box.report.samples_lost, 2u);
  EXPECT_NE(box.report.lastError().find("the oldest dropped"), std::string::npos);
  box.writer.history_full = false;
  box.outbox.drain(box.guard, DDS_MSECS(100));
  ASSERT_EQ(box.writer.written.size(), Outbox<FakeWriter>::kCapacity);
  EXPECT_EQ(box.writer.written.front(), 3);
  EXPECT_EQ(box.writer.written.back(), sent);
}

TEST(OutboxTest, AFailedWriteIsReportedAndNotRetried) {
  Box box;
  box.writer.fail = true;
  box.outbox.send(1);
  EXPECT_EQ(box.outbox.waiting(), 0u);
  EXPECT_EQ(box.report.samples_out, 0u);
  EXPECT_EQ(box.report.lastError(), "writing FakeTopic: Error (-1)");
}

}  // namespace
}  // namespace monorail::service
