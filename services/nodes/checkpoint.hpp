#pragma once
// A checkpoint: the whole state of a SINS or a fusion after one update, as bytes that a
// restarted service (from its file) or `monorail reprocess` (from a capture) takes up again.
// The envelope says whose state it is and of which configuration, and carries a CRC-32, so
// that a state of another crane, another configuration or survey, another layout, or damaged,
// is refused with the reason, never half-used.
//
// Layout, little-endian: "MRCK", format version (u32), kind (u8: 1 SINS, 2 fusion),
// configuration fingerprint (u64), run id (u64), update sequence (u64), sensor time (i64), crane
// id and state (each a u64 length and its bytes), CRC-32 of all before it (u32).
#include <cstdint>
#include <string>
#include <vector>

#include "monorail/navigation/result.hpp"
#include "monorail/navigation/state_archive.hpp"

namespace monorail::nodes {

enum class CheckpointKind : std::uint8_t { kSins = 1, kFusion = 2 };
const char* toString(CheckpointKind kind);

struct Checkpoint {
  CheckpointKind kind = CheckpointKind::kSins;
  std::string crane_id;
  /// Of the configuration and survey the state was computed with (service::fingerprint).
  std::uint64_t fingerprint = 0;
  std::uint64_t run_id = 0;
  std::uint64_t sequence = 0;  ///< of the update after which the state was taken
  std::int64_t t_ns = 0;       ///< sensor time of that update
  std::vector<std::uint8_t> state;
};

/// Bumped whenever a node's state changes its layout: an older checkpoint is then refused.
inline constexpr std::uint32_t kCheckpointFormat = 1;
/// A bound on the bytes of one checkpoint: the states are a few kilobytes.
inline constexpr std::size_t kMaxCheckpointBytes = 1u << 20;

std::vector<std::uint8_t> encodeCheckpoint(const Checkpoint& checkpoint);
/// The checkpoint, or why the bytes are not one (cut, damaged, another format).
navigation::Result<Checkpoint> decodeCheckpoint(const std::vector<std::uint8_t>& bytes);

/// Whether a checkpoint is one that a node of this kind, crane and configuration may take;
/// the error says what differs.
navigation::Result<navigation::Success> checkFits(const Checkpoint& checkpoint, CheckpointKind kind,
                                                  const std::string& crane_id,
                                                  std::uint64_t fingerprint);

/// The state of `node` (its archive function) in a checkpoint's envelope.
template <typename Node>
Checkpoint checkpointOf(Node& node, Checkpoint envelope) {
  navigation::StateWriter writer(envelope.state);
  node.archive(writer);
  return envelope;
}

/// Takes a checkpoint that fits (checkFits) into `node`: its state read first into `scratch`,
/// a node of the same settings, and once it reads whole into `node`, so that a state that does
/// not read leaves `node` as it was. The error names `whose` state it is.
template <typename Node>
navigation::Result<navigation::Success> readStateInto(
    Node& scratch, Node& node, const Checkpoint& checkpoint, CheckpointKind kind,
    const std::string& crane_id, std::uint64_t fingerprint, const std::string& whose) {
  if (auto fits = checkFits(checkpoint, kind, crane_id, fingerprint); !fits) return fits;
  for (Node* target : {&scratch, &node}) {
    navigation::StateReader reader(checkpoint.state.data(), checkpoint.state.size());
    target->archive(reader);
    if (!reader.finished()) {
      return navigation::Error{whose + " state does not read: " +
                               (reader.ok() ? std::string("bytes left over") : reader.error())};
    }
  }
  return navigation::Success{};
}

/// Checkpoints are taken after the first update of each new second of sensor time, and after
/// the first of each run (the SINS aligned, the fusion started): the SINS and the fusion then
/// take theirs after the same update.
class CheckpointClock {
 public:
  bool due(std::uint64_t run_id, std::int64_t t_ns);

  template <typename Archive>
  void archive(Archive& a) {
    a(run_id_, second_);
  }

 private:
  std::uint64_t run_id_ = 0;
  std::int64_t second_ = 0;
};

}  // namespace monorail::nodes
