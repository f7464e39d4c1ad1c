// The CDR bytes a DDS sample travels as (OMG DDS-XTypes 7.6: a 4-byte encapsulation header, then
// the sample in XCDR1, little endian on this rig's hosts, padded to a multiple of 4), made and
// read with Cyclone DDS's own serializer (dds_stream_write / dds_stream_read over the type's
// descriptor ops), so that a recording holds exactly what the wire holds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "interfaces/dds/topics.hpp"

namespace hil::dds {

/// Bytes 0..1 of a CDR encapsulation header: CDR_LE (plain XCDR1, little endian).
inline constexpr std::uint8_t kCdrLe[2] = {0x00, 0x01};
/// The same for CDR_BE (big endian), which ReadCdr accepts too.
inline constexpr std::uint8_t kCdrBe[2] = {0x00, 0x00};

/// Serializes samples into one reused buffer: no allocation once the buffer has grown to the
/// largest sample. Not thread-safe.
class CdrWriter {
 public:
  CdrWriter();
  ~CdrWriter();
  CdrWriter(const CdrWriter&) = delete;
  CdrWriter& operator=(const CdrWriter&) = delete;

  /// The CDR of `sample` as Cyclone DDS writes it on the wire; valid until the next call.
  template <HilTopic T>
  std::span<const std::byte> Write(const T& sample) {
    return Write(&sample, TopicTraits<T>::descriptor());
  }
  /// The same for a sample of the type `descriptor` describes.
  std::span<const std::byte> Write(const void* sample, const dds_topic_descriptor_t* descriptor);

 private:
  struct Stream;
  std::unique_ptr<Stream> stream_;  //: a dds_ostream_t (whose header this one does not include) and the output
};

/// Deserializes `bytes` (an encapsulation header and the XCDR1 sample, either byte order) into
/// `sample`, the type `descriptor` describes. False, with `why` saying what is wrong, if the
/// header is not plain CDR or the bytes do not hold a valid sample of that type (too short, an
/// enumerator out of range, a string without its terminator); `sample` is then unspecified.
bool ReadCdr(std::span<const std::byte> bytes, void* sample, const dds_topic_descriptor_t* descriptor,
             std::string* why = nullptr);

/// ReadCdr for a sample of a topic type.
template <HilTopic T>
bool ReadCdr(std::span<const std::byte> bytes, T& sample, std::string* why = nullptr) {
  return ReadCdr(bytes, &sample, TopicTraits<T>::descriptor(), why);
}

}  // namespace hil::dds
