#pragma once
// MCAP files (https://mcap.dev/spec, version 0): the capture format of monorail-record, read
// back by replay, reprocessing and reports, and by any MCAP reader (Foxglove, @mcap/core).
// Written here because Debian packages no MCAP library; zlib gives the CRC-32, zstd the chunk
// compression.
//
// Layout written: magic, header, then schemas and channels as they first appear (outside the
// chunks, so a file cut short keeps them), chunks each followed by their message indexes,
// data end; then the summary (schemas, channels, chunk indexes, statistics), summary offsets,
// footer and magic. A chunk is closed when it is full or when the writer is told to close it,
// and is flushed to the disk then: what a crash loses is the open chunk.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "monorail/navigation/result.hpp"

namespace monorail::mcap {

namespace detail {
class Encoder;
}

struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< the type's fully qualified name, e.g. monorail::FusedPose
  std::string encoding;  ///< e.g. omgidl
  std::string data;      ///< e.g. the IDL text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< e.g. cdr
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;         ///< per channel: 1, 2, 3, ...
  std::uint64_t log_time_ns = 0;      ///< when the recorder received it
  std::uint64_t publish_time_ns = 0;  ///< the sample's source timestamp
  std::vector<std::uint8_t> data;
};

/// A file kept in the capture beside the messages: a crane's configuration and survey, so
/// that the capture can be reprocessed as its services ran.
struct Attachment {
  std::string name;  ///< e.g. crane-1/crane.toml
  std::string media_type;
  std::uint64_t log_time_ns = 0;
  std::string data;
};

enum class Compression { kNone, kZstd };

struct WriterOptions {
  Compression compression = Compression::kZstd;
  std::size_t chunk_bytes = 1 << 20;  ///< a chunk is closed once this big, uncompressed, bytes
  bool sync_chunks = true;            ///< fdatasync after each chunk: a power loss keeps it
  std::string library = "monorail-nav";
  std::string profile = "";  ///< none of the well-known profiles: DDS with CDR
};

/// Writes one MCAP file. Not thread safe; the recorder's one thread owns it.
class Writer {
 public:
  static navigation::Result<std::unique_ptr<Writer>> open(const std::string& path,
                                                          const WriterOptions& options);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Adds a schema (written at once, outside the chunks); returns its id.
  navigation::Result<std::uint16_t> addSchema(const std::string& name, const std::string& encoding,
                                              const std::string& data);
  /// Adds a channel of a schema added before; returns its id.
  navigation::Result<std::uint16_t> addChannel(std::uint16_t schema_id, const std::string& topic,
                                               const std::string& message_encoding,
                                               const std::map<std::string, std::string>& metadata);
  /// Appends a message to the open chunk; closes the chunk when it is full. The sequence is
  /// the channel's next.
  navigation::Result<navigation::Success> write(std::uint16_t channel_id, std::uint64_t log_time_ns,
                                                std::uint64_t publish_time_ns,
                                                std::span<const std::uint8_t> data);
  /// Writes an attachment at once, outside the chunks.
  navigation::Result<navigation::Success> addAttachment(const Attachment& attachment);
  /// Writes out the open chunk, if it has messages, and flushes it to the disk.
  navigation::Result<navigation::Success> closeChunk();
  /// Closes the chunk, writes the summary and footer, closes the file. Once.
  navigation::Result<navigation::Success> finish();

  std::uint64_t messages() const { return message_count_; }
  std::uint64_t bytesWritten() const { return file_offset_; }
  std::uint64_t chunkBytesOpen() const { return chunk_.size(); }
  const std::string& path() const { return path_; }

 private:
  Writer(std::FILE* file, std::string path, const WriterOptions& options);
  navigation::Result<navigation::Success> writeOut(const std::vector<std::uint8_t>& bytes);
  navigation::Result<navigation::Success> writeChunkRecord();
  std::vector<std::uint8_t> dataEndRecord() const;
  /// The summary section, to lie at `summary_start` in the file: schemas, channels, chunk
  /// indexes, attachment indexes and statistics, a summary offset for each group, the footer
  /// and the closing magic.
  std::vector<std::uint8_t> summarySection(std::uint64_t summary_start) const;
  void encodeChunkIndexes(detail::Encoder& e) const;
  void encodeAttachmentIndexes(detail::Encoder& e) const;
  void encodeStatistics(detail::Encoder& e) const;
  /// Flushes (and syncs, with sync_chunks) and closes the file.
  navigation::Result<navigation::Success> closeFile();

  struct ChunkIndexEntry {
    std::uint64_t start_ns, end_ns, offset, length, compressed_size, uncompressed_size;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length;
  };

  std::FILE* file_;
  std::string path_;
  WriterOptions options_;
  std::uint64_t file_offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint32_t> sequences_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::vector<std::uint8_t> chunk_;  ///< the open chunk's records, uncompressed
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  struct AttachmentIndexEntry {
    std::uint64_t offset, length, log_time_ns, data_size;
    std::string name, media_type;
  };
  std::vector<AttachmentIndexEntry> attachment_indexes_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_ns_ = 0, end_ns_ = 0;
  bool finished_ = false;
};

/// What reading found wrong, at the byte offset in the file where it was found.
struct Problem {
  std::uint64_t offset = 0;
  std::string what;
};

/// What a reader is told, in file order. Messages come chunk by chunk, in the order written.
struct Visitor {
  std::function<void(const Schema&)> on_schema = [](const Schema&) {};
  std::function<void(const Channel&)> on_channel = [](const Channel&) {};
  std::function<void(const Message&)> on_message = [](const Message&) {};
  std::function<void(const Attachment&)> on_attachment = [](const Attachment&) {};
};

struct ReadSummary {
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;          ///< intact chunks read
  std::uint64_t chunks_skipped = 0;  ///< damaged chunks, left out
  bool complete = false;             ///< ends with data end, footer and magic
  std::vector<Problem> problems;     ///< each with its offset; empty for a sound file
};

/// Reads `path` from start to end, checking every length and CRC. A damaged chunk is left out
/// and reading goes on at the next intact one; a file cut short gives all it holds. Fails only
/// where the file cannot be opened or is not MCAP at all.
navigation::Result<ReadSummary> read(const std::string& path, const Visitor& visitor);

/// A whole capture in memory: what replay, reprocessing and reports work on.
struct Contents {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  ///< in log-time order; file order among equal times
  std::vector<Attachment> attachments;
  ReadSummary summary;
};
navigation::Result<Contents> readAll(const std::string& path);

/// "FILE: offset N: what" for each problem, one a line.
std::string describe(const std::string& path, const std::vector<Problem>& problems);

}  // namespace monorail::mcap
