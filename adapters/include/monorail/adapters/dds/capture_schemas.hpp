#pragma once
// The schema each channel of a capture declares: what an MCAP reader that decodes by the
// schema (Foxglove's @foxglove/omgidl-serialization) needs to read every message of it.
//
// A data sample is the whole type. A dispose or unregister carries the key only: Cyclone
// serialises a @final type's key members in declaration order, in XCDR2 (encapsulation
// 0x0006/0x0007), with no header. Its channel declares the type's key holder (DDS-XTypes 1.3,
// 7.6.8): a @final struct of the key members alone, named after the type
// (monorail::StopTargetKeyHolder), made from the type's descriptor (the serialiser's own
// account of the keys): a few lines of IDL that stand alone. Every project type is @final;
// another is refused, as its key-only framing is not checked against a reader.
#include <string>

#include "monorail/adapters/dds/raw_cdr.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::dds {

/// A channel's schema record: the type's fully qualified name and the IDL text declaring it.
struct ChannelSchema {
  std::string name;  ///< e.g. monorail::StopTarget, monorail::StopTargetKeyHolder
  std::string idl;
};

/// The schema of the channel of `topic`'s samples of `kind`: the type and the project's IDL
/// for data; for a dispose or unregister the type's key holder and its IDL. An error names a
/// key member of a kind no key holder here describes.
navigation::Result<ChannelSchema> channelSchemaOf(const TopicInfo& topic, SampleKind kind);

/// The project's topic of this name; null for a name that is none of them.
const TopicInfo* projectTopicNamed(const std::string& name);

/// The DDS type whose samples a channel of this schema carries: the type a key holder holds
/// the key of, any other name as it is.
std::string ddsTypeOfSchema(const std::string& schema_name);

/// Whether a schema of this name decodes what a channel of samples of `kind` carries: the key
/// holder for a dispose or unregister, the type itself for data. Captures recorded before key
/// holders declare the whole type on their dispose and unregister channels.
bool schemaFitsKind(const std::string& schema_name, SampleKind kind);

}  // namespace monorail::dds
