// Fuzz target: the CDR decoders of every topic, as a capture's samples are read offline (the
// bytes checked against the type before they are read). The first byte picks the topic.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "monorail/adapters/dds/cdr.hpp"
#include "monorail/adapters/dds/raw_cdr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto topics = monorail::dds::projectTopics();
  const dds_topic_descriptor_t& descriptor = *topics[data[0] % topics.size()].descriptor;
  std::vector<std::uint8_t> sample(descriptor.m_size);
  const std::span<const std::uint8_t> cdr(data + 1, size - 1);
  if (monorail::dds::decodeCdr(cdr, descriptor, sample.data())) {
    monorail::dds::freeDecoded(sample.data(), descriptor);
  }
  return 0;
}
