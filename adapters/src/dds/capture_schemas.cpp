#include "monorail/adapters/dds/capture_schemas.hpp"

#include <dds/ddsc/dds_opcodes.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace monorail::dds {

namespace {

constexpr const char* kKeyHolderSuffix = "KeyHolder";

/// "monorail::StopTarget": {"monorail", "StopTarget"}.
std::vector<std::string> scopedName(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t at; (at = name.find("::", from)) != std::string::npos; from = at + 2) {
    parts.push_back(name.substr(from, at - from));
  }
  parts.push_back(name.substr(from));
  return parts;
}

/// The IDL type of a primitive or string member, from its ADR instruction; nothing for the
/// kinds a key holder here does not describe (enums, structs, arrays, ...).
std::optional<std::string> memberType(const std::uint32_t* adr) {
  const std::uint32_t op = adr[0];
  const bool is_signed = (op & DDS_OP_FLAG_SGN) != 0;
  const bool floating = (op & DDS_OP_FLAG_FP) != 0;
  switch (DDS_OP_TYPE(op)) {
    case DDS_OP_VAL_BST:
      // The bound the descriptor holds counts the terminating NUL.
      return "string<" + std::to_string(adr[2] - 1) + ">";
    case DDS_OP_VAL_STR:
      return "string";
    case DDS_OP_VAL_BLN:
      return "boolean";
    case DDS_OP_VAL_1BY:
      return is_signed ? "int8" : "uint8";
    case DDS_OP_VAL_2BY:
      return is_signed ? "short" : "unsigned short";
    case DDS_OP_VAL_4BY:
      return floating ? "float" : is_signed ? "long" : "unsigned long";
    case DDS_OP_VAL_8BY:
      return floating ? "double" : is_signed ? "long long" : "unsigned long long";
    default:
      return std::nullopt;
  }
}

/// Whether the type is @final, from its first instruction: neither a delimited (DLC) nor a
/// parameter-list (PLC) header.
bool isFinal(const dds_topic_descriptor_t& descriptor) {
  const std::uint32_t first = descriptor.m_ops[0];
  return DDS_OP(first) != DDS_OP_DLC && DDS_OP(first) != DDS_OP_PLC;
}

/// The key holder of the topic's type, in its module, as IDL that stands alone (its members'
/// types are primitives and strings): the key members in the order the descriptor lists them,
/// which is the order Cyclone serialises them in.
navigation::Result<std::string> keyHolderIdl(const TopicInfo& topic) {
  const dds_topic_descriptor_t& descriptor = *topic.descriptor;
  const std::vector<std::string> scope = scopedName(descriptor.m_typename);
  if (descriptor.m_nkeys == 0) {
    return navigation::Error{std::string(descriptor.m_typename) + " has no key to hold"};
  }
  // How Cyclone frames the key-only sample of an @appendable or @mutable type, and which member
  // ids a @mutable key holder would keep, is not checked against a reader: refused until it is.
  if (!isFinal(descriptor)) {
    return navigation::Error{std::string(descriptor.m_typename) +
                             ": not @final, and a key holder is described for @final types only"};
  }
  std::string members;
  for (std::uint32_t k = 0; k < descriptor.m_nkeys; ++k) {
    const dds_key_descriptor_t& key = descriptor.m_keys[k];
    // DDS_OP_KOF | n, then the n instruction offsets of the path to the key member: one for a
    // member of the type itself.
    const std::uint32_t kof = descriptor.m_ops[key.m_offset];
    const auto type = DDS_OP(kof) == DDS_OP_KOF && (kof & 0xFFFFu) == 1
                          ? memberType(descriptor.m_ops + descriptor.m_ops[key.m_offset + 1])
                          : std::nullopt;
    if (!type) {
      return navigation::Error{
          std::string("key member '") + key.m_name + "' of " + descriptor.m_typename +
          ": not a string or primitive of the type itself, which no key holder "
          "of a capture describes"};
    }
    members += "    @key " + *type + " " + key.m_name + ";\n";
  }
  std::string idl = "// The key holder of " + std::string(descriptor.m_typename) +
                    " (DDS-XTypes 1.3, 7.6.8): what its disposes and unregisters carry.\n";
  for (std::size_t i = 0; i + 1 < scope.size(); ++i) idl += "module " + scope[i] + " {\n";
  idl += std::string("  @final\n  struct ") + scope.back() + kKeyHolderSuffix + " {\n" + members +
         "  };\n";
  for (std::size_t i = 0; i + 1 < scope.size(); ++i) idl += "};\n";
  return idl;
}

}  // namespace

navigation::Result<ChannelSchema> channelSchemaOf(const TopicInfo& topic, SampleKind kind) {
  const std::string type = topic.descriptor->m_typename;
  if (kind == SampleKind::kData) return ChannelSchema{type, projectIdl()};
  auto key_holder = keyHolderIdl(topic);
  if (!key_holder) return key_holder.error();
  return ChannelSchema{type + kKeyHolderSuffix, key_holder.value()};
}

const TopicInfo* projectTopicNamed(const std::string& name) {
  const auto topics = projectTopics();
  const auto it = std::find_if(topics.begin(), topics.end(),
                               [&](const TopicInfo& t) { return name == t.name; });
  return it == topics.end() ? nullptr : &*it;
}

std::string ddsTypeOfSchema(const std::string& schema_name) {
  const std::string suffix = kKeyHolderSuffix;
  if (!schema_name.ends_with(suffix)) return schema_name;
  const std::string held = schema_name.substr(0, schema_name.size() - suffix.size());
  const auto topics = projectTopics();
  const bool known = std::any_of(topics.begin(), topics.end(), [&](const TopicInfo& t) {
    return held == t.descriptor->m_typename;
  });
  return known ? held : schema_name;
}

bool schemaFitsKind(const std::string& schema_name, SampleKind kind) {
  const bool key_holder = ddsTypeOfSchema(schema_name) != schema_name;
  return key_holder == (kind != SampleKind::kData);
}

}  // namespace monorail::dds
