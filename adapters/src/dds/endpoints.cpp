#include "monorail/adapters/dds/endpoints.hpp"

namespace monorail::dds {

std::uint32_t updateReaderStatus(dds_entity_t reader, const char* topic, StatusCounts& counts) {
  std::uint32_t changed = 0;
  const std::string of = std::string(" of the reader of ") + topic;
  check(dds_take_status(reader, &changed, kReaderStatusMask & ~DDS_DATA_AVAILABLE_STATUS),
        "taking the status" + of);
  if (changed & DDS_REQUESTED_DEADLINE_MISSED_STATUS) {
    dds_requested_deadline_missed_status_t status{};
    check(dds_get_requested_deadline_missed_status(reader, &status), "deadline status" + of);
    counts.deadlines_missed += status.total_count_change;
  }
  if (changed & DDS_LIVELINESS_CHANGED_STATUS) {
    dds_liveliness_changed_status_t status{};
    check(dds_get_liveliness_changed_status(reader, &status), "liveliness status" + of);
    // A writer that lost its liveliness shows as one fewer alive, one more not alive.
    if (status.not_alive_count_change > 0) {
      counts.liveliness_lost += static_cast<std::uint64_t>(status.not_alive_count_change);
    }
    counts.alive_writers = static_cast<int>(status.alive_count);
  }
  if (changed & DDS_SAMPLE_LOST_STATUS) {
    dds_sample_lost_status_t status{};
    check(dds_get_sample_lost_status(reader, &status), "sample lost status" + of);
    counts.samples_lost += status.total_count_change;
  }
  if (changed & DDS_SAMPLE_REJECTED_STATUS) {
    dds_sample_rejected_status_t status{};
    check(dds_get_sample_rejected_status(reader, &status), "sample rejected status" + of);
    counts.samples_rejected += status.total_count_change;
  }
  if (changed & DDS_SUBSCRIPTION_MATCHED_STATUS) {
    dds_subscription_matched_status_t status{};
    check(dds_get_subscription_matched_status(reader, &status), "matched status" + of);
    counts.matched_endpoints = static_cast<int>(status.current_count);
  }
  return changed;
}

}  // namespace monorail::dds
