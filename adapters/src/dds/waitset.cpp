#include "monorail/adapters/dds/waitset.hpp"

#include <pthread.h>

#include <ctime>

namespace monorail::dds {

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.handle()), "creating a waitset")),
      guard_(check(dds_create_guardcondition(participant.handle()), "creating a guard condition")) {
  attach(guard_.handle());
}

WaitSet::~WaitSet() {
  if (signals_ != nullptr) signals_->forget(*this);
}

void WaitSet::attach(dds_entity_t entity) {
  check(dds_waitset_attach(waitset_.handle(), entity, static_cast<dds_attach_t>(entity)),
        "attaching an entity to the waitset");
}

std::vector<dds_entity_t> WaitSet::wait(dds_duration_t timeout) {
  constexpr std::size_t kMaxTriggered = 16;
  dds_attach_t triggered[kMaxTriggered];
  const dds_return_t n =
      check(dds_waitset_wait(waitset_.handle(), triggered, kMaxTriggered, timeout),
            "waiting on the waitset");
  std::vector<dds_entity_t> entities;
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(kMaxTriggered); ++i) {
    const auto entity = static_cast<dds_entity_t>(triggered[i]);
    if (entity == guard_.handle()) {
      check(dds_set_guardcondition(guard_.handle(), false), "resetting the guard condition");
    } else {
      entities.push_back(entity);
    }
  }
  return entities;
}

void WaitSet::wake() {
  check(dds_set_guardcondition(guard_.handle(), true), "triggering the guard condition");
}

void WaitSet::requestStop() {
  stopping_.store(true);
  wake();
}

ShutdownSignals::ShutdownSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  waiter_ = std::thread([this] {
    // A bounded wait, so the destructor can end the thread without a signal of its own.
    const timespec poll{0, 100'000'000};
    while (signal_.load() >= 0) {
      const int received = sigtimedwait(&set_, nullptr, &poll);
      if (received <= 0) continue;
      signal_.store(received);
      stopWaitSet();
      return;
    }
  });
}

ShutdownSignals::~ShutdownSignals() {
  int expected = 0;
  signal_.compare_exchange_strong(expected, -1);
  waiter_.join();
}

void ShutdownSignals::notify(WaitSet& waitset) {
  const std::lock_guard lock(mutex_);
  if (waitset_ != nullptr) waitset_->signals_ = nullptr;
  waitset_ = &waitset;
  waitset.signals_ = this;
  if (signal_.load() > 0) waitset.requestStop();
}

void ShutdownSignals::forget(const WaitSet& waitset) {
  const std::lock_guard lock(mutex_);
  if (waitset_ == &waitset) waitset_ = nullptr;
}

void ShutdownSignals::stopWaitSet() {
  const std::lock_guard lock(mutex_);
  if (waitset_ == nullptr) return;
  try {
    waitset_->requestStop();
  } catch (const DdsError&) {
    // Nothing may escape the signal's thread. The stop is already marked; only the wake-up
    // failed (the participant going away), and the loop sees it at its next wake.
  }
}

}  // namespace monorail::dds
