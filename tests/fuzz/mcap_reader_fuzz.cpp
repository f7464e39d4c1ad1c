// Fuzz target mcap_reader: rig/record/mcap_reader.hpp's McapReader (what `hil-rig replay` and
// the recording checks read a recording with) on the input as a whole file, through the real
// Open(path) (an in-memory file, /proc/self/fd/N) and Next() to the end.
//
// Invariants: Open either fails with a message or leaves a reader whose Next() ends; messages
// come in file order (increasing offsets inside the file) on a channel defined before them,
// their data inside the file; a channel's schema is 0 or one defined before it; at the end
// the reader is ended(), and either ok (maybe truncated()) or failed with a message naming the
// file; the consumed offset never passes the file size; Next() keeps returning false.
#include <sys/mman.h>
#include <unistd.h>

#include <string>

#include "rig/record/mcap_reader.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

// One in-memory file, rewritten for each input.
int MemFile() {
  static const int fd = memfd_create("mcap_reader_fuzz", 0);
  FUZZ_CHECK(fd >= 0);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = MemFile();
  FUZZ_CHECK(ftruncate(fd, 0) == 0);
  FUZZ_CHECK(pwrite(fd, data, size, 0) == static_cast<ssize_t>(size));
  const std::string path = "/proc/self/fd/" + std::to_string(fd);

  hil::record::McapReader r;
  const hil::record::Status opened = r.Open(path);
  if (!opened) {
    FUZZ_CHECK(!opened.message().empty());
    hil::record::McapMessage m;
    FUZZ_CHECK(!r.Next(m));
    return 0;
  }
  FUZZ_CHECK(r.size() == size);
  hil::record::McapMessage m;
  std::uint64_t last = 0;
  bool first = true;
  std::size_t count = 0;
  while (r.Next(m)) {
    // Offsets grow from record to record; the messages of one chunk share its offset, and their
    // data (decompressed) may be larger than the file but never than a chunk may be.
    FUZZ_CHECK(first || m.offset >= last);
    first = false;
    last = m.offset;
    FUZZ_CHECK(m.offset < size && m.data.size() <= hil::record::kMaxChunkBytes);
    FUZZ_CHECK(r.channels().count(m.channel_id) == 1);
    FUZZ_CHECK(r.offset() <= size);
    ++count;
  }
  FUZZ_CHECK(r.ended());
  FUZZ_CHECK(r.offset() <= size);
  if (!r.status()) FUZZ_CHECK(r.status().message().find(path) != std::string::npos);
  for (const auto& [id, ch] : r.channels()) {
    FUZZ_CHECK(ch.id == id);
    FUZZ_CHECK(ch.schema_id == 0 || r.schemas().count(ch.schema_id) == 1);
  }
  for (const auto& [id, s] : r.schemas()) FUZZ_CHECK(s.id == id && id != 0);
  FUZZ_CHECK(!r.Next(m));
  (void)count;
  return 0;
}
