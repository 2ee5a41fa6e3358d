#pragma once
// A reader's samples handled where they arrive: Cyclone calls the listener from its receive
// thread as soon as it has put the data in the reader, instead of waking a waitset's thread
// that then takes it. That is one thread wake-up less per sample and per hop of the chain
// (docs/decisions/0012-listener-in-the-receive-thread.md: the latency measured both ways).
//
// The callback runs on Cyclone's thread, beside the service's own: whatever both touch needs a
// lock. It must not block for long either, since the same thread carries the acknowledgements
// the process's writers wait for.
#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

namespace monorail::dds {

class DataListener {
 public:
  /// From now on calls `on_data` whenever data arrives at `reader`; an exception it throws
  /// goes to `on_failure` with its message (Cyclone's thread must not see it).
  DataListener(dds_entity_t reader, std::function<void()> on_data,
               std::function<void(const std::string&)> on_failure);
  /// Removes the listener; Cyclone waits for a call under way to finish.
  ~DataListener();
  DataListener(const DataListener&) = delete;
  DataListener& operator=(const DataListener&) = delete;

 private:
  static void onDataAvailable(dds_entity_t reader, void* self);
  dds_entity_t reader_;
  std::function<void()> on_data_;
  std::function<void(const std::string&)> on_failure_;
  // Cyclone hands the listener over under its entity's lock: set before the first call, and
  // every call over before dds_set_listener(nullptr) returns. These two atomics say the same in
  // the project's own code (release when handed over and after each call, acquire at each
  // call and when taken back), where ThreadSanitizer, which cannot see inside Debian's
  // uninstrumented libddsc, checks it (tests/run --tsan). Uncontended: a few ns a call.
  std::atomic<bool> handed_over_{false};
  std::atomic<std::uint64_t> calls_done_{0};
};

}  // namespace monorail::dds
