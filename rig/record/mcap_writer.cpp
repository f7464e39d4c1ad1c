#include "rig/record/mcap_writer.hpp"

#include "rig/record/mcap_format.hpp"

#include <fcntl.h>
#include <stdio_ext.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace hil::record {
namespace {

using namespace mcap;  // kMagic and the opcodes (rig/record/mcap_format.hpp)

constexpr char kLibrary[] = "hil-rig";

// The stdio buffer, given to setvbuf (glibc ignores a size without a buffer and uses 4 KiB: a
// default lockstep run wrote 4 KiB at a time, over a thousand write calls a second). A second
// of a default run's recording is about 250 KiB, so a flush per second is about one write.
constexpr std::size_t kStdioBufferBytes = 256 * 1024;
// The space kept allocated ahead of the write position (fallocate, beyond the file's size), so
// that when the disk fills the recording still has room to close as a valid file: it is
// extended by kReserveStepBytes whenever less than kReserveLowBytes is left, and a full disk
// shows at that extension, while everything buffered (kStdioBufferBytes) and the summary
// (schemas, channels, statistics: tens of KiB) still fit in what is left.
constexpr std::uint64_t kReserveStepBytes = 1024 * 1024;
constexpr std::uint64_t kReserveLowBytes = 384 * 1024;
constexpr std::uint64_t kMaxU32 = 0xFFFFFFFFu;
constexpr std::size_t kMaxIds = 0xFFFF;  // IDs are uint16 and 0 is not handed out

// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) for the footer's summary_crc.
constexpr std::array<std::uint32_t, 256> kCrcTable = [] {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[i] = c;
  }
  return t;
}();

std::uint32_t Crc32(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = kCrcTable[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void PutLe(unsigned char* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

std::uint64_t ToTimestamp(std::int64_t ns) { return ns < 0 ? 0 : static_cast<std::uint64_t>(ns); }

// Little-endian serialisation into a growing byte buffer.
class Buf {
 public:
  explicit Buf(std::vector<unsigned char>& b) : b_(b) {}
  std::size_t size() const { return b_.size(); }
  void U8(std::uint8_t v) { b_.push_back(v); }
  void U16(std::uint16_t v) { Le(v, 2); }
  void U32(std::uint32_t v) { Le(v, 4); }
  void U64(std::uint64_t v) { Le(v, 8); }
  void Raw(std::string_view s) { b_.insert(b_.end(), s.begin(), s.end()); }
  void Str(std::string_view s) {  // uint32 byte length + bytes (String and length-prefixed Bytes)
    U32(static_cast<std::uint32_t>(s.size()));
    Raw(s);
  }
  // A record: opcode, uint64 content length (patched by End), content.
  std::size_t Begin(std::uint8_t op) {
    const std::size_t start = b_.size();
    U8(op);
    U64(0);
    return start;
  }
  void End(std::size_t start) { PutLe(&b_[start + 1], b_.size() - start - 9, 8); }
  // A Map or Array: uint32 byte length (patched by EndLength), entries.
  std::size_t BeginLength() {
    const std::size_t start = b_.size();
    U32(0);
    return start;
  }
  void EndLength(std::size_t start) { PutLe(&b_[start], b_.size() - start - 4, 4); }

 private:
  void Le(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) b_.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  std::vector<unsigned char>& b_;
};

void AppendSchema(Buf& b, std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) {
  const std::size_t r = b.Begin(kOpSchema);
  b.U16(id);
  b.Str(name);
  b.Str(encoding);
  b.Str(data);
  b.End(r);
}

void AppendChannel(Buf& b, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                   std::string_view message_encoding, const std::map<std::string, std::string>& metadata) {
  const std::size_t r = b.Begin(kOpChannel);
  b.U16(id);
  b.U16(schema_id);
  b.Str(topic);
  b.Str(message_encoding);
  const std::size_t m = b.BeginLength();
  for (const auto& [key, value] : metadata) {
    b.Str(key);
    b.Str(value);
  }
  b.EndLength(m);
  b.End(r);
}

}  // namespace

McapWriter::McapWriter(McapWriterOptions options) : options_(options) {}

McapWriter::~McapWriter() { (void)Close(); }

Status McapWriter::Fail(const char* what, int err) const {
  return Status::Error(std::string("McapWriter: cannot ") + what + " '" + path_ + "': " + std::strerror(err));
}

Status McapWriter::WriteBytes(const void* data, std::size_t size) {
  if (failed_) return Status::Error(failure_);
  if (size != 0 && std::fwrite(data, 1, size, file_) != size) {
    write_failed_ = true;
    return Broken(Fail("write", errno));
  }
  offset_ += size;
  return {};
}

Status McapWriter::Reserve(std::uint64_t upcoming) {
  if (failed_) return Status::Error(failure_);
  const std::uint64_t end = offset_ + upcoming;
  if (!reserving_ || closing_ || (reserved_end_ > end && reserved_end_ - end >= kReserveLowBytes)) return {};
  const int fd = ::fileno(file_);
  const auto start = static_cast<off_t>(std::max(reserved_end_, offset_));
  const std::uint64_t step = std::max(kReserveStepBytes, end + kReserveLowBytes - static_cast<std::uint64_t>(start));
  if (::fallocate(fd, FALLOC_FL_KEEP_SIZE, start, static_cast<off_t>(step)) == 0) {
    reserved_end_ = static_cast<std::uint64_t>(start) + step;
    return {};
  }
  const int err = errno;
  if (err == EOPNOTSUPP || err == ENOSYS) {  // a file system without it: writes fail where they fail
    reserving_ = false;
    return {};
  }
  // The disk is full (or the file at its size limit): what is written stays, within the space
  // kept, and Close() ends the file there.
  return Broken(Fail("reserve space for", err));
}

Status McapWriter::Broken(Status st) {
  if (!failed_) {
    failed_ = true;
    failure_ = st.message();
  }
  return st;
}

Status McapWriter::WriteScratch() {
  Status st = Reserve(scratch_.size());
  if (st) st = WriteBytes(scratch_.data(), scratch_.size());
  scratch_.clear();
  return st;
}

Status McapWriter::Open(const std::string& path) {
  if (file_) (void)Close();
  schemas_.clear();
  channels_.clear();
  total_messages_ = first_log_time_ = last_log_time_ = last_flush_log_time_ = 0;
  offset_ = durable_offset_ = reserved_end_ = 0;
  failed_ = closing_ = write_failed_ = false;
  reserving_ = true;
  failure_.clear();
  path_ = path;
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    return Status::Error("McapWriter: cannot open '" + path + "' for writing: " + std::strerror(errno));
  }
  if (!stdio_buffer_) stdio_buffer_ = std::make_unique<char[]>(kStdioBufferBytes);
  std::setvbuf(file_, stdio_buffer_.get(), _IOFBF, kStdioBufferBytes);
  scratch_.clear();
  Buf b(scratch_);
  b.Raw(std::string_view(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  const std::size_t r = b.Begin(kOpHeader);
  b.Str("");  // profile
  b.Str(kLibrary);
  b.End(r);
  Status st = WriteScratch();
  if (!st) {
    std::fclose(file_);
    file_ = nullptr;
  }
  return st;
}

std::uint16_t McapWriter::AddSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (!file_ || schemas_.size() >= kMaxIds || name.size() > kMaxU32 || encoding.size() > kMaxU32 ||
      data.size() > kMaxU32) {
    return 0;
  }
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  scratch_.clear();
  Buf b(scratch_);
  AppendSchema(b, id, name, encoding, data);
  if (!WriteScratch()) return 0;
  schemas_.push_back({std::string(name), std::string(encoding), std::string(data)});
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (!file_ || channels_.size() >= kMaxIds || schema_id > schemas_.size() || topic.size() > kMaxU32 ||
      message_encoding.size() > kMaxU32) {
    return 0;
  }
  std::uint64_t metadata_bytes = 0;
  for (const auto& [key, value] : metadata) metadata_bytes += 8 + key.size() + value.size();
  if (metadata_bytes > kMaxU32) return 0;
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  scratch_.clear();
  Buf b(scratch_);
  AppendChannel(b, id, schema_id, topic, message_encoding, metadata);
  if (!WriteScratch()) return 0;
  channels_.push_back({schema_id, std::string(topic), std::string(message_encoding), metadata, 0});
  return id;
}

Status McapWriter::Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns,
                         std::int64_t publish_time_ns, std::span<const std::byte> data) {
  if (!file_) return Status::Error("McapWriter::Write: no file open");
  if (channel_id == 0 || channel_id > channels_.size()) {
    return Status::Error("McapWriter::Write: unknown channel " + std::to_string(channel_id) + " in '" + path_ + "'");
  }
  std::uint64_t log_time = ToTimestamp(log_time_ns);
  if (total_messages_ > 0 && log_time < last_log_time_) log_time = last_log_time_;

  unsigned char* h = message_header_;
  h[0] = kOpMessage;
  PutLe(h + 1, 2 + 4 + 8 + 8 + static_cast<std::uint64_t>(data.size()), 8);
  PutLe(h + 9, channel_id, 2);
  PutLe(h + 11, sequence, 4);
  PutLe(h + 15, log_time, 8);
  PutLe(h + 23, ToTimestamp(publish_time_ns), 8);
  // Room first, so that a full disk never cuts a record in two.
  if (Status st = Reserve(sizeof message_header_ + data.size()); !st) return st;
  if (Status st = WriteBytes(h, sizeof message_header_); !st) return st;
  if (Status st = WriteBytes(data.data(), data.size()); !st) return st;

  if (total_messages_ == 0) {
    first_log_time_ = log_time;
    last_flush_log_time_ = log_time;
  }
  last_log_time_ = log_time;
  ++total_messages_;
  ++channels_[channel_id - 1].messages;

  if (options_.flush_period_ns <= 0 ||
      log_time - last_flush_log_time_ >= static_cast<std::uint64_t>(options_.flush_period_ns)) {
    last_flush_log_time_ = log_time;
    return Flush();
  }
  return {};
}

Status McapWriter::Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns,
                         std::int64_t publish_time_ns, std::string_view data) {
  return Write(channel_id, sequence, log_time_ns, publish_time_ns,
               std::as_bytes(std::span<const char>(data.data(), data.size())));
}

Status McapWriter::Flush() {
  if (!file_) return {};
  if (failed_) return Status::Error(failure_);
  if (std::fflush(file_) != 0) {
    write_failed_ = true;
    return Broken(Fail("flush", errno));
  }
  if (options_.sync_on_flush && ::fdatasync(::fileno(file_)) != 0) return Broken(Fail("fdatasync", errno));
  durable_offset_ = offset_;
  return {};
}

Status McapWriter::Close() {
  if (!file_) return {};
  closing_ = true;
  Status first_failure = failed_ ? Status::Error(failure_) : Status();
  if (write_failed_) {
    // A write failed although space was kept (a file system that cannot allocate ahead, a file
    // size limit): what stdio still holds is dropped and the file cut back to the last flush,
    // a record boundary, before the summary.
    __fpurge(file_);
    offset_ = durable_offset_;
    if (::ftruncate(::fileno(file_), static_cast<off_t>(offset_)) != 0 ||
        ::fseeko(file_, static_cast<off_t>(offset_), SEEK_SET) != 0) {
      std::fclose(file_);
      file_ = nullptr;
      return first_failure;
    }
  }
  failed_ = false;  // the summary and footer go into the space kept
  scratch_.clear();
  Buf b(scratch_);
  std::size_t r = b.Begin(kOpDataEnd);
  b.U32(0);  // data_section_crc: not computed
  b.End(r);
  Status st = WriteScratch();

  // Summary section: records grouped by opcode (Schema, Channel, Statistics).
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  Group groups[3];
  int n_groups = 0;
  auto group = [&](std::uint8_t op, std::size_t begin) {
    if (b.size() > begin) groups[n_groups++] = {op, summary_start + begin, b.size() - begin};
  };
  std::size_t begin = b.size();
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    const SchemaInfo& s = schemas_[i];
    AppendSchema(b, static_cast<std::uint16_t>(i + 1), s.name, s.encoding, s.data);
  }
  group(kOpSchema, begin);
  begin = b.size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const ChannelInfo& c = channels_[i];
    AppendChannel(b, static_cast<std::uint16_t>(i + 1), c.schema_id, c.topic, c.message_encoding, c.metadata);
  }
  group(kOpChannel, begin);
  begin = b.size();
  r = b.Begin(kOpStatistics);
  b.U64(total_messages_);
  b.U16(static_cast<std::uint16_t>(schemas_.size()));
  b.U32(static_cast<std::uint32_t>(channels_.size()));
  b.U32(0);  // attachment_count
  b.U32(0);  // metadata_count
  b.U32(0);  // chunk_count
  b.U64(total_messages_ ? first_log_time_ : 0);
  b.U64(total_messages_ ? last_log_time_ : 0);
  const std::size_t counts = b.BeginLength();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].messages == 0) continue;
    b.U16(static_cast<std::uint16_t>(i + 1));
    b.U64(channels_[i].messages);
  }
  b.EndLength(counts);
  b.End(r);
  group(kOpStatistics, begin);

  // Summary Offset section, then the Footer (its CRC covers everything from summary_start up to
  // and including summary_offset_start) and the magic.
  const std::uint64_t summary_offset_start = summary_start + b.size();
  for (int i = 0; i < n_groups; ++i) {
    r = b.Begin(kOpSummaryOffset);
    b.U8(groups[i].op);
    b.U64(groups[i].start);
    b.U64(groups[i].length);
    b.End(r);
  }
  b.U8(kOpFooter);
  b.U64(8 + 8 + 4);  // content length, known up front: the CRC covers it
  b.U64(summary_start);
  b.U64(summary_offset_start);
  b.U32(Crc32(scratch_.data(), scratch_.size()));
  b.Raw(std::string_view(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  if (Status s = WriteScratch(); st && !s) st = std::move(s);

  if (std::fflush(file_) != 0 && st) st = Fail("flush", errno);
  // The space kept beyond the end goes back to the file system.
  if (reserved_end_ > offset_ && ::ftruncate(::fileno(file_), static_cast<off_t>(offset_)) != 0 && st)
    st = Fail("truncate", errno);
  if (std::fclose(file_) != 0 && st) st = Fail("close", errno);
  file_ = nullptr;
  closing_ = false;
  if (!first_failure) return first_failure;  // the recording ended early; the file is valid up to there
  return st;
}

std::uint64_t McapWriter::MessageCount(std::uint16_t channel_id) const noexcept {
  if (channel_id == 0 || channel_id > channels_.size()) return 0;
  return channels_[channel_id - 1].messages;
}

}  // namespace hil::record
