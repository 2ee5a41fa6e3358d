// The CDR codec, the recorded-QoS metadata, the key reader of replay and the channels' schemas:
// what comes out of a capture is checked, and bad bytes or metadata are errors that say what,
// never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "monorail/adapters/dds/capture_schemas.hpp"
#include "monorail/adapters/dds/cdr.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/adapters/dds/endpoints.hpp"
#include "monorail/adapters/dds/raw_cdr.hpp"

namespace monorail::dds {
namespace {

monorail_FusedPose pose() {
  monorail_FusedPose p{};
  std::strcpy(p.crane_id, "crane-7");
  p.t_ns = 123'456'789;
  p.status = monorail_POSE_NAVIGATING;
  p.chainage_m = 375.825;
  p.sigma_chainage_m = 0.012;
  p.q_nb[0] = 1.0;
  return p;
}

TEST(CdrCodec, AFusedPoseRoundTripsBitForBit) {
  const monorail_FusedPose sent = pose();
  const std::vector<std::uint8_t> cdr = encode(sent);
  // XCDR1 little endian, padded to 4 with the padding's length in the options.
  ASSERT_GE(cdr.size(), 4u);
  EXPECT_EQ(cdr[1], 0x01);
  EXPECT_EQ(cdr.size() % 4, 0u);
  auto back = decode<monorail_FusedPose>(cdr);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_STREQ(back.value()->crane_id, "crane-7");
  EXPECT_EQ(back.value()->t_ns, sent.t_ns);
  EXPECT_EQ(back.value()->chainage_m, sent.chainage_m);
  EXPECT_EQ(encode(*back.value()), cdr);
}

TEST(CdrCodec, AnImuBatchWithItsSequenceRoundTrips) {
  monorail_ImuBatch batch{};
  std::strcpy(batch.crane_id, "crane-1");
  monorail_ImuIncrement samples[3] = {};
  for (int i = 0; i < 3; ++i) {
    samples[i].t_ns = 10'000'000LL * (i + 1);
    samples[i].dv_mps[2] = 0.098 * (i + 1);
  }
  batch.samples._buffer = samples;
  batch.samples._length = 3;
  batch.samples._maximum = 3;
  const auto cdr = encode(batch);
  auto back = decode<monorail_ImuBatch>(cdr);
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back.value()->samples._length, 3u);
  EXPECT_EQ(back.value()->samples._buffer[2].dv_mps[2], samples[2].dv_mps[2]);
}

TEST(DriveStateCodec, ADriveReadingCrossesTheWireAndBadOnesAreNamed) {
  navigation::DriveReading reading;
  reading.t_ns = 300'020'000'000;
  reading.encoder_count = 4294967290U;
  reading.brake = navigation::BrakeState::kApplied;
  reading.mode = navigation::DriveMode::kStopped;
  reading.fault_flags = navigation::kDriveFaultTraction;
  monorail_DriveState sample;
  toDds("crane-2", 17, reading, sample);
  auto cdr = encode(sample);
  auto decoded = decode<monorail_DriveState>(cdr);
  ASSERT_TRUE(decoded) << decoded.error().message;
  auto back = fromDds(*decoded.value());
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back.value().t_ns, reading.t_ns);
  EXPECT_EQ(back.value().encoder_count, reading.encoder_count);
  EXPECT_FALSE(back.value().wheel_speed_mps);
  EXPECT_EQ(back.value().brake, navigation::BrakeState::kApplied);
  EXPECT_EQ(back.value().mode, navigation::DriveMode::kStopped);
  EXPECT_EQ(back.value().fault_flags, navigation::kDriveFaultTraction);

  monorail_DriveState bad = sample;
  bad.has_wheel_speed = true;
  bad.wheel_speed_mps = std::nan("");
  EXPECT_FALSE(fromDds(bad));  // both a count and a speed
  bad.has_encoder_count = false;
  auto speed = fromDds(bad);
  ASSERT_FALSE(speed);
  EXPECT_NE(speed.error().message.find("DriveState crane 'crane-2' sequence 17: wheel_speed_mps"),
            std::string::npos)
      << speed.error().message;
  bad = sample;
  const std::int32_t unknown = 7;  // as a foreign writer may put it on the wire
  std::memcpy(&bad.brake, &unknown, sizeof unknown);
  auto brake = fromDds(bad);
  ASSERT_FALSE(brake);
  EXPECT_NE(brake.error().message.find("unknown brake state 7"), std::string::npos);
}

TEST(CdrCodec, TruncatedOrGarbageBytesAreErrorsNamingTheType) {
  const auto cdr = encode(pose());
  for (std::size_t n :
       {std::size_t{0}, std::size_t{3}, std::size_t{4}, std::size_t{12}, cdr.size() - 5}) {
    auto cut = decode<monorail_FusedPose>(std::span(cdr.data(), n));
    ASSERT_FALSE(cut) << n << " bytes";
    EXPECT_NE(cut.error().message.find("monorail::FusedPose"), std::string::npos);
  }
  // A string length far past the end: the bound check refuses it.
  std::vector<std::uint8_t> lying = cdr;
  lying[4] = 0xFF;
  lying[5] = 0xFF;
  EXPECT_FALSE(decode<monorail_FusedPose>(lying));
  std::uint32_t state = 7;  // a fixed LCG: reproducible garbage
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> garbage = {0x00, 0x01, 0x00, 0x00};
    for (int i = 0; i < 64; ++i) {
      state = state * 1664525u + 1013904223u;
      garbage.push_back(static_cast<std::uint8_t>(state >> 24));
    }
    auto decoded = decode<monorail_ImuBatch>(garbage);  // must not crash, either way
    static_cast<void>(decoded);
  }
}

// XCDR2 big endian, as another vendor's writer may send it: 8-byte values aligned to 4.
class Xcdr2BigEndian {
 public:
  Xcdr2BigEndian() : bytes_{0x00, 0x06, 0x00, 0x00} {}
  Xcdr2BigEndian& string(const char* text) {
    const auto length = static_cast<std::uint32_t>(std::strlen(text) + 1);
    unsigned32(length);
    bytes_.insert(bytes_.end(), text, text + length);
    return *this;
  }
  Xcdr2BigEndian& unsigned32(std::uint32_t value) { return bigEndian(value, 4); }
  Xcdr2BigEndian& unsigned64(std::uint64_t value) { return bigEndian(value, 8); }
  Xcdr2BigEndian& real(double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    return unsigned64(bits);
  }
  std::vector<std::uint8_t> cutTo(std::size_t body_bytes) const {
    return {bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(4 + body_bytes)};
  }
  std::size_t bodySize() const { return bytes_.size() - 4; }

 private:
  Xcdr2BigEndian& bigEndian(std::uint64_t value, int width) {
    while (bodySize() % 4 != 0) bytes_.push_back(0);
    for (int shift = 8 * (width - 1); shift >= 0; shift -= 8) {
      bytes_.push_back(static_cast<std::uint8_t>(value >> shift));
    }
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

TEST(CdrCodec, Xcdr2BigEndianSamplesDecodeAndOnesCutInsideADoubleAreRefused) {
  Xcdr2BigEndian truth;
  truth.string("crane-1").unsigned64(5'000'000'000).real(120.25).real(1.5);
  auto whole = decode<monorail_CraneTruth>(truth.cutTo(truth.bodySize()));
  ASSERT_TRUE(whole) << whole.error().message;
  EXPECT_STREQ(whole.value()->crane_id, "crane-1");
  EXPECT_EQ(whole.value()->chainage_m, 120.25);
  EXPECT_EQ(whole.value()->speed_mps, 1.5);
  // Cyclone 0.10.2 checks 4 of the last double's 8 bytes: half of it passes its check.
  auto cut = decode<monorail_CraneTruth>(truth.cutTo(truth.bodySize() - 4));
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().message.find("end inside an 8-byte value"), std::string::npos)
      << cut.error().message;

  Xcdr2BigEndian correction;
  correction.string("crane-1").unsigned64(3).unsigned64(41).unsigned64(5'000'000'000);
  for (int i = 0; i < 16; ++i) correction.real(0.5 * i);
  ASSERT_TRUE(decode<monorail_NavCorrection>(correction.cutTo(correction.bodySize())));
  // accel_bias_mps2[3] with 12 of its 24 bytes: room for three 4-byte values is what is checked.
  EXPECT_FALSE(decode<monorail_NavCorrection>(correction.cutTo(correction.bodySize() - 12)));

  // alignment_covariance, 225 doubles, with half its bytes: the overrun is 900 bytes.
  Xcdr2BigEndian state;
  state.string("crane-1").unsigned64(3).unsigned64(41).unsigned64(5'000'000'000).unsigned64(0);
  state.unsigned32(monorail_NAV_ALIGNED);
  for (int i = 0; i < 20; ++i) state.real(0.25 * i);
  state.unsigned64(10'000'000).unsigned32(225);
  for (int i = 0; i < 225; ++i) state.real(1e-6 * i);
  auto aligned = decode<monorail_NavState>(state.cutTo(state.bodySize()));
  ASSERT_TRUE(aligned) << aligned.error().message;
  EXPECT_EQ(aligned.value()->alignment_covariance._length, 225u);
  EXPECT_EQ(aligned.value()->alignment_covariance._buffer[224], 1e-6 * 224);
  EXPECT_FALSE(decode<monorail_NavState>(state.cutTo(state.bodySize() - 225 * 4)));
}

TEST(RecordedQos, TheTopicsQosRoundTripsThroughMetadata) {
  for (const TopicInfo& topic : projectTopics()) {
    Qos qos = endpointQos(topic.kind, "crane-3");
    const auto metadata = qosToMetadata(qos.get());
    EXPECT_EQ(metadata.at("partition"), "crane-3");
    auto back = qosFromMetadata(metadata);
    ASSERT_TRUE(back) << topic.name << ": " << back.error().message;
    // Back, every policy is set: those the topic leaves unset come back as their default.
    const auto again = qosToMetadata(back.value().get());
    for (const auto& [key, value] : metadata)
      EXPECT_EQ(again.at(key), value) << topic.name << " " << key;
    for (const char* key : {"deadline_ns", "lease_ns"}) {
      if (!metadata.contains(key)) {
        EXPECT_EQ(again.at(key), "infinite") << topic.name << " " << key;
      }
    }
  }
}

TEST(RecordedQos, BadMetadataNamesKeyAndValue) {
  auto bad = qosFromMetadata({{"reliability", "sometimes"}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("reliability 'sometimes'"), std::string::npos);
  auto negative = qosFromMetadata({{"deadline_ns", "-5"}});
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("deadline_ns"), std::string::npos);
  EXPECT_FALSE(qosFromMetadata({{"history", "keep_last"}, {"history_depth", "0"}}));
}

TEST(ReplayKeys, TheLeadingStringsOfAStopTargetAreItsKey) {
  monorail_StopTarget target{};
  std::strcpy(target.crane_id, "crane-2");
  std::strcpy(target.target_id, "stop-9");
  const auto key = leadingStrings(encode(target), 2);
  ASSERT_TRUE(key);
  EXPECT_EQ((*key)[0], "crane-2");
  EXPECT_EQ((*key)[1], "stop-9");
  EXPECT_EQ(keyStringsOf("monorail::StopTarget"), 2);
  EXPECT_EQ(keyStringsOf("monorail::ImuBatch"), 1);
  EXPECT_EQ(keyStringsOf("other::Type"), 0);
  const std::vector<std::uint8_t> cut = {0x00, 0x01, 0x00, 0x00, 0x20, 0x00, 0x00, 0x00, 'c'};
  EXPECT_FALSE(leadingStrings(cut, 1));
}

TEST(ChannelSchemas, DataChannelsDeclareTheTypeInTheProjectsIdl) {
  for (const TopicInfo& topic : projectTopics()) {
    auto schema = channelSchemaOf(topic, SampleKind::kData);
    ASSERT_TRUE(schema) << topic.name << ": " << schema.error().message;
    EXPECT_EQ(schema.value().name, topic.descriptor->m_typename);
    EXPECT_EQ(schema.value().idl, projectIdl());
  }
}

TEST(ChannelSchemas, AStopTargetsDisposeDeclaresItsKeyHolder) {
  auto schema = channelSchemaOf(*projectTopicNamed("StopTarget"), SampleKind::kDispose);
  ASSERT_TRUE(schema) << schema.error().message;
  EXPECT_EQ(schema.value().name, "monorail::StopTargetKeyHolder");
  // The key members in the type's order with their bounds (string<32> counts 32 characters;
  // the descriptor's bound of 33 counts the NUL), @final as the type.
  EXPECT_EQ(schema.value().idl,
            "// The key holder of monorail::StopTarget (DDS-XTypes 1.3, 7.6.8): what its disposes "
            "and unregisters carry.\n"
            "module monorail {\n"
            "  @final\n"
            "  struct StopTargetKeyHolder {\n"
            "    @key string<32> crane_id;\n"
            "    @key string<32> target_id;\n"
            "  };\n"
            "};\n");
}

TEST(ChannelSchemas, EveryTopicsKeyHolderHoldsItsKeysInOrder) {
  for (const TopicInfo& topic : projectTopics()) {
    auto schema = channelSchemaOf(topic, SampleKind::kUnregister);
    ASSERT_TRUE(schema) << topic.name << ": " << schema.error().message;
    EXPECT_EQ(schema.value().name, std::string(topic.descriptor->m_typename) + "KeyHolder");
    const std::string& holder = schema.value().idl;
    std::size_t at = 0;
    for (std::uint32_t k = 0; k < topic.descriptor->m_nkeys; ++k) {
      const std::string member = std::string(" ") + topic.descriptor->m_keys[k].m_name + ";\n";
      const std::size_t found = holder.find(member, at);
      ASSERT_NE(found, std::string::npos) << topic.name << ": key " << member;
      at = found + member.size();
    }
    // As many members as keys: each member line is a key.
    std::size_t members = 0;
    for (std::size_t i = holder.find("@key"); i != std::string::npos;
         i = holder.find("@key", i + 1))
      ++members;
    EXPECT_EQ(members, topic.descriptor->m_nkeys) << topic.name;
  }
}

TEST(ChannelSchemas, AKeyHolderNamesTheTypeItHoldsTheKeyOf) {
  EXPECT_EQ(ddsTypeOfSchema("monorail::StopTargetKeyHolder"), "monorail::StopTarget");
  EXPECT_EQ(ddsTypeOfSchema("monorail::StopTarget"), "monorail::StopTarget");
  // Not a project type's key holder: the name as it is.
  EXPECT_EQ(ddsTypeOfSchema("other::TypeKeyHolder"), "other::TypeKeyHolder");
  EXPECT_TRUE(schemaFitsKind("monorail::ImuBatch", SampleKind::kData));
  EXPECT_TRUE(schemaFitsKind("monorail::ImuBatchKeyHolder", SampleKind::kDispose));
  EXPECT_TRUE(schemaFitsKind("monorail::ImuBatchKeyHolder", SampleKind::kUnregister));
  // A capture recorded before key holders: the whole type on a dispose channel.
  EXPECT_FALSE(schemaFitsKind("monorail::ImuBatch", SampleKind::kDispose));
  EXPECT_FALSE(schemaFitsKind("monorail::ImuBatchKeyHolder", SampleKind::kData));
  EXPECT_EQ(projectTopicNamed("NoSuchTopic"), nullptr);
}

}  // namespace
}  // namespace monorail::dds
