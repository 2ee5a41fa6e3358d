// Cyclone's CDR stream functions over a type's descriptor ops. Normalising first is what
// Cyclone does with received data: it checks every length and bound and swaps the byte order
// in place, so reading afterwards cannot run past the buffer.
#include "monorail/adapters/dds/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsrt/endian.h>

#include <cstring>

namespace monorail::dds {

namespace {
constexpr std::uint32_t kXcdr1 = 1;
constexpr std::uint32_t kXcdr2 = 2;
}  // namespace

navigation::Result<navigation::Success> decodeCdr(std::span<const std::uint8_t> cdr,
                                                  const dds_topic_descriptor_t& descriptor,
                                                  void* sample) {
  std::memset(sample, 0, descriptor.m_size);
  if (cdr.size() < 4 || cdr[0] != 0 || cdr[1] > 0x0b) {
    return navigation::Error{std::string(descriptor.m_typename) + ": " +
                             std::to_string(cdr.size()) +
                             " bytes without a CDR encapsulation header"};
  }
  if (cdr.size() == 4) {
    return navigation::Error{std::string(descriptor.m_typename) + ": a CDR header and no sample"};
  }
  // Identifiers (XTypes 7.6.3.1.2): 0/1 XCDR1 big/little endian, 6..11 XCDR2 kinds; odd is LE.
  const bool little = (cdr[1] & 1) != 0;
  const std::uint32_t version = cdr[1] >= 6 ? kXcdr2 : kXcdr1;
  if (cdr[1] >= 2 && cdr[1] < 6) {
    return navigation::Error{std::string(descriptor.m_typename) +
                             ": parameter-list CDR is not read here"};
  }
  std::vector<char> body(cdr.begin() + 4, cdr.end());
  std::uint32_t size = static_cast<std::uint32_t>(body.size());
  std::uint32_t offset = 0;
  const bool swap = little != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  if (dds_stream_normalize_data(body.data(), &offset, size, swap, version, descriptor.m_ops) ==
      nullptr) {
    return navigation::Error{std::string(descriptor.m_typename) + ": " +
                             std::to_string(cdr.size()) +
                             " bytes that are not a valid sample of the type (lengths or bounds)"};
  }
  dds_istream_t in;
  dds_istream_init(&in, size, body.data(), version);
  dds_stream_read(&in, static_cast<char*>(sample), descriptor.m_ops);
  dds_istream_fini(&in);
  return navigation::Success{};
}

void freeDecoded(void* sample, const dds_topic_descriptor_t& descriptor) {
  dds_stream_free_sample(sample, descriptor.m_ops);
}

std::vector<std::uint8_t> encodeCdr(const void* sample, const dds_topic_descriptor_t& descriptor) {
  dds_ostreamLE_t out;
  dds_ostreamLE_init(&out, 0, kXcdr1);
  dds_stream_writeLE(&out, static_cast<const char*>(sample), descriptor.m_ops);
  // Padded to a multiple of 4 with the padding's length in the options (XTypes 7.6.3.1.2), as
  // Cyclone's writers send it.
  const std::uint32_t padding = (4 - out.x.m_index % 4) % 4;
  std::vector<std::uint8_t> cdr(4 + out.x.m_index + padding, 0);
  cdr[1] = 0x01;  // XCDR1, little endian
  cdr[3] = static_cast<std::uint8_t>(padding);
  if (out.x.m_index > 0) std::memcpy(cdr.data() + 4, out.x.m_buffer, out.x.m_index);
  dds_ostreamLE_fini(&out);
  return cdr;
}

}  // namespace monorail::dds
