#pragma once
// A writer that Cyclone's receive thread may write with (the fusion's and the advisor's
// listeners, decision 0012) without ever waiting there. That thread is also the one that takes
// the readers' acknowledgements in: a keep-all writer whose history is full of what its readers
// have not acknowledged waits for them, and in that thread it would wait for itself (measured
// at 1 % packet loss: writes timing out after 10 s, the crane without poses for as long). A
// sample that finds the history full waits in the outbox instead, with every sample after it,
// until the service's own thread has seen the readers acknowledge and writes them, in order.
#include <dds/dds.h>

#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>

#include "../nodes/report.hpp"
#include "monorail/adapters/dds/endpoints.hpp"

namespace monorail::service {

/// Over a dds::Writer made with WriteWait::kNever (or any type with its tryWrite and
/// waitForAcks). Samples are copied as they are: for the flat types only (no sequences).
template <typename Writer>
class Outbox {
 public:
  using Sample = typename Writer::Sample;
  /// At most this many samples wait (at 200 Hz, 5 s of poses); past it the oldest is dropped
  /// and counted lost: the newest tell most of where the crane is, and readers see the gap in
  /// the sequence numbers.
  static constexpr std::size_t kCapacity = 1024;

  /// `report` counts what is written, dropped or failed; `wake` asks the service's thread to
  /// drain (called holding the guard).
  Outbox(Writer& writer, nodes::Report& report, std::function<void()> wake)
      : writer_(writer), report_(report), wake_(std::move(wake)) {}

  /// Holding the service's guard, on any thread: writes `sample` at once, or queues it behind
  /// those waiting.
  void send(const Sample& sample) {
    if (waiting_.empty() && write(sample)) return;
    if (waiting_.size() == kCapacity) {
      waiting_.pop_front();
      report_.lost(1,
                   "an outbox full (" + std::to_string(kCapacity) +
                       " samples waiting for the readers' acknowledgements): the oldest dropped");
    }
    waiting_.push_back(sample);
    if (waiting_.size() == 1) wake_();
  }

  /// On the service's thread, not holding `guard`: while samples wait, waits for the readers'
  /// acknowledgements and writes what waits, in order, until none waits or a wait of
  /// `timeout` goes unanswered (the service's next turn tries again).
  void drain(std::mutex& guard, dds_duration_t timeout) {
    for (;;) {
      {
        const std::lock_guard lock(guard);
        if (waiting_.empty()) return;
      }
      if (!writer_.waitForAcks(timeout)) return;
      const std::lock_guard lock(guard);
      const std::size_t before = waiting_.size();
      while (!waiting_.empty() && write(waiting_.front())) waiting_.pop_front();
      if (waiting_.size() == before) return;  // acknowledged, yet no room: the next turn
    }
  }

  std::size_t waiting() const { return waiting_.size(); }

 private:
  /// False when the history is full: the sample is to wait. A failure is logged and kept as
  /// the last error, and the sample dropped.
  bool write(const Sample& sample) {
    std::string error;
    switch (writer_.tryWrite(sample, error)) {
      case dds::WriteOutcome::kWritten:
        ++report_.samples_out;
        return true;
      case dds::WriteOutcome::kHistoryFull:
        return false;
      case dds::WriteOutcome::kFailed:
        report_.error(error);
        return true;
    }
    return true;
  }

  Writer& writer_;
  nodes::Report& report_;
  std::function<void()> wake_;
  std::deque<Sample> waiting_;
};

}  // namespace monorail::service
