// The raw-CDR sertype of replay, and taking samples as CDR for the recorder.
//
// A Cyclone sertype is a table of functions over serdata, the library's sample in its
// serialized form. Ours keeps the bytes it is given and the instance key read from their
// leading strings; it is write-only (replay has no readers of it), so the operations that
// deserialise return nothing. It carries no type information: a reader matches it by the type
// name, as it matches any writer without XTypes type information.
#include "monorail/adapters/dds/raw_cdr.hpp"

#include <dds/ddsi/ddsi_keyhash.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_protocol.h>
#include <dds/ddsrt/md5.h>
#include <dds/ddsrt/mh3.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <optional>

#include "monorail.h"

namespace monorail::dds {

const char* toString(SampleKind kind) {
  switch (kind) {
    case SampleKind::kData:
      return "data";
    case SampleKind::kDispose:
      return "dispose";
    case SampleKind::kUnregister:
      return "unregister";
  }
  return "?";
}

navigation::Result<SampleKind> sampleKindFromString(const std::string& text) {
  for (SampleKind kind : {SampleKind::kData, SampleKind::kDispose, SampleKind::kUnregister}) {
    if (text == toString(kind)) return kind;
  }
  return navigation::Error{"sample kind '" + text + "': not data, dispose or unregister"};
}

navigation::Result<std::vector<RawSample>> takeRaw(dds_entity_t reader, const char* topic_name) {
  constexpr std::uint32_t kBatch = 64;
  std::vector<RawSample> taken;
  for (;;) {
    ddsi_serdata* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_takecdr(reader, samples, kBatch, infos, DDS_ANY_STATE);
    if (n < 0)
      return navigation::Error{describe(std::string("taking ") + topic_name + " as CDR", n)};
    for (dds_return_t i = 0; i < n; ++i) {
      RawSample sample;
      sample.cdr.resize(ddsi_serdata_size(samples[i]));
      ddsi_serdata_to_ser(samples[i], 0, sample.cdr.size(), sample.cdr.data());
      ddsi_serdata_unref(samples[i]);
      if (!infos[i].valid_data) {
        sample.kind = infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED
                          ? SampleKind::kDispose
                          : SampleKind::kUnregister;
      }
      sample.source_time_ns = infos[i].source_timestamp;
      sample.publication = infos[i].publication_handle;
      taken.push_back(std::move(sample));
    }
    if (static_cast<std::uint32_t>(n) < kBatch) return taken;
  }
}

namespace {

struct RawSertype : ddsi_sertype {
  int key_strings = 0;
  /// As RawSerdata's below: released when made, acquired when Cyclone frees it.
  mutable std::atomic<std::uint32_t> released{0};
};

/// A sertype's fields, read by Cyclone's threads (its ops) or by a serdata being made: acquired
/// before, released after, as the serdata's below.
const RawSertype& readType(const ddsi_sertype* type) {
  const auto& raw_type = *static_cast<const RawSertype*>(type);
  static_cast<void>(raw_type.released.load(std::memory_order_acquire));
  return raw_type;
}
void doneWithType(const ddsi_sertype* type) {
  static_cast<const RawSertype*>(type)->released.fetch_add(1, std::memory_order_release);
}

struct RawSerdata : ddsi_serdata {
  std::vector<std::uint8_t> cdr;  ///< padded with zeros to a multiple of 4
  std::uint32_t size = 0;         ///< of the CDR, with its header
  std::vector<std::uint8_t> key;  ///< the key strings, big-endian CDR: the keyhash's input
  /// Released when made and after each op's reads, acquired when freed: the hand-over that
  /// Cyclone's reference count makes (its atomics, inside an uninstrumented libddsc) said in the
  /// project's own code, where ThreadSanitizer sees it (tests/run --tsan): the last reference
  /// may be dropped, and the serdata freed, in another of Cyclone's threads.
  mutable std::atomic<std::uint32_t> released{0};
};

/// A serdata's fields, for one of its ops: released when the op is done with them.
class Read {
 public:
  explicit Read(const ddsi_serdata* d) : data_(*static_cast<const RawSerdata*>(d)) {}
  ~Read() { data_.released.fetch_add(1, std::memory_order_release); }
  Read(const Read&) = delete;
  Read& operator=(const Read&) = delete;
  const RawSerdata* operator->() const { return &data_; }

 private:
  const RawSerdata& data_;
};

/// The key strings of `cdr` in big-endian CDR, or nothing where the bytes do not hold them.
/// Encapsulation identifiers: 0x0000/0x0001 XCDR1 big/little endian, 0x0006/0x0007 plain
/// XCDR2; strings are aligned to 4 in both.
std::optional<std::vector<std::uint8_t>> keyOf(std::span<const std::uint8_t> cdr, int strings) {
  if (cdr.size() < 4 || cdr[0] != 0 || (cdr[1] != 0 && cdr[1] != 1 && cdr[1] != 6 && cdr[1] != 7)) {
    return std::nullopt;
  }
  const bool little = (cdr[1] & 1) != 0;
  const auto body = cdr.subspan(4);
  std::vector<std::uint8_t> key;
  std::size_t at = 0;
  for (int i = 0; i < strings; ++i) {
    at = (at + 3) & ~std::size_t{3};
    if (at + 4 > body.size()) return std::nullopt;
    std::uint32_t length = 0;
    for (int b = 0; b < 4; ++b) {
      const std::uint32_t byte = body[at + (little ? b : 3 - b)];
      length |= byte << (8 * b);
    }
    if (length == 0 || length > body.size() - at - 4 || body[at + 4 + length - 1] != 0) {
      return std::nullopt;
    }
    key.resize((key.size() + 3) & ~std::size_t{3}, 0);
    for (int b = 3; b >= 0; --b) key.push_back(static_cast<std::uint8_t>(length >> (8 * b)));
    key.insert(key.end(), body.begin() + static_cast<long>(at) + 4,
               body.begin() + static_cast<long>(at + 4 + length));
    at += 4 + length;
  }
  return key;
}

const ddsi_serdata_ops& rawSerdataOps();

RawSerdata* newSerdata(const ddsi_sertype* type, ddsi_serdata_kind kind,
                       std::span<const std::uint8_t> cdr, std::vector<std::uint8_t> key) {
  auto* d = new RawSerdata();
  ddsi_serdata_init(d, type, kind);
  d->size = static_cast<std::uint32_t>(cdr.size());
  d->cdr.assign(cdr.begin(), cdr.end());
  d->cdr.resize((cdr.size() + 3) & ~std::size_t{3}, 0);
  d->key = std::move(key);
  d->hash = ddsrt_mh3(d->key.data(), d->key.size(), readType(type).serdata_basehash);
  doneWithType(type);
  d->released.fetch_add(1, std::memory_order_release);
  return d;
}

ddsi_serdata* fromSerIov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                         const ddsrt_iovec_t* iov, size_t size) {
  std::vector<std::uint8_t> cdr;
  cdr.reserve(size);
  for (ddsrt_msg_iovlen_t i = 0; i < niov && cdr.size() < size; ++i) {
    const auto* base = static_cast<const std::uint8_t*>(iov[i].iov_base);
    const std::size_t n = std::min<std::size_t>(iov[i].iov_len, size - cdr.size());
    cdr.insert(cdr.end(), base, base + n);
  }
  auto key = keyOf(cdr, static_cast<const RawSertype*>(type)->key_strings);
  if (!key) return nullptr;
  return newSerdata(type, kind, cdr, std::move(*key));
}

const ddsi_serdata_ops& rawSerdataOps() {
  static const ddsi_serdata_ops ops = [] {
    ddsi_serdata_ops o{};
    o.eqkey = [](const ddsi_serdata* a, const ddsi_serdata* b) {
      return Read(a)->key == Read(b)->key;
    };
    o.get_size = [](const ddsi_serdata* d) { return Read(d)->size; };
    // Write-only: nothing of this type is received.
    o.from_ser = [](const ddsi_sertype*, ddsi_serdata_kind, const nn_rdata*,
                    size_t) -> ddsi_serdata* { return nullptr; };
    o.from_ser_iov = fromSerIov;
    o.from_keyhash = [](const ddsi_sertype*, const ddsi_keyhash*) -> ddsi_serdata* {
      return nullptr;
    };
    o.from_sample = [](const ddsi_sertype*, ddsi_serdata_kind, const void*) -> ddsi_serdata* {
      return nullptr;
    };
    o.to_ser = [](const ddsi_serdata* d, size_t off, size_t sz, void* buf) {
      std::memcpy(buf, Read(d)->cdr.data() + off, sz);
    };
    o.to_ser_ref = [](const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
      const Read from(d);  // released after the reference is taken, too
      ref->iov_base = const_cast<std::uint8_t*>(from->cdr.data() + off);
      ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
      return ddsi_serdata_ref(d);
    };
    o.to_ser_unref = [](ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); };
    o.to_sample = [](const ddsi_serdata*, void*, void**, void*) { return false; };
    // The library keeps instances by an untyped copy of the key.
    o.to_untyped = [](const ddsi_serdata* d) -> ddsi_serdata* {
      const Read from(d);
      return newSerdata(from->type, SDK_KEY, {from->cdr.data(), from->size}, from->key);
    };
    o.untyped_to_sample = [](const ddsi_sertype*, const ddsi_serdata*, void*, void**, void*) {
      return false;
    };
    o.free = [](ddsi_serdata* d) {
      auto* data = static_cast<RawSerdata*>(d);
      static_cast<void>(data->released.load(std::memory_order_acquire));
      delete data;
    };
    o.print = [](const ddsi_sertype*, const ddsi_serdata* d, char* buf, size_t size) -> size_t {
      return static_cast<size_t>(
          std::snprintf(buf, size, "(%u bytes of recorded CDR)", Read(d)->size));
    };
    // The XTypes keyhash: the MD5 of the big-endian key, since the key's bound exceeds 16 bytes.
    o.get_keyhash = [](const ddsi_serdata* d, ddsi_keyhash* buf, bool) {
      ddsrt_md5_state_t md5;
      ddsrt_md5_init(&md5);
      const Read from(d);
      ddsrt_md5_append(&md5, from->key.data(), static_cast<uint32_t>(from->key.size()));
      ddsrt_md5_finish(&md5, reinterpret_cast<ddsrt_md5_byte_t*>(buf->value));
    };
    return o;
  }();
  return ops;
}

const ddsi_sertype_ops& rawSertypeOps() {
  static const ddsi_sertype_ops ops = [] {
    ddsi_sertype_ops o{};
    o.version = ddsi_sertype_v0;
    o.free = [](ddsi_sertype* type) {
      auto* raw_type = static_cast<RawSertype*>(type);
      static_cast<void>(raw_type->released.load(std::memory_order_acquire));
      ddsi_sertype_fini(type);
      delete raw_type;
    };
    // No samples of this type are ever made: replay hands it bytes.
    o.zero_samples = [](const ddsi_sertype*, void*, size_t) {};
    o.realloc_samples = [](void** ptrs, const ddsi_sertype*, void*, size_t, size_t count) {
      for (size_t i = 0; i < count; ++i) ptrs[i] = nullptr;
    };
    o.free_samples = [](const ddsi_sertype*, void**, size_t, dds_free_op_t) {};
    o.equal = [](const ddsi_sertype* a, const ddsi_sertype* b) {
      const bool equal = readType(a).key_strings == readType(b).key_strings;
      doneWithType(a);
      doneWithType(b);
      return equal;
    };
    o.hash = [](const ddsi_sertype* type) {
      const auto hash = static_cast<uint32_t>(readType(type).key_strings);
      doneWithType(type);
      return hash;
    };
    return o;
  }();
  return ops;
}

}  // namespace

RawTopic::RawTopic(const Participant& participant, const std::string& topic_name,
                   const std::string& type_name, int key_strings, const dds_qos_t* qos)
    : name_(topic_name) {
  auto* type = new RawSertype();
  type->key_strings = key_strings;
  ddsi_sertype_init_flags(type, type_name.c_str(), &rawSertypeOps(), &rawSerdataOps(),
                          key_strings == 0 ? DDSI_SERTYPE_FLAG_TOPICKIND_NO_KEY : 0u);
  type->released.fetch_add(1, std::memory_order_release);
  ddsi_sertype* registered = type;
  const dds_entity_t topic = dds_create_topic_sertype(participant.handle(), topic_name.c_str(),
                                                      &registered, qos, nullptr, nullptr);
  if (topic < 0) {
    ddsi_sertype_unref(type);
    check(topic, "creating the replay topic " + topic_name + " of type " + type_name);
  }
  sertype_ = registered;
  topic_ = Entity(topic);
}

std::string RawTopic::forward(dds_entity_t writer, std::span<const std::uint8_t> cdr,
                              SampleKind kind, std::int64_t source_time_ns) const {
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<std::uint8_t*>(cdr.data());
  iov.iov_len = static_cast<ddsrt_iov_len_t>(cdr.size());
  ddsi_serdata* d =
      fromSerIov(sertype_, kind == SampleKind::kData ? SDK_DATA : SDK_KEY, 1, &iov, cdr.size());
  if (d == nullptr) {
    return name_ + ": " + std::to_string(cdr.size()) +
           " recorded bytes do not start with a CDR header and the key strings";
  }
  d->timestamp.v = source_time_ns;
  d->statusinfo = kind == SampleKind::kDispose      ? NN_STATUSINFO_DISPOSE
                  : kind == SampleKind::kUnregister ? NN_STATUSINFO_UNREGISTER
                                                    : 0;
  // dds_forwardcdr takes the reference, and keeps the timestamp and status info as they are.
  const dds_return_t code = dds_forwardcdr(writer, d);
  return code < 0 ? describe("replaying " + name_, code) : "";
}

std::optional<std::vector<std::string>> leadingStrings(std::span<const std::uint8_t> cdr,
                                                       int count) {
  const auto key = keyOf(cdr, count);
  if (!key) return std::nullopt;
  // keyOf's big-endian layout: each string's length, its bytes with the NUL, padding to 4.
  std::vector<std::string> strings;
  std::size_t at = 0;
  for (int i = 0; i < count; ++i) {
    at = (at + 3) & ~std::size_t{3};
    const std::uint32_t length = (std::uint32_t{(*key)[at]} << 24) |
                                 (std::uint32_t{(*key)[at + 1]} << 16) |
                                 (std::uint32_t{(*key)[at + 2]} << 8) | (*key)[at + 3];
    strings.emplace_back(reinterpret_cast<const char*>(key->data() + at + 4), length - 1);
    at += 4 + length;
  }
  return strings;
}

int keyStringsOf(const std::string& type_name) {
  for (const TopicInfo& topic : projectTopics()) {
    // The IDL puts every key first, and every key is a bounded string.
    if (type_name == topic.descriptor->m_typename)
      return static_cast<int>(topic.descriptor->m_nkeys);
  }
  return 0;
}

}  // namespace monorail::dds
