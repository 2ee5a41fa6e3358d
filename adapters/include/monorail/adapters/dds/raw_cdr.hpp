#pragma once
// Samples as serialized CDR, never deserialised: what monorail-record takes off the wire
// (dds_takecdr) and monorail-replay puts back on it (dds_forwardcdr). Replay writes through a
// sertype of its own that carries the recorded bytes as they are, so a capture of any of the
// project's topics goes back out byte for byte with its source timestamp.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "monorail/adapters/dds/entity.hpp"
#include "monorail/adapters/dds/topics.hpp"
#include "monorail/navigation/result.hpp"

struct ddsi_sertype;
struct ddsi_serdata;

namespace monorail::dds {

/// What a recorded sample is: data, or the key of an instance disposed or unregistered.
enum class SampleKind { kData, kDispose, kUnregister };
const char* toString(SampleKind kind);
navigation::Result<SampleKind> sampleKindFromString(const std::string& text);

/// One sample taken as CDR: its bytes (with the 4-byte encapsulation header) and info.
struct RawSample {
  std::vector<std::uint8_t> cdr;
  SampleKind kind = SampleKind::kData;
  std::int64_t source_time_ns = 0;
  dds_instance_handle_t publication = 0;  ///< the writer's, for its QoS and partition
};

/// Takes every sample the reader holds, as CDR, in the order taken.
navigation::Result<std::vector<RawSample>> takeRaw(dds_entity_t reader, const char* topic_name);

/// A topic whose type is recorded CDR of the named type. Its key is the type's leading
/// `key_strings` bounded strings (crane_id, and target_id or service where the IDL says so):
/// the writer needs it to keep instances apart.
class RawTopic {
 public:
  RawTopic(const Participant& participant, const std::string& topic_name,
           const std::string& type_name, int key_strings, const dds_qos_t* qos);
  dds_entity_t handle() const { return topic_.handle(); }
  /// Writes recorded bytes with their source timestamp; a dispose or unregister as such.
  /// Errors name the topic and what was wrong with the bytes.
  std::string forward(dds_entity_t writer, std::span<const std::uint8_t> cdr, SampleKind kind,
                      std::int64_t source_time_ns) const;

 private:
  std::string name_;
  const ddsi_sertype* sertype_ = nullptr;  ///< owned by the topic
  Entity topic_;
};

/// The leading `count` strings of CDR bytes: the key of a dispose or unregister, which carries
/// nothing else. Nothing where the bytes do not hold them.
std::optional<std::vector<std::string>> leadingStrings(std::span<const std::uint8_t> cdr,
                                                       int count);

/// The number of leading string keys of the project's type `type_name` (monorail::StopTarget:
/// 2); 0 where it is not one of the project's.
int keyStringsOf(const std::string& type_name);

}  // namespace monorail::dds

namespace monorail::dds {

/// A writer's QoS as text, for a capture's channel metadata: partition, reliability, history,
/// durability, deadline and liveliness (times in ns, "infinite" for none).
std::map<std::string, std::string> qosToMetadata(const dds_qos_t* qos);
/// The QoS written by qosToMetadata, back; an error names the key and value it cannot take.
navigation::Result<Qos> qosFromMetadata(const std::map<std::string, std::string>& metadata);

/// One of the project's topics, for code that handles them all alike (record, replay).
struct TopicInfo {
  const char* name;  ///< the topic's, which is also the IDL type's short name
  TopicKind kind;
  const dds_topic_descriptor_t* descriptor;
};
/// The project's topics, in the IDL's order.
std::span<const TopicInfo> projectTopics();
/// idl/monorail.idl, the text the types were generated from: a capture's schema.
const char* projectIdl();

}  // namespace monorail::dds
