// A writer's QoS as a capture's channel metadata, and back: replay offers what was offered.
#include <cstdlib>

#include "monorail/adapters/dds/raw_cdr.hpp"

namespace monorail::dds {

namespace {

std::string nanoseconds(dds_duration_t d) {
  return d == DDS_INFINITY ? "infinite" : std::to_string(d);
}

navigation::Result<dds_duration_t> durationOf(const std::map<std::string, std::string>& metadata,
                                              const std::string& key) {
  const auto it = metadata.find(key);
  if (it == metadata.end() || it->second == "infinite") return DDS_INFINITY;
  char* end = nullptr;
  const long long value = std::strtoll(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0' || value < 0) {
    return navigation::Error{"QoS " + key + " '" + it->second + "': not a duration in ns"};
  }
  return static_cast<dds_duration_t>(value);
}

template <typename Enum>
navigation::Result<Enum> choiceOf(const std::map<std::string, std::string>& metadata,
                                  const std::string& key,
                                  std::initializer_list<std::pair<const char*, Enum>> choices,
                                  Enum fallback) {
  const auto it = metadata.find(key);
  if (it == metadata.end()) return fallback;
  for (const auto& [text, value] : choices) {
    if (it->second == text) return value;
  }
  return navigation::Error{"QoS " + key + " '" + it->second + "': not one known"};
}

}  // namespace

std::map<std::string, std::string> qosToMetadata(const dds_qos_t* qos) {
  std::map<std::string, std::string> m;
  uint32_t n = 0;
  char** partitions = nullptr;
  if (dds_qget_partition(qos, &n, &partitions)) {
    std::string joined;
    for (uint32_t i = 0; i < n; ++i) {
      if (i > 0) joined += ',';
      joined += partitions[i];
      dds_free(partitions[i]);
    }
    dds_free(partitions);
    m["partition"] = joined;
  }
  dds_reliability_kind_t reliability;
  dds_duration_t blocking;
  if (dds_qget_reliability(qos, &reliability, &blocking)) {
    m["reliability"] = reliability == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort";
    m["max_blocking_ns"] = nanoseconds(blocking);
  }
  dds_history_kind_t history;
  int32_t depth = 0;
  if (dds_qget_history(qos, &history, &depth)) {
    m["history"] = history == DDS_HISTORY_KEEP_ALL ? "keep_all" : "keep_last";
    m["history_depth"] = std::to_string(depth);
  }
  dds_durability_kind_t durability;
  if (dds_qget_durability(qos, &durability)) {
    m["durability"] = durability == DDS_DURABILITY_VOLATILE          ? "volatile"
                      : durability == DDS_DURABILITY_TRANSIENT_LOCAL ? "transient_local"
                      : durability == DDS_DURABILITY_TRANSIENT       ? "transient"
                                                                     : "persistent";
  }
  dds_duration_t deadline;
  if (dds_qget_deadline(qos, &deadline)) m["deadline_ns"] = nanoseconds(deadline);
  dds_liveliness_kind_t liveliness;
  dds_duration_t lease;
  if (dds_qget_liveliness(qos, &liveliness, &lease)) {
    m["liveliness"] = liveliness == DDS_LIVELINESS_AUTOMATIC               ? "automatic"
                      : liveliness == DDS_LIVELINESS_MANUAL_BY_PARTICIPANT ? "manual_by_participant"
                                                                           : "manual_by_topic";
    m["lease_ns"] = nanoseconds(lease);
  }
  return m;
}

navigation::Result<Qos> qosFromMetadata(const std::map<std::string, std::string>& metadata) {
  Qos qos;
  const auto reliability = choiceOf<dds_reliability_kind_t>(
      metadata, "reliability",
      {{"reliable", DDS_RELIABILITY_RELIABLE}, {"best_effort", DDS_RELIABILITY_BEST_EFFORT}},
      DDS_RELIABILITY_RELIABLE);
  const auto blocking = durationOf(metadata, "max_blocking_ns");
  const auto history = choiceOf<dds_history_kind_t>(
      metadata, "history",
      {{"keep_all", DDS_HISTORY_KEEP_ALL}, {"keep_last", DDS_HISTORY_KEEP_LAST}},
      DDS_HISTORY_KEEP_LAST);
  const auto durability =
      choiceOf<dds_durability_kind_t>(metadata, "durability",
                                      {{"volatile", DDS_DURABILITY_VOLATILE},
                                       {"transient_local", DDS_DURABILITY_TRANSIENT_LOCAL},
                                       {"transient", DDS_DURABILITY_TRANSIENT},
                                       {"persistent", DDS_DURABILITY_PERSISTENT}},
                                      DDS_DURABILITY_VOLATILE);
  const auto deadline = durationOf(metadata, "deadline_ns");
  const auto liveliness = choiceOf<dds_liveliness_kind_t>(
      metadata, "liveliness",
      {{"automatic", DDS_LIVELINESS_AUTOMATIC},
       {"manual_by_participant", DDS_LIVELINESS_MANUAL_BY_PARTICIPANT},
       {"manual_by_topic", DDS_LIVELINESS_MANUAL_BY_TOPIC}},
      DDS_LIVELINESS_AUTOMATIC);
  const auto lease = durationOf(metadata, "lease_ns");
  for (const navigation::Error* error :
       {reliability ? nullptr : &reliability.error(), blocking ? nullptr : &blocking.error(),
        history ? nullptr : &history.error(), durability ? nullptr : &durability.error(),
        deadline ? nullptr : &deadline.error(), liveliness ? nullptr : &liveliness.error(),
        lease ? nullptr : &lease.error()}) {
    if (error != nullptr) return *error;
  }
  int depth = 1;
  if (const auto it = metadata.find("history_depth"); it != metadata.end()) {
    depth = std::atoi(it->second.c_str());
  }
  if (history.value() == DDS_HISTORY_KEEP_LAST && depth < 1) {
    return navigation::Error{"QoS history_depth: keep_last needs a depth of 1 or more"};
  }
  dds_qset_reliability(qos.get(), reliability.value(),
                       blocking.value() == DDS_INFINITY ? DDS_SECS(10) : blocking.value());
  dds_qset_history(qos.get(), history.value(), depth);
  dds_qset_durability(qos.get(), durability.value());
  dds_qset_deadline(qos.get(), deadline.value());
  dds_qset_liveliness(qos.get(), liveliness.value(), lease.value());
  if (const auto it = metadata.find("partition"); it != metadata.end() && !it->second.empty()) {
    std::vector<std::string> names;
    std::size_t from = 0;
    for (std::size_t comma; (comma = it->second.find(',', from)) != std::string::npos;
         from = comma + 1) {
      names.push_back(it->second.substr(from, comma - from));
    }
    names.push_back(it->second.substr(from));
    std::vector<const char*> pointers;
    for (const std::string& name : names) pointers.push_back(name.c_str());
    dds_qset_partition(qos.get(), static_cast<uint32_t>(pointers.size()), pointers.data());
  }
  return qos;
}

}  // namespace monorail::dds
