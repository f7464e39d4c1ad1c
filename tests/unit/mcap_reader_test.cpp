// Unit tests of rig/record/mcap_reader.hpp: McapReader reads what McapWriter writes, stops
// cleanly at a cut, skips unknown records and names the file and byte offset of corruption.
// No test sleeps or reads a clock.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include "rig/record/mcap_reader.hpp"
#include "rig/record/mcap_writer.hpp"

namespace hil::record {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;
const std::string_view kMagic("\x89MCAP0\r\n", 8);

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        fs::temp_directory_path() / (std::string("hil_mcap_reader_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void WriteAll(const std::string& path, std::string_view bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Little-endian record building, for files McapWriter would not write.
void Le(std::string& b, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void Str(std::string& b, std::string_view s) {
  Le(b, s.size(), 4);
  b.append(s);
}
std::string Record(std::uint8_t op, const std::string& content) {
  std::string r(1, static_cast<char>(op));
  Le(r, content.size(), 8);
  return r + content;
}
std::string HeaderRecord() {
  std::string c;
  Str(c, "");
  Str(c, "test");
  return Record(0x01, c);
}
std::string SchemaRecord(std::uint16_t id) {
  std::string c;
  Le(c, id, 2);
  Str(c, "hil::X");
  Str(c, "jsonschema");
  Str(c, "{}");
  return Record(0x03, c);
}
std::string ChannelRecord(std::uint16_t id, std::uint16_t schema, std::string_view topic) {
  std::string c;
  Le(c, id, 2);
  Le(c, schema, 2);
  Str(c, topic);
  Str(c, "json");
  Le(c, 0, 4);  // empty metadata map
  return Record(0x04, c);
}
std::string MessageRecord(std::uint16_t channel, std::uint32_t seq, std::uint64_t t, std::string_view data) {
  std::string c;
  Le(c, channel, 2);
  Le(c, seq, 4);
  Le(c, t, 8);
  Le(c, t + 1, 8);
  c.append(data);
  return Record(0x05, c);
}
std::string DataEndRecord() { return Record(0x0F, std::string(4, '\0')); }

// A Chunk record of `records` (compressed here with zstd or lz4's frame format, or not), its
// CRC that of the records unless `bad_crc`; `raw_records`, if given, stands for the compressed
// bytes (a chunk that does not decompress).
std::string ChunkRecord(const std::string& compression, const std::string& records, const std::string& raw_records = "",
                        bool bad_crc = false, std::uint64_t claimed_size = 0) {
  std::string packed = records;
  if (compression == "zstd") {
    packed.resize(ZSTD_compressBound(records.size()));
    packed.resize(ZSTD_compress(packed.data(), packed.size(), records.data(), records.size(), 3));
  } else if (compression == "lz4") {
    packed.resize(LZ4F_compressFrameBound(records.size(), nullptr));
    packed.resize(LZ4F_compressFrame(packed.data(), packed.size(), records.data(), records.size(), nullptr));
  }
  if (!raw_records.empty()) packed = raw_records;
  std::uint64_t start = ~0ull, end = 0;
  for (std::size_t at = 0; at + 31 <= records.size();) {  // the messages' log times
    std::uint64_t len = 0, t = 0;
    for (int i = 7; i >= 0; --i) len = (len << 8) | static_cast<unsigned char>(records[at + 1 + i]);
    for (int i = 7; i >= 0; --i) t = (t << 8) | static_cast<unsigned char>(records[at + 15 + i]);
    start = std::min(start, t);
    end = std::max(end, t);
    at += 9 + len;
  }
  const auto crc = static_cast<std::uint32_t>(
      ::crc32(0, reinterpret_cast<const Bytef*>(records.data()), static_cast<uInt>(records.size())));
  std::string b;
  Le(b, start == ~0ull ? 0 : start, 8);
  Le(b, end, 8);
  Le(b, claimed_size ? claimed_size : records.size(), 8);
  Le(b, bad_crc ? crc ^ 1u : crc, 4);
  Str(b, compression);
  Le(b, packed.size(), 8);
  b += packed;
  return Record(0x06, b);
}

// Reads every message; returns them (status and truncation through the reader).
std::vector<McapMessage> ReadAllMessages(McapReader& r) {
  std::vector<McapMessage> out;
  McapMessage m;
  while (r.Next(m)) out.push_back(m);
  return out;
}

// A closed file of `n` messages alternating on two channels; returns the record offsets of the
// messages.
std::vector<std::uint64_t> WriteSample(const std::string& path, int n) {
  McapWriter w(McapWriterOptions{.chunk_bytes = 0});  // unchunked: the offsets are the records'
  EXPECT_TRUE(w.Open(path).ok());
  const std::uint16_t s = w.AddSchema("hil::GroundTruth", "jsonschema", R"({"type":"object"})");
  const std::uint16_t a = w.AddChannel(s, "hil/ground_truth", "json", {{"k", "v"}, {"x", ""}});
  const std::uint16_t b = w.AddChannel(0, "hil/alarm", "json");
  for (int i = 0; i < n; ++i) {
    const std::string data = "{\"i\":" + std::to_string(i) + "}";
    EXPECT_TRUE(w.Write(i % 2 ? b : a, static_cast<std::uint32_t>(i + 1), kT0 + i * kMs, kT0 + i * kMs + 7, data).ok());
  }
  EXPECT_TRUE(w.Close().ok());
  // Find the message records by walking the file (independent of the reader under test).
  const std::string bytes = ReadAll(path);
  std::vector<std::uint64_t> offsets;
  std::size_t at = kMagic.size();
  while (at + 9 <= bytes.size()) {
    const auto op = static_cast<std::uint8_t>(bytes[at]);
    std::uint64_t len = 0;
    for (int i = 7; i >= 0; --i) len = (len << 8) | static_cast<unsigned char>(bytes[at + 1 + i]);
    if (op == 0x05) offsets.push_back(at);
    if (op == 0x0F) break;
    at += 9 + len;
  }
  return offsets;
}

TEST(McapReader, RoundTripWithMcapWriter) {
  TempDir dir;
  const std::string path = dir / "a.mcap";
  const auto offsets = WriteSample(path, 11);
  McapReader r;
  ASSERT_TRUE(r.Open(path).ok()) << r.status().message();
  EXPECT_EQ(r.library(), "hil-rig");
  const auto msgs = ReadAllMessages(r);
  EXPECT_TRUE(r.status().ok()) << r.status().message();
  EXPECT_FALSE(r.truncated());
  EXPECT_TRUE(r.ended());
  ASSERT_EQ(msgs.size(), 11u);
  ASSERT_EQ(offsets.size(), 11u);
  for (int i = 0; i < 11; ++i) {
    const McapMessage& m = msgs[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.channel_id, i % 2 ? 2 : 1);
    EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i + 1));
    EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(kT0 + i * kMs));
    EXPECT_EQ(m.publish_time_ns, static_cast<std::uint64_t>(kT0 + i * kMs + 7));
    EXPECT_EQ(m.data, "{\"i\":" + std::to_string(i) + "}");
    EXPECT_EQ(m.offset, offsets[static_cast<std::size_t>(i)]);
  }
  ASSERT_EQ(r.channels().size(), 2u);
  const McapChannel& a = r.channels().at(1);
  EXPECT_EQ(a.topic, "hil/ground_truth");
  EXPECT_EQ(a.message_encoding, "json");
  EXPECT_EQ(a.schema_id, 1);
  EXPECT_EQ(a.metadata.size(), 2u);
  EXPECT_EQ(a.metadata.at("k"), "v");
  EXPECT_EQ(r.channels().at(2).schema_id, 0);
  ASSERT_EQ(r.schemas().size(), 1u);
  EXPECT_EQ(r.schemas().at(1).name, "hil::GroundTruth");
  EXPECT_EQ(r.schemas().at(1).encoding, "jsonschema");
  EXPECT_EQ(r.schemas().at(1).data, R"({"type":"object"})");
  McapMessage m;
  EXPECT_FALSE(r.Next(m));  // stays at the end
  EXPECT_LE(r.offset(), r.size());
}

TEST(McapReader, EmptyRecordingHasChannelsAndNoMessages) {
  TempDir dir;
  const std::string path = dir / "e.mcap";
  WriteSample(path, 0);
  McapReader r;
  ASSERT_TRUE(r.Open(path).ok());
  EXPECT_TRUE(ReadAllMessages(r).empty());
  EXPECT_TRUE(r.status().ok());
  EXPECT_FALSE(r.truncated());
  EXPECT_EQ(r.channels().size(), 2u);
}

TEST(McapReader, TruncatedFileYieldsEveryWholeMessageAndSaysItWasCut) {
  TempDir dir;
  const std::string full = dir / "full.mcap";
  const auto offsets = WriteSample(full, 9);
  const std::string bytes = ReadAll(full);
  const std::string path = dir / "cut.mcap";
  // Data End follows the last message; cut at every length from inside the magic to just
  // before Data End.
  const std::uint64_t last_end = offsets.back() + (offsets[1] - offsets[0]);  // same-size records
  for (std::size_t len = 1; len < last_end; ++len) {
    WriteAll(path, std::string_view(bytes).substr(0, len));
    McapReader r;
    ASSERT_TRUE(r.Open(path).ok()) << "cut at " << len << ": " << r.status().message();
    const auto msgs = ReadAllMessages(r);
    std::size_t whole = 0;
    for (std::size_t i = 0; i < offsets.size(); ++i)
      if (offsets[i] + (offsets[1] - offsets[0]) <= len) whole = i + 1;
    EXPECT_TRUE(r.status().ok()) << "cut at " << len << ": " << r.status().message();
    EXPECT_TRUE(r.truncated()) << "cut at " << len;
    EXPECT_EQ(msgs.size(), whole) << "cut at " << len;
  }
  // Cut right after Data End (no summary, no footer): complete data, not truncated.
  WriteAll(path, std::string_view(bytes).substr(0, last_end + 9 + 4));
  McapReader r;
  ASSERT_TRUE(r.Open(path).ok());
  EXPECT_EQ(ReadAllMessages(r).size(), 9u);
  EXPECT_FALSE(r.truncated());
  EXPECT_TRUE(r.status().ok());
}

TEST(McapReader, CorruptLengthFieldNamesTheFileAndByteOffset) {
  TempDir dir;
  const std::string full = dir / "full.mcap";
  const auto offsets = WriteSample(full, 6);
  const std::string bytes = ReadAll(full);
  const std::string path = dir / "corrupt.mcap";
  const auto with_length = [&](const std::string& b, std::uint64_t at, std::uint64_t len) {
    std::string c = b;
    for (int i = 0; i < 8; ++i) c[at + 1 + static_cast<std::size_t>(i)] = static_cast<char>((len >> (8 * i)) & 0xFF);
    return c;
  };
  const std::string at3 = std::to_string(offsets[3]);
  // 1. A closed file: any overrun is corruption, even a small one.
  for (std::uint64_t len : {std::uint64_t{1} << 62, std::uint64_t{bytes.size()}, std::uint64_t{3}}) {
    WriteAll(path, with_length(bytes, offsets[3], len));
    McapReader r;
    ASSERT_TRUE(r.Open(path).ok());
    EXPECT_EQ(ReadAllMessages(r).size(), 3u) << len;
    EXPECT_FALSE(r.status().ok()) << len;
    EXPECT_FALSE(r.truncated()) << len;
    EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find("byte offset " + at3), std::string::npos) << r.status().message();
  }
  // 2. A cut file (no closing magic): a claim beyond kMaxCutRecordBytes is corruption, not a cut.
  const std::string cut = bytes.substr(0, offsets[5]);
  WriteAll(path, with_length(cut, offsets[3], std::uint64_t{1} << 62));
  {
    McapReader r;
    ASSERT_TRUE(r.Open(path).ok());
    EXPECT_EQ(ReadAllMessages(r).size(), 3u);
    EXPECT_FALSE(r.status().ok());
    EXPECT_FALSE(r.truncated());
    EXPECT_NE(r.status().message().find("byte offset " + at3), std::string::npos) << r.status().message();
  }
  // 3. A length that stays inside the file but lands on garbage: the next "record" is named.
  WriteAll(path, with_length(bytes, offsets[3], (offsets[4] - offsets[3] - 9) + 1));
  {
    McapReader r;
    ASSERT_TRUE(r.Open(path).ok());
    EXPECT_EQ(ReadAllMessages(r).size(), 4u);  // the 4th message swallowed a byte of the 5th
    EXPECT_FALSE(r.status().ok());
    EXPECT_NE(r.status().message().find("byte offset " + std::to_string(offsets[4] + 1)), std::string::npos)
        << r.status().message();
  }
}

TEST(McapReader, SkipsUnknownRecordsByLength) {
  TempDir dir;
  const std::string path = dir / "skip.mcap";
  std::string b(kMagic);
  b += HeaderRecord();
  b += SchemaRecord(1);
  b += Record(0x80, "private bytes of another writer");  // private opcode
  b += ChannelRecord(3, 1, "hil/alarm");
  b += Record(0x0C, std::string(12, '\0'));  // a Metadata record (name "", empty map... any content)
  b += MessageRecord(3, 1, 100, "{\"a\":1}");
  b += Record(0x07, std::string(7, 'x'));  // a Message Index
  b += MessageRecord(3, 2, 200, "");
  b += DataEndRecord();
  WriteAll(path, b);
  McapReader r;
  ASSERT_TRUE(r.Open(path).ok()) << r.status().message();
  const auto msgs = ReadAllMessages(r);
  EXPECT_TRUE(r.status().ok()) << r.status().message();
  EXPECT_FALSE(r.truncated());
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_EQ(msgs[0].data, "{\"a\":1}");
  EXPECT_EQ(msgs[1].log_time_ns, 200u);
  EXPECT_TRUE(msgs[1].data.empty());
  EXPECT_EQ(r.channels().at(3).topic, "hil/alarm");
  EXPECT_EQ(r.library(), "test");
}

TEST(McapReader, RejectsInvalidRecords) {
  TempDir dir;
  const std::string path = dir / "bad.mcap";
  const std::string head = std::string(kMagic) + HeaderRecord() + SchemaRecord(1) + ChannelRecord(1, 1, "hil/alarm");
  struct Case {
    std::string bytes, expect;
  } cases[] = {
      {head + Record(0x20, "x"), "invalid opcode 0x20"},
      {head + MessageRecord(9, 1, 1, "{}"), "channel 9"},
      {head + Record(0x05, std::string(5, '\0')), "Message record of 5 bytes"},
      {head + Record(0x06, std::string(30, '\0')), "Chunk record whose fields overrun it"},
      {head + ChunkRecord("brotli", MessageRecord(1, 1, 5, "{}")), "compressed with 'brotli'"},
      {head + ChunkRecord("zstd", MessageRecord(1, 1, 5, "{}"), /*raw_records=*/"not zstd"), "is not a zstd frame"},
      // A chunk that claims 200 MiB where its zstd frame holds 31 bytes: refused before allocating.
      {head + ChunkRecord("zstd", MessageRecord(1, 1, 5, "{}"), "", false, 200ull << 20), "whose frame holds 33 bytes"},
      {head + ChunkRecord("lz4", MessageRecord(1, 1, 5, "{}"), /*raw_records=*/"not lz4 at all"),
       "does not decompress"},
      {head + ChunkRecord("", MessageRecord(1, 1, 5, "{}"), "", /*bad_crc=*/true), "fail their CRC"},
      {head + ChunkRecord("", MessageRecord(9, 1, 5, "{}")), "channel 9"},
      {head + ChunkRecord("", Record(0x20, "x")), "invalid opcode 0x20 in a Chunk"},
      {head + ChunkRecord("", MessageRecord(1, 1, 5, "{}").substr(0, 20)), "runs past the chunk"},
      {head + ChannelRecord(2, 7, "hil/x"), "schema 7"},
      {head + Record(0x04, std::string(3, '\0')), "Channel record"},
      {std::string(kMagic) + SchemaRecord(1), "expected a Header"},
      {head + HeaderRecord(), "second Header"},
  };
  for (const Case& c : cases) {
    WriteAll(path, c.bytes + DataEndRecord());
    McapReader r;
    Status open = r.Open(path);
    if (open.ok()) ReadAllMessages(r);
    EXPECT_FALSE(r.status().ok()) << c.expect;
    EXPECT_NE(r.status().message().find(c.expect), std::string::npos) << r.status().message();
    EXPECT_NE(
        r.status().message().find("byte offset " + std::to_string(c.expect == "expected a Header" ? 8 : head.size())),
        std::string::npos)
        << r.status().message();
  }
}

// Chunks of every compression the reader knows, as other writers make them: zstd and lz4
// frames, and uncompressed; the messages of a chunk handed out in log-time order.
TEST(McapReader, ReadsZstdLz4AndUncompressedChunksInLogTimeOrder) {
  TempDir dir;
  const std::string path = dir / "chunks.mcap";
  const std::string head = std::string(kMagic) + HeaderRecord() + SchemaRecord(1) + ChannelRecord(1, 1, "hil/alarm");
  const std::string late_first = MessageRecord(1, 2, kT0 + 2 * kMs, "b") + MessageRecord(1, 1, kT0 + kMs, "a");
  WriteAll(path,
           head + ChunkRecord("zstd", late_first) + ChunkRecord("lz4", MessageRecord(1, 3, kT0 + 3 * kMs, "c")) +
               ChunkRecord("", MessageRecord(1, 4, kT0 + 4 * kMs, "d") + MessageRecord(1, 5, kT0 + 5 * kMs, "e")) +
               DataEndRecord());
  McapReader r;
  ASSERT_TRUE(r.Open(path).ok());
  const std::vector<McapMessage> got = ReadAllMessages(r);
  ASSERT_TRUE(r.status().ok()) << r.status().message();
  ASSERT_EQ(got.size(), 5u);
  const char* want = "abcde";
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].data, std::string(1, want[i])) << i;
    EXPECT_EQ(got[i].sequence, i + 1);
  }
  EXPECT_EQ(r.chunks(), 3u);
  EXPECT_FALSE(r.truncated());
}

// What McapWriter writes by default (zstd chunks) reads back whole, and cut short, up to the
// last whole chunk before the cut.
TEST(McapReader, ReadsMcapWritersZstdChunksWholeAndCut) {
  TempDir dir;
  const std::string path = dir / "w.mcap";
  {
    McapWriter w(McapWriterOptions{.chunk_bytes = 1024});
    ASSERT_TRUE(w.Open(path).ok());
    const std::uint16_t ch = w.AddChannel(0, "hil/alarm", "json");
    for (int i = 0; i < 500; ++i)
      ASSERT_TRUE(
          w.Write(ch, static_cast<std::uint32_t>(i), kT0 + i * kMs, kT0, "{\"i\":" + std::to_string(i) + "}").ok());
    ASSERT_TRUE(w.Close().ok());
  }
  McapReader r;
  ASSERT_TRUE(r.Open(path).ok());
  const std::vector<McapMessage> all = ReadAllMessages(r);
  ASSERT_TRUE(r.status().ok()) << r.status().message();
  ASSERT_EQ(all.size(), 500u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].sequence, i);
  EXPECT_GT(r.chunks(), 5u);
  const std::string bytes = ReadAll(path);
  std::size_t previous = 0;
  for (std::size_t cut = 100; cut < bytes.size() - 200; cut += 211) {
    WriteAll(path, bytes.substr(0, cut));
    McapReader c;
    ASSERT_TRUE(c.Open(path).ok());
    const std::vector<McapMessage> got = ReadAllMessages(c);
    EXPECT_TRUE(c.status().ok()) << c.status().message();
    if (!c.truncated()) {  // cut in the summary, past Data End: the messages are all there
      EXPECT_EQ(got.size(), all.size()) << cut;
      break;
    }
    EXPECT_GE(got.size(), previous) << "a longer prefix reads fewer messages";
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].sequence, i);
    previous = got.size();
  }
  EXPECT_GT(previous, 400u) << "the cuts did not reach the last chunks";
}

TEST(McapReader, NotAnMcapFileFailsToOpen) {
  TempDir dir;
  const std::string path = dir / "text.mcap";
  WriteAll(path, "scenario: short-dive\nmode: realtime\n");
  McapReader r;
  const Status st = r.Open(path);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("'" + path + "' is not an MCAP file"), std::string::npos) << st.message();
  McapMessage m;
  EXPECT_FALSE(r.Next(m));
  WriteAll(path, "");
  EXPECT_NE(r.Open(path).message().find("is empty"), std::string::npos);
  EXPECT_NE(r.Open(dir / "").message().find("directory"), std::string::npos);
}

TEST(McapReader, MissingFileFailsNamingIt) {
  McapReader r;
  const Status st = r.Open("/nonexistent/dir/x.mcap");
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("cannot open '/nonexistent/dir/x.mcap': No such file"), std::string::npos)
      << st.message();
  McapMessage m;
  EXPECT_FALSE(r.Next(m));
}

}  // namespace
}  // namespace hil::record
