#include "monorail/adapters/dds/listener.hpp"

#include <exception>
#include <memory>
#include <utility>

#include "monorail/adapters/dds/entity.hpp"

namespace monorail::dds {

namespace {

struct ListenerDeleter {
  void operator()(dds_listener_t* listener) const { dds_delete_listener(listener); }
};

}  // namespace

DataListener::DataListener(dds_entity_t reader, std::function<void()> on_data,
                           std::function<void(const std::string&)> on_failure)
    : reader_(reader), on_data_(std::move(on_data)), on_failure_(std::move(on_failure)) {
  const std::unique_ptr<dds_listener_t, ListenerDeleter> listener(dds_create_listener(this));
  dds_lset_data_available(listener.get(), &DataListener::onDataAvailable);
  handed_over_.store(true, std::memory_order_release);
  check(dds_set_listener(reader_, listener.get()), "setting a reader's data listener");
}

DataListener::~DataListener() {
  // Cannot fail for a reader that still exists; one already deleted has no listener to call.
  static_cast<void>(dds_set_listener(reader_, nullptr));
  static_cast<void>(calls_done_.load(std::memory_order_acquire));
}

void DataListener::onDataAvailable(dds_entity_t /*reader*/, void* self) {
  auto& listener = *static_cast<DataListener*>(self);
  static_cast<void>(listener.handed_over_.load(std::memory_order_acquire));
  try {
    listener.on_data_();
  } catch (const std::exception& e) {
    listener.on_failure_(e.what());
  }
  listener.calls_done_.fetch_add(1, std::memory_order_release);
}

}  // namespace monorail::dds
