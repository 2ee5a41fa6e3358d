#pragma once
// What a capture's channel says of its DDS origin (monorail-record writes it): the topic, the
// writer's partition, and the kind of sample.
#include <string>

#include "monorail/adapters/dds/raw_cdr.hpp"
#include "monorail/adapters/mcap.hpp"

namespace monorail::dds {

inline std::string metadataOf(const mcap::Channel& channel, const std::string& key,
                              const std::string& fallback = "") {
  const auto it = channel.metadata.find(key);
  return it != channel.metadata.end() ? it->second : fallback;
}
/// The DDS topic: the channel's, up to a "/dispose" or "/unregister".
inline std::string ddsTopicOf(const mcap::Channel& channel) {
  return metadataOf(channel, "dds_topic", channel.topic.substr(0, channel.topic.find('/')));
}
inline std::string partitionOf(const mcap::Channel& channel) {
  return metadataOf(channel, "partition");
}
inline navigation::Result<SampleKind> sampleKindOf(const mcap::Channel& channel) {
  return sampleKindFromString(metadataOf(channel, "monorail.sample", "data"));
}

}  // namespace monorail::dds
