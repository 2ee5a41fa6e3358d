#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>

#include "monorail/adapters/mcap.hpp"
#include "records.hpp"

namespace monorail::mcap {

namespace detail {
std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  // zlib's crc32 is the CRC-32 (ISO-HDLC) that MCAP names; it takes at most 4 GiB a call.
  return static_cast<std::uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(bytes.size())));
}
}  // namespace detail

using detail::Encoder;

namespace {

void encodeSchema(Encoder& e, const Schema& schema) {
  const std::size_t at = e.beginRecord(detail::kSchema);
  e.u16(schema.id);
  e.string(schema.name);
  e.string(schema.encoding);
  e.string(schema.data);  // bytes, uint32-prefixed, like a string
  e.endRecord(at);
}

void encodeChannel(Encoder& e, const Channel& channel) {
  const std::size_t at = e.beginRecord(detail::kChannel);
  e.u16(channel.id);
  e.u16(channel.schema_id);
  e.string(channel.topic);
  e.string(channel.message_encoding);
  e.stringMap(channel.metadata);
  e.endRecord(at);
}

std::string systemError(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

}  // namespace

navigation::Result<std::unique_ptr<Writer>> Writer::open(const std::string& path,
                                                         const WriterOptions& options) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return navigation::Error{systemError("cannot create", path)};
  std::unique_ptr<Writer> writer(new Writer(file, path, options));
  std::vector<std::uint8_t> start(std::begin(detail::kMagic), std::end(detail::kMagic));
  Encoder e(start);
  const std::size_t at = e.beginRecord(detail::kHeader);
  e.string(options.profile);
  e.string(options.library);
  e.endRecord(at);
  if (auto written = writer->writeOut(start); !written) return written.error();
  return writer;
}

Writer::Writer(std::FILE* file, std::string path, const WriterOptions& options)
    : file_(file), path_(std::move(path)), options_(options) {}

Writer::~Writer() {
  if (!finished_) static_cast<void>(finish());
}

navigation::Result<navigation::Success> Writer::writeOut(const std::vector<std::uint8_t>& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    return navigation::Error{systemError("cannot write", path_)};
  }
  file_offset_ += bytes.size();
  data_crc_ = detail::crc32(data_crc_, bytes);
  return navigation::Success{};
}

navigation::Result<std::uint16_t> Writer::addSchema(const std::string& name,
                                                    const std::string& encoding,
                                                    const std::string& data) {
  if (schemas_.size() >= 0xFFFE) return navigation::Error{path_ + ": too many schemas"};
  Schema schema{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  std::vector<std::uint8_t> bytes;
  Encoder e(bytes);
  encodeSchema(e, schema);
  if (auto written = writeOut(bytes); !written) return written.error();
  schemas_.push_back(std::move(schema));
  return schemas_.back().id;
}

navigation::Result<std::uint16_t> Writer::addChannel(
    std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
    const std::map<std::string, std::string>& metadata) {
  if (schema_id == 0 || schema_id > schemas_.size()) {
    return navigation::Error{path_ + ": channel '" + topic + "' names schema " +
                             std::to_string(schema_id) + ", which was not added"};
  }
  if (channels_.size() >= 0xFFFF) return navigation::Error{path_ + ": too many channels"};
  Channel channel{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding,
                  metadata};
  std::vector<std::uint8_t> bytes;
  Encoder e(bytes);
  encodeChannel(e, channel);
  if (auto written = writeOut(bytes); !written) return written.error();
  channels_.push_back(std::move(channel));
  return channels_.back().id;
}

navigation::Result<navigation::Success> Writer::write(std::uint16_t channel_id,
                                                      std::uint64_t log_time_ns,
                                                      std::uint64_t publish_time_ns,
                                                      std::span<const std::uint8_t> data) {
  if (channel_id >= channels_.size()) {
    return navigation::Error{path_ + ": a message of channel " + std::to_string(channel_id) +
                             ", which was not added"};
  }
  if (chunk_.empty() || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (chunk_.empty() || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Encoder e(chunk_);
  const std::size_t at = e.beginRecord(detail::kMessage);
  e.u16(channel_id);
  e.u32(++sequences_[channel_id]);
  e.u64(log_time_ns);
  e.u64(publish_time_ns);
  e.bytes(data);
  e.endRecord(at);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) return closeChunk();
  return navigation::Success{};
}

navigation::Result<navigation::Success> Writer::addAttachment(const Attachment& attachment) {
  std::vector<std::uint8_t> bytes;
  Encoder e(bytes);
  const std::size_t at = e.beginRecord(detail::kAttachment);
  e.u64(attachment.log_time_ns);
  e.u64(attachment.log_time_ns);  // create time: when it was attached
  e.string(attachment.name);
  e.string(attachment.media_type);
  e.u64(attachment.data.size());
  e.bytes({reinterpret_cast<const std::uint8_t*>(attachment.data.data()), attachment.data.size()});
  // The CRC covers the record's fields before it, from the log time on.
  e.u32(detail::crc32(0, std::span(bytes).subspan(at + 8)));
  e.endRecord(at);
  attachment_indexes_.push_back({file_offset_, bytes.size(), attachment.log_time_ns,
                                 attachment.data.size(), attachment.name, attachment.media_type});
  return writeOut(bytes);
}

navigation::Result<navigation::Success> Writer::writeChunkRecord() {
  std::vector<std::uint8_t> compressed;
  std::string compression;
  if (options_.compression == Compression::kZstd) {
    compression = "zstd";
    compressed.resize(ZSTD_compressBound(chunk_.size()));
    // Level 3, zstd's default: the recorder's one core keeps up with a fleet at it.
    const std::size_t n =
        ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), 3);
    if (ZSTD_isError(n)) {
      return navigation::Error{path_ + ": zstd: " + ZSTD_getErrorName(n)};
    }
    compressed.resize(n);
  }
  const std::vector<std::uint8_t>& records = compression.empty() ? chunk_ : compressed;

  std::vector<std::uint8_t> bytes;
  Encoder e(bytes);
  const std::size_t at = e.beginRecord(detail::kChunk);
  e.u64(chunk_start_ns_);
  e.u64(chunk_end_ns_);
  e.u64(chunk_.size());
  e.u32(detail::crc32(0, chunk_));
  e.string(compression);
  e.u64(records.size());
  e.bytes(records);
  e.endRecord(at);
  ChunkIndexEntry index{chunk_start_ns_, chunk_end_ns_, file_offset_, bytes.size(),
                        records.size(),  chunk_.size(), {},           0};
  const std::size_t indexes_start = bytes.size();
  for (const auto& [channel_id, entries] : chunk_index_) {
    index.message_index_offsets[channel_id] = file_offset_ + bytes.size();
    const std::size_t index_at = e.beginRecord(detail::kMessageIndex);
    e.u16(channel_id);
    e.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [log_time, offset] : entries) {
      e.u64(log_time);
      e.u64(offset);
    }
    e.endRecord(index_at);
  }
  index.message_index_length = bytes.size() - indexes_start;
  if (auto written = writeOut(bytes); !written) return written.error();
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  return navigation::Success{};
}

navigation::Result<navigation::Success> Writer::closeChunk() {
  if (chunk_.empty()) return navigation::Success{};
  if (auto written = writeChunkRecord(); !written) return written;
  if (std::fflush(file_) != 0) return navigation::Error{systemError("cannot flush", path_)};
  if (options_.sync_chunks && ::fdatasync(fileno(file_)) != 0) {
    return navigation::Error{systemError("cannot sync", path_)};
  }
  return navigation::Success{};
}

navigation::Result<navigation::Success> Writer::finish() {
  if (finished_) return navigation::Success{};
  finished_ = true;
  auto closed = closeChunk();
  // The data end, then the summary: its offsets say where it lies, just after the data end.
  std::vector<std::uint8_t> end = dataEndRecord();
  const std::vector<std::uint8_t> summary = summarySection(file_offset_ + end.size());
  end.insert(end.end(), summary.begin(), summary.end());
  auto written = writeOut(end);
  auto file_closed = closeFile();
  if (!closed) return closed;
  if (!written) return written;
  return file_closed;
}

/// The data end record: the CRC of all written before it.
std::vector<std::uint8_t> Writer::dataEndRecord() const {
  std::vector<std::uint8_t> end;
  Encoder e(end);
  const std::size_t at = e.beginRecord(detail::kDataEnd);
  e.u32(data_crc_);
  e.endRecord(at);
  return end;
}

std::vector<std::uint8_t> Writer::summarySection(std::uint64_t summary_start) const {
  std::vector<std::uint8_t> summary;
  Encoder s(summary);
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  // Each kind of record a group, where it has any, whose place a summary offset gives.
  const auto group = [&](detail::Opcode opcode, const auto& encodeRecords) {
    const std::size_t from = summary.size();
    encodeRecords();
    if (summary.size() > from)
      groups.push_back({opcode, summary_start + from, summary.size() - from});
  };
  group(detail::kSchema, [&] {
    for (const Schema& schema : schemas_) encodeSchema(s, schema);
  });
  group(detail::kChannel, [&] {
    for (const Channel& channel : channels_) encodeChannel(s, channel);
  });
  group(detail::kChunkIndex, [&] { encodeChunkIndexes(s); });
  group(detail::kAttachmentIndex, [&] { encodeAttachmentIndexes(s); });
  group(detail::kStatistics, [&] { encodeStatistics(s); });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const Group& g : groups) {
    const std::size_t at = s.beginRecord(detail::kSummaryOffset);
    s.u8(g.opcode);
    s.u64(g.start);
    s.u64(g.length);
    s.endRecord(at);
  }
  // The footer's CRC covers the summary up to and including the footer's own two offsets.
  s.u8(detail::kFooter);
  s.u64(20);
  s.u64(summary_start);
  s.u64(summary_offset_start);
  s.u32(detail::crc32(0, summary));
  s.bytes(detail::kMagic);
  return summary;
}

void Writer::encodeChunkIndexes(Encoder& s) const {
  for (const ChunkIndexEntry& index : chunk_indexes_) {
    const std::size_t at = s.beginRecord(detail::kChunkIndex);
    s.u64(index.start_ns);
    s.u64(index.end_ns);
    s.u64(index.offset);
    s.u64(index.length);
    s.u32(static_cast<std::uint32_t>(index.message_index_offsets.size() * 10));
    for (const auto& [channel_id, offset] : index.message_index_offsets) {
      s.u16(channel_id);
      s.u64(offset);
    }
    s.u64(index.message_index_length);
    s.string(options_.compression == Compression::kZstd ? "zstd" : "");
    s.u64(index.compressed_size);
    s.u64(index.uncompressed_size);
    s.endRecord(at);
  }
}

void Writer::encodeAttachmentIndexes(Encoder& s) const {
  for (const AttachmentIndexEntry& index : attachment_indexes_) {
    const std::size_t at = s.beginRecord(detail::kAttachmentIndex);
    s.u64(index.offset);
    s.u64(index.length);
    s.u64(index.log_time_ns);
    s.u64(index.log_time_ns);
    s.u64(index.data_size);
    s.string(index.name);
    s.string(index.media_type);
    s.endRecord(at);
  }
}

void Writer::encodeStatistics(Encoder& s) const {
  const std::size_t at = s.beginRecord(detail::kStatistics);
  s.u64(message_count_);
  s.u16(static_cast<std::uint16_t>(schemas_.size()));
  s.u32(static_cast<std::uint32_t>(channels_.size()));
  s.u32(static_cast<std::uint32_t>(attachment_indexes_.size()));
  s.u32(0);  // metadata
  s.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
  s.u64(start_ns_);
  s.u64(end_ns_);
  s.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
  for (const auto& [channel_id, count] : channel_counts_) {
    s.u16(channel_id);
    s.u64(count);
  }
  s.endRecord(at);
}

navigation::Result<navigation::Success> Writer::closeFile() {
  const bool flushed =
      std::fflush(file_) == 0 && (!options_.sync_chunks || ::fdatasync(fileno(file_)) == 0);
  const bool file_closed = std::fclose(file_) == 0;
  if (!flushed || !file_closed) return navigation::Error{systemError("cannot close", path_)};
  return navigation::Success{};
}

}  // namespace monorail::mcap
