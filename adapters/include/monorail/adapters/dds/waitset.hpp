#pragma once
// A waitset a service loop blocks on, and its way out: SIGINT and SIGTERM, caught on a thread
// of their own (so nothing runs in a signal handler), trigger a guard condition on it.
#include <dds/dds.h>

#include <atomic>
#include <csignal>
#include <thread>
#include <vector>

#include "monorail/adapters/dds/entity.hpp"

namespace monorail::dds {

class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  /// Wakes the wait when `entity`'s enabled status or trigger is set.
  void attach(dds_entity_t entity);
  /// Blocks up to `timeout`; returns the attached entities that woke it.
  std::vector<dds_entity_t> wait(dds_duration_t timeout);
  /// Wakes the wait from any thread.
  void wake();
  /// After a wake() or a shutdown signal.
  bool stopping() const { return stopping_.load(); }
  void requestStop();

 private:
  Entity waitset_;
  Entity guard_;
  std::atomic<bool> stopping_{false};
};

/// Blocks SIGINT and SIGTERM in this thread and every thread started after it (so call it
/// first in main, before the participant's threads start), and waits for them on a thread
/// that then stops the waitset.
class ShutdownSignals {
 public:
  ShutdownSignals();
  ~ShutdownSignals();
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;
  /// The waitset to stop on a signal; the last one set wins.
  void notify(WaitSet& waitset);
  int signalReceived() const { return signal_.load(); }

 private:
  sigset_t set_{};
  std::atomic<WaitSet*> waitset_{nullptr};
  std::atomic<int> signal_{0};
  std::thread waiter_;
};

}  // namespace monorail::dds
