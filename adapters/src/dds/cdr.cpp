// Cyclone's CDR stream functions over a type's descriptor ops. Normalising first is what
// Cyclone does with received data: it checks every length and bound and swaps the byte order
// in place, so reading afterwards cannot run past the buffer.
#include "monorail/adapters/dds/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsrt/endian.h>

#include <algorithm>
#include <cstring>

namespace monorail::dds {

namespace {
constexpr std::uint32_t kXcdr1 = 1;
constexpr std::uint32_t kXcdr2 = 2;

// Cyclone 0.10.2 normalises an XCDR2 8-byte value (aligned to 4 there) after checking room for
// 4 bytes only, then swaps or passes all 8: a cut sample has it write and read past its end, up
// to 4 bytes for each 8-byte value (fixed upstream in 11.0.0, commit 9dd9e75, "Fix in cdrstream
// check_align for XCDR2"). Since room for n such values is checked as 4 n bytes, the overrun
// stays within as many bytes again as the body has; the few 1-byte values after it read one
// byte each. In this buffer it harms nothing, and the offset past the body refuses the sample.
std::vector<char> bodyWithOverrunRoom(std::span<const std::uint8_t> body) {
  constexpr std::size_t kBytesAfterOverrun = 64;
  std::vector<char> room(2 * body.size() + kBytesAfterOverrun, 0);
  std::copy(body.begin(), body.end(), room.begin());
  return room;
}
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
  const std::uint32_t size = static_cast<std::uint32_t>(cdr.size() - 4);
  std::vector<char> body = bodyWithOverrunRoom(cdr.subspan(4));
  std::uint32_t offset = 0;
  const bool swap = little != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  if (dds_stream_normalize_data(body.data(), &offset, size, swap, version, descriptor.m_ops) ==
      nullptr) {
    return navigation::Error{std::string(descriptor.m_typename) + ": " +
                             std::to_string(cdr.size()) +
                             " bytes that are not a valid sample of the type (lengths or bounds)"};
  }
  if (offset > size) {
    return navigation::Error{std::string(descriptor.m_typename) + ": " +
                             std::to_string(cdr.size()) + " bytes that end inside an 8-byte value"};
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
