#include "checkpoint.hpp"

#include <zlib.h>

#include "monorail/navigation/state_archive.hpp"

namespace monorail::nodes {

namespace {

constexpr char kMagic[4] = {'M', 'R', 'C', 'K'};

std::uint32_t crc32Of(const std::uint8_t* bytes, std::size_t size) {
  return static_cast<std::uint32_t>(
      ::crc32(::crc32(0L, Z_NULL, 0), bytes, static_cast<uInt>(size)));
}

/// The envelope's fields in order; the magic, the lengths and the CRC around them.
template <typename Archive>
void envelope(Archive& a, std::uint32_t& format, Checkpoint& c) {
  auto kind = static_cast<std::uint8_t>(c.kind);
  a(format, kind, c.fingerprint, c.run_id, c.sequence, c.t_ns);
  c.kind = static_cast<CheckpointKind>(kind);
}

}  // namespace

const char* toString(CheckpointKind kind) {
  return kind == CheckpointKind::kSins ? "SINS" : "fusion";
}

std::vector<std::uint8_t> encodeCheckpoint(const Checkpoint& checkpoint) {
  std::vector<std::uint8_t> bytes(std::begin(kMagic), std::end(kMagic));
  navigation::StateWriter writer(bytes);
  Checkpoint fields = checkpoint;
  std::uint32_t format = kCheckpointFormat;
  envelope(writer, format, fields);
  writer(fields.crane_id, fields.state);
  writer.integer(crc32Of(bytes.data(), bytes.size()));
  return bytes;
}

navigation::Result<Checkpoint> decodeCheckpoint(const std::vector<std::uint8_t>& bytes) {
  constexpr std::size_t kCrcBytes = 4;
  if (bytes.size() > kMaxCheckpointBytes) {
    return navigation::Error{std::to_string(bytes.size()) + " bytes, more than a checkpoint's " +
                             std::to_string(kMaxCheckpointBytes)};
  }
  if (bytes.size() < sizeof kMagic + kCrcBytes ||
      !std::equal(std::begin(kMagic), std::end(kMagic), bytes.begin())) {
    return navigation::Error{"not a checkpoint (no MRCK at its start)"};
  }
  navigation::StateReader crc_reader(bytes.data() + bytes.size() - kCrcBytes, kCrcBytes);
  std::uint32_t crc = 0;
  crc_reader.integer(crc);
  if (crc != crc32Of(bytes.data(), bytes.size() - kCrcBytes)) {
    return navigation::Error{"damaged: its CRC-32 does not match its bytes"};
  }
  navigation::StateReader reader(bytes.data() + sizeof kMagic,
                                 bytes.size() - sizeof kMagic - kCrcBytes);
  Checkpoint checkpoint;
  std::uint32_t format = 0;
  envelope(reader, format, checkpoint);
  if (reader.ok() && format != kCheckpointFormat) {
    return navigation::Error{"format " + std::to_string(format) + ", this build reads format " +
                             std::to_string(kCheckpointFormat)};
  }
  reader(checkpoint.crane_id, checkpoint.state);
  if (!reader.finished()) {
    return navigation::Error{"malformed: " +
                             (reader.ok() ? std::string("bytes left over") : reader.error())};
  }
  if (checkpoint.kind != CheckpointKind::kSins && checkpoint.kind != CheckpointKind::kFusion) {
    return navigation::Error{"of an unknown kind of state"};
  }
  return checkpoint;
}

navigation::Result<navigation::Success> checkFits(const Checkpoint& checkpoint, CheckpointKind kind,
                                                  const std::string& crane_id,
                                                  std::uint64_t fingerprint) {
  if (checkpoint.kind != kind) {
    return navigation::Error{std::string("a ") + toString(checkpoint.kind) + " checkpoint, not a " +
                             toString(kind) + " one"};
  }
  if (checkpoint.crane_id != crane_id) {
    return navigation::Error{"of crane '" + checkpoint.crane_id + "', not '" + crane_id + "'"};
  }
  if (checkpoint.fingerprint != fingerprint) {
    return navigation::Error{"of another configuration or survey (fingerprint " +
                             std::to_string(checkpoint.fingerprint) + ", this one " +
                             std::to_string(fingerprint) + ")"};
  }
  return navigation::Success{};
}

bool CheckpointClock::due(std::uint64_t run_id, std::int64_t t_ns) {
  constexpr std::int64_t kSecond_ns = 1'000'000'000;
  const std::int64_t second = t_ns / kSecond_ns;
  if (run_id == run_id_ && second == second_) return false;
  run_id_ = run_id;
  second_ = second;
  return true;
}

}  // namespace monorail::nodes
