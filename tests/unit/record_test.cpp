// Unit tests of hil_record: McapWriter, checked with a minimal MCAP reader written here from the
// spec (https://mcap.dev/spec). No test sleeps or reads a clock.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <zlib.h>
#include <zstd.h>

#include "rig/record/mcap_writer.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace hil::record {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 1'700'000'000 * kSecond;
const std::string_view kMagic("\x89MCAP0\r\n", 8);

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / (std::string("hil_record_") + info->test_suite_name() + "_" + info->name() +
                                         "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---------------------------------------------------------------------------------------------
// A minimal MCAP reader, independent of the writer: little-endian fields, records as
// <opcode u8><length u64><content>, stopping at the first record that is not complete.

class Fields {
 public:
  explicit Fields(std::string_view s) : s_(s) {}
  std::uint64_t Uint(std::size_t bytes) {
    if (!Have(bytes)) return 0;
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s_[pos_ + i])) << (8 * i);
    }
    pos_ += bytes;
    return v;
  }
  std::uint8_t U8() { return static_cast<std::uint8_t>(Uint(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Uint(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Uint(4)); }
  std::uint64_t U64() { return Uint(8); }
  std::string Bytes(std::size_t n) {
    if (!Have(n)) return {};
    std::string out(s_.substr(pos_, n));
    pos_ += n;
    return out;
  }
  std::string Str() { return Bytes(U32()); }
  std::string Rest() { return Bytes(s_.size() - pos_); }
  std::map<std::string, std::string> StrMap() {
    std::map<std::string, std::string> m;
    Fields entries(Bytes(U32()));
    while (ok_ && !entries.AtEnd()) {
      std::string k = entries.Str();
      m[k] = entries.Str();
      ok_ = ok_ && entries.ok();
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> CountMap() {
    std::map<std::uint16_t, std::uint64_t> m;
    const std::string bytes = Bytes(U32());
    Fields entries(bytes);
    while (ok_ && !entries.AtEnd()) {
      const std::uint16_t k = entries.U16();
      m[k] = entries.U64();
      ok_ = ok_ && entries.ok();
    }
    return m;
  }
  bool ok() const { return ok_; }
  bool AtEnd() const { return pos_ == s_.size(); }

 private:
  bool Have(std::size_t n) {
    if (ok_ && s_.size() - pos_ >= n) return true;
    ok_ = false;
    return false;
  }
  std::string s_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

struct RawRecord {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;  // of the opcode
  std::uint64_t end = 0;     // past the content
  std::string body;
};
struct SchemaRec {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct ChannelRec {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, encoding;
  std::map<std::string, std::string> metadata;
};
struct MessageRec {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
  std::uint64_t offset = 0, end = 0;
};
struct StatisticsRec {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t start = 0, end = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
};

SchemaRec ParseSchema(const RawRecord& r) {
  Fields f(r.body);
  SchemaRec s;
  s.id = f.U16();
  s.name = f.Str();
  s.encoding = f.Str();
  s.data = f.Str();
  EXPECT_TRUE(f.ok() && f.AtEnd()) << "schema record at " << r.offset;
  return s;
}

ChannelRec ParseChannel(const RawRecord& r) {
  Fields f(r.body);
  ChannelRec c;
  c.id = f.U16();
  c.schema_id = f.U16();
  c.topic = f.Str();
  c.encoding = f.Str();
  c.metadata = f.StrMap();
  EXPECT_TRUE(f.ok() && f.AtEnd()) << "channel record at " << r.offset;
  return c;
}

StatisticsRec ParseStatistics(const RawRecord& r) {
  Fields f(r.body);
  StatisticsRec s;
  s.message_count = f.U64();
  s.schema_count = f.U16();
  s.channel_count = f.U32();
  s.attachment_count = f.U32();
  s.metadata_count = f.U32();
  s.chunk_count = f.U32();
  s.start = f.U64();
  s.end = f.U64();
  s.channel_counts = f.CountMap();
  EXPECT_TRUE(f.ok() && f.AtEnd()) << "statistics record at " << r.offset;
  return s;
}

// What the reader found. A file cut short has complete == false and holds what came before the
// first incomplete record.
struct McapFile {
  bool leading_magic = false;
  std::string profile, library;
  std::vector<SchemaRec> schemas;
  std::vector<ChannelRec> channels;
  std::vector<MessageRec> messages;
  std::vector<std::uint8_t> data_ops;  // opcodes of the data section, in order
  bool data_end = false;
  std::uint64_t data_end_offset = 0, summary_begin = 0;
  std::vector<RawRecord> summary;  // records between Data End and Footer
  bool footer = false;
  std::uint64_t footer_offset = 0, summary_start = 0, summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
  bool complete = false;  // footer followed by the magic and the end of the file
};

McapFile ReadMcap(std::string_view file) {
  McapFile out;
  if (file.substr(0, 8) != kMagic) return out;
  out.leading_magic = true;
  std::uint64_t pos = 8;
  bool header = false;
  while (file.size() - pos >= 9) {
    Fields prefix(file.substr(pos, 9));
    RawRecord r;
    r.offset = pos;
    r.op = prefix.U8();
    const std::uint64_t length = prefix.U64();
    if (file.size() - pos - 9 < length) break;  // incomplete record
    r.body = std::string(file.substr(pos + 9, length));
    r.end = pos = pos + 9 + length;
    if (!header) {
      if (r.op != 0x01) return out;
      Fields f(r.body);
      out.profile = f.Str();
      out.library = f.Str();
      header = true;
      continue;
    }
    if (r.op == 0x02) {
      Fields f(r.body);
      out.footer = true;
      out.footer_offset = r.offset;
      out.summary_start = f.U64();
      out.summary_offset_start = f.U64();
      out.summary_crc = f.U32();
      out.complete = f.ok() && f.AtEnd() && file.substr(pos) == kMagic;
      break;
    }
    if (out.data_end) {
      out.summary.push_back(r);
      continue;
    }
    out.data_ops.push_back(r.op);
    if (r.op == 0x03) {
      out.schemas.push_back(ParseSchema(r));
    } else if (r.op == 0x04) {
      out.channels.push_back(ParseChannel(r));
    } else if (r.op == 0x05) {
      Fields f(r.body);
      MessageRec m;
      m.channel = f.U16();
      m.sequence = f.U32();
      m.log_time = f.U64();
      m.publish_time = f.U64();
      m.data = f.Rest();
      m.offset = r.offset;
      m.end = r.end;
      EXPECT_TRUE(f.ok()) << "message record at " << r.offset;
      out.messages.push_back(m);
    } else if (r.op == 0x0F) {
      out.data_end = true;
      out.data_end_offset = r.offset;
      out.summary_begin = r.end;
      EXPECT_EQ(r.body.size(), 4u);
    }
  }
  return out;
}

// Bitwise CRC-32 (IEEE, reflected), as MCAP's summary_crc.
std::uint32_t Crc32(std::string_view s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char byte : s) {
    c ^= byte;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// The writer's options without chunks: the tests of the unchunked layout, which the minimal
// reader above reads record by record.
McapWriterOptions Unchunked() {
  McapWriterOptions o;
  o.chunk_bytes = 0;
  return o;
}

// ---------------------------------------------------------------------------------------------
// The reference recording: 2 schemas, 3 channels, 300 messages.

constexpr char kPoseSchema[] = R"({"type":"object","properties":{"x":{"type":"number"},"v":{"type":"number"}}})";
constexpr char kCanSchema[] = R"({"type":"object","properties":{"id":{"type":"integer"}}})";
constexpr int kMessages = 300;

struct Expected {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::int64_t log, pub;
  std::string data;
};

std::vector<Expected> ReferenceMessages() {
  std::vector<Expected> v;
  std::uint32_t seq[4] = {0, 0, 0, 0};
  for (int i = 0; i < kMessages; ++i) {
    const auto ch = static_cast<std::uint16_t>(1 + i % 3);
    const std::int64_t log = kT0 + i * 5 * kMs;
    v.push_back(
        {ch, seq[ch]++, log, log - 1000, R"({"i":)" + std::to_string(i) + R"(,"x":)" + std::to_string(i * 0.5) + "}"});
  }
  return v;
}

void WriteReference(const fs::path& path, McapWriterOptions options = Unchunked()) {
  McapWriter w(options);
  ASSERT_TRUE(w.Open(path.string()).ok());
  ASSERT_EQ(w.AddSchema("hil.Pose", "jsonschema", kPoseSchema), 1);
  ASSERT_EQ(w.AddChannel(1, "/plant/pose", "json"), 1);
  ASSERT_EQ(w.AddChannel(1, "/plant/pose_ref", "json", {{"unit", "m"}, {"node", "planner"}}), 2);
  ASSERT_EQ(w.AddSchema("hil.CanFrame", "jsonschema", kCanSchema), 2);
  ASSERT_EQ(w.AddChannel(2, "/can/frames", "json"), 3);
  for (const Expected& e : ReferenceMessages()) {
    const Status st = w.Write(e.channel, e.sequence, e.log, e.pub, e.data);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(w.TotalMessages(), static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(w.MessageCount(1), 100u);
  EXPECT_EQ(w.MessageCount(2), 100u);
  EXPECT_EQ(w.MessageCount(3), 100u);
  EXPECT_EQ(w.MessageCount(4), 0u);
  const Status st = w.Close();
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_FALSE(w.IsOpen());
}

// ---------------------------------------------------------------------------------------------

TEST(McapWriter, RoundTripThroughIndependentReader) {
  TempDir dir;
  const fs::path path = dir / "run.mcap";
  WriteReference(path);
  const std::string bytes = ReadAll(path);
  const McapFile f = ReadMcap(bytes);

  ASSERT_TRUE(f.leading_magic);
  ASSERT_TRUE(f.complete) << "footer + trailing magic + end of file";
  EXPECT_EQ(bytes.substr(bytes.size() - 8), kMagic);
  EXPECT_EQ(f.profile, "");
  EXPECT_EQ(f.library, "hil-rig");

  // Data section: Schema 1, Channel 1, Channel 2, Schema 2, Channel 3, 300 Messages, Data End.
  const std::vector<std::uint8_t> head = {0x03, 0x04, 0x04, 0x03, 0x04};
  ASSERT_EQ(f.data_ops.size(), head.size() + kMessages + 1);
  EXPECT_EQ(std::vector<std::uint8_t>(f.data_ops.begin(), f.data_ops.begin() + 5), head);
  EXPECT_EQ(f.data_ops.back(), 0x0F);
  ASSERT_EQ(f.schemas.size(), 2u);
  EXPECT_EQ(f.schemas[0].id, 1);
  EXPECT_EQ(f.schemas[0].name, "hil.Pose");
  EXPECT_EQ(f.schemas[0].encoding, "jsonschema");
  EXPECT_EQ(f.schemas[0].data, kPoseSchema);
  EXPECT_EQ(f.schemas[1].id, 2);
  EXPECT_EQ(f.schemas[1].name, "hil.CanFrame");
  EXPECT_EQ(f.schemas[1].data, kCanSchema);
  ASSERT_EQ(f.channels.size(), 3u);
  EXPECT_EQ(f.channels[0].id, 1);
  EXPECT_EQ(f.channels[0].schema_id, 1);
  EXPECT_EQ(f.channels[0].topic, "/plant/pose");
  EXPECT_EQ(f.channels[0].encoding, "json");
  EXPECT_TRUE(f.channels[0].metadata.empty());
  EXPECT_EQ(f.channels[1].topic, "/plant/pose_ref");
  EXPECT_EQ(f.channels[1].metadata, (std::map<std::string, std::string>{{"node", "planner"}, {"unit", "m"}}));
  EXPECT_EQ(f.channels[2].id, 3);
  EXPECT_EQ(f.channels[2].schema_id, 2);
  EXPECT_EQ(f.channels[2].topic, "/can/frames");

  const std::vector<Expected> expected = ReferenceMessages();
  ASSERT_EQ(f.messages.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("message " + std::to_string(i));
    EXPECT_EQ(f.messages[i].channel, expected[i].channel);
    EXPECT_EQ(f.messages[i].sequence, expected[i].sequence);
    EXPECT_EQ(f.messages[i].log_time, static_cast<std::uint64_t>(expected[i].log));
    EXPECT_EQ(f.messages[i].publish_time, static_cast<std::uint64_t>(expected[i].pub));
    EXPECT_EQ(f.messages[i].data, expected[i].data);
  }

  // Summary: grouped Schema, Channel, Statistics records, then Summary Offsets.
  ASSERT_TRUE(f.data_end);
  EXPECT_EQ(f.summary_start, f.summary_begin) << "summary_start -> first summary record";
  std::vector<std::uint8_t> ops;
  for (const RawRecord& r : f.summary) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<std::uint8_t>{0x03, 0x03, 0x04, 0x04, 0x04, 0x0B, 0x0E, 0x0E, 0x0E}));
  ASSERT_EQ(f.summary.size(), 9u);
  EXPECT_EQ(f.summary[0].offset, f.summary_start);
  EXPECT_EQ(ParseSchema(f.summary[1]).name, "hil.CanFrame");
  EXPECT_EQ(ParseChannel(f.summary[3]).metadata.at("unit"), "m");
  EXPECT_EQ(ParseChannel(f.summary[4]).topic, "/can/frames");

  const StatisticsRec s = ParseStatistics(f.summary[5]);
  EXPECT_EQ(s.message_count, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(s.schema_count, 2);
  EXPECT_EQ(s.channel_count, 3u);
  EXPECT_EQ(s.attachment_count, 0u);
  EXPECT_EQ(s.metadata_count, 0u);
  EXPECT_EQ(s.chunk_count, 0u);
  EXPECT_EQ(s.start, static_cast<std::uint64_t>(expected.front().log));
  EXPECT_EQ(s.end, static_cast<std::uint64_t>(expected.back().log));
  EXPECT_EQ(s.channel_counts, (std::map<std::uint16_t, std::uint64_t>{{1, 100}, {2, 100}, {3, 100}}));

  // Summary Offset records point at each group; summary_offset_start at the first of them.
  EXPECT_EQ(f.summary_offset_start, f.summary[6].offset);
  struct Span {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  const Span groups[3] = {{0x03, f.summary[0].offset, f.summary[2].offset - f.summary[0].offset},
                          {0x04, f.summary[2].offset, f.summary[5].offset - f.summary[2].offset},
                          {0x0B, f.summary[5].offset, f.summary[6].offset - f.summary[5].offset}};
  for (int g = 0; g < 3; ++g) {
    Fields o(f.summary[6 + g].body);
    EXPECT_EQ(o.U8(), groups[g].op);
    EXPECT_EQ(o.U64(), groups[g].start);
    EXPECT_EQ(o.U64(), groups[g].length);
    EXPECT_TRUE(o.ok() && o.AtEnd());
  }

  // summary_crc: from the summary start through the footer's summary_offset_start field.
  const std::uint64_t crc_end = f.footer_offset + 1 + 8 + 8 + 8;
  EXPECT_EQ(f.summary_crc, Crc32(std::string_view(bytes).substr(f.summary_start, crc_end - f.summary_start)));
  EXPECT_EQ(bytes.size(), f.footer_offset + 9 + 20 + 8);
}

TEST(McapWriter, TruncatedFileYieldsEveryCompleteMessage) {
  TempDir dir;
  const fs::path path = dir / "run.mcap";
  WriteReference(path);
  const McapFile full = ReadMcap(ReadAll(path));
  ASSERT_TRUE(full.complete);
  ASSERT_EQ(full.messages.size(), static_cast<std::size_t>(kMessages));
  const auto& m = full.messages;

  const std::uint64_t cuts[] = {
      m[0].offset - 3,           // inside the last Channel record: no message
      m[0].offset,               // just before the first message
      m[10].end,                 // exactly at a record boundary
      m[10].end + 1,             // just the next opcode
      m[50].offset + 5,          // inside the length field
      m[100].offset + 20,        // inside the fixed fields
      m[150].end - 1,            // one byte short of complete
      m[299].end,                // every message, no Data End
      full.data_end_offset + 4,  // inside Data End
  };
  for (const std::uint64_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const fs::path copy = dir / "cut.mcap";
    fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
    fs::resize_file(copy, cut);
    const McapFile f = ReadMcap(ReadAll(copy));
    ASSERT_TRUE(f.leading_magic);
    EXPECT_EQ(f.library, "hil-rig");
    EXPECT_FALSE(f.data_end);
    EXPECT_FALSE(f.footer);
    std::size_t expected = 0;
    while (expected < m.size() && m[expected].end <= cut) ++expected;
    ASSERT_EQ(f.messages.size(), expected);
    EXPECT_EQ(f.channels.size(), cut >= m[0].offset ? 3u : 2u);
    if (expected > 0) {
      EXPECT_EQ(f.messages.back().sequence, m[expected - 1].sequence);
      EXPECT_EQ(f.messages.back().channel, m[expected - 1].channel);
      EXPECT_EQ(f.messages.back().data, m[expected - 1].data);
    }
  }
}

TEST(McapWriter, FlushesEveryFlushPeriodOfLogTime) {
  TempDir dir;
  const fs::path path = dir / "live.mcap";
  McapWriter w(Unchunked());  // default: 1 s of log time
  ASSERT_TRUE(w.Open(path.string()).ok());
  const std::uint16_t ch = w.AddChannel(0, "/tick", "json");
  ASSERT_EQ(ch, 1);
  auto write = [&](int i) {
    ASSERT_TRUE(w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i * 100 * kMs, kT0, "{}").ok());
  };
  for (int i = 0; i < 10; ++i) write(i);  // 0 .. 0.9 s: all in the stdio buffer
  EXPECT_EQ(fs::file_size(path), 0u);
  write(10);  // 1.0 s after the first message: flushed
  EXPECT_EQ(ReadMcap(ReadAll(path)).messages.size(), 11u);
  for (int i = 11; i < 30; ++i) write(i);  // up to 2.9 s, flushed at 2.0 s

  // Read through a second handle, without Close(): every message older than 1 s is there.
  const McapFile on_disk = ReadMcap(ReadAll(path));
  EXPECT_FALSE(on_disk.data_end);
  const std::uint64_t last = static_cast<std::uint64_t>(kT0 + 29 * 100 * kMs);
  std::size_t older = 0;
  for (int i = 0; i < 30; ++i) older += (kT0 + i * 100 * kMs) <= static_cast<std::int64_t>(last - kSecond);
  EXPECT_GE(on_disk.messages.size(), older);
  EXPECT_EQ(on_disk.messages.size(), 21u);
  for (std::size_t i = 0; i < on_disk.messages.size(); ++i) {
    EXPECT_EQ(on_disk.messages[i].sequence, i);
  }
  ASSERT_TRUE(w.Close().ok());
  EXPECT_EQ(ReadMcap(ReadAll(path)).messages.size(), 30u);
}

TEST(McapWriter, FlushPeriodZeroFlushesEveryMessage) {
  TempDir dir;
  const fs::path path = dir / "live.mcap";
  McapWriter w(McapWriterOptions{.flush_period_ns = 0, .sync_on_flush = true, .chunk_bytes = 0});
  ASSERT_TRUE(w.Open(path.string()).ok());
  const std::uint16_t ch = w.AddChannel(0, "/tick", "json");
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i, kT0 + i, "{}").ok());
    EXPECT_EQ(ReadMcap(ReadAll(path)).messages.size(), static_cast<std::size_t>(i + 1));
  }
}

TEST(McapWriter, ClampsLogTimeGoingBackwards) {
  TempDir dir;
  const fs::path path = dir / "clamp.mcap";
  {
    McapWriter w(Unchunked());
    ASSERT_TRUE(w.Open(path.string()).ok());
    const std::uint16_t ch = w.AddChannel(0, "/t", "json");
    ASSERT_TRUE(w.Write(ch, 0, kT0 + 1000, kT0 + 1000, "a").ok());
    ASSERT_TRUE(w.Write(ch, 1, kT0 + 500, kT0 + 500, "b").ok());  // older: clamped to kT0 + 1000
    ASSERT_TRUE(w.Write(ch, 2, kT0 + 2000, kT0 + 2000, "c").ok());
    ASSERT_TRUE(w.Close().ok());
  }
  const McapFile f = ReadMcap(ReadAll(path));
  ASSERT_TRUE(f.complete);
  ASSERT_EQ(f.messages.size(), 3u);
  const std::uint64_t t0 = static_cast<std::uint64_t>(kT0);
  EXPECT_EQ(f.messages[0].log_time, t0 + 1000);
  EXPECT_EQ(f.messages[1].log_time, t0 + 1000);
  EXPECT_EQ(f.messages[1].publish_time, t0 + 500) << "publish time is kept";
  EXPECT_EQ(f.messages[2].log_time, t0 + 2000);
  ASSERT_EQ(f.summary.size(), 4u);  // Channel, Statistics, 2 Summary Offsets (no schema)
  const StatisticsRec s = ParseStatistics(f.summary[1]);
  EXPECT_EQ(s.start, t0 + 1000);
  EXPECT_EQ(s.end, t0 + 2000);
  EXPECT_EQ(s.schema_count, 0);
}

TEST(McapWriter, UnknownChannelFailsAndWritesNothing) {
  TempDir dir;
  auto record = [&](const fs::path& path, bool with_bad_calls) {
    McapWriter w(Unchunked());
    ASSERT_TRUE(w.Open(path.string()).ok());
    const std::uint16_t schema = w.AddSchema("s", "jsonschema", "{}");
    EXPECT_EQ(w.AddChannel(7, "/bad", "json"), 0) << "unknown schema";
    const std::uint16_t ch = w.AddChannel(schema, "/good", "json");
    ASSERT_TRUE(w.Write(ch, 0, kT0, kT0, "{}").ok());
    if (with_bad_calls) {
      const Status st = w.Write(99, 1, kT0 + 1, kT0 + 1, "{}");
      EXPECT_FALSE(st.ok());
      EXPECT_NE(st.message().find("99"), std::string::npos) << st.message();
      EXPECT_FALSE(w.Write(0, 1, kT0 + 1, kT0 + 1, "{}").ok());
      EXPECT_EQ(w.MessageCount(99), 0u);
    }
    ASSERT_TRUE(w.Write(ch, 1, kT0 + 2, kT0 + 2, "{}").ok());
    EXPECT_EQ(w.TotalMessages(), 2u);
    EXPECT_EQ(w.MessageCount(ch), 2u);
  };
  record(dir / "with.mcap", true);
  record(dir / "without.mcap", false);
  const std::string with = ReadAll(dir / "with.mcap");
  EXPECT_EQ(with, ReadAll(dir / "without.mcap"));
  EXPECT_EQ(ReadMcap(with).messages.size(), 2u);

  McapWriter closed;
  EXPECT_FALSE(closed.Write(1, 0, 0, 0, "{}").ok());
  EXPECT_EQ(closed.AddSchema("s", "jsonschema", "{}"), 0);
  EXPECT_EQ(closed.AddChannel(0, "/t", "json"), 0);
}

TEST(McapWriter, OpenFailsNamingThePath) {
  TempDir dir;
  const std::string path = (dir / "no_such_dir" / "run.mcap").string();
  McapWriter w(Unchunked());
  const Status st = w.Open(path);
  ASSERT_FALSE(st.ok());
  EXPECT_FALSE(w.IsOpen());
  EXPECT_NE(st.message().find(path), std::string::npos) << st.message();
  EXPECT_NE(st.message().find(std::strerror(ENOENT)), std::string::npos) << st.message();
  EXPECT_TRUE(w.Close().ok());
}

TEST(McapWriter, DestructorWritesSummaryAndFooter) {
  TempDir dir;
  const fs::path path = dir / "raii.mcap";
  {
    McapWriter w(Unchunked());
    ASSERT_TRUE(w.Open(path.string()).ok());
    const std::uint16_t ch = w.AddChannel(0, "/t", "json");
    ASSERT_TRUE(w.Write(ch, 0, kT0, kT0, "{}").ok());
  }
  const McapFile f = ReadMcap(ReadAll(path));
  EXPECT_TRUE(f.complete);
  EXPECT_TRUE(f.data_end);
  EXPECT_EQ(f.messages.size(), 1u);
}

TEST(McapWriter, EmptyFileIsValid) {
  TempDir dir;
  const fs::path path = dir / "empty.mcap";
  McapWriter w(Unchunked());
  ASSERT_TRUE(w.Open(path.string()).ok());
  ASSERT_TRUE(w.Close().ok());
  const McapFile f = ReadMcap(ReadAll(path));
  ASSERT_TRUE(f.complete);
  EXPECT_EQ(f.data_ops, (std::vector<std::uint8_t>{0x0F}));
  ASSERT_EQ(f.summary.size(), 2u);  // Statistics + its Summary Offset
  const StatisticsRec s = ParseStatistics(f.summary[0]);
  EXPECT_EQ(s.message_count, 0u);
  EXPECT_EQ(s.start, 0u);
  EXPECT_EQ(s.end, 0u);
  EXPECT_TRUE(s.channel_counts.empty());
}

TEST(McapWriter, WriteDoesNotAllocateInSteadyState) {
  TempDir dir;
  McapWriter w(Unchunked());
  ASSERT_TRUE(w.Open((dir / "alloc.mcap").string()).ok());
  const std::uint16_t ch = w.AddChannel(0, "/t", "json");
  const std::string payload(200, 'x');
  ASSERT_TRUE(w.Write(ch, 0, kT0, kT0, payload).ok());  // warm-up
  hil::test::AllocationCounter counter;
  for (int i = 1; i <= 5000; ++i) {  // 5 s of log time: several flushes
    if (!w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i * kMs, kT0, payload).ok()) break;
  }
  EXPECT_EQ(counter.Stop(), 0u);
  EXPECT_EQ(w.TotalMessages(), 5001u);
}

// A write that fails although space was kept ahead (here: the file size limit, which fails the
// write with EFBIG but not the reservation beyond the file's size): the writer reports it, every
// later call fails with it, and Close() still leaves a valid file, cut back to its last flush
// (the messages buffered since are lost). The full disk proper, where the reservation is what
// fails and nothing is lost, is tests/system/rig_disk_full.sh on a tmpfs.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = SIG_DFL;
};

TEST(McapWriter, AFullDiskEndsTheRecordingAsAValidFileUpToItsLastMessage) {
  TempDir dir;
  const fs::path path = dir / "full.mcap";
  constexpr rlim_t kLimit = 3 * 1024 * 1024;
  std::uint64_t written = 0;
  std::string failure, close_failure;
  {
    FileSizeLimit limit(kLimit);
    McapWriter w(Unchunked());
    ASSERT_TRUE(w.Open(path.string()).ok());
    const std::uint16_t schema = w.AddSchema("s", "jsonschema", "{}");
    const std::uint16_t ch = w.AddChannel(schema, "/t", "json");
    const std::string payload(900, 'x');
    for (int i = 0; i < 100000; ++i) {
      const Status st = w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i * kMs, kT0, payload);
      if (!st) {
        failure = st.message();
        break;
      }
      ++written;
    }
    // Every later call fails with the first failure, writing nothing.
    EXPECT_FALSE(w.Write(ch, 0, kT0, kT0, payload).ok());
    EXPECT_EQ(w.TotalMessages(), written);
    const Status closed = w.Close();
    EXPECT_FALSE(closed.ok()) << "Close() must report that the recording ended early";
    close_failure = closed.message();
  }
  EXPECT_NE(failure.find(path.string()), std::string::npos) << failure;
  EXPECT_NE(failure.find(std::strerror(EFBIG)), std::string::npos) << failure;
  EXPECT_EQ(close_failure, failure);
  EXPECT_GT(written, 1000u);
  const std::string bytes = ReadAll(path);
  EXPECT_LE(bytes.size(), kLimit);
  const McapFile f = ReadMcap(bytes);
  EXPECT_TRUE(f.complete) << "no summary and footer after the disk filled";
  EXPECT_TRUE(f.data_end);
  // Everything up to the last flush (1 s of log time = 1000 messages here) is in the file.
  EXPECT_LE(f.messages.size(), written);
  EXPECT_GE(f.messages.size() + 1000, written);
  ASSERT_FALSE(f.summary.empty());
  // The space kept ahead was given back: the file ends where its footer does.
  EXPECT_EQ(fs::file_size(path), bytes.size());
}

// ---------------------------------------------------------------------------------------------
// The chunked layout, checked by the minimal reader and zstd itself: every record of the data
// section, each chunk decompressed and its records walked, each message index entry pointing
// at its message, the summary's chunk, metadata and attachment indexes pointing at their records.

struct ChunkedFile {
  McapFile file;                     // the top-level records (ReadMcap)
  std::vector<RawRecord> data;       // every data-section record, in order
  std::vector<MessageRec> messages;  // from the chunks, in order
  std::size_t chunks = 0;
  std::size_t index_entries = 0;  // message index entries that point at their message
};

ChunkedFile ReadChunked(const std::string& bytes) {
  ChunkedFile out;
  out.file = ReadMcap(bytes);
  std::uint64_t pos = 8;
  while (pos + 9 <= out.file.data_end_offset) {
    Fields h(bytes.substr(pos, 9));
    RawRecord r;
    r.offset = pos;
    r.op = h.U8();
    const std::uint64_t n = h.U64();
    r.body = bytes.substr(pos + 9, n);
    r.end = pos = pos + 9 + n;
    out.data.push_back(r);
  }
  // chunk offset -> its records, to check the message indexes after it
  std::string records;
  std::uint64_t chunk_start = 0, chunk_end = 0;
  for (const RawRecord& r : out.data) {
    if (r.op == 0x06) {
      Fields f(r.body);
      const std::uint64_t start = f.U64(), end = f.U64(), size = f.U64();
      const std::uint32_t crc = f.U32();
      const std::string compression = f.Str();
      const std::string compressed = f.Bytes(f.U64());
      EXPECT_TRUE(f.ok() && f.AtEnd()) << "chunk at " << r.offset;
      EXPECT_EQ(compression, "zstd");
      records.assign(size, '\0');
      const std::size_t got = ZSTD_decompress(records.data(), size, compressed.data(), compressed.size());
      EXPECT_EQ(got, size) << "chunk at " << r.offset << ": " << ZSTD_getErrorName(got);
      EXPECT_EQ(crc, static_cast<std::uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(records.data()),
                                                        static_cast<uInt>(records.size()))));
      chunk_start = start;
      chunk_end = end;
      std::size_t at = 0;
      while (at + 9 <= records.size()) {
        Fields rh(records.substr(at, 9));
        const std::uint8_t op = rh.U8();
        const std::uint64_t len = rh.U64();
        EXPECT_EQ(op, 0x05) << "a chunk holds messages only";
        Fields m(records.substr(at + 9, len));
        MessageRec msg;
        msg.channel = m.U16();
        msg.sequence = m.U32();
        msg.log_time = m.U64();
        msg.publish_time = m.U64();
        msg.data = m.Rest();
        msg.offset = at;
        EXPECT_GE(msg.log_time, chunk_start);
        EXPECT_LE(msg.log_time, chunk_end);
        out.messages.push_back(msg);
        at += 9 + len;
      }
      EXPECT_EQ(at, records.size());
      ++out.chunks;
    } else if (r.op == 0x07) {
      Fields f(r.body);
      const std::uint16_t channel = f.U16();
      Fields entries(f.Bytes(f.U32()));
      while (entries.ok() && !entries.AtEnd()) {
        const std::uint64_t log_time = entries.U64(), at = entries.U64();
        Fields m(records.substr(at + 9, 14));
        EXPECT_EQ(static_cast<std::uint8_t>(records[at]), 0x05);
        EXPECT_EQ(m.U16(), channel);
        (void)m.U32();
        EXPECT_EQ(m.U64(), log_time);
        ++out.index_entries;
      }
    }
  }
  return out;
}

TEST(McapWriter, ChunkedFileHasZstdChunksMessageIndexesAndASummaryThatPointsAtThem) {
  TempDir dir;
  const fs::path path = dir / "chunked.mcap";
  McapWriterOptions o;
  o.chunk_bytes = 4096;  // the reference's 300 messages over several chunks
  {
    McapWriter w(o);
    ASSERT_TRUE(w.Open(path.string()).ok());
    ASSERT_TRUE(w.AddMetadata("run", {{"scenario", "default"}, {"seed", "1"}}).ok());
    ASSERT_TRUE(w.AddAttachment("scenario.yaml", "application/yaml", "name: x\n", kT0, kT0 + 1).ok());
    const std::uint16_t schema = w.AddSchema("hil.Pose", "jsonschema", kPoseSchema);
    const std::uint16_t a = w.AddChannel(schema, "/plant/pose", "json");
    const std::uint16_t b = w.AddChannel(schema, "/plant/pose_ref", "json");
    for (const Expected& e : ReferenceMessages())
      ASSERT_TRUE(w.Write(e.channel == 1 ? a : b, e.sequence, e.log, e.pub, e.data).ok());
    EXPECT_GT(w.ChunkCount(), 2u);
    ASSERT_TRUE(w.Close().ok());
  }
  const std::string bytes = ReadAll(path);
  const ChunkedFile f = ReadChunked(bytes);
  ASSERT_TRUE(f.file.complete);
  EXPECT_TRUE(f.file.messages.empty()) << "no message outside a chunk";
  ASSERT_EQ(f.messages.size(), static_cast<std::size_t>(kMessages));
  EXPECT_EQ(f.index_entries, f.messages.size());
  const std::vector<Expected> want = ReferenceMessages();
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(f.messages[i].data, want[i].data) << i;
    EXPECT_EQ(f.messages[i].log_time, static_cast<std::uint64_t>(want[i].log)) << i;
  }
  // The summary: Statistics counts the chunks, one Chunk Index per chunk pointing at it, the
  // metadata and attachment indexes pointing at their records.
  std::size_t chunk_indexes = 0, metadata_indexes = 0, attachment_indexes = 0;
  for (const RawRecord& r : f.file.summary) {
    Fields x(r.body);
    if (r.op == 0x0B) {
      const StatisticsRec st = ParseStatistics(r);
      EXPECT_EQ(st.chunk_count, f.chunks);
      EXPECT_EQ(st.metadata_count, 1u);
      EXPECT_EQ(st.attachment_count, 1u);
      EXPECT_EQ(st.message_count, static_cast<std::uint64_t>(kMessages));
    } else if (r.op == 0x08) {
      (void)x.U64();
      (void)x.U64();
      const std::uint64_t at = x.U64(), length = x.U64();
      EXPECT_EQ(static_cast<std::uint8_t>(bytes[at]), 0x06) << "chunk index " << chunk_indexes;
      Fields len(bytes.substr(at + 1, 8));
      EXPECT_EQ(len.U64() + 9, length);
      ++chunk_indexes;
    } else if (r.op == 0x0D) {
      const std::uint64_t at = x.U64();
      (void)x.U64();
      EXPECT_EQ(x.Str(), "run");
      EXPECT_EQ(static_cast<std::uint8_t>(bytes[at]), 0x0C);
      ++metadata_indexes;
    } else if (r.op == 0x0A) {
      const std::uint64_t at = x.U64(), length = x.U64();
      EXPECT_EQ(static_cast<std::uint8_t>(bytes[at]), 0x09);
      // The attachment's CRC covers its fields before it.
      const std::string rec = bytes.substr(at + 9, length - 9);
      Fields crc(rec.substr(rec.size() - 4));
      EXPECT_EQ(crc.U32(), static_cast<std::uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(rec.data()),
                                                              static_cast<uInt>(rec.size() - 4))));
      ++attachment_indexes;
    }
  }
  EXPECT_EQ(chunk_indexes, f.chunks);
  EXPECT_EQ(metadata_indexes, 1u);
  EXPECT_EQ(attachment_indexes, 1u);
}

TEST(McapWriter, ChunkedWriteDoesNotAllocateInSteadyState) {
  TempDir dir;
  McapWriter w;
  ASSERT_TRUE(w.Open((dir / "alloc.mcap").string()).ok());
  const std::uint16_t ch = w.AddChannel(0, "/t", "json");
  const std::string payload(200, 'x');
  for (int i = 0; i < 3000; ++i)  // 3 s of log time: the first chunks make the buffers grow
    ASSERT_TRUE(w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i * kMs, kT0, payload).ok());
  hil::test::AllocationCounter counter;
  for (int i = 3000; i < 8000; ++i) {  // 5 s more: five chunks compressed and written
    if (!w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i * kMs, kT0, payload).ok()) break;
  }
  EXPECT_EQ(counter.Stop(), 0u);
  EXPECT_EQ(w.TotalMessages(), 8000u);
  EXPECT_GE(w.ChunkCount(), 7u);
}

// A kill loses the open chunk only: a file cut anywhere holds every chunk written whole before
// the cut (the independent reader's data records end at the last whole one).
TEST(McapWriter, ChunkedFileCutAnywhereKeepsEveryWholeChunk) {
  TempDir dir;
  const fs::path path = dir / "cut.mcap";
  McapWriterOptions o;
  o.chunk_bytes = 2048;
  WriteReference(path, o);
  const std::string bytes = ReadAll(path);
  const ChunkedFile whole = ReadChunked(bytes);
  ASSERT_GT(whole.chunks, 3u);
  for (std::size_t cut = 64; cut < bytes.size(); cut += 397) {
    std::string prefix = bytes.substr(0, cut);
    std::size_t chunks_before = 0;
    for (const RawRecord& r : whole.data)
      if (r.op == 0x06 && r.end <= cut) ++chunks_before;
    const McapFile f = ReadMcap(prefix);
    EXPECT_FALSE(f.complete);
    std::size_t chunks = 0;
    for (std::uint8_t op : f.data_ops) chunks += op == 0x06;
    EXPECT_EQ(chunks, chunks_before) << "cut at " << cut;
  }
}

// ---------------------------------------------------------------------------------------------

}  // namespace
}  // namespace hil::record
