// MCAP writer and reader: what is written reads back; damaged files give every intact chunk
// and name the offset of what is wrong. (The tests of tests/capture/ check our files with an
// MCAP reader that is not ours.)
#include "monorail/adapters/mcap.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace monorail::mcap {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mcap_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<std::uint8_t> payload(int i) {
  std::vector<std::uint8_t> data(40 + i % 7);
  for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(i * 31 + k);
  return data;
}

/// Writes `count` messages over two channels, in chunks of about 1 KiB: about 20 chunks.
void writeFile(const std::string& path, Compression compression, int count = 400) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_bytes = 1024;
  options.sync_chunks = false;
  auto writer = Writer::open(path, options);
  ASSERT_TRUE(writer) << writer.error().message;
  auto& w = *writer.value();
  const auto schema =
      w.addSchema("monorail::Test", "omgidl", "module monorail { struct Test { long x; }; };");
  ASSERT_TRUE(schema);
  const auto a = w.addChannel(schema.value(), "A", "cdr", {{"qos", "reliable"}});
  const auto b = w.addChannel(schema.value(), "B", "cdr", {});
  ASSERT_TRUE(a && b);
  for (int i = 0; i < count; ++i) {
    const auto data = payload(i);
    ASSERT_TRUE(w.write(i % 3 == 0 ? b.value() : a.value(), 1000 + i, 500 + i, data));
    if (i == count / 2) {
      ASSERT_TRUE(w.addAttachment({"crane-1/crane.toml", "application/toml", 77, "[service]\n"}));
    }
  }
  ASSERT_TRUE(w.finish());
}

struct Collected {
  std::vector<Attachment> attachments;
  std::vector<Channel> channels;
  std::vector<Message> messages;
  ReadSummary summary;
};

Collected readAll(const std::string& path) {
  Collected c;
  Visitor visitor;
  visitor.on_attachment = [&](const Attachment& a) { c.attachments.push_back(a); };
  visitor.on_channel = [&](const Channel& ch) { c.channels.push_back(ch); };
  visitor.on_message = [&](const Message& m) { c.messages.push_back(m); };
  auto summary = read(path, visitor);
  EXPECT_TRUE(summary) << (summary ? "" : summary.error().message);
  if (summary) c.summary = summary.value();
  return c;
}

std::vector<char> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, ReadsBackEveryMessageInOrderWithItsTimesAndChannel) {
  const std::string path = tempPath("roundtrip");
  writeFile(path, GetParam());
  const Collected c = readAll(path);
  EXPECT_TRUE(c.summary.complete) << describe(path, c.summary.problems);
  ASSERT_EQ(c.channels.size(), 2u);
  EXPECT_EQ(c.channels[0].metadata.at("qos"), "reliable");
  ASSERT_EQ(c.messages.size(), 400u);
  EXPECT_GT(c.summary.chunks, 5u);
  ASSERT_EQ(c.attachments.size(), 1u);
  EXPECT_EQ(c.attachments[0].name, "crane-1/crane.toml");
  EXPECT_EQ(c.attachments[0].data, "[service]\n");
  EXPECT_EQ(c.attachments[0].log_time_ns, 77u);
  std::uint32_t sequence_a = 0, sequence_b = 0;
  for (int i = 0; i < 400; ++i) {
    const Message& m = c.messages[i];
    EXPECT_EQ(m.log_time_ns, 1000u + i);
    EXPECT_EQ(m.publish_time_ns, 500u + i);
    EXPECT_EQ(m.data, payload(i));
    EXPECT_EQ(m.sequence, i % 3 == 0 ? ++sequence_b : ++sequence_a);
  }
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd));

TEST(McapDamaged, ACutShortFileGivesEveryWholeChunkAndSaysWhere) {
  const std::string path = tempPath("cut");
  writeFile(path, Compression::kZstd);
  const auto bytes = fileBytes(path);
  const Collected whole = readAll(path);
  // Cut anywhere in the data section: the messages read are a prefix of the whole, and only
  // the chunk the cut falls in is lost (at most 1 KiB of records: about 20 messages).
  for (std::size_t cut = 100; cut < bytes.size(); cut += bytes.size() / 13) {
    writeBytes(path, {bytes.begin(), bytes.begin() + static_cast<long>(cut)});
    const Collected c = readAll(path);
    EXPECT_FALSE(c.summary.complete);
    ASSERT_FALSE(c.summary.problems.empty()) << "cut at " << cut;
    EXPECT_LE(c.summary.problems.front().offset, cut);
    ASSERT_LE(c.messages.size(), whole.messages.size());
    for (std::size_t i = 0; i < c.messages.size(); ++i) {
      EXPECT_EQ(c.messages[i].data, whole.messages[i].data);
    }
    EXPECT_GE(c.messages.size() + 30, whole.messages.size() * cut / bytes.size()) << cut;
  }
  std::filesystem::remove(path);
}

TEST(McapDamaged, ACorruptChunkIsLeftOutAndTheOthersAreRead) {
  const std::string path = tempPath("corrupt");
  writeFile(path, Compression::kNone);
  auto bytes = fileBytes(path);
  const Collected whole = readAll(path);
  const std::size_t middle = bytes.size() / 2;
  bytes[middle] = static_cast<char>(bytes[middle] ^ 0x5A);
  writeBytes(path, bytes);
  const Collected c = readAll(path);
  ASSERT_FALSE(c.summary.problems.empty());
  EXPECT_NE(describe(path, c.summary.problems).find("offset"), std::string::npos);
  EXPECT_FALSE(c.summary.complete);
  // One chunk of about 20 messages lost, the rest recovered.
  EXPECT_LT(c.messages.size(), whole.messages.size());
  EXPECT_GT(c.messages.size(), whole.messages.size() - 40);
  std::filesystem::remove(path);
}

TEST(McapDamaged, ACorruptLengthFieldStillRecoversTheChunksAfterIt) {
  const std::string path = tempPath("length");
  writeFile(path, Compression::kZstd);
  auto bytes = fileBytes(path);
  const Collected whole = readAll(path);
  // The first chunk record's length: make it point far past the end.
  std::size_t at = 0;
  for (std::size_t i = 8; i + 9 < bytes.size(); ++i) {
    if (bytes[i] == 0x06 && bytes[i + 8] == 0 && bytes[i + 7] == 0) {
      at = i;
      break;
    }
  }
  ASSERT_GT(at, 0u);
  bytes[at + 6] = static_cast<char>(0x7F);
  writeBytes(path, bytes);
  const Collected c = readAll(path);
  ASSERT_FALSE(c.summary.problems.empty());
  EXPECT_EQ(c.summary.problems.front().offset, at);
  EXPECT_GT(c.messages.size(), whole.messages.size() - 40);
  std::filesystem::remove(path);
}

TEST(McapDamaged, AForeignFileIsRefusedAtOffsetZero) {
  const std::string path = tempPath("foreign");
  std::ofstream(path) << "t_ns,dtheta_x\n1,2\n";
  const auto result = read(path, Visitor{});
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("offset 0: not an MCAP file"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_FALSE(read(path, Visitor{}));  // gone: cannot open, says so
}

TEST(McapDamaged, RandomGarbageAfterTheMagicNeverCrashes) {
  const std::string path = tempPath("garbage");
  std::vector<char> bytes = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  std::uint32_t state = 12345;  // a fixed LCG: reproducible garbage
  for (int i = 0; i < 20000; ++i) {
    state = state * 1664525u + 1013904223u;
    bytes.push_back(static_cast<char>(state >> 24));
  }
  writeBytes(path, bytes);
  const Collected c = readAll(path);
  EXPECT_FALSE(c.summary.complete);
  EXPECT_FALSE(c.summary.problems.empty());
  EXPECT_TRUE(c.messages.empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace monorail::mcap
