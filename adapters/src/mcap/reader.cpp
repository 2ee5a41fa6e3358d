// Reads MCAP files front to back. The lengths and CRCs are trusted only once checked: a file
// cut short, a damaged chunk or a corrupted length is a Problem at its offset, and reading
// goes on at the next chunk that checks out, so every intact chunk is recovered.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <sstream>

#include "monorail/adapters/mcap.hpp"
#include "records.hpp"

namespace monorail::mcap {

using detail::Decoder;

namespace {

/// The file's bytes, mapped read-only.
class MappedFile {
 public:
  static navigation::Result<std::unique_ptr<MappedFile>> open(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return navigation::Error{"cannot open " + path + ": " + std::strerror(errno)};
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      return navigation::Error{"cannot stat " + path + ": " + std::strerror(errno)};
    }
    std::unique_ptr<MappedFile> file(new MappedFile());
    file->size_ = static_cast<std::size_t>(st.st_size);
    if (file->size_ > 0) {
      void* data = ::mmap(nullptr, file->size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (data == MAP_FAILED) {
        ::close(fd);
        return navigation::Error{"cannot map " + path + ": " + std::strerror(errno)};
      }
      file->data_ = static_cast<const std::uint8_t*>(data);
    }
    ::close(fd);
    return file;
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  }
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  MappedFile() = default;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Decompresses a zstd chunk into `out`, which grows only as output comes and never past one
/// byte more than `size`: a chunk or frame claiming more than its data makes allocates nothing
/// for the claim (found by fuzzing: a chunk claiming 4 GB). Several frames, and frames without
/// their size, are read too. An error in words, or nullopt.
std::optional<std::string> decompressZstd(std::span<const std::uint8_t> in, std::uint64_t size,
                                          std::vector<std::uint8_t>& out) {
  const std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> context(ZSTD_createDCtx(),
                                                                        ZSTD_freeDCtx);
  if (!context) return "zstd: no memory for a context";
  constexpr std::uint64_t kGrowth = std::uint64_t{1} << 20;
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  std::size_t produced = 0;
  std::size_t unfinished = 1;  // nonzero while a frame is not decoded to its end
  while (input.pos < input.size || unfinished != 0) {
    if (produced == out.size()) {
      if (produced > size) return "decompressed past the size it states";
      out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(size + 1, produced + kGrowth)));
    }
    ZSTD_outBuffer output{out.data(), out.size(), produced};
    const std::size_t consumed = input.pos;
    unfinished = ZSTD_decompressStream(context.get(), &output, &input);
    if (ZSTD_isError(unfinished)) return std::string("zstd: ") + ZSTD_getErrorName(unfinished);
    const bool progress = output.pos > produced || input.pos > consumed;
    produced = output.pos;
    if (!progress) return "a zstd frame cut short";
  }
  out.resize(produced);
  if (produced != size) return "decompressed to a size other than it says";
  return std::nullopt;
}

std::string opcodeName(std::uint8_t op) {
  std::ostringstream out;
  out << "0x" << std::hex << static_cast<int>(op);
  return out.str();
}

constexpr std::uint64_t kRecordHeader = 9;  // opcode and length

class FileReader {
 public:
  FileReader(std::span<const std::uint8_t> bytes, const Visitor& visitor)
      : bytes_(bytes), visitor_(visitor) {}

  ReadSummary read() {
    std::uint64_t at = sizeof(detail::kMagic);
    while (at < bytes_.size() && !data_end_) {
      const auto next = record(at);
      at = next ? *next : resync(at);
    }
    if (data_end_) checkTail(at);
    return std::move(summary_);
  }

 private:
  void problem(std::uint64_t offset, std::string what) {
    summary_.problems.push_back({offset, std::move(what)});
  }

  /// Handles the record at `at`; the offset after it, or nothing where it cannot be trusted.
  std::optional<std::uint64_t> record(std::uint64_t at) {
    if (bytes_.size() - at < kRecordHeader) {
      problem(at, "cut short inside a record's opcode and length");
      return bytes_.size();
    }
    Decoder head(bytes_.subspan(at, kRecordHeader));
    const std::uint8_t op = head.u8();
    const std::uint64_t length = head.u64();
    const std::uint64_t left = bytes_.size() - at - kRecordHeader;
    if (length > left) {
      problem(at, "record " + opcodeName(op) + " claims " + std::to_string(length) +
                      " bytes where " + std::to_string(left) + " are left: cut short or corrupt");
      return std::nullopt;
    }
    const auto content = bytes_.subspan(at + kRecordHeader, length);
    const std::uint64_t next = at + kRecordHeader + length;
    switch (op) {
      case detail::kHeader:
        if (at != sizeof(detail::kMagic)) problem(at, "a header record after the start");
        return next;
      case detail::kSchema:
      case detail::kChannel:
      case detail::kMessage:
        if (!topLevel(op, content, at)) return std::nullopt;
        return next;
      case detail::kChunk:
        // A damaged chunk may have a damaged length too: look for the next one from here.
        if (chunk(content, at, /*quiet=*/false)) return next;
        ++summary_.chunks_skipped;
        return std::nullopt;
      case detail::kAttachment:
        if (const std::string error = attachment(content); !error.empty()) problem(at, error);
        return next;
      case detail::kDataEnd:
        data_end_ = true;
        return next;
      default:
        // Opcodes from 0x80 are for applications; the rest this reader knows or skips.
        if (op == 0 || (op > detail::kDataEnd && op < 0x80)) {
          problem(at, "unknown record opcode " + opcodeName(op) + ": corrupt");
          return std::nullopt;
        }
        return next;
    }
  }

  bool topLevel(std::uint8_t op, std::span<const std::uint8_t> content, std::uint64_t at) {
    std::string error;
    if (op == detail::kSchema) error = schema(content);
    if (op == detail::kChannel) error = channel(content);
    if (op == detail::kMessage) error = message(content);
    if (!error.empty()) problem(at, error);
    return error.empty();
  }

  std::string schema(std::span<const std::uint8_t> content) {
    Decoder d(content);
    Schema s;
    s.id = d.u16();
    s.name = d.string();
    s.encoding = d.string();
    s.data = d.string();
    if (d.failed()) return "a schema record shorter than its fields";
    if (schemas_.insert(s.id).second) visitor_.on_schema(s);
    return "";
  }

  std::string channel(std::span<const std::uint8_t> content) {
    Decoder d(content);
    Channel c;
    c.id = d.u16();
    c.schema_id = d.u16();
    c.topic = d.string();
    c.message_encoding = d.string();
    c.metadata = d.stringMap();
    if (d.failed()) return "a channel record shorter than its fields";
    if (c.schema_id != 0 && !schemas_.contains(c.schema_id)) {
      return "channel " + std::to_string(c.id) + " '" + c.topic + "' names schema " +
             std::to_string(c.schema_id) + ", not defined before it";
    }
    if (channels_.insert(c.id).second) visitor_.on_channel(c);
    return "";
  }

  std::string message(std::span<const std::uint8_t> content) {
    Decoder d(content);
    Message m;
    m.channel_id = d.u16();
    m.sequence = d.u32();
    m.log_time_ns = d.u64();
    m.publish_time_ns = d.u64();
    if (d.failed()) return "a message record shorter than its fields";
    if (!channels_.contains(m.channel_id)) {
      return "a message of channel " + std::to_string(m.channel_id) + ", not defined before it";
    }
    const auto data = d.rest();
    m.data.assign(data.begin(), data.end());
    visitor_.on_message(m);
    ++summary_.messages;
    return "";
  }

  std::string attachment(std::span<const std::uint8_t> content) {
    Decoder d(content);
    Attachment a;
    a.log_time_ns = d.u64();
    d.u64();  // create time
    a.name = d.string();
    a.media_type = d.string();
    const auto data = d.bytes(d.u64());
    const std::uint64_t covered = content.size() - d.left();
    const std::uint32_t crc = d.u32();
    if (d.failed()) return "an attachment record shorter than its fields; left out";
    if (crc != 0 && detail::crc32(0, content.first(covered)) != crc) {
      return "attachment '" + a.name + "': CRC mismatch; left out";
    }
    a.data.assign(reinterpret_cast<const char*>(data.data()), data.size());
    visitor_.on_attachment(a);
    return "";
  }

  /// A chunk's records, decompressed and checked, or nothing (with a problem unless quiet).
  std::optional<std::vector<std::uint8_t>> chunkRecords(std::span<const std::uint8_t> content,
                                                        std::uint64_t at, bool quiet) {
    const auto fail = [&](const std::string& what) -> std::optional<std::vector<std::uint8_t>> {
      if (!quiet) problem(at, "chunk: " + what + "; its messages are left out");
      return std::nullopt;
    };
    Decoder d(content);
    d.u64();  // message start time
    d.u64();  // message end time
    const std::uint64_t uncompressed_size = d.u64();
    const std::uint32_t crc = d.u32();
    const std::string compression = d.string();
    const std::uint64_t records_size = d.u64();
    const auto records = d.bytes(records_size);
    if (d.failed()) return fail("shorter than its fields");
    if (uncompressed_size > (std::uint64_t{1} << 32)) return fail("implausibly large");
    std::vector<std::uint8_t> plain;
    if (compression.empty()) {
      if (uncompressed_size != records.size()) return fail("sizes disagree");
      plain.assign(records.begin(), records.end());
    } else if (compression == "zstd") {
      if (auto error = decompressZstd(records, uncompressed_size, plain)) return fail(*error);
    } else {
      return fail("compression '" + compression + "' is not supported (zstd or none)");
    }
    // A CRC of 0 means none was computed (the spec); then only the records' structure checks.
    if (crc != 0 && detail::crc32(0, plain) != crc) return fail("CRC mismatch");
    return plain;
  }

  bool chunk(std::span<const std::uint8_t> content, std::uint64_t at, bool quiet) {
    auto plain = chunkRecords(content, at, quiet);
    if (!plain) return false;
    if (!wellFormed(*plain)) {
      if (!quiet) problem(at, "chunk: its records do not fit together; left out");
      return false;
    }
    ++summary_.chunks;
    const std::span<const std::uint8_t> records(*plain);
    std::uint64_t inner = 0;
    while (inner < records.size()) {
      Decoder head(records.subspan(inner, kRecordHeader));
      const std::uint8_t op = head.u8();
      const std::uint64_t length = head.u64();
      const auto body = records.subspan(inner + kRecordHeader, length);
      std::string error;
      if (op == detail::kSchema) error = schema(body);
      if (op == detail::kChannel) error = channel(body);
      if (op == detail::kMessage) error = message(body);
      if (!error.empty())
        problem(at, "in the chunk at byte " + std::to_string(inner) + ": " + error);
      inner += kRecordHeader + length;
    }
    return true;
  }

  /// The records' lengths tile the chunk exactly.
  static bool wellFormed(std::span<const std::uint8_t> records) {
    std::uint64_t inner = 0;
    while (inner < records.size()) {
      if (records.size() - inner < kRecordHeader) return false;
      Decoder head(records.subspan(inner, kRecordHeader));
      head.u8();
      const std::uint64_t length = head.u64();
      if (length > records.size() - inner - kRecordHeader) return false;
      inner += kRecordHeader + length;
    }
    return true;
  }

  /// After a record that could not be trusted: the offset of the next chunk that checks out,
  /// or the end of the file.
  std::uint64_t resync(std::uint64_t from) {
    for (std::uint64_t at = from + 1; at + kRecordHeader <= bytes_.size(); ++at) {
      if (bytes_[at] != detail::kChunk) continue;
      Decoder head(bytes_.subspan(at + 1, 8));
      const std::uint64_t length = head.u64();
      if (length > bytes_.size() - at - kRecordHeader || length < 36) continue;
      if (!chunkRecords(bytes_.subspan(at + kRecordHeader, length), at, /*quiet=*/true)) {
        continue;
      }
      problem(from, "skipped " + std::to_string(at - from) +
                        " bytes to the next intact chunk, at offset " + std::to_string(at));
      return at;
    }
    problem(from, "no intact chunk after this offset");
    return bytes_.size();
  }

  /// The summary, footer and closing magic; their CRC.
  void checkTail(std::uint64_t data_end) {
    constexpr std::uint64_t kFooterRecord = kRecordHeader + 20;
    const std::uint64_t tail = kFooterRecord + sizeof(detail::kMagic);
    if (bytes_.size() < data_end + tail) {
      problem(data_end, "no footer after the data end: cut short");
      return;
    }
    const std::uint64_t footer_at = bytes_.size() - tail;
    if (std::memcmp(bytes_.data() + bytes_.size() - 8, detail::kMagic, 8) != 0) {
      problem(bytes_.size() - 8, "does not end with the MCAP magic");
      return;
    }
    Decoder footer(bytes_.subspan(footer_at, kFooterRecord));
    const std::uint8_t op = footer.u8();
    const std::uint64_t length = footer.u64();
    const std::uint64_t summary_start = footer.u64();
    footer.u64();  // summary offset start
    const std::uint32_t crc = footer.u32();
    if (op != detail::kFooter || length != 20) {
      problem(footer_at, "no footer record before the closing magic");
      return;
    }
    if (summary_start != 0 && crc != 0) {
      if (summary_start > footer_at) {
        problem(footer_at, "the footer's summary start lies after the footer");
        return;
      }
      const auto covered =
          bytes_.subspan(summary_start, footer_at + kFooterRecord - 4 - summary_start);
      if (detail::crc32(0, covered) != crc) {
        problem(summary_start, "summary CRC mismatch");
        return;
      }
    }
    summary_.complete = summary_.problems.empty();
  }

  std::span<const std::uint8_t> bytes_;
  const Visitor& visitor_;
  ReadSummary summary_;
  std::set<std::uint16_t> schemas_, channels_;
  bool data_end_ = false;
};

}  // namespace

navigation::Result<ReadSummary> read(const std::string& path, const Visitor& visitor) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  const auto bytes = file.value()->bytes();
  if (bytes.size() < sizeof(detail::kMagic) ||
      std::memcmp(bytes.data(), detail::kMagic, sizeof(detail::kMagic)) != 0) {
    return navigation::Error{
        path + ": offset 0: not an MCAP file (it does not start with the MCAP " + "magic)"};
  }
  return FileReader(bytes, visitor).read();
}

navigation::Result<Contents> readAll(const std::string& path) {
  Contents contents;
  Visitor visitor;
  visitor.on_schema = [&](const Schema& s) { contents.schemas[s.id] = s; };
  visitor.on_channel = [&](const Channel& c) { contents.channels[c.id] = c; };
  visitor.on_message = [&](const Message& m) { contents.messages.push_back(m); };
  visitor.on_attachment = [&](const Attachment& a) { contents.attachments.push_back(a); };
  auto summary = read(path, visitor);
  if (!summary) return summary.error();
  contents.summary = std::move(summary).value();
  // Chunks may overlap in time; a capture is replayed and reprocessed in the order received.
  std::stable_sort(
      contents.messages.begin(), contents.messages.end(),
      [](const Message& a, const Message& b) { return a.log_time_ns < b.log_time_ns; });
  return contents;
}

std::string describe(const std::string& path, const std::vector<Problem>& problems) {
  std::string text;
  for (const Problem& p : problems) {
    text += path + ": offset " + std::to_string(p.offset) + ": " + p.what + "\n";
  }
  return text;
}

}  // namespace monorail::mcap
