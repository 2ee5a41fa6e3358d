#pragma once
// A waitset a service loop blocks on, and its way out: SIGINT and SIGTERM, caught on a thread
// of their own (so nothing runs in a signal handler), trigger a guard condition on it.
#include <dds/dds.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>
#include <vector>

#include "monorail/adapters/dds/entity.hpp"

namespace monorail::dds {

class ShutdownSignals;

class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  /// Leaves the ShutdownSignals it was given to: a signal after it is gone finds no waitset.
  ~WaitSet();
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;
  /// Wakes the wait when `entity`'s enabled status or trigger is set.
  void attach(dds_entity_t entity);
  /// Blocks up to `timeout`; returns the attached entities that woke it.
  std::vector<dds_entity_t> wait(dds_duration_t timeout);
  /// Wakes the wait from any thread.
  void wake();
  /// After requestStop() or a shutdown signal.
  bool stopping() const { return stopping_.load(); }
  void requestStop();

 private:
  friend class ShutdownSignals;
  Entity waitset_;
  Entity guard_;
  std::atomic<bool> stopping_{false};
  ShutdownSignals* signals_ = nullptr;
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
  /// The waitset to stop on a signal; the last one set wins, until it is destroyed.
  void notify(WaitSet& waitset);
  int signalReceived() const { return signal_.load(); }

 private:
  friend class WaitSet;
  void forget(const WaitSet& waitset);
  void stopWaitSet();

  sigset_t set_{};
  std::mutex mutex_;  ///< the signal thread's use of waitset_ against its destruction
  WaitSet* waitset_ = nullptr;
  std::atomic<int> signal_{0};
  std::thread waiter_;
};

}  // namespace monorail::dds
