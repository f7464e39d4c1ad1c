#include "interfaces/dds/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <bit>
#include <cstring>
#include <vector>

namespace hil::dds {
namespace {
constexpr std::uint32_t kXcdr1 = 1;                  // CDR_ENC_VERSION_1
constexpr std::size_t kHeaderBytes = 4;              // encapsulation kind (2), options (2)
constexpr std::uint32_t kInitialStreamBytes = 1024;  // grows to the largest sample once
}  // namespace

struct CdrWriter::Stream {
  dds_ostream_t os;
  std::vector<std::byte> out;  // header, sample, padding
};

CdrWriter::CdrWriter() : stream_(std::make_unique<Stream>()) {
  dds_ostream_init(&stream_->os, kInitialStreamBytes, kXcdr1);
  stream_->out.reserve(kInitialStreamBytes);
}

CdrWriter::~CdrWriter() { dds_ostream_fini(&stream_->os); }

std::span<const std::byte> CdrWriter::Write(const void* sample, const dds_topic_descriptor_t* descriptor) {
  // The sample alone first: its alignment counts from the end of the header, as in Cyclone's
  // serdata. Then header, sample and padding into the output buffer.
  dds_ostream_t& os = stream_->os;
  os.m_index = 0;
  (void)dds_stream_write(&os, static_cast<const char*>(sample), descriptor->m_ops);
  const std::size_t body = os.m_index;
  const std::size_t pad = (4 - body % 4) % 4;
  stream_->out.resize(kHeaderBytes + body + pad);
  std::byte* out = stream_->out.data();
  out[0] = std::byte{kCdrLe[0]};
  out[1] = std::byte{kCdrLe[1]};
  out[2] = std::byte{0};
  out[3] = static_cast<std::byte>(pad);  // DDS-XTypes 7.6.3.1.2: the padding added at the end
  std::memcpy(out + kHeaderBytes, os.m_buffer, body);
  std::memset(out + kHeaderBytes + body, 0, pad);
  return stream_->out;
}

bool ReadCdr(std::span<const std::byte> bytes, void* sample, const dds_topic_descriptor_t* descriptor,
             std::string* why) {
  const auto fail = [why](const char* what) {
    if (why) *why = what;
    return false;
  };
  if (bytes.size() < kHeaderBytes) return fail("fewer than 4 bytes: no CDR encapsulation header");
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool le = p[0] == kCdrLe[0] && p[1] == kCdrLe[1];
  const bool be = p[0] == kCdrBe[0] && p[1] == kCdrBe[1];
  if (!le && !be) return fail("the encapsulation header is not plain CDR (CDR_LE 00 01 or CDR_BE 00 00)");
  const std::size_t pad = p[3] & 0x3u;
  if (bytes.size() - kHeaderBytes < pad) return fail("the header's padding is longer than the data");
  const auto size = static_cast<std::uint32_t>(bytes.size() - kHeaderBytes - pad);
  // Normalized in place (bounds, enumerators, strings checked; byte order made native): a copy.
  thread_local std::vector<char> copy;
  copy.assign(reinterpret_cast<const char*>(p + kHeaderBytes), reinterpret_cast<const char*>(p + kHeaderBytes) + size);
  std::uint32_t offset = 0;
  const bool native_le = std::endian::native == std::endian::little;
  if (dds_stream_normalize_data(copy.data(), &offset, size, le != native_le, kXcdr1, descriptor->m_ops) == nullptr)
    return fail("the bytes are not a valid sample of the type (short, or a field out of its range)");
  dds_istream_t is{};
  dds_istream_init(&is, size, copy.data(), kXcdr1);
  (void)dds_stream_read(&is, static_cast<char*>(sample), descriptor->m_ops);
  dds_istream_fini(&is);
  return true;
}

}  // namespace hil::dds
