#pragma once
// The project's samples to and from CDR bytes (with the 4-byte encapsulation header), without
// a DDS entity: reprocessing reads a capture's inputs and writes its outputs with them, as the
// services' writers would. The bytes are checked against the type before they are read, so a
// damaged capture is an error, never a crash.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "monorail/adapters/dds/topics.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::dds {

/// Decodes into `sample` (zeroed first); afterwards freeDecoded releases what it allocated.
navigation::Result<navigation::Success> decodeCdr(std::span<const std::uint8_t> cdr,
                                                  const dds_topic_descriptor_t& descriptor,
                                                  void* sample);
void freeDecoded(void* sample, const dds_topic_descriptor_t& descriptor);
/// XCDR1, little endian, as Cyclone's writers send the project's @final types.
std::vector<std::uint8_t> encodeCdr(const void* sample, const dds_topic_descriptor_t& descriptor);

/// A decoded sample that frees its sequences when it goes.
template <typename T>
class Decoded {
 public:
  Decoded() : sample_(std::make_unique<T>()) {}
  Decoded(Decoded&&) noexcept = default;
  Decoded& operator=(Decoded&&) noexcept = default;
  ~Decoded() {
    if (sample_) freeDecoded(sample_.get(), *TopicTraits<T>::descriptor());
  }
  const T& operator*() const { return *sample_; }
  const T* operator->() const { return sample_.get(); }
  T* get() { return sample_.get(); }

 private:
  std::unique_ptr<T> sample_;
};

template <typename T>
navigation::Result<Decoded<T>> decode(std::span<const std::uint8_t> cdr) {
  Decoded<T> decoded;
  auto done = decodeCdr(cdr, *TopicTraits<T>::descriptor(), decoded.get());
  if (!done) return done.error();
  return decoded;
}

template <typename T>
std::vector<std::uint8_t> encode(const T& sample) {
  return encodeCdr(&sample, *TopicTraits<T>::descriptor());
}

}  // namespace monorail::dds
